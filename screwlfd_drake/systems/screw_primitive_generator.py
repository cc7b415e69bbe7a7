"""ScrewPrimitiveGenerator: the nominal pose T0 exp(xi theta) of the active primitive."""

from typing import NamedTuple

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from screwlfd_drake.systems._pose import (axis_angle_matrix, identity, make_pose, pose_to_vector,
                                          rotvec_matrix)


class _Axis:
    """A primitive's constants, precomputed for the per-tick pose."""

    def __init__(self, primitive):
        self.screw = primitive.kind == "screw"
        s = np.asarray(primitive.s, dtype=float)
        self.s = s / np.linalg.norm(s)
        self.q = np.asarray(primitive.q, dtype=float) if self.screw else np.zeros(3)
        self.h = float(primitive.h) if self.screw else 0.0

    def motion(self, theta):
        """(R, p) of exp(xi theta): about the axis through q, h theta along it."""
        if not self.screw:
            return identity(), self.s * theta
        R = axis_angle_matrix(self.s, theta)
        return R, self.q - R @ self.q + (self.h * theta) * self.s

    def adapted(self, s, q, h):
        """This primitive with axis s, point q and pitch h (same kind)."""
        axis = _Axis.__new__(_Axis)
        axis.screw = self.screw
        axis.s = s / np.linalg.norm(s)
        axis.q, axis.h = (q, h) if self.screw else (np.zeros(3), 0.0)
        return axis


class _Latch(NamedTuple):
    """The latched primitive and its start; one discrete-state vector in this field order.

    The twist runs in the frame P = (R0, p0); the tool's rotation in P is
    R_PE, the identity unless the tool was realigned (then T0 = (R0 R_PE, p0)).
    """

    epoch: int                # the latched primitive_epoch; -1 before the first
    index: int                # the latched primitive_index
    R0: np.ndarray            # 3x3, R_WP (stored row-major)
    p0: np.ndarray            # T0's translation
    realigned: bool           # R_PE is not the identity
    R_PE: np.ndarray          # 3x3 (None when not realigned)
    lead: float               # T0's place along the axis ahead of the measured pose's, m

    @classmethod
    def read(cls, context, index):
        v = context.get_discrete_state(index).get_value()
        realigned = bool(v[14])
        return cls(int(v[0]), int(v[1]), v[2:11].reshape(3, 3), v[11:14], realigned,
                   v[15:24].reshape(3, 3) if realigned else None, float(v[24]))

    @staticmethod
    def read_epoch(context, index):
        """The epoch field alone (read every tick)."""
        return context.get_discrete_state(index).GetAtIndex(0)

    @staticmethod
    def vector(epoch, index, X0, R_PE=None, lead=0.0):
        """The latch of T0 = X0 whose tool is turned by R_PE in the twist's frame (None: not)."""
        if R_PE is None:
            return np.concatenate([[epoch, index], pose_to_vector(X0), [0.0], np.eye(3).ravel(),
                                   [lead]])
        R_WP = X0.rotation().matrix() @ R_PE.T
        return np.concatenate([[epoch, index], R_WP.ravel(), X0.translation(), [1.0], R_PE.ravel(),
                               [lead]])


class ScrewPrimitiveGenerator(LeafSystem):
    """Turns progress theta into the desired pose along the active primitive.

    @system
    name: ScrewPrimitiveGenerator
    input_ports:
    - theta
    - X_WE_start
    - X_WE_measured
    - primitive_index
    - primitive_epoch
    - rewind_angle
    output_ports:
    - X_WE_desired
    - axis_E
    - rotation
    - theta_measured
    @endsystem

    - theta: progress of the active primitive (ProgressAdmittance).
    - X_WE_start: RigidTransform, latched as T0 on the tick the epoch changes.
      Wire it to the pose command before this system (the PoseSelector's
      output) so that a new primitive starts where the last source left off.
      A different primitive following a latched one starts from
      X_WE_measured instead: the current pose, not the stalled desired pose
      of its predecessor (SkillSupervisor resets the admittance with it).
    - X_WE_measured: RigidTransform, the measured EE pose.
    - primitive_index: the primitive to run, latched with T0.
    - primitive_epoch: a counter; each change starts primitive_index anew.
    - rewind_angle: phi >= 0, turns the tool back about the screw axis by
      phi without moving along it (the open-gripper rotation of a regrasp).
      A new epoch of the same screw primitive latched while phi is nonzero
      follows a regrasp: with reanchor_after_regrasp, T0 is X_WE_start moved
      along the axis to lead the measured pose by as much as the primitive's
      first start led it (the tool closed on the screw where the screw is,
      and keeps the push it started with; decisions E25).
    - screw_W (only with adaptive=True): 8-vector [s_W, q_W, h, index] from
      OnlineScrewAdaptation; while index is the latched primitive's, it
      replaces that primitive's axis, point and pitch, taken into the twist's
      frame P (s = R_WP^T s_W, q = R_WP^T (q_W - p_WP)).
    - realignment_E: optional 3-vector r, a rotation vector in the tool
      frame by which the tool was turned before the primitives (SpiralSearch's
      re-alignment); read at each latch. Unconnected or zero: none.
    - X_WE_desired: P exp(xi theta) R_axis(-phi) R_PE with P = T0 R_PE^T
      and R_PE = exp([r]) (the identity without a re-alignment): the twist
      keeps the world direction it had before the tool was turned; T0
      itself while no primitive has been latched (identity before the first
      epoch).
    - axis_E: 6-vector [s_E, q_E], the latched primitive's axis expressed in
      the measured EE frame (the axis P s in W); for a translation q_E = 0
      (moments about E).
    - rotation: the rotation about the axis since T0 was latched, theta for
      screw primitives and 0 for translations (the regrasp trigger).
    - theta_measured: the progress the measured pose has made from T0: the
      displacement along P s (translation) or the rotation about it (screw,
      in (-pi, pi]).
      Unlike theta it excludes what the admittance took back, so it tells a
      blocked primitive from one that moved.

    Primitives come from the constructor in execution order (for a reverse
    skill: reversed and negated), objects with the fields of
    `learning.screw_fit.Primitive`: kind 'screw' (unit axis s, point q on
    it, pitch h in m/rad, theta in rad) or 'translation' (unit direction s,
    theta in m), theta_end and duration_s, s and q in the frame of the
    primitive's start pose. Outputs depend on theta, rewind_angle and
    X_WE_measured directly and on X_WE_start only through the latch, so the
    start input may close a loop through the pose selector.
    """

    def __init__(self, primitives, period_s=1e-3, adaptive=False, reanchor_after_regrasp=False):
        super().__init__()
        self._reanchor = bool(reanchor_after_regrasp)
        if not primitives:
            raise ValueError("ScrewPrimitiveGenerator needs at least one primitive")
        self._axes = [_Axis(p) for p in primitives]
        self._theta = self.DeclareVectorInputPort("theta", 1)
        self._start = self.DeclareAbstractInputPort("X_WE_start", AbstractValue.Make(RigidTransform()))
        self._measured = self.DeclareAbstractInputPort(
            "X_WE_measured", AbstractValue.Make(RigidTransform()))
        self._index = self.DeclareVectorInputPort("primitive_index", 1)
        self._epoch = self.DeclareVectorInputPort("primitive_epoch", 1)
        self._rewind = self.DeclareVectorInputPort("rewind_angle", 1)
        self._realignment = self.DeclareVectorInputPort("realignment_E", 3)
        self._screw_W = self.DeclareVectorInputPort("screw_W", 8) if adaptive else None
        self._latch = self.DeclareDiscreteState(_Latch.vector(-1, 0, RigidTransform()))
        latch_ticket = self.discrete_state_ticket(self._latch)
        if adaptive:  # every output reads the latched axis, so each depends on screw_W
            latch_ticket = {latch_ticket, self.input_port_ticket(self._screw_W.get_index())}
        else:
            latch_ticket = {latch_ticket}
        theta_ticket = self.input_port_ticket(self._theta.get_index())
        self.DeclareAbstractOutputPort(
            "X_WE_desired", lambda: AbstractValue.Make(RigidTransform()), self._calc_desired,
            latch_ticket | {theta_ticket, self.input_port_ticket(self._rewind.get_index())})
        self.DeclareVectorOutputPort(
            "axis_E", 6, self._calc_axis,
            latch_ticket | {self.input_port_ticket(self._measured.get_index())})
        self.DeclareVectorOutputPort("rotation", 1, self._calc_rotation, latch_ticket | {theta_ticket})
        self.DeclareVectorOutputPort(
            "theta_measured", 1, self._calc_theta_measured,
            latch_ticket | {self.input_port_ticket(self._measured.get_index())})
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def _update(self, context, state):
        epoch = self._epoch.Eval(context)[0]
        if epoch == _Latch.read_epoch(context, self._latch):
            return
        latch = _Latch.read(context, self._latch)
        index = min(max(int(self._index.Eval(context)[0]), 0), len(self._axes) - 1)
        follows = latch.epoch >= 0 and index != latch.index
        X0 = (self._measured if follows else self._start).Eval(context)
        R_PE = self._realignment_rotation(context)
        lead = 0.0
        if self._reanchor and self._axes[index].screw:
            p_m = self._measured.Eval(context).translation()
            if latch.epoch >= 0 and not follows and self._rewind.Eval(context)[0] != 0.0:
                X0, lead = self._reanchored(context, X0, p_m, latch.lead), latch.lead
            else:
                R_WP = X0.rotation().matrix() if R_PE is None else X0.rotation().matrix() @ R_PE.T
                lead = float((X0.translation() - p_m) @ (R_WP @ self._axes[index].s))
        state.set_value(self._latch, _Latch.vector(int(epoch), index, X0, R_PE, lead))

    def _reanchored(self, context, X0, p_m, lead):
        """X0 moved along the latched screw axis to `lead` ahead of p_m, the measured position.

        Without it the start of each grasp interval is the last one's desired
        pose, so a pitch error adds up over the regrasps, and the hand closes
        that far off the screw (E25). Only the axial part moves: across the
        axis the measured pose carries the arm's tracking offset.
        """
        latch, axis = self._latched(context)
        s_W = latch.R0 @ axis.s
        p0 = X0.translation()
        return RigidTransform(X0.rotation(), p0 + (lead - (p0 - p_m) @ s_W) * s_W)

    def _realignment_rotation(self, context):
        """R_PE = exp([r]) of the realignment_E input, or None for none."""
        if not self._realignment.HasValue(context):
            return None
        r = self._realignment.Eval(context)
        return rotvec_matrix(r) if r.any() else None

    def _latched(self, context):
        """(latch, axis) of the latched primitive."""
        latch = _Latch.read(context, self._latch)
        axis = self._axes[latch.index]
        if self._screw_W is not None:
            v = self._screw_W.Eval(context)
            if v[7] == latch.index and latch.epoch >= 0:
                axis = axis.adapted(latch.R0.T @ v[0:3], latch.R0.T @ (v[3:6] - latch.p0), v[6])
        return latch, axis

    def _calc_desired(self, context, output):
        latch, axis = self._latched(context)
        R0, p0 = latch.R0, latch.p0
        if latch.epoch < 0:
            output.set_value(make_pose(R0, p0))
            return
        R, p = axis.motion(self._theta.Eval(context)[0])
        phi = self._rewind.Eval(context)[0]
        if phi != 0.0 and axis.screw:
            # Rotation by -phi about the axis, which exp(xi theta) maps to itself.
            Rb = axis_angle_matrix(axis.s, -phi)
            p = p + R @ (axis.q - Rb @ axis.q)
            R = R @ Rb
        if latch.realigned:
            R = R @ latch.R_PE
        output.set_value(make_pose(R0 @ R, p0 + R0 @ p))

    def _calc_axis(self, context, output):
        latch, axis = self._latched(context)
        R0, p0 = latch.R0, latch.p0
        X_WE = self._measured.Eval(context)
        R_EW = X_WE.rotation().matrix().T
        s_E = R_EW @ (R0 @ axis.s)
        if axis.screw:
            q_E = R_EW @ (p0 + R0 @ axis.q - X_WE.translation())
            q_E = q_E - (q_E @ s_E) * s_E  # the axis point nearest E's origin
        else:
            q_E = np.zeros(3)
        output.SetFromVector(np.concatenate([s_E, q_E]))

    def _calc_rotation(self, context, output):
        # The latched index alone (field 1): the rest of the latch is not needed.
        axis = self._axes[int(context.get_discrete_state(self._latch).GetAtIndex(1))]
        output.SetAtIndex(0, self._theta.Eval(context)[0] if axis.screw else 0.0)

    def _calc_theta_measured(self, context, output):
        latch, axis = self._latched(context)
        R0, p0 = latch.R0, latch.p0
        X_WE = self._measured.Eval(context)
        if axis.screw:
            R = R0.T @ X_WE.rotation().matrix()
            if latch.realigned:
                R = R @ latch.R_PE.T
            # Rotation about s: the angle of R's twist part, robust at any angle.
            c = np.trace(R) - axis.s @ R @ axis.s  # 2 cos(angle) for a pure rotation about s
            sn = axis.s @ np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
            output.SetAtIndex(0, float(np.arctan2(sn, c)))
        else:
            output.SetAtIndex(0, float(axis.s @ (R0.T @ (X_WE.translation() - p0))))
