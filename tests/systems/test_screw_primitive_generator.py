import math

import numpy as np
import pytest
from pydrake.math import RigidTransform

from screwlfd_drake.geometry import Screw, exp_se3
from screwlfd_drake.learning.screw_fit import Primitive
from screwlfd_drake.systems.screw_primitive_generator import ScrewPrimitiveGenerator
from tests.systems.helpers import advance_ticks, pose, simulator_for, value

S = np.array([0.2, -0.3, 0.9]) / np.linalg.norm([0.2, -0.3, 0.9])
Q_RAW = np.array([0.01, 0.02, -0.005])
Q = Q_RAW - (Q_RAW @ S) * S  # the point nearest the origin, as a Skill stores it
SCREW = Primitive("screw", tuple(S), tuple(Q), 0.0008, 1.2, 4.0)
TRANSLATION = Primitive("translation", (0.0, 0.6, -0.8), (0, 0, 0), math.inf, 0.02, 2.0)
X0 = pose((0.3, -0.2, 1.1), (0.5, 0.1, 0.4))


def make(index=0, theta=0.0, rewind=0.0):
    system = ScrewPrimitiveGenerator([SCREW, TRANSLATION])
    simulator, context = simulator_for(system)
    fix = {n: system.GetInputPort(n) for n in
           ("theta", "X_WE_start", "X_WE_measured", "primitive_index", "primitive_epoch",
            "rewind_angle")}
    fix["theta"].FixValue(context, [theta])
    fix["X_WE_start"].FixValue(context, X0)
    fix["X_WE_measured"].FixValue(context, X0)
    fix["primitive_index"].FixValue(context, [index])
    fix["primitive_epoch"].FixValue(context, [1])
    fix["rewind_angle"].FixValue(context, [rewind])
    advance_ticks(simulator, 1)
    return system, simulator, context, fix


def desired(system, context):
    return system.GetOutputPort("X_WE_desired").Eval(context)


def assert_pose_close(X, Y, tol=1e-12):
    assert np.allclose(X.GetAsMatrix4(), Y.GetAsMatrix4(), atol=tol)


@pytest.mark.parametrize("theta", [0.0, 0.3, 1.2, -0.4, 3.0])
def test_screw_pose_is_start_times_exp_of_twist(theta):
    system, _, context, _ = make(0, theta)
    xi = Screw("screw", S, Q, SCREW.h).twist()
    assert_pose_close(desired(system, context), X0 @ exp_se3(xi, theta))


def test_translation_pose_moves_along_the_direction_in_the_start_frame():
    system, _, context, _ = make(1, 0.015)
    xi = np.concatenate([np.zeros(3), TRANSLATION.s])
    assert_pose_close(desired(system, context), X0 @ exp_se3(xi, 0.015))
    assert value(system, context, "rotation") == 0.0


def test_start_pose_is_latched_on_epoch_change_only():
    system, simulator, context, fix = make(0, 0.5)
    before = RigidTransform(desired(system, context))  # a copy: the port's value is reused
    fix["X_WE_start"].FixValue(context, RigidTransform())
    advance_ticks(simulator, 5)
    assert_pose_close(desired(system, context), before)
    fix["primitive_epoch"].FixValue(context, [2])
    advance_ticks(simulator, 1)
    xi = Screw("screw", S, Q, SCREW.h).twist()
    assert_pose_close(desired(system, context), exp_se3(xi, 0.5))


def test_axis_in_the_measured_frame():
    system, _, context, fix = make(0, 0.7)
    # At the start pose the axis is the primitive's own.
    assert np.allclose(value(system, context, "axis_E"), np.concatenate([S, Q]))
    # Along the screw the axis is invariant: the same coordinates at T(theta).
    fix["X_WE_measured"].FixValue(context, desired(system, context))
    assert np.allclose(value(system, context, "axis_E"), np.concatenate([S, Q]), atol=1e-12)
    # From a frame shifted by d along E's x axis, q moves by -d (off the axis direction).
    d = np.array([0.01, 0.0, 0.0])
    fix["X_WE_measured"].FixValue(context, X0 @ RigidTransform(d))
    q_expected = Q - d - ((Q - d) @ S) * S
    assert np.allclose(value(system, context, "axis_E"), np.concatenate([S, q_expected]))


def test_rotation_output_is_theta_for_a_screw():
    system, _, context, _ = make(0, 0.9)
    assert value(system, context, "rotation") == pytest.approx(0.9)


def test_measured_progress_excludes_what_the_command_did_not_reach():
    system, _, context, fix = make(0, 0.7)
    X_T = desired(system, context)
    fix["X_WE_measured"].FixValue(context, X_T)
    assert value(system, context, "theta_measured") == pytest.approx(0.7)
    # Measured half way: the progress is what the pose made, not theta.
    xi = Screw("screw", S, Q, SCREW.h).twist()
    fix["X_WE_measured"].FixValue(context, X0 @ exp_se3(xi, 0.35))
    assert value(system, context, "theta_measured") == pytest.approx(0.35)
    system, _, context, fix = make(1, 0.015)
    lateral = np.cross(TRANSLATION.s, [1.0, 0.0, 0.0])
    fix["X_WE_measured"].FixValue(context, X0 @ RigidTransform(0.004 * np.asarray(TRANSLATION.s) + 0.01 * lateral))
    assert value(system, context, "theta_measured") == pytest.approx(0.004)


def test_rewind_turns_back_about_the_axis_without_advancing():
    theta, phi = 1.0, math.pi / 2
    system, _, context, _ = make(0, theta, rewind=phi)
    xi = Screw("screw", S, Q, SCREW.h).twist()
    pure_rotation = Screw("screw", S, Q, 0.0).twist()
    expected = X0 @ exp_se3(xi, theta) @ exp_se3(pure_rotation, -phi)
    assert_pose_close(desired(system, context), expected)


def test_start_input_has_no_direct_feedthrough():
    system = ScrewPrimitiveGenerator([SCREW])
    start = system.GetInputPort("X_WE_start").get_index()
    for name in ("X_WE_desired", "axis_E", "rotation"):
        assert not system.HasDirectFeedthrough(start, system.GetOutputPort(name).get_index())


def test_the_next_primitive_starts_from_the_measured_pose():
    # A stalled primitive's desired pose is pushed into the obstacle; the
    # next starts where the tool is.
    system, simulator, context, fix = make(0, 0.5)
    X_measured = pose((0.31, -0.19, 1.09), (0.45, 0.12, 0.41))
    fix["X_WE_measured"].FixValue(context, X_measured)
    fix["X_WE_start"].FixValue(context, X0 @ RigidTransform([0.0, 0.0, 0.003]))
    fix["primitive_index"].FixValue(context, [1])
    fix["primitive_epoch"].FixValue(context, [2])
    fix["theta"].FixValue(context, [0.0])
    advance_ticks(simulator, 1)
    assert_pose_close(desired(system, context), X_measured)


def test_the_same_primitive_restarted_starts_from_the_start_input():
    system, simulator, context, fix = make(0, 0.5)
    X_start = X0 @ RigidTransform([0.0, 0.0, 0.003])
    fix["X_WE_measured"].FixValue(context, pose((0.31, -0.19, 1.09), (0.45, 0.12, 0.41)))
    fix["X_WE_start"].FixValue(context, X_start)
    fix["primitive_epoch"].FixValue(context, [2])
    fix["theta"].FixValue(context, [0.0])
    advance_ticks(simulator, 1)
    assert_pose_close(desired(system, context), X_start)


def _regrasp_relatch(reanchor, offset_W, lead=0.0):
    """The start pose latched for the next grasp interval of the screw, after
    a rewind, with the measured pose offset_W (in W) from the commanded
    start; the first start led the measured pose by `lead` along the axis."""
    system = ScrewPrimitiveGenerator([SCREW, TRANSLATION], reanchor_after_regrasp=reanchor)
    simulator, context = simulator_for(system)
    behind = RigidTransform(-lead * (X0.rotation().matrix() @ S))
    for name, v in (("theta", [0.4]), ("X_WE_start", X0), ("X_WE_measured", behind @ X0),
                    ("primitive_index", [0]), ("primitive_epoch", [1]), ("rewind_angle", [0.0])):
        system.GetInputPort(name).FixValue(context, v)
    advance_ticks(simulator, 1)
    start = RigidTransform(desired(system, context))
    # The handover tick into the next interval: new epoch, rewind still held.
    system.GetInputPort("rewind_angle").FixValue(context, [0.4])
    system.GetInputPort("X_WE_start").FixValue(context, start)
    system.GetInputPort("X_WE_measured").FixValue(
        context, RigidTransform(start.rotation(), start.translation() + offset_W))
    system.GetInputPort("primitive_epoch").FixValue(context, [2])
    advance_ticks(simulator, 1)
    system.GetInputPort("theta").FixValue(context, [0.0])
    system.GetInputPort("rewind_angle").FixValue(context, [0.0])
    return start, RigidTransform(desired(system, context))


@pytest.mark.parametrize("lead", [0.0, 0.002])
def test_a_grasp_interval_after_a_regrasp_starts_at_the_measured_place_along_the_axis(lead):
    s_W = X0.rotation().matrix() @ S
    across = np.cross(s_W, [1.0, 0.0, 0.0])
    offset = 60e-6 * s_W + 30e-6 * across / np.linalg.norm(across)
    start, latched = _regrasp_relatch(True, offset, lead)
    # Along the axis it moved to lead the measured pose by what the first
    # start led it (a push it began with is kept, a drift is not); across
    # it and in orientation it kept the commanded start (the arm's
    # tracking offset is no evidence of where the screw is).
    expected = start.translation() + (60e-6 + lead) * s_W
    assert np.allclose(latched.translation(), expected, atol=1e-12)
    assert np.allclose(latched.rotation().matrix(), start.rotation().matrix(), atol=1e-12)
    # Off, the start pose is latched as it was commanded.
    start, latched = _regrasp_relatch(False, offset)
    assert_pose_close(latched, start)


def test_no_reanchor_without_a_rewind():
    system = ScrewPrimitiveGenerator([SCREW, TRANSLATION], reanchor_after_regrasp=True)
    simulator, context = simulator_for(system)
    for name, v in (("theta", [0.0]), ("X_WE_start", X0),
                    ("X_WE_measured", X0 @ RigidTransform([0.0, 0.0, 0.001])),
                    ("primitive_index", [0]), ("primitive_epoch", [1]), ("rewind_angle", [0.0])):
        system.GetInputPort(name).FixValue(context, v)
    advance_ticks(simulator, 1)
    system.GetInputPort("primitive_epoch").FixValue(context, [2])
    advance_ticks(simulator, 1)
    assert_pose_close(desired(system, context), X0)
