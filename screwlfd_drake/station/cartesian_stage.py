"""The Cartesian-to-joint stage on the controller side: X_WE_command -> panda.position.

Drake's DifferentialInverseKinematicsIntegrator (kind "drake") or its closed
form where no limit binds (kind "closed_form", closed_form_diff_ik.py), on
the arm-only control plant, integrating open loop from its own state (not
the measured joints), so the joint command a compliant controller sends
stays where it put it.
"""

import numpy as np
from pydrake.multibody.inverse_kinematics import (
    DifferentialInverseKinematicsIntegrator, DifferentialInverseKinematicsParameters)
from pydrake.systems.framework import DiagramBuilder

from screwlfd_drake.station.closed_form_diff_ik import ClosedFormDiffIk
from screwlfd_drake.station.panda import make_control_plant

DIFF_IK_KINDS = ("drake", "closed_form")


def make_pose_to_joint_stage(q0, time_step=1e-3, X_WBase=None, kind="drake"):
    """Diagram: in `X_WE_command` (abstract RigidTransform), out `panda.position` (7).

    Returns (diagram, integrator). Before simulating, start the integrator
    where the arm is: `integrator.SetPositions(
    integrator.GetMyMutableContextFromRoot(root_context), q0)`.
    """
    from pydrake.math import RigidTransform
    plant, frame_E = make_control_plant(X_WBase or RigidTransform())
    params = DifferentialInverseKinematicsParameters(plant.num_positions(), plant.num_velocities())
    params.set_joint_position_limits((plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()))
    v = plant.GetVelocityUpperLimits()
    params.set_joint_velocity_limits((-v, v))
    params.set_nominal_joint_position(np.asarray(q0))
    # A weak pull towards q0 keeps the redundant elbow from drifting.
    params.set_joint_centering_gain(0.1 * np.eye(7))
    builder = DiagramBuilder()
    if kind == "closed_form":
        ik = builder.AddSystem(ClosedFormDiffIk(plant, frame_E, time_step, params))
    elif kind == "drake":
        ik = builder.AddSystem(DifferentialInverseKinematicsIntegrator(
            plant, plant.world_frame(), frame_E, time_step, params))
    else:
        raise ValueError(f"diff_ik kind must be one of {DIFF_IK_KINDS}, got {kind!r}")
    ik.set_name("diff_ik")
    builder.ExportInput(ik.GetInputPort("X_AE_desired"), "X_WE_command")
    builder.ExportOutput(ik.get_output_port(), "panda.position")
    diagram = builder.Build()
    diagram.set_name("pose_to_joint")
    return diagram, ik
