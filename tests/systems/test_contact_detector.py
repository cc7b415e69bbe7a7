import math

import pytest

from screwlfd_drake.controller.config import ContactDetectionConfig
from screwlfd_drake.systems.contact_detector import ContactDetector
from tests.systems.helpers import advance_ticks, simulator_for, value, wrench


def make(debounce_s=0.005):
    system = ContactDetector(ContactDetectionConfig(debounce_s=debounce_s))
    simulator, context = simulator_for(system)
    port = system.GetInputPort("wrench_E")
    return system, simulator, context, lambda f: port.FixValue(context, wrench(force=f))


def test_no_contact_below_threshold():
    system, simulator, context, push = make()
    push((0.0, 2.4, 0.0))
    advance_ticks(simulator, 50)
    assert value(system, context, "contact") == 0.0
    assert math.isnan(value(system, context, "onset_time"))


def test_contact_after_debounce_with_onset_at_first_sample():
    system, simulator, context, push = make(debounce_s=0.005)
    push((0.0, 0.0, 0.0))
    advance_ticks(simulator, 10)
    push((1.5, 0.0, -2.1))  # |F| = 2.58 N >= 2.5 N
    advance_ticks(simulator, 4)
    assert value(system, context, "contact") == 0.0  # only 4 samples so far
    advance_ticks(simulator, 1)
    assert value(system, context, "contact") == 1.0
    onset = value(system, context, "onset_time")
    # Drake runs the tick at t = 0.010 at the start of the next AdvanceTo, so
    # that tick already sampled the new force: it is the onset.
    assert onset == pytest.approx(0.010)


def test_single_spike_is_not_contact():
    system, simulator, context, push = make(debounce_s=0.005)
    push((0.0, 0.0, 10.0))
    advance_ticks(simulator, 2)
    push((0.0, 0.0, 0.0))
    advance_ticks(simulator, 20)
    assert value(system, context, "contact") == 0.0


def test_hysteresis_keeps_contact_until_force_well_below_threshold():
    system, simulator, context, push = make()
    push((0.0, 0.0, 5.0))
    advance_ticks(simulator, 10)
    assert value(system, context, "contact") == 1.0
    push((0.0, 0.0, 2.0))  # below 2.5 but above the release level 1.5
    advance_ticks(simulator, 50)
    assert value(system, context, "contact") == 1.0
    push((0.0, 0.0, 1.0))
    advance_ticks(simulator, 10)
    assert value(system, context, "contact") == 0.0
