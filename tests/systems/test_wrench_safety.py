import pytest

from screwlfd_drake.controller.config import WrenchLimits
from screwlfd_drake.systems.modes import LimitReason
from screwlfd_drake.systems.wrench_safety import WrenchSafety
from tests.systems.helpers import advance_ticks, simulator_for, value, wrench

LIMITS = WrenchLimits(force_limit_N=25.0, torque_limit_Nm=2.0, tz_limit_Nm=0.6, debounce_samples=3)


def run(w, ticks=10):
    system = WrenchSafety(LIMITS)
    simulator, context = simulator_for(system)
    system.GetInputPort("wrench_E").FixValue(context, w)
    advance_ticks(simulator, ticks)
    return system, simulator, context


def test_within_limits_no_abort():
    system, _, context = run(wrench((1.0, 1.0, 0.5), (15.0, 15.0, 10.0)))  # |F| = 23.5
    assert value(system, context, "abort") == 0.0
    assert value(system, context, "reason") == LimitReason.NONE


@pytest.mark.parametrize("w, reason", [
    (wrench(force=(0.0, 20.0, 16.0)), LimitReason.FORCE),      # |F| = 25.6
    (wrench(torque=(1.5, 1.5, 0.0)), LimitReason.TORQUE),      # 2.12 Nm bending
    (wrench(torque=(0.0, 0.0, -0.7)), LimitReason.TZ),
])
def test_each_limit_trips_with_its_reason(w, reason):
    system, _, context = run(w)
    assert value(system, context, "abort") == 1.0
    assert value(system, context, "reason") == reason


def test_abort_is_latched_and_debounced():
    system = WrenchSafety(LIMITS)
    simulator, context = simulator_for(system)
    port = system.GetInputPort("wrench_E")
    port.FixValue(context, wrench(force=(30.0, 0.0, 0.0)))
    advance_ticks(simulator, 2)
    assert value(system, context, "abort") == 0.0  # 2 of 3 samples
    advance_ticks(simulator, 1)
    assert value(system, context, "abort") == 1.0
    port.FixValue(context, wrench())
    advance_ticks(simulator, 100)
    assert value(system, context, "abort") == 1.0
    assert value(system, context, "reason") == LimitReason.FORCE
