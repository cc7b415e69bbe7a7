"""ClosedFormDiffIk against Drake's DifferentialInverseKinematicsIntegrator, step by step."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.multibody.inverse_kinematics import DifferentialInverseKinematicsIntegrator

from screwlfd_drake.errors import UserError
from screwlfd_drake.station.cartesian_stage import make_pose_to_joint_stage
from screwlfd_drake.station.closed_form_diff_ik import ClosedFormDiffIk
from screwlfd_drake.station.panda import Q_HOME, make_control_plant


def _pair():
    drake, ours = (make_pose_to_joint_stage(Q_HOME, kind=kind)[1] for kind in ("drake", "closed_form"))
    assert isinstance(drake, DifferentialInverseKinematicsIntegrator)
    assert isinstance(ours, ClosedFormDiffIk)
    return drake, ours


def _home_pose():
    plant, frame_E = make_control_plant()
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, Q_HOME)
    return plant.CalcRelativeTransform(context, plant.world_frame(), frame_E)


def _integrate(ik, targets):
    context = ik.CreateDefaultContext()
    ik.SetPositions(context, Q_HOME)
    qs = []
    for X in targets:
        ik.get_input_port(0).FixValue(context, X)
        q = ik.EvalUniquePeriodicDiscreteUpdate(context).get_vector(0).get_value().copy()
        context.SetDiscreteState(0, q)
        qs.append(q)
    assert np.array_equal(ik.get_output_port().Eval(context), qs[-1])
    return np.array(qs)


def test_it_follows_drakes_integrator_with_and_without_binding_limits():
    X0 = _home_pose()
    # A 0.1 rad jump first (beyond the joint speed limits: the QP's steps),
    # then a smooth screw-like motion (the closed form's).
    targets = [RigidTransform(RotationMatrix(RollPitchYaw(0.3 * np.sin(t), 0.2 * t, 0.1)) @ X0.rotation(),
                              X0.translation() + [0.05 * np.sin(2 * t), 0.03 * t, -0.04 * t])
               for t in np.arange(600) * 1e-3]
    drake, ours = _pair()
    q_drake, q_ours = _integrate(drake, targets), _integrate(ours, targets)
    assert ours.qp_steps > 5 and ours.closed_form_steps > 500
    np.testing.assert_allclose(q_ours, q_drake, rtol=0, atol=1e-12)


def test_an_out_of_reach_target_is_the_qps_every_step():
    X0 = _home_pose()
    far = RigidTransform(X0.rotation(), X0.translation() + [0.0, 0.0, 1.5])
    drake, ours = _pair()
    q_drake, q_ours = _integrate(drake, [far] * 300), _integrate(ours, [far] * 300)
    assert ours.closed_form_steps == 0
    np.testing.assert_allclose(q_ours, q_drake, rtol=0, atol=1e-12)


def test_an_unknown_kind_is_refused(tmp_path):
    from screwlfd_drake.trial.scenario import load_experiment
    path = tmp_path / "e.yaml"
    path.write_text("task: peg\ncontroller: {diff_ik: qp}\n")
    with pytest.raises(UserError, match="controller.diff_ik: must be one of drake, closed_form"):
        load_experiment(path)
