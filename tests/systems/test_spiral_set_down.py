"""SpiralSearch where the object is set down (no insertion direction, E5): the lateral probe (E24)."""

import dataclasses
import math

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from screwlfd_drake.controller.config import SpiralSearchConfig
from screwlfd_drake.systems.modes import SpiralStatus
from screwlfd_drake.systems.spiral_search import SpiralSearch
from tests.systems.helpers import advance_ticks, simulator_for, value, wrench

CONFIG = SpiralSearchConfig()
R = CONFIG.set_down_probe_radius_m
# The tool points down (E's z = world -z): z_S = -z_W, the depth grows downwards.
START = RigidTransform(RotationMatrix.MakeXRotation(math.pi), [0.5, 0.1, 0.2])
ALIGN = round(CONFIG.align_duration_s * 1e3)
SAMPLE = round(1e3 / CONFIG.rate_hz)
REST = CONFIG.termination_stable_samples * SAMPLE       # the stable samples before the probe
PROBE = round(CONFIG.set_down_probe_duration_s * 1e3)


def make(config=CONFIG, push_N=CONFIG.press_force_N - 1.0):
    system = SpiralSearch(config, insertion_direction_W=None,
                          entrance_point_W=START.translation(), past_entrance_m=-config.drop_travel_m)
    simulator, context = simulator_for(system)
    system.GetInputPort("wrench_E").FixValue(context, wrench(force=(0, 0, -push_N)))
    system.GetInputPort("X_WE_start").FixValue(context, START)
    system.GetInputPort("X_WE_measured").FixValue(context, START)
    system.GetInputPort("enable").FixValue(context, [1])
    advance_ticks(simulator, 1)
    return system, simulator, context


def status(system, context):
    return SpiralStatus(round(value(system, context, "status")))


def lateral(X):
    return np.linalg.norm(X.translation()[:2] - START.translation()[:2])


def run_free(system, simulator, context, ticks, drop_m=0.0):
    """The measured tool follows the desired one laterally (nothing holds it), drop_m below START."""
    widest = 0.0
    for _ in range(ticks):
        X = system.GetOutputPort("X_WE_desired").Eval(context)
        p = X.translation().copy()
        p[2] = START.translation()[2] - drop_m
        system.GetInputPort("X_WE_measured").FixValue(context, RigidTransform(START.rotation(), p))
        widest = max(widest, lateral(X))
        advance_ticks(simulator, 1)
    return widest


def test_a_rest_in_a_cavity_is_found_after_the_probe():
    system, simulator, context = make()
    advance_ticks(simulator, ALIGN + REST)
    assert status(system, context) == SpiralStatus.SEARCHING
    advance_ticks(simulator, PROBE // 2)
    # The probe's circle, the push released: the desired depth is the measured one.
    X = system.GetOutputPort("X_WE_desired").Eval(context)
    assert lateral(X) > 0.9 * R
    assert X.translation()[2] == START.translation()[2]
    advance_ticks(simulator, PROBE // 2 + 2)
    assert status(system, context) == SpiralStatus.FOUND   # it never moved: confined


def test_a_rest_on_a_rim_is_refuted_and_the_search_goes_on_until_a_drop():
    system, simulator, context = make()
    advance_ticks(simulator, ALIGN + REST - 1)
    widest = run_free(system, simulator, context, PROBE + 2)
    assert widest > 0.9 * R
    assert status(system, context) == SpiralStatus.SEARCHING   # it moved with the circle
    # Still on the rim: rests there are no set-down any more.
    run_free(system, simulator, context, 2 * REST)
    assert status(system, context) == SpiralStatus.SEARCHING
    # Fallen a drop's travel past the rim: a rest there is probed again, and found.
    drop = 1.5 * CONFIG.drop_travel_m
    p = START.translation() - [0.0, 0.0, drop]
    system.GetInputPort("X_WE_measured").FixValue(context, RigidTransform(START.rotation(), p))
    advance_ticks(simulator, REST + PROBE + SAMPLE)
    assert status(system, context) == SpiralStatus.FOUND


def test_a_push_below_the_termination_force_is_no_rest():
    system, simulator, context = make(push_N=CONFIG.termination_force_N - 0.5)
    advance_ticks(simulator, ALIGN + REST + PROBE + 2 * SAMPLE)
    assert status(system, context) == SpiralStatus.SEARCHING


def test_without_the_probe_the_demonstrated_depth_is_found_at_once():
    config = dataclasses.replace(CONFIG, set_down_probe_radius_m=0.0)
    system, simulator, context = make(config, push_N=CONFIG.termination_force_N - 0.5)
    advance_ticks(simulator, ALIGN + REST + 2)
    assert status(system, context) == SpiralStatus.FOUND
