import math

import numpy as np
import pytest

from screwlfd_drake.controller.config import LoadWeights, ProgressAdmittanceConfig
from screwlfd_drake.systems.progress_admittance import ProgressAdmittance
from screwlfd_drake.learning.screw_fit import Primitive
from tests.systems.helpers import advance_ticks, simulator_for, value, wrench

# A translation along +z, 10 mm in 2 s: theta_dot_0 = 5 mm/s, B = 2000, M = 100.
TRANSLATION = Primitive("translation", np.array([0.0, 0.0, 1.0]), np.zeros(3), math.inf, 0.010, 2.0)
# A screw about z, 90 degrees in 3 s.
SCREW = Primitive("screw", (0, 0, 1), (0, 0, 0), 0.001, math.pi / 2, 3.0)
WEIGHTS = LoadWeights(kF_par=1.0, kT_par=5.0, kF_perp=0.0, kT_perp=0.0)


def make(force_z=0.0, torque_z=0.0):
    system = ProgressAdmittance([TRANSLATION, SCREW], WEIGHTS, WEIGHTS, ProgressAdmittanceConfig())
    simulator, context = simulator_for(system)
    fix = {name: system.GetInputPort(name) for name in
           ("wrench_E", "axis_E", "primitive_index", "primitive_epoch", "enable")}
    fix["wrench_E"].FixValue(context, wrench((0, 0, torque_z), (0, 0, force_z)))
    fix["axis_E"].FixValue(context, [0, 0, 1, 0, 0, 0])
    fix["primitive_index"].FixValue(context, [0])
    fix["primitive_epoch"].FixValue(context, [1])
    fix["enable"].FixValue(context, [1])
    advance_ticks(simulator, 1)  # the first tick latches the epoch
    return system, simulator, context, fix


def test_free_motion_runs_at_nominal_speed_and_never_ends():
    system, simulator, context, _ = make()
    advance_ticks(simulator, 1000)
    assert value(system, context, "theta_dot") == pytest.approx(0.005)
    assert value(system, context, "theta") == pytest.approx(0.005, rel=1e-9)
    assert value(system, context, "done") == 0.0


def test_step_load_matches_the_analytic_first_order_response():
    load = 4.0  # N opposing: F_z = -4
    system, simulator, context, _ = make(force_z=-load)
    B, tau = 10.0 / 0.005, 0.05
    for ticks in (10, 40, 100, 300):
        advance_ticks(simulator, ticks - (round(context.get_time() * 1000) - 1))
        t = ticks * 1e-3
        expected = 0.005 - load / B * (1.0 - math.exp(-t / tau))
        assert value(system, context, "theta_dot") == pytest.approx(expected, rel=1e-9)
    assert value(system, context, "load") == pytest.approx(load)


def test_opposing_load_slows_and_assisting_load_speeds_up():
    slow, sim_s, ctx_s, _ = make(force_z=-3.0)
    fast, sim_f, ctx_f, _ = make(force_z=+3.0)
    advance_ticks(sim_s, 500)
    advance_ticks(sim_f, 500)
    assert value(slow, ctx_s, "theta_dot") < 0.005 < value(fast, ctx_f, "theta_dot")


def test_stall_reports_done_after_0_3_s_below_10_percent():
    # L = B theta_dot_0 = 10 drives theta_dot = theta_dot_0 exp(-t / 0.05), below
    # 10 % from t = 0.05 ln 10 = 0.115 s; done 0.3 s later, at 0.415 s.
    system, simulator, context, _ = make(force_z=-10.0)
    advance_ticks(simulator, 400)
    assert value(system, context, "done") == 0.0
    advance_ticks(simulator, 20)
    assert value(system, context, "done") == 1.0


def test_new_epoch_restarts_progress_for_the_selected_primitive():
    system, simulator, context, fix = make(force_z=-10.0)
    advance_ticks(simulator, 600)
    assert value(system, context, "done") == 1.0
    fix["primitive_index"].FixValue(context, [1])
    fix["primitive_epoch"].FixValue(context, [2])
    fix["wrench_E"].FixValue(context, wrench())
    advance_ticks(simulator, 1)
    assert value(system, context, "theta") == 0.0
    assert value(system, context, "done") == 0.0
    advance_ticks(simulator, 1000)
    assert value(system, context, "theta") == pytest.approx(math.pi / 2 / 3.0, rel=1e-9)


def test_screw_torque_about_the_axis_is_weighted():
    system, simulator, context, fix = make()
    fix["primitive_index"].FixValue(context, [1])
    fix["primitive_epoch"].FixValue(context, [2])
    fix["wrench_E"].FixValue(context, wrench(torque=(0, 0, -0.2)))
    advance_ticks(simulator, 3)
    assert value(system, context, "load") == pytest.approx(5.0 * 0.2)


def test_disabled_progress_is_frozen():
    system, simulator, context, fix = make()
    advance_ticks(simulator, 100)
    theta = value(system, context, "theta")
    fix["enable"].FixValue(context, [0])
    advance_ticks(simulator, 100)
    assert value(system, context, "theta") == theta


def _fix_translation_along_z(system, context):
    """Every input but the wrench: primitive 0, an axis along z through E, driving."""
    for name, v in (("axis_E", [0, 0, 1, 0, 0, 0]), ("primitive_index", [0]),
                    ("primitive_epoch", [1]), ("enable", [1])):
        system.GetInputPort(name).FixValue(context, v)


def _probe(filter_s, wrenches):
    """probe_load and load after each of `wrenches` (one per tick), perp weights on."""
    weights = LoadWeights(kF_par=1.0, kT_par=5.0, kF_perp=1.0, kT_perp=0.1)
    system = ProgressAdmittance([TRANSLATION], weights, weights, ProgressAdmittanceConfig(),
                                probe_filter_s=filter_s)
    simulator, context = simulator_for(system)
    _fix_translation_along_z(system, context)
    port = system.GetInputPort("wrench_E")
    port.FixValue(context, wrenches[0])
    advance_ticks(simulator, 1)
    probe, raw = [], []
    for w in wrenches:
        port.FixValue(context, w)
        advance_ticks(simulator, 1)
        probe.append(value(system, context, "probe_load"))
        raw.append(value(system, context, "load"))
    return np.array(probe), np.array(raw)


def test_probe_load_without_a_filter_is_the_load():
    rng = np.random.default_rng(1)
    probe, raw = _probe(0.0, rng.normal(0.0, 0.3, (200, 6)))
    assert np.array_equal(probe, raw)


def test_probe_load_filters_sensor_noise_below_the_release_threshold():
    # A real wrist sensor's noise, no contact: the per-tick median |L| is far
    # above the 0.1 release threshold, the filtered one well below it.
    rng = np.random.default_rng(2)
    noise = np.hstack([rng.normal(0.0, 0.01, (3000, 3)), rng.normal(0.0, 0.3, (3000, 3))])
    probe, raw = _probe(0.05, noise)
    assert np.median(np.abs(raw[500:])) > 0.3
    assert np.median(np.abs(probe[500:])) < 0.06


def test_probe_load_keeps_a_slow_contact_load():
    # A 1 Hz lateral load of 2.5 N (a blocked dither) passes a 50 ms filter at ~95%.
    t = np.arange(3000) * 1e-3
    w = np.zeros((3000, 6))
    w[:, 3] = 2.5 * np.cos(2 * np.pi * t)
    w[:, 4] = 2.5 * np.sin(2 * np.pi * t)
    probe, raw = _probe(0.05, w)
    assert np.median(probe[1000:]) == pytest.approx(np.median(raw[1000:]), rel=0.06)


def _unload_system(weights, force_of_theta):
    """ProgressAdmittance in UNLOAD against a spring along z: F_z = force_of_theta(theta)."""
    system = ProgressAdmittance([TRANSLATION], weights, weights, ProgressAdmittanceConfig())
    simulator, context = simulator_for(system)
    for name, v in (("axis_E", [0, 0, 1, 0, 0, 0]), ("primitive_index", [0]),
                    ("primitive_epoch", [1]), ("enable", [2])):
        system.GetInputPort(name).FixValue(context, v)
    port = system.GetInputPort("wrench_E")
    theta = 0.0
    for _ in range(3000):
        port.FixValue(context, wrench((0, 0, 0), force_of_theta(theta)))
        advance_ticks(simulator, 1)
        theta = value(system, context, "theta")
    return system, context


def test_unload_backs_off_until_the_axial_load_is_gone_then_is_done():
    # Pressed 2 mm into a 5 kN/m stop (F_z = -10 N pushing back): UNLOAD moves
    # theta backwards until the spring is relaxed, at no more than nominal speed.
    def stop(theta):
        return (0.0, 0.0, -5000.0 * max(0.0, 0.002 + theta))
    system, context = _unload_system(WEIGHTS, stop)
    assert value(system, context, "theta") == pytest.approx(-0.002, abs=2e-5)
    assert value(system, context, "done") == 1.0


def test_unload_ignores_the_perpendicular_terms():
    # A lateral 5 N (kF_perp 1) would drive DRIVE back forever; UNLOAD stays put.
    weights = LoadWeights(kF_par=1.0, kT_par=5.0, kF_perp=1.0, kT_perp=1.0)
    system, context = _unload_system(weights, lambda theta: (5.0, 0.0, 0.0))
    assert value(system, context, "theta") == 0.0
def _bounce(config, mean_force_z, seconds=3.0, half_period_ticks=29, swing_N=20.0):
    """A load alternating every half_period_ticks between mean +- swing (a bounce
    at a stop, decisions E16); returns the first tick done is ON (None), and
    theta_dot per tick."""
    system = ProgressAdmittance([TRANSLATION], WEIGHTS, WEIGHTS, config)
    simulator, context = simulator_for(system)
    _fix_translation_along_z(system, context)
    port = system.GetInputPort("wrench_E")
    port.FixValue(context, wrench())
    advance_ticks(simulator, 1)
    done_at, speeds = None, []
    for tick in range(round(seconds * 1000)):
        sign = 1.0 if (tick // half_period_ticks) % 2 == 0 else -1.0
        port.FixValue(context, wrench(force=(0, 0, mean_force_z - sign * swing_N)))
        advance_ticks(simulator, 1)
        speeds.append(value(system, context, "theta_dot"))
        if done_at is None and value(system, context, "done") == 1.0:
            done_at = tick + 1
    return done_at, np.array(speeds)


def test_a_bounce_without_net_progress_is_a_stall_after_one_window():
    # The mean load 10 (= B theta_dot_0) stops progress on average, the swing
    # drives theta_dot above 10 % of nominal in every 58 ms: the per-tick rule
    # never holds 0.3 s; the window rule ends it once a second has been seen.
    off, speeds = _bounce(ProgressAdmittanceConfig(window_stall_s=0.0), -10.0)
    assert off is None
    assert all(np.max(speeds[k:k + 300]) > 0.1 * 0.005 for k in range(0, len(speeds) - 300, 50))
    on, _ = _bounce(ProgressAdmittanceConfig(), -10.0)
    assert on is not None and 1000 <= on <= 1100


def test_a_bounce_with_net_progress_above_the_window_fraction_goes_on():
    # Mean load 9: theta advances at about 10 % of nominal on average (above
    # window_stall_speed_fraction 5 %), so neither rule ends the primitive.
    done_at, speeds = _bounce(ProgressAdmittanceConfig(), -9.0)
    assert done_at is None
    assert np.mean(speeds[500:]) == pytest.approx(0.1 * 0.005, rel=0.1)


def test_the_window_restarts_with_the_epoch_and_skips_disabled_ticks():
    config = ProgressAdmittanceConfig(termination_duration_s=100.0)  # the window rule alone
    system = ProgressAdmittance([TRANSLATION], WEIGHTS, WEIGHTS, config)
    simulator, context = simulator_for(system)
    fix = {name: system.GetInputPort(name) for name in
           ("wrench_E", "axis_E", "primitive_index", "primitive_epoch", "enable")}
    for name, v in (("axis_E", [0, 0, 1, 0, 0, 0]), ("primitive_index", [0]),
                    ("primitive_epoch", [1]), ("enable", [1])):
        fix[name].FixValue(context, v)
    fix["wrench_E"].FixValue(context, wrench(force=(0, 0, -200.0)))  # theta_dot < 0 at once
    advance_ticks(simulator, 1)
    advance_ticks(simulator, 600)
    fix["primitive_epoch"].FixValue(context, [2])      # a restart after 0.6 s
    advance_ticks(simulator, 1)
    fix["enable"].FixValue(context, [0])               # 2 s disabled: no window time
    advance_ticks(simulator, 2000)
    fix["enable"].FixValue(context, [1])
    advance_ticks(simulator, 990)
    assert value(system, context, "done") == 0.0
    advance_ticks(simulator, 20)
    assert value(system, context, "done") == 1.0


def _measured_stall(follow):
    """Free motion (no load) with the measured-progress window rule; the measured
    progress follows the commanded one (follow) or stays frozen after 0.5 s."""
    system = ProgressAdmittance([TRANSLATION], WEIGHTS, WEIGHTS, ProgressAdmittanceConfig(),
                                measured_stall=True)
    simulator, context = simulator_for(system)
    for name, v in (("wrench_E", wrench((0, 0, 0), (0, 0, 0))), ("axis_E", [0, 0, 1, 0, 0, 0]),
                    ("primitive_index", [0]), ("primitive_epoch", [1]), ("enable", [1]),
                    ("theta_measured", [0.0])):
        system.GetInputPort(name).FixValue(context, v)
    done_at = None
    for tick in range(3000):
        theta = value(system, context, "theta")
        measured = theta - 0.0005 if follow or tick < 500 else measured
        system.GetInputPort("theta_measured").FixValue(context, [measured])
        advance_ticks(simulator, 1)
        if done_at is None and value(system, context, "done") == 1.0:
            done_at = tick
    return done_at


def test_measured_progress_that_does_not_follow_is_a_stall():
    assert _measured_stall(follow=True) is None      # free motion never ends
    done_at = _measured_stall(follow=False)           # frozen from 0.5 s: one window later
    assert done_at is not None and 1400 <= done_at <= 1600


@pytest.mark.parametrize("lowpass", [0.0, 0.6])
def test_the_probe_floor_is_the_mean_unsigned_load_of_the_sensor_noise(lowpass):
    # White noise, and noise low-passed as FtSensor's lowpass_cutoff_hz does
    # (AR(1), lag-1 autocorrelation 0.6): the floor set from the raw noise's
    # std and lag-1 autocorrelation (as a tare measures them; a tare of
    # 10^9 samples, so no mean error) is the mean probe_load the filtered
    # noise gives, within sampling error (decisions E27).
    from screwlfd_drake.station.tare import _lag1
    rng = np.random.default_rng(3)
    white = np.hstack([rng.normal(0.0, 0.01, (6000, 3)), rng.normal(0.0, 0.3, (6000, 3))])
    noise = np.empty_like(white)
    y = np.zeros(6)
    for k, x in enumerate(white):
        y = lowpass * y + (1.0 - lowpass) * x
        noise[k] = y
    weights = LoadWeights(kF_par=1.5, kT_par=10.0, kF_perp=1.0, kT_perp=1.0)
    system = ProgressAdmittance([TRANSLATION], weights, weights, ProgressAdmittanceConfig(),
                                probe_filter_s=0.05, probe_unsigned=True)
    simulator, context = simulator_for(system)
    _fix_translation_along_z(system, context)
    port = system.GetInputPort("wrench_E")
    port.FixValue(context, noise[0])
    advance_ticks(simulator, 1)
    assert value(system, context, "probe_floor") == 0.0   # no noise given yet
    system.set_sensor_noise(context, noise.std(axis=0), _lag1(noise), 10**9)
    probe = []
    for w in noise:
        port.FixValue(context, w)
        advance_ticks(simulator, 1)
        probe.append(value(system, context, "probe_load"))
    assert value(system, context, "probe_floor") == pytest.approx(np.mean(probe[500:]), rel=0.08)


def test_the_tares_mean_error_raises_the_floor():
    weights = LoadWeights(kF_par=1.0, kT_par=0.0, kF_perp=0.0, kT_perp=0.0)
    system = ProgressAdmittance([TRANSLATION], weights, weights, ProgressAdmittanceConfig(),
                                probe_filter_s=0.05, probe_unsigned=True)
    context = system.CreateDefaultContext()
    system.GetInputPort("axis_E").FixValue(context, [0, 0, 1, 0, 0, 0])
    sigma = [0.0] * 5 + [0.3]
    floors = []
    for n in (10**9, 200):
        system.set_sensor_noise(context, sigma, np.zeros(6), n)
        floors.append(system.GetOutputPort("probe_floor").Eval(context)[0])
    a = 1e-3 / 0.051
    # |f_z| of N(0, s): s sqrt(2/pi); s^2 = 0.09 a / (2 - a) filtered, + 0.09 / 200 the tare's.
    assert floors[0] == pytest.approx(math.sqrt(2 / math.pi * 0.09 * a / (2 - a)))
    assert floors[1] == pytest.approx(math.sqrt(2 / math.pi * (0.09 * a / (2 - a) + 0.09 / 200)))


def test_past_its_demonstrated_end_a_translation_slows_to_the_past_end_speed():
    # 10 mm in 2 s (5 mm/s nominal); past 10 mm at most 2 mm/s (decisions
    # E28); free of load it still never stalls, and off it runs on at 5 mm/s.
    def run(past_end_speed, ticks):
        system = ProgressAdmittance([TRANSLATION], WEIGHTS, WEIGHTS, ProgressAdmittanceConfig(),
                                    past_end_speed=past_end_speed)
        simulator, context = simulator_for(system)
        _fix_translation_along_z(system, context)
        system.GetInputPort("wrench_E").FixValue(context, np.zeros(6))
        advance_ticks(simulator, 1 + ticks)
        return (value(system, context, "theta"), value(system, context, "theta_dot"),
                value(system, context, "done"))
    theta, theta_dot, done = run(0.002, 3000)
    assert theta_dot == pytest.approx(0.002)
    assert theta == pytest.approx(0.010 + 0.002 * 1.0, abs=1e-5)
    assert done == 0.0
    assert run(0.0, 3000)[0] == pytest.approx(0.015, abs=1e-5)
    assert run(0.010, 3000)[0] == pytest.approx(0.015, abs=1e-5)   # faster than nominal: no limit


def test_past_the_end_a_steady_load_of_10_still_stops_progress():
    system = ProgressAdmittance([TRANSLATION], WEIGHTS, WEIGHTS, ProgressAdmittanceConfig(),
                                past_end_speed=0.002)
    simulator, context = simulator_for(system)
    _fix_translation_along_z(system, context)
    system.GetInputPort("wrench_E").FixValue(context, np.zeros(6))
    advance_ticks(simulator, 2500)
    system.GetInputPort("wrench_E").FixValue(context, wrench(force=(0, 0, -10.0)))
    advance_ticks(simulator, 1000)
    assert value(system, context, "done") == 1.0
    assert abs(value(system, context, "theta_dot")) < 1e-4
