import math

import numpy as np
import pytest
from pydrake.math import RollPitchYaw, RotationMatrix

from screwlfd_drake.controller.config import SpiralSearchConfig
from screwlfd_drake.systems.modes import SpiralStatus
from screwlfd_drake.systems.spiral_search import SpiralSearch, realign_approach_axis
from tests.systems.helpers import advance_ticks, pose, simulator_for, value, wrench

CONFIG = SpiralSearchConfig()
DOWN = np.array([0.0, 0.0, -1.0])
# A tool pointing down (E's z = world -z), tilted by 0.1 rad and turned 0.7 about its axis.
R_TILTED = (RotationMatrix.MakeXRotation(0.1) @ RotationMatrix.MakeXRotation(math.pi)
            @ RotationMatrix.MakeZRotation(0.7)).matrix()
START = pose(p=(0.4, 0.0, 0.2))
START.set_rotation(RotationMatrix(R_TILTED))


def test_realignment_turns_the_approach_axis_and_keeps_the_twist():
    R = realign_approach_axis(R_TILTED, DOWN)
    assert np.allclose(R[:, 2], DOWN)
    expected = (RotationMatrix.MakeXRotation(math.pi) @ RotationMatrix.MakeZRotation(0.7)).matrix()
    assert np.allclose(R, expected)


@pytest.mark.parametrize("rpy", [(0.3, -0.2, 1.0), (2.9, 0.1, -2.0), (math.pi, 0.0, 0.0)])
def test_realignment_is_the_smallest_turn(rpy):
    R0 = RotationMatrix(RollPitchYaw(*rpy)).matrix()
    R = realign_approach_axis(R0, (0.0, 0.0, 1.0))
    assert np.allclose(R[:, 2], [0.0, 0.0, 1.0])
    angle = math.acos(np.clip((np.trace(R @ R0.T) - 1) / 2, -1, 1))
    assert angle == pytest.approx(math.acos(np.clip(R0[2, 2], -1, 1)), abs=1e-9)


def make(push_N, config=CONFIG, entrance_point_W=None, past_entrance_m=None):
    system = SpiralSearch(config, insertion_direction_W=DOWN, entrance_point_W=entrance_point_W,
                          past_entrance_m=past_entrance_m)
    simulator, context = simulator_for(system)
    system.GetInputPort("wrench_E").FixValue(context, wrench(force=(0, 0, -push_N)))
    system.GetInputPort("X_WE_start").FixValue(context, START)
    system.GetInputPort("X_WE_measured").FixValue(context, START)  # standing on the surface
    system.GetInputPort("enable").FixValue(context, [1])
    advance_ticks(simulator, 1)  # latches the start pose
    return system, simulator, context


def desired(system, context):
    return system.GetOutputPort("X_WE_desired").Eval(context)


def test_alignment_ramps_then_spiral_points_follow_the_sampled_spiral():
    system, simulator, context = make(push_N=CONFIG.press_force_N)
    advance_ticks(simulator, 500)
    half = desired(system, context).rotation().matrix()
    assert 0.0 < half[2, 2] + 1.0 < 1.0 + R_TILTED[2, 2]  # half way down
    advance_ticks(simulator, 500)
    R_WS = realign_approach_axis(R_TILTED, DOWN)
    assert np.allclose(desired(system, context).rotation().matrix(), R_WS)
    # Samples k = 0, 1, ... every 0.5 s; after 3.2 s of search, 7 points were placed.
    advance_ticks(simulator, 3200)
    t_k = 6 / CONFIG.rate_hz
    r = CONFIG.radial_rate_m_s * t_k
    phi = CONFIG.angular_rate_rad_s * t_k
    offset = value(system, context, "offset_S")
    assert offset[:2] == pytest.approx([r * math.cos(phi), r * math.sin(phi)], abs=1e-12)
    assert offset[2] == pytest.approx(0.0, abs=1e-12)  # the push is at its target
    p = desired(system, context).translation()
    assert np.allclose(p, START.translation() + R_WS @ offset)
    assert value(system, context, "status") == SpiralStatus.SEARCHING


def test_depth_loop_pushes_in_when_the_push_is_too_small():
    system, simulator, context = make(push_N=CONFIG.press_force_N - 3.0)
    advance_ticks(simulator, 1000 + 200)
    rate = CONFIG.press_gain_m_per_Ns * 3.0
    assert value(system, context, "offset_S")[2] == pytest.approx(rate * 0.2, rel=1e-9)


def test_found_after_five_stable_samples_below_the_termination_force_once_pushed():
    system, simulator, context = make(push_N=CONFIG.press_force_N)
    advance_ticks(simulator, 1000 + 1)  # the first sample, pushing: the spiral starts
    system.GetInputPort("wrench_E").FixValue(context, wrench(force=(0, 0, -(CONFIG.termination_force_N - 0.5))))
    placed = value(system, context, "offset_S")[:2].copy()
    # The drop is seen at samples 0.5, 1.0, ..., 2.5 s; the fifth ends the search.
    advance_ticks(simulator, 2499)
    assert value(system, context, "status") == SpiralStatus.SEARCHING
    advance_ticks(simulator, 1)
    assert value(system, context, "status") == SpiralStatus.FOUND
    assert value(system, context, "done") == 1.0
    assert np.array_equal(value(system, context, "offset_S")[:2], placed)  # stopped there


def test_a_push_still_building_up_is_not_a_drop():
    # Below the termination force from the start (the press has not reached
    # the surface yet): the spiral goes on instead of reporting found.
    system, simulator, context = make(push_N=CONFIG.termination_force_N - 0.5)
    advance_ticks(simulator, 1000 + 5000)
    assert value(system, context, "status") == SpiralStatus.SEARCHING
    assert np.linalg.norm(value(system, context, "offset_S")[:2]) > 0


def test_exhausted_beyond_max_radius():
    small = SpiralSearchConfig(max_radius_m=0.0002)  # reached at search time 1.6 s
    system, simulator, context = make(push_N=small.press_force_N, config=small)
    advance_ticks(simulator, 1000 + 1600)
    assert value(system, context, "status") == SpiralStatus.SEARCHING
    advance_ticks(simulator, 500)
    assert value(system, context, "status") == SpiralStatus.EXHAUSTED
    assert value(system, context, "done") == 0.0


def test_depth_holds_while_the_push_has_dropped_and_resumes_when_it_is_back():
    system, simulator, context = make(push_N=CONFIG.press_force_N)
    advance_ticks(simulator, 1000 + 1)  # aligned, the push has reached the termination force
    system.GetInputPort("wrench_E").FixValue(context, wrench(force=(0, 0, -1.0)))  # dropped in
    held = value(system, context, "offset_S")[2]
    advance_ticks(simulator, 1200)
    assert value(system, context, "offset_S")[2] == held
    back = CONFIG.termination_force_N + 1.0
    system.GetInputPort("wrench_E").FixValue(context, wrench(force=(0, 0, -back)))
    advance_ticks(simulator, 100)
    rate = CONFIG.press_gain_m_per_Ns * (CONFIG.press_force_N - back)
    assert value(system, context, "offset_S")[2] == pytest.approx(held + rate * 0.1, rel=1e-9)
    assert value(system, context, "status") == SpiralStatus.SEARCHING


def test_a_tool_going_in_without_a_push_is_a_drop():
    # The hole was found before the search began: the press meets no surface,
    # the push stays low while the tool advances along the axis. Past
    # drop_travel_m the depth holds and the samples count the drop.
    system, simulator, context = make(push_N=0.3)
    advance_ticks(simulator, 1000 + 400)
    assert value(system, context, "status") == SpiralStatus.SEARCHING
    deeper = value(system, context, "offset_S")[2]
    assert deeper > 0  # pressing on: nothing says the peg is in yet
    going_in = pose(p=START.translation() + 1.01 * CONFIG.drop_travel_m * DOWN)
    going_in.set_rotation(START.rotation())
    system.GetInputPort("X_WE_measured").FixValue(context, going_in)
    advance_ticks(simulator, 1)
    held = value(system, context, "offset_S")[2]
    # Samples at search times 0.5, ..., 2.5 s count it; the fifth is found.
    advance_ticks(simulator, 2499 - 400)
    assert value(system, context, "status") == SpiralStatus.SEARCHING
    assert value(system, context, "offset_S")[2] == held
    advance_ticks(simulator, 1)
    assert value(system, context, "status") == SpiralStatus.FOUND
    assert value(system, context, "offset_S")[2] == held


def test_once_found_the_desired_pose_is_the_measured_one_without_the_press():
    # The first primitive latches this pose as its start: it must start from
    # the current pose, not from a desired pose pressed into the surface.
    system, simulator, context = make(push_N=CONFIG.termination_force_N - 0.5)
    advance_ticks(simulator, 1000 + 400)  # aligned; pressing on as nothing pushes back
    below = pose(p=START.translation() + 1.01 * CONFIG.drop_travel_m * DOWN)
    below.set_rotation(START.rotation())
    system.GetInputPort("X_WE_measured").FixValue(context, below)
    advance_ticks(simulator, 3000)
    assert value(system, context, "status") == SpiralStatus.FOUND
    assert value(system, context, "offset_S")[2] > 0  # the press was on until then
    X = desired(system, context)
    assert np.allclose(X.GetAsMatrix4(), below.GetAsMatrix4())
    # The measured pose moving on does not move the found pose.
    system.GetInputPort("X_WE_measured").FixValue(context, START)
    advance_ticks(simulator, 10)
    assert np.allclose(desired(system, context).GetAsMatrix4(), below.GetAsMatrix4())
    # A new search starts from its start pose again.
    system.GetInputPort("enable").FixValue(context, [0])
    advance_ticks(simulator, 1)
    system.GetInputPort("enable").FixValue(context, [1])
    advance_ticks(simulator, 1)
    assert value(system, context, "status") == SpiralStatus.SEARCHING
    assert np.allclose(desired(system, context).GetAsMatrix4(), START.GetAsMatrix4())


@pytest.mark.parametrize("below_m", [0.0, 0.9 * CONFIG.drop_travel_m])
def test_a_tool_standing_at_the_demonstrated_entrance_depth_needs_no_search(below_m):
    # Pressed onto a floor at the depth the demonstration's first primitive
    # started at (here the start pose): the full push never drops, yet the
    # object is where it was set down; the samples count it, no press builds.
    entrance = START.translation() + below_m * DOWN
    system, simulator, context = make(push_N=CONFIG.press_force_N + 1.0, entrance_point_W=entrance)
    advance_ticks(simulator, 1000 + 2500)
    assert value(system, context, "status") == SpiralStatus.FOUND
    assert value(system, context, "offset_S") == pytest.approx([0.0, 0.0, 0.0], abs=1e-12)


def test_a_tool_held_above_the_demonstrated_entrance_depth_searches_on():
    # Set down on a rim 1.1 drop_travel above the demonstrated depth: search
    # and press as without an entrance point.
    entrance = START.translation() + 1.1 * CONFIG.drop_travel_m * DOWN
    system, simulator, context = make(push_N=CONFIG.press_force_N, entrance_point_W=entrance)
    advance_ticks(simulator, 1000 + 5000)
    assert value(system, context, "status") == SpiralStatus.SEARCHING
    assert np.linalg.norm(value(system, context, "offset_S")[:2]) > 0


@pytest.mark.parametrize("past_m, found", [(1.1 * CONFIG.drop_travel_m, True),
                                           (0.9 * CONFIG.drop_travel_m, False),
                                           (0.0, False)])
def test_an_insertion_already_a_drop_past_the_entrance_needs_no_search(past_m, found):
    # An axial insertion whose approach went straight in and met the floor:
    # the tool stands past the demonstrated entrance by more than a drop's
    # travel, pressing; at the entrance or less deep (a surface beside the
    # hole) it searches on.
    entrance = START.translation() - past_m * DOWN
    system, simulator, context = make(push_N=CONFIG.press_force_N + 1.0, entrance_point_W=entrance,
                                      past_entrance_m=CONFIG.drop_travel_m)
    advance_ticks(simulator, 1000 + 2500)
    status = SpiralStatus.FOUND if found else SpiralStatus.SEARCHING
    assert value(system, context, "status") == status


def test_a_push_that_settles_just_below_the_termination_force_is_no_drop():
    # Armed at the termination force itself, the admittance yielding against
    # the held depth settled the push at 3.85 N on a rim the cell never
    # left (battery, seed 3): only a fall from the full press is a drop.
    system, simulator, context = make(push_N=CONFIG.termination_force_N)
    advance_ticks(simulator, 1000 + 1)
    system.GetInputPort("wrench_E").FixValue(context, wrench(force=(0, 0, -(CONFIG.termination_force_N - 0.15))))
    advance_ticks(simulator, 5000)
    assert value(system, context, "status") == SpiralStatus.SEARCHING
    assert value(system, context, "offset_S")[2] > 0  # pressing on towards the full press
