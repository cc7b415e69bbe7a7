"""ClosedFormDiffIk: Drake's DiffIK integrator, without its QP where no limit binds."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.inverse_kinematics import (DifferentialInverseKinematicsStatus,
                                                  DoDifferentialInverseKinematics)
from pydrake.multibody.tree import JacobianWrtVariable
from pydrake.systems.framework import LeafSystem
from scipy.linalg.lapack import dposv

_NO_SOLUTION = DifferentialInverseKinematicsStatus.kNoSolutionFound


class ClosedFormDiffIk(LeafSystem):
    """Joint positions integrated towards a desired pose of frame E, as Drake's
    DifferentialInverseKinematicsIntegrator does with the same parameters.

    @system
    name: ClosedFormDiffIk
    input_ports:
    - X_AE_desired (abstract RigidTransform, A = world)
    output_ports:
    - joint_positions (its state q)
    @endsystem

    Every dt, from its own q (open loop): V = pose difference X_WE(q) ->
    X_WE_desired over dt (angular part capped at the angular speed limit),
    v_c = K (q_nominal - q) and v = v_c + J^T (J J^T)^-1 (V - J v_c). That is
    the optimum of Drake's DiffIK QP (max alpha, J v = alpha V, joint
    centering in J's null space) whenever J has full row rank and v and
    q + v dt lie within the velocity and position limits: then alpha = 1 and
    no constraint binds. Otherwise Drake's DoDifferentialInverseKinematics
    solves the QP, so a binding limit behaves as before. q <- q + v dt, or q
    held when the QP has no solution. Building and solving the QP with OSQP
    is most of Drake's integrator's cost per step.
    """

    def __init__(self, plant, frame_E, time_step, parameters):
        super().__init__()
        if plant.num_positions() != plant.num_velocities():
            raise ValueError("ClosedFormDiffIk: the control plant needs v = qdot")
        parameters.set_time_step(time_step)
        self._plant, self._frame_E, self._dt = plant, frame_E, time_step
        self._params = parameters
        self._world = plant.world_frame()
        # Scratch only: every update sets all of its positions first.
        self._plant_context = plant.CreateDefaultContext()
        n = plant.num_positions()
        self._zero_v, self._origin = np.zeros(n), np.zeros(3)
        self._q_lo, self._q_hi = parameters.get_joint_position_limits() or (
            np.full(n, -np.inf), np.full(n, np.inf))
        self._v_lo, self._v_hi = parameters.get_joint_velocity_limits() or (
            np.full(n, -np.inf), np.full(n, np.inf))
        self._v_c_gain = parameters.get_joint_centering_gain()
        self._q_nominal = parameters.get_nominal_joint_position()
        self._w_max = parameters.get_end_effector_angular_speed_limit()
        self._p_limits = parameters.get_end_effector_translational_velocity_limits()
        # The closed form holds for these only; anything else takes the QP
        # (pydrake cannot add linear velocity constraints to the parameters).
        self._plain = (parameters.get_joint_acceleration_limits() is None
                       and bool(np.all(parameters.get_end_effector_velocity_flag())))
        self._desired = self.DeclareAbstractInputPort("X_AE_desired",
                                                      AbstractValue.Make(RigidTransform()))
        self._q = self.DeclareDiscreteState(n)
        self.DeclareStateOutputPort("joint_positions", self._q)
        self.DeclarePeriodicDiscreteUpdateEvent(time_step, 0.0, self._update)
        # Diagnostics for the tests and the bench, per system (not per context).
        self.closed_form_steps = 0
        self.qp_steps = 0

    def SetPositions(self, context, q):
        """Start (or reset) the integration at joint positions q."""
        context.SetDiscreteState(self._q, np.asarray(q, dtype=float))

    def _update(self, context, state):
        q = context.get_discrete_state(self._q).get_value()
        plant, ctx = self._plant, self._plant_context
        plant.SetPositions(ctx, q)
        X_WE = plant.CalcRelativeTransform(ctx, self._world, self._frame_E)
        X_WE_desired = self._desired.Eval(context)
        aa = (X_WE_desired.rotation() @ X_WE.rotation().inverse()).ToAngleAxis()
        V = np.concatenate([aa.axis() * aa.angle(),
                            X_WE_desired.translation() - X_WE.translation()]) / self._dt
        w = np.linalg.norm(V[:3])
        if w > self._w_max:
            V[:3] *= self._w_max / w
        if self._p_limits is not None:
            V[3:] = np.clip(V[3:], *self._p_limits)
        J = plant.CalcJacobianSpatialVelocity(ctx, JacobianWrtVariable.kV, self._frame_E,
                                              self._origin, self._world, self._world)
        v = self._closed_form(q, V, J) if self._plain else None
        if v is None:
            self.qp_steps += 1
            # In E, as Drake's integrator poses it: with a limit binding, the
            # QP's null-space weight depends on the frame J is expressed in.
            R_EW = X_WE.rotation().inverse().matrix()
            V_E = np.concatenate([R_EW @ V[:3], R_EW @ V[3:]])
            J_E = np.vstack([R_EW @ J[:3], R_EW @ J[3:]])
            result = DoDifferentialInverseKinematics(q, self._zero_v, V_E, J_E, self._params)
            if result.status == _NO_SOLUTION:
                state.set_value(self._q, q)
                return
            v = result.joint_velocities
        else:
            self.closed_form_steps += 1
        state.set_value(self._q, q + self._dt * v)

    def _closed_form(self, q, V, J):
        """The QP's optimum when no limit binds and J has full row rank, else None."""
        v_c = self._v_c_gain @ (self._q_nominal - q)
        # Cholesky of J J^T: fails (info != 0) where J J^T is not numerically
        # positive definite (J lost row rank); near it, v is large and the
        # limit checks below hand the step to the QP.
        _, x, info = dposv(J @ J.T, V - J @ v_c)
        if info != 0:
            return None
        v = v_c + J.T @ x
        q_next = q + self._dt * v
        if ((v >= self._v_lo).all() and (v <= self._v_hi).all() and (q_next >= self._q_lo).all()
                and (q_next <= self._q_hi).all()):
            return v
        return None
