"""The spiral's re-alignment: bounded, and the primitives keep their world directions across it."""

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform, RotationMatrix

from screwlfd_drake.controller.config import SpiralSearchConfig
from screwlfd_drake.learning.screw_fit import Primitive
from screwlfd_drake.systems.modes import SpiralStatus
from screwlfd_drake.systems.screw_primitive_generator import ScrewPrimitiveGenerator
from screwlfd_drake.systems.spiral_search import SpiralSearch
from tests.systems.helpers import advance_ticks, simulator_for, value, wrench

CONFIG = SpiralSearchConfig()
TILT = 0.1  # rad, the learned insertion direction off the tool's z axis
# The tool points down, turned 0.7 about its axis; the first primitive is
# a translation TILT off its z axis (about the tool's x), as learned at contact.
R_W0 = (RotationMatrix.MakeXRotation(math.pi) @ RotationMatrix.MakeZRotation(0.7)).matrix()
S_E = np.array([0.0, -math.sin(TILT), math.cos(TILT)])
START = RigidTransform(RotationMatrix(R_W0), [0.4, 0.0, 0.2])
S_W = R_W0 @ S_E  # the demonstrated world direction of the first primitive
INSERT = Primitive("translation", tuple(S_E), (0, 0, 0), math.inf, 0.02, 2.0)
LOCK_TURN = Primitive("screw", tuple(S_E), (0.0, 0.0, 0.0), 0.0, 1.5, 3.0)


def angle(u, v):
    return math.acos(np.clip(u @ v / np.linalg.norm(u) / np.linalg.norm(v), -1.0, 1.0))


def run_search(max_realignment_rad=math.pi):
    """A search that turns the tool toward S_W, then finds at once (the peg advances freely)."""
    spiral = SpiralSearch(CONFIG, insertion_direction_W=S_W, max_realignment_rad=max_realignment_rad)
    simulator, context = simulator_for(spiral)
    spiral.GetInputPort("wrench_E").FixValue(context, wrench())
    spiral.GetInputPort("X_WE_start").FixValue(context, START)
    spiral.GetInputPort("X_WE_measured").FixValue(context, START)
    spiral.GetInputPort("enable").FixValue(context, [1])
    advance_ticks(simulator, 1 + 1000)  # latch, align
    aligned = RigidTransform(spiral.GetOutputPort("X_WE_desired").Eval(context))
    # The measured tool follows the aligned command and drops in by drop_travel_m.
    z_S = aligned.rotation().matrix()[:, 2]
    dropped = RigidTransform(aligned.rotation(), aligned.translation() + 0.003 * z_S)
    spiral.GetInputPort("X_WE_measured").FixValue(context, dropped)
    advance_ticks(simulator, CONFIG.termination_stable_samples * 500 + 1)
    assert value(spiral, context, "status") == SpiralStatus.FOUND
    found = RigidTransform(spiral.GetOutputPort("X_WE_desired").Eval(context))
    return aligned, found, value(spiral, context, "realignment_E")


def run_primitive(primitive, start, realignment_E, theta):
    generator = ScrewPrimitiveGenerator([primitive])
    simulator, context = simulator_for(generator)
    for name, v in (("theta", [theta]), ("X_WE_start", start), ("X_WE_measured", start),
                    ("primitive_index", [0]), ("primitive_epoch", [1]), ("rewind_angle", [0.0])):
        generator.GetInputPort(name).FixValue(context, v)
    if realignment_E is not None:
        generator.GetInputPort("realignment_E").FixValue(context, realignment_E)
    advance_ticks(simulator, 1)
    return generator, context


def test_the_full_realignment_turns_the_tool_onto_the_direction():
    aligned, _, realignment_E = run_search()
    assert angle(aligned.rotation().matrix()[:, 2], S_W) == pytest.approx(0.0, abs=1e-9)
    assert np.linalg.norm(realignment_E) == pytest.approx(TILT, rel=1e-9)
    # The turn in the tool frame at the start: exp([r]) z = S_E.
    assert np.allclose(R_W0.T @ aligned.rotation().matrix()[:, 2], S_E)


def test_the_realignment_is_bounded_by_the_measured_tilt():
    aligned, _, realignment_E = run_search(max_realignment_rad=0.03)
    z_S = aligned.rotation().matrix()[:, 2]
    assert angle(R_W0[:, 2], z_S) == pytest.approx(0.03, rel=1e-9)
    assert angle(z_S, S_W) == pytest.approx(TILT - 0.03, rel=1e-9)  # toward the direction
    assert np.linalg.norm(realignment_E) == pytest.approx(0.03, rel=1e-9)


def test_no_realignment_with_a_zero_bound():
    aligned, _, realignment_E = run_search(max_realignment_rad=0.0)
    assert np.allclose(aligned.rotation().matrix(), R_W0)
    assert not realignment_E.any()


@pytest.mark.parametrize("bound", [math.pi, 0.03])
def test_the_first_primitive_keeps_its_demonstrated_world_direction(bound):
    _, found, realignment_E = run_search(bound)
    generator, context = run_primitive(INSERT, found, realignment_E, 0.01)
    X = generator.GetOutputPort("X_WE_desired").Eval(context)
    # Moves along the demonstrated direction (not 2 x TILT off the tool's
    # original axis, as the twist run in the turned frame would), and the
    # tool keeps its realigned orientation.
    assert np.allclose(X.translation() - found.translation(), 0.01 * S_W, atol=1e-12)
    assert np.allclose(X.rotation().matrix(), found.rotation().matrix(), atol=1e-12)
    axis_E = value(generator, context, "axis_E")
    assert np.allclose(found.rotation().matrix() @ axis_E[:3], S_W, atol=1e-12)


def test_without_the_realignment_input_the_twist_runs_in_the_start_frame():
    _, found, _ = run_search()
    generator, context = run_primitive(INSERT, found, None, 0.01)
    X = generator.GetOutputPort("X_WE_desired").Eval(context)
    moved = X.translation() - found.translation()
    assert angle(moved, S_W) == pytest.approx(TILT, rel=1e-6)  # the doubled tilt: 2 x TILT off the axis
    assert angle(moved, R_W0[:, 2]) == pytest.approx(2 * TILT, rel=1e-6)


def test_a_screw_turns_about_its_demonstrated_world_axis_and_measures_its_progress():
    _, found, realignment_E = run_search()
    theta = 0.4
    generator, context = run_primitive(LOCK_TURN, found, realignment_E, theta)
    X = generator.GetOutputPort("X_WE_desired").Eval(context)
    R_rel = X.rotation().matrix() @ found.rotation().matrix().T  # the rotation in W
    expected = RotationMatrix.MakeFromOneVector(S_W, 2)  # any frame with z = S_W
    R_axis = expected.matrix() @ RotationMatrix.MakeZRotation(theta).matrix() @ expected.matrix().T
    assert np.allclose(R_rel, R_axis, atol=1e-12)
    assert np.allclose(X.translation(), found.translation(), atol=1e-12)  # the axis through E
    # theta_measured of the measured tool at the desired pose reads theta back.
    generator.GetInputPort("X_WE_measured").FixValue(context, RigidTransform(X))
    assert value(generator, context, "theta_measured") == pytest.approx(theta, abs=1e-12)
