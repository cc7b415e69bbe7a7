import numpy as np
import pytest

from screwlfd_drake.systems.hand_schedule import HandSchedule, hand_schedule
from tests.systems.helpers import advance_ticks, simulator_for, value


def test_schedule_forward_and_reverse_switch_where_the_teacher_did():
    t = np.arange(0.0, 1.0, 0.1)                # 0.0 ... 0.9
    closed = [1, 1, 1, 0, 0, 1, 1, 1, 1, 0]    # opens at 0.3, closes at 0.5, opens at 0.9
    assert np.allclose(hand_schedule(t, closed), [(0.0, 1), (0.3, 0), (0.5, 1), (0.9, 0)])
    # reversed: the last sample's opening is at 0.9 - 0.9 = 0, so it starts
    # closed; opens at 0.9 - 0.5, closes at 0.9 - 0.3
    rev = hand_schedule(t, closed, "reverse")
    assert np.allclose(rev, [(0.0, 1), (0.4, 0), (0.6, 1)])
    assert np.allclose(hand_schedule(t, closed[:9] + [1], "reverse"), [(0.0, 1), (0.4, 0), (0.6, 1)])
    with pytest.raises(ValueError):
        hand_schedule(t, closed[:-1])


def _command(system, context):
    return value(system, context, "hand.command")


def test_hand_follows_the_schedule_on_the_dmp_clock_and_holds_when_disabled():
    system = HandSchedule([(0.0, 1.0), (0.010, 0.0), (0.020, 1.0)], period_s=1e-3)
    simulator, context = simulator_for(system)
    enable = system.GetInputPort("enable")
    enable.FixValue(context, [0])
    advance_ticks(simulator, 5)
    assert _command(system, context) == 1.0          # before the start: the first entry
    enable.FixValue(context, [1])
    advance_ticks(simulator, 8)
    assert _command(system, context) == 1.0          # elapsed 7 ms
    advance_ticks(simulator, 5)
    assert _command(system, context) == 0.0          # elapsed 12 ms: open
    enable.FixValue(context, [0])                    # a hold: keeps the open hand
    advance_ticks(simulator, 20)
    assert _command(system, context) == 0.0
    enable.FixValue(context, [1])                    # re-enabled: the clock starts over
    advance_ticks(simulator, 3)
    assert _command(system, context) == 1.0


def test_a_schedule_must_start_at_zero():
    with pytest.raises(ValueError):
        HandSchedule([(0.5, 1.0)])
