"""The hardware trial tares the wrist sensor first, with the arm held still."""

import dataclasses

import numpy as np
import pytest
from pydrake.systems.primitives import ConstantVectorSource

from screwlfd_drake.errors import UserError
from screwlfd_drake.station.config import StationConfig
from screwlfd_drake.station.ik import solve_ik
from screwlfd_drake.station.make_station import Loopback
from screwlfd_drake.station.panda import Q_HOME, make_control_plant
from screwlfd_drake.station.tare import measure_tare, tared
from screwlfd_drake.trial.run import run_hardware_trial
from screwlfd_drake.trial.scenario import DemonstrationSource, SimulationSettings, make_experiment
from screwlfd_drake.trial.skill_source import learn_experiment_skill

# A miscalibrated sensor: what the station subtracts is off by this much.
OFFSET = [0.01, -0.02, 0.03, 1.5, -0.7, 0.4]


def test_the_tare_measures_the_offset_and_removes_it():
    config = StationConfig()
    config.hardware.ft_bias = list(OFFSET)
    tare = measure_tare(config, Q_HOME, loopback=True)
    np.testing.assert_allclose(tare.bias, -np.array(OFFSET), atol=1e-9)
    assert tare.samples >= 190 and tare.std.max() < 1e-9
    np.testing.assert_allclose(tared(config, tare).hardware.ft_bias, 0.0, atol=1e-9)
    assert "tared the F/T sensor over 200 ms" in str(tare)


@pytest.mark.parametrize("hand_open", [False, True])
def test_the_hardware_tare_holds_the_hand_as_asked(hand_open, monkeypatch):
    from screwlfd_drake.station import tare as tare_module
    sources = []

    def recording_source(value):
        sources.append(np.asarray(value, float))
        return ConstantVectorSource(value)
    monkeypatch.setattr(tare_module, "ConstantVectorSource", recording_source)
    measure_tare(StationConfig(), Q_HOME, loopback=True, hand_open=hand_open)
    (hand,) = [v for v in sources if v.shape == (1,)]
    assert hand[0] == (0.0 if hand_open else 1.0)


def test_only_a_task_that_starts_in_contact_tares_with_the_hand_open():
    from screwlfd_drake.station.tare import tare_with_hand_open
    from screwlfd_drake.tasks import make_task
    config = StationConfig()
    assert tare_with_hand_open(make_task("screw"), config)
    assert not tare_with_hand_open(make_task("peg"), config)
    config.ft_sensor.tare_hand_open_in_contact = False
    assert not tare_with_hand_open(make_task("screw"), config)


def test_a_stale_sensor_cannot_be_tared():
    from screwlfd_drake.station.stream_relay import StreamSwitch
    with pytest.raises(UserError, match="cannot tare the F/T sensor: FT_SENSOR stale"):
        measure_tare(StationConfig(), Q_HOME,
                     loopback=Loopback([StreamSwitch("FT_SENSOR", 0.05)]))


@pytest.mark.parametrize("window", [0.0, 0.2])
def test_a_hardware_trial_reads_zero_in_free_space_only_when_tared(window):
    e = make_experiment(task="peg", direction="forward", simulated=False,
                        demonstration=DemonstrationSource(teacher_seed=0),
                        simulation=SimulationSettings(duration_s=1.0, log_period_s=0.01))
    e.station.hardware.ft_bias = list(OFFSET)
    e.station.hardware.tare_window_s = window
    skill = learn_experiment_skill(e)
    plant, frame_E = make_control_plant()
    q0 = solve_ik(plant, frame_E, skill.forward_dmp.pose(skill.forward_dmp.initial_state()), Q_HOME)
    result = run_hardware_trial(e, skill, loopback=True, q0=q0, realtime_rate=0.0)
    offset_force = np.linalg.norm(OFFSET[3:])
    if window:
        assert result.peak_force_N < 0.05
        np.testing.assert_allclose(result.log["ft_tare"], -np.array(OFFSET), atol=1e-6)
    else:
        assert abs(result.peak_force_N - offset_force) < 0.05
        np.testing.assert_array_equal(result.log["ft_tare"], np.zeros(6))
    assert e.station.hardware.ft_bias == OFFSET      # the caller's experiment is left as it was
    assert dataclasses.is_dataclass(e)


@pytest.mark.parametrize("window", [0.0, 0.2])
def test_a_silent_robot_is_one_line_not_a_traceback(window):
    from pydrake.lcm import DrakeLcm
    e = make_experiment(task="peg", direction="reverse", simulated=False,
                        demonstration=DemonstrationSource(teacher_seed=0),
                        simulation=SimulationSettings(duration_s=1.0))
    e.station.hardware.wait_for_first_message_s = 0.1
    e.station.hardware.tare_window_s = window
    with pytest.raises(UserError, match="no message from the robot within 0.1 s"):
        run_hardware_trial(e, lcm=DrakeLcm("memq://"), q0=Q_HOME, realtime_rate=0.0)


def test_the_lag1_autocorrelation_tells_white_noise_from_low_passed():
    from screwlfd_drake.station.tare import _lag1
    rng = np.random.default_rng(5)
    white = rng.normal(0.0, 0.3, (4000, 6))
    low = np.empty_like(white)
    y = np.zeros(6)
    for k, x in enumerate(white):
        y = 0.7 * y + 0.3 * x
        low[k] = y
    assert np.all(np.abs(_lag1(white)) < 0.06)
    np.testing.assert_allclose(_lag1(low), 0.7, atol=0.05)
    assert np.all(_lag1(np.ones((50, 6))) == 0.0)


@pytest.mark.parametrize("task", ["battery", "screw"])
def test_a_noiseless_simulated_tare_gives_the_release_test_no_floor(task):
    # Why a row without F/T noise keeps its key (evaluation/conditions.py
    # _NOISY_SENSOR_ONLY, decisions E27): a still arm's tare spread gives a
    # floor below 1e-5 of the 0.1 threshold's units; with the robustness
    # sweep's noise (0.3 N, 0.01 N m) 0.06-0.1.
    from screwlfd_drake.controller.config import (ProgressAdmittanceConfig,
                                                  controller_config_for_task)
    from screwlfd_drake.station.tare import measure_simulated_tare
    from screwlfd_drake.systems.progress_admittance import ProgressAdmittance
    from screwlfd_drake.tasks import make_task
    from tests.systems.test_progress_admittance import TRANSLATION
    weights = controller_config_for_task(task).load_translation
    system = ProgressAdmittance([TRANSLATION], weights, weights, ProgressAdmittanceConfig(),
                                probe_filter_s=0.05, probe_unsigned=True)
    context = system.CreateDefaultContext()
    system.GetInputPort("axis_E").FixValue(context, [0, 0, 1, 0, 0, 0])
    floors = []
    for noise in (0.0, 0.3):
        config = StationConfig()
        config.ft_sensor.force_noise_std, config.ft_sensor.torque_noise_std = noise, noise / 30
        t = make_task(task)
        tare = measure_simulated_tare(t, t.randomize(np.random.default_rng(1)), config)
        system.set_sensor_noise(context, tare.std, tare.lag1, tare.samples)
        floors.append(system.GetOutputPort("probe_floor").Eval(context)[0])
    assert floors[0] < 1e-5
    assert 0.03 < floors[1] < 0.12
    print(f"{task}: floor {floors[0]:.2e} noiseless, {floors[1]:.3f} at 0.3 N")
