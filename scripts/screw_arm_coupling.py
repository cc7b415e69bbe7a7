#!/usr/bin/env python
"""Why the screw teacher bends the screw it holds: the station arm's joint PD seen at E.

    PYTHONPATH=. python scripts/screw_arm_coupling.py

At the screw's start pose (E on the head's axis; the grasp turned 0, 45, 90
deg), quasi-static, the arm's 7th degree of freedom relaxed:
- the snug: the command turned 0.1 deg past the stop, E held: the wrench
  K_E e_z 0.1 deg, K_E = (J Kp^-1 J^T)^-1;
- the turn: E turned at 1.4 rad/s (a quarter turn's mid-speed) with the
  joints' desired velocity zero, the screw free about its axis: the
  dampers' torque Kd q' (q' = J^+ V) leaves the command a lag
  J Kp^-1 Kd q'; E stays on the axis, so C W + lag = alpha e_z with
  W_z = 0 gives the bending W and the yaw lag alpha.
"""

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.tree import JacobianWrtVariable

from screwlfd_drake.station.config import StationConfig
from screwlfd_drake.station.ik import solve_ik
from screwlfd_drake.station.panda import Q_HOME, make_control_plant
from screwlfd_drake.tasks.screw import ScrewTask


def jacobian_in_E(plant, context, frame_E):
    """6x7 spatial velocity Jacobian [w; v] of E, expressed in E."""
    J = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kQDot, frame_E, np.zeros(3),
                                          plant.world_frame(), plant.world_frame())
    R_EW = plant.CalcRelativeTransform(context, plant.world_frame(), frame_E).rotation().inverse()
    return np.vstack([R_EW.matrix() @ J[:3], R_EW.matrix() @ J[3:]])


def main():
    task = ScrewTask(thread_play=False)
    plant, frame_E = make_control_plant()
    context = plant.CreateDefaultContext()
    config = StationConfig()
    Kp, Kd = np.diag(config.joint_stiffness), np.diag(config.joint_damping)
    for grasp_deg in (0.0, 45.0, 90.0):
        X_WE = (task.default_object_pose() @ task.X_OE_start()
                @ RigidTransform(RotationMatrix.MakeZRotation(np.deg2rad(-grasp_deg))))
        plant.SetPositions(context, solve_ik(plant, frame_E, X_WE, Q_HOME))
        J = jacobian_in_E(plant, context, frame_E)
        C = J @ np.linalg.inv(Kp) @ J.T
        snug = np.linalg.inv(C)[:, 2] * np.deg2rad(0.1)
        lag = J @ np.linalg.inv(Kp) @ Kd @ np.linalg.pinv(J) @ np.array([0, 0, 1.4, 0, 0, 0])
        A = np.column_stack([C[:, [0, 1, 3, 4, 5]], -np.eye(6)[:, 2]])
        x = np.linalg.solve(A, -lag)
        print(f"grasp {grasp_deg:4.0f} deg: snug 0.1 deg -> |t_xy| {np.linalg.norm(snug[:2]):.2f} N m, "
              f"tz {abs(snug[2]):.2f} N m, |F| {np.linalg.norm(snug[3:]):.2f} N; "
              f"turn at 1.4 rad/s -> |t_xy| {np.linalg.norm(x[:2]):.2f} N m, "
              f"|F| {np.linalg.norm(x[2:5]):.2f} N, yaw lag {np.rad2deg(x[5]):.2f} deg")


if __name__ == "__main__":
    main()
