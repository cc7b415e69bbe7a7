"""The hardware station's watchdog: a stale or disordered stream holds the arm,
and a hardware trial ends in stale_input naming the channel."""

import numpy as np
import pytest
from pydrake.systems.analysis import Simulator

from drake import lcmt_force_torque, lcmt_panda_status, lcmt_schunk_wsg_status
from screwlfd_drake.station.ik import solve_ik
from screwlfd_drake.station.make_station import Loopback
from screwlfd_drake.station.panda import Q_HOME, make_control_plant
from screwlfd_drake.station.stream_relay import StreamSwitch
from screwlfd_drake.station.watchdog import FaultKind, Stream, StreamWatchdog
from screwlfd_drake.systems.modes import SkillMode
from screwlfd_drake.trial.diagram import build_diagram
from screwlfd_drake.trial.run import run_hardware_trial
from screwlfd_drake.trial.scenario import DemonstrationSource, SimulationSettings, make_experiment
from screwlfd_drake.trial.skill_source import learn_experiment_skill

CHANNELS = ("PANDA_STATUS", "FT_SENSOR", "HAND_STATUS")


# -- the LeafSystem alone ---------------------------------------------------------------

def _messages(t_us):
    status, ft, hand = lcmt_panda_status(), lcmt_force_torque(), lcmt_schunk_wsg_status()
    status.utime, ft.timestamp, hand.utime = t_us
    return status, ft, hand


def _fixed_watchdog(max_age=(0.02, 0.02, 0.1)):
    w = StreamWatchdog(max_age)
    context = w.CreateDefaultContext()
    w.GetInputPort("position_command").FixValue(context, np.arange(7.0))
    w.GetInputPort("hand_command").FixValue(context, [1.0])
    return w, context


def _feed(w, context, t_us):
    for port, msg in zip(("panda_status", "ft_sensor", "hand_status"), _messages(t_us)):
        w.GetInputPort(port).FixValue(context, msg)


def _step_to(w, context, simulator, t):
    simulator.AdvanceTo(t)
    return int(w.GetOutputPort("fault").Eval(context)[0])


def test_fresh_streams_pass_the_commands_on():
    w, context = _fixed_watchdog()
    simulator = Simulator(w, context)
    for k in range(1, 60):
        _feed(w, context, (k * 1000,) * 3)
        assert _step_to(w, context, simulator, k * 1e-3) == Stream.NONE
    np.testing.assert_array_equal(w.GetOutputPort("position_command_out").Eval(context),
                                  np.arange(7.0))


@pytest.mark.parametrize("stream", [Stream.PANDA_STATUS, Stream.FT_SENSOR, Stream.HAND_STATUS])
def test_a_stream_without_news_past_its_age_is_stale_and_the_command_is_held(stream):
    max_age = (0.02, 0.02, 0.1)
    w, context = _fixed_watchdog(max_age)
    simulator = Simulator(w, context)
    k_stop = 10
    for k in range(400):
        stamps = [k * 1000] * 3
        if k > k_stop:
            stamps[stream - 1] = k_stop * 1000     # the same message again: no news
        _feed(w, context, stamps)
        if _step_to(w, context, simulator, k * 1e-3) != Stream.NONE:
            break
    assert int(w.GetOutputPort("fault").Eval(context)[0]) == stream
    assert int(w.GetOutputPort("fault_kind").Eval(context)[0]) == FaultKind.STALE
    age = max_age[stream - 1]
    assert age < w.GetOutputPort("fault_age").Eval(context)[0] <= age + 0.0011
    # Held from now on: a new command and fresh streams change nothing.
    w.GetInputPort("position_command").FixValue(context, np.zeros(7))
    w.GetInputPort("hand_command").FixValue(context, [0.0])
    _feed(w, context, (10**9,) * 3)
    simulator.AdvanceTo(context.get_time() + 0.05)
    np.testing.assert_array_equal(w.GetOutputPort("position_command_out").Eval(context),
                                  np.arange(7.0))
    assert w.GetOutputPort("hand_command_out").Eval(context)[0] == 1.0
    assert int(w.GetOutputPort("fault").Eval(context)[0]) == stream


def test_a_stamp_going_backwards_is_a_fault():
    w, context = _fixed_watchdog()
    simulator = Simulator(w, context)
    for k in range(1, 6):
        _feed(w, context, (k * 1000,) * 3)
        _step_to(w, context, simulator, k * 1e-3)
    _feed(w, context, (6000, 2000, 6000))
    assert _step_to(w, context, simulator, 6e-3) == Stream.FT_SENSOR
    assert int(w.GetOutputPort("fault_kind").Eval(context)[0]) == FaultKind.BACKWARDS


# -- a whole reverse skill on the loopback robot ----------------------------------------

@pytest.fixture(scope="module")
def peg_reverse():
    """The peg's reverse skill (it starts in its first primitive) and where the
    loopback robot stands."""
    e = make_experiment(task="peg", direction="reverse", simulated=False,
                        demonstration=DemonstrationSource(teacher_seed=0),
                        simulation=SimulationSettings(duration_s=0.6, log_period_s=0.001))
    skill = learn_experiment_skill(e)
    plant, frame_E = make_control_plant()
    dmp = skill.reverse_dmp
    return e, skill, solve_ik(plant, frame_E, dmp.pose(dmp.initial_state()), Q_HOME)


PAUSE_AT = 0.3


@pytest.mark.parametrize("channel", CHANNELS)
def test_a_paused_stream_mid_primitive_ends_the_trial_in_stale_input_within_25_ms(
        peg_reverse, channel):
    e, skill, q0 = peg_reverse
    # The hand's default age is 0.1 s (a bridge reports slower); 20 ms here as for the others.
    e.station.hardware.hand_status_max_age_s = 0.02
    result = run_hardware_trial(e, skill, loopback=Loopback([StreamSwitch(channel, PAUSE_AT, 0.05)]),
                                q0=q0, realtime_rate=0.0)
    assert result.reason == "stale_input" and not result.success
    assert result.fault.startswith(f"{channel} stale")
    assert PAUSE_AT + 0.02 < result.duration_s <= PAUSE_AT + 0.025
    assert result.log["mode"][-1] == SkillMode.PRIMITIVE      # it stopped mid-primitive


def test_the_hand_default_age_rides_out_a_50_ms_gap(peg_reverse):
    e, skill, q0 = peg_reverse
    e.station.hardware.hand_status_max_age_s = 0.1
    result = run_hardware_trial(
        e, skill, loopback=Loopback([StreamSwitch("HAND_STATUS", PAUSE_AT, 0.05)]),
        q0=q0, realtime_rate=0.0)
    assert result.reason != "stale_input" and result.fault == ""


@pytest.mark.parametrize("switch, kind", [
    (StreamSwitch("FT_SENSOR", PAUSE_AT, mode="delay", delay_s=0.03), "stale"),
    (StreamSwitch("PANDA_STATUS", PAUSE_AT, mode="rewind", delay_s=0.01), "backwards"),
])
def test_a_delayed_or_rewound_stream_is_a_fault(peg_reverse, switch, kind):
    e, skill, q0 = peg_reverse
    result = run_hardware_trial(e, skill, loopback=Loopback([switch]), q0=q0, realtime_rate=0.0)
    assert result.reason == "stale_input"
    assert result.fault.startswith(f"{switch.channel} {kind}")
    assert result.duration_s <= PAUSE_AT + 0.025


def test_after_a_fault_the_arm_holds_even_when_the_stream_comes_back(peg_reverse):
    """The FT stream pauses for 50 ms and resumes; the arm stops at the fault
    and stays there while the controller goes on commanding."""
    e, skill, q0 = peg_reverse
    td = build_diagram(e, skill, hardware=True, q0=q0,
                       loopback=Loopback([StreamSwitch("FT_SENSOR", PAUSE_AT, 0.05)]))
    td.station.realtime_rate = 0.0
    simulator = Simulator(td.diagram)
    td.initialize(simulator)
    context = simulator.get_mutable_context()
    station_context = td.station.diagram.GetMyContextFromRoot(context)
    q_port = td.station.diagram.GetOutputPort("panda.state_estimated")
    simulator.AdvanceTo(PAUSE_AT + 0.03)
    assert td.station.fault(context).channel == "FT_SENSOR"
    q_held = q_port.Eval(station_context)[:7].copy()
    ik_context = td.ik.GetMyContextFromRoot(context)
    ik_before = td.ik.get_output_port().Eval(ik_context).copy()
    simulator.AdvanceTo(PAUSE_AT + 0.3)     # the stream is back since PAUSE_AT + 0.05
    np.testing.assert_array_equal(q_port.Eval(station_context)[:7], q_held)
    ik_after = td.ik.get_output_port().Eval(ik_context)
    assert np.abs(ik_after - ik_before).max() > 1e-5      # the controller still commanded motion
