"""SpiralSearch: re-align the approach axis, then a sampled spiral until the peg drops in."""

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from screwlfd_drake.controller.config import SpiralSearchConfig
from screwlfd_drake.systems._pose import make_pose, pose_to_vector, rotvec_matrix

SEARCHING, FOUND, EXHAUSTED = 0.0, 1.0, -1.0


def alignment_rotation(R_WE, insertion_direction_W, approach_axis_E=(0.0, 0.0, 1.0)):
    """Rotation vector (world frame) of the smallest turn of the approach axis onto the direction.

    The smallest turn has its axis perpendicular to both directions, so it
    leaves the rotation about the approach axis as it was (the twist part
    of a swing-twist split). Opposite directions turn by pi about an axis
    perpendicular to the approach axis.
    """
    a = np.asarray(R_WE) @ np.asarray(approach_axis_E, float)
    a = a / np.linalg.norm(a)
    d = np.asarray(insertion_direction_W, float)
    d = d / np.linalg.norm(d)
    axis = np.cross(a, d)
    sin, cos = np.linalg.norm(axis), float(a @ d)
    if sin < 1e-12:
        if cos > 0:
            return np.zeros(3)
        helper = np.eye(3)[np.argmin(np.abs(a))]
        axis = np.cross(a, helper)
        return math.pi * axis / np.linalg.norm(axis)
    return math.atan2(sin, cos) * axis / sin


def realign_approach_axis(R_WE, insertion_direction_W, approach_axis_E=(0.0, 0.0, 1.0)):
    """R_WE turned so that its approach axis is the insertion direction, twist kept."""
    return rotvec_matrix(alignment_rotation(R_WE, insertion_direction_W, approach_axis_E)) @ np.asarray(R_WE)


class SpiralSearch(LeafSystem):
    """Aligns the tool's z axis with the insertion direction, then searches in a spiral.

    @system
    name: SpiralSearch
    input_ports:
    - wrench_E
    - X_WE_start
    - X_WE_measured
    - enable
    output_ports:
    - X_WE_desired
    - offset_S
    - status
    - done
    @endsystem

    - wrench_E: 6-vector [tx, ty, tz, fx, fy, fz], the wrench the environment
      applies to the tool, in the EE frame E about E's origin.
    - X_WE_start: RigidTransform, latched on the first enabled tick (no
      feedthrough).
    - X_WE_measured: RigidTransform, the measured EE pose (how far the tool
      has advanced along the approach axis; no feedthrough).
    - enable: 1-vector; the search runs while it is 1 and restarts on the
      next rising edge.
    - X_WE_desired: the start pose with its z axis turned onto the insertion
      direction (linearly in angle over align_duration_s), then moved by
      offset_S in that aligned frame S.
    - offset_S: 3-vector [x, y, depth] in S: the spiral point in the plane
      orthogonal to the approach axis, and the pressing depth along it.
    - status: 0 searching, 1 found, -1 the spiral passed max_radius_m.
    - done: 1 once found.

    After the alignment the spiral point is resampled at rate_hz: sample k
    at search time t_k = k / rate_hz lies at radius radial_rate t_k and
    angle angular_rate t_k. Meanwhile `depth` is an integral force loop that
    keeps the axial push (-fz) at press_force_N. Once the push has reached
    press_force_N, or the measured tool has advanced drop_travel_m
    along the axis since the alignment (no surface holds it: the peg is
    going in, as when the hole was found before the search began), a push
    below the termination force is a drop (before either, the press is still
    building up and it says nothing; armed at the termination force
    itself, the admittance's own yield against the held depth settled the
    push 0.15 N below it, a drop on a rim it never left): the peg has
    started to drop in, so the depth
    holds on every tick the push stays below (pressing on would carry the
    peg into the hole at the loop's speed cap, which is the primitive's
    job), and the spiral stops at the next sample; the next samples check
    it, found once termination_stable_samples consecutive samples are below.
    A push back above the termination force resumes the press, and at a
    sample the spiral where it stopped.
    Once found, X_WE_desired is the measured pose of that tick: the press
    ends there, and the first primitive, which latches this pose as its
    start, starts from the current pose (the paper) instead of a desired
    pose held pressed into the surface (a cell set straight into its bed
    was pressed 4 mm into the floor, and the slide that followed dragged it
    with the press on until the friction stalled it).
    `insertion_direction_W` None keeps the start orientation.

    `entrance_point_W`, when given, is where the first primitive starts in
    the demonstration (for a first primitive that is no insertion along the
    approach axis, such as a slide after setting an object down, there is
    no hole to drop into; what the search looks for is the depth the
    primitive started at). A measured tool within drop_travel_m of that
    depth along the approach axis counts as a drop, with or without a
    push: an object set down straight where the demonstration set it needs
    no search (pressing it on against the floor, no drop could come), and
    one set down on a rim above finds it when it falls off.
    """

    def __init__(self, config=SpiralSearchConfig(), insertion_direction_W=None, period_s=1e-3,
                 entrance_point_W=None):
        super().__init__()
        self._entrance = None if entrance_point_W is None else np.asarray(entrance_point_W, float)
        self._c = config
        self._dt = period_s
        self._direction = None if insertion_direction_W is None else np.asarray(insertion_direction_W, float)
        self._sample_ticks = max(1, round(1.0 / (config.rate_hz * period_s)))
        self._align_ticks = max(1, round(config.align_duration_s / period_s))
        self._wrench = self.DeclareVectorInputPort("wrench_E", 6)
        self._start = self.DeclareAbstractInputPort("X_WE_start", AbstractValue.Make(RigidTransform()))
        self._measured = self.DeclareAbstractInputPort("X_WE_measured", AbstractValue.Make(RigidTransform()))
        self._enable = self.DeclareVectorInputPort("enable", 1)
        # [running, ticks since start, spiral samples placed, stable samples,
        #  armed (the push has reached press_force_N or the tool has
        #  advanced drop_travel_m: a low push is a drop from then on)]
        self._clock = self.DeclareDiscreteState(5)
        # [approach axis z_S in W (3), measured position along it at the end of the alignment]
        self._axis = self.DeclareDiscreteState(4)
        # [R0 row-major (9), p0 (3), alignment rotation vector (3), alignment fraction]
        self._frame = self.DeclareDiscreteState(np.concatenate([pose_to_vector(RigidTransform()), np.zeros(4)]))
        self._offset = self.DeclareDiscreteState(3)
        self._status = self.DeclareDiscreteState(1)
        self._done = self.DeclareDiscreteState(1)
        # The measured pose latched when found, R row-major (9), p (3).
        self._found = self.DeclareDiscreteState(pose_to_vector(RigidTransform()))
        self.DeclareAbstractOutputPort(
            "X_WE_desired", lambda: AbstractValue.Make(RigidTransform()), self._calc_pose,
            {self.discrete_state_ticket(self._frame), self.discrete_state_ticket(self._offset),
             self.discrete_state_ticket(self._done), self.discrete_state_ticket(self._found)})
        self.DeclareStateOutputPort("offset_S", self._offset)
        self.DeclareStateOutputPort("status", self._status)
        self.DeclareStateOutputPort("done", self._done)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def _update(self, context, state):
        running, ticks, placed, stable, armed = context.get_discrete_state(self._clock).get_value()
        if self._enable.Eval(context)[0] < 0.5:
            if running:
                state.get_mutable_vector(self._clock).SetAtIndex(0, 0.0)
            return
        if not running:
            self._begin(context, state)
            return
        if context.get_discrete_state(self._status).GetAtIndex(0) != SEARCHING:
            return
        ticks += 1
        if ticks <= self._align_ticks:
            state.get_mutable_vector(self._frame).SetAtIndex(15, ticks / self._align_ticks)
            state.get_mutable_vector(self._clock).SetAtIndex(1, ticks)
            if ticks == self._align_ticks:
                f = context.get_discrete_state(self._frame).get_value()
                z_S = (rotvec_matrix(f[12:15]) @ f[:9].reshape(3, 3))[:, 2]
                state.get_mutable_vector(self._axis).SetFromVector(
                    np.concatenate([z_S, [z_S @ self._measured.Eval(context).translation()]]))
            return
        c = self._c
        x, y, depth = context.get_discrete_state(self._offset).get_value()
        push = -self._wrench.Eval(context)[5]
        if not armed:
            axis = context.get_discrete_state(self._axis).get_value()
            advance = axis[:3] @ self._measured.Eval(context).translation() - axis[3]
            armed = float(push >= c.press_force_N or advance >= c.drop_travel_m)
        low = armed and push < c.termination_force_N or self._at_entrance_depth(context)
        if not low:
            rate = min(max(c.press_gain_m_per_Ns * (c.press_force_N - push), -c.press_max_speed_m_s),
                       c.press_max_speed_m_s)
            depth += rate * self._dt
        if (ticks - self._align_ticks - 1) % self._sample_ticks == 0:
            stable = stable + 1 if low else 0
            if stable >= c.termination_stable_samples:
                state.get_mutable_vector(self._status).SetAtIndex(0, FOUND)
                state.get_mutable_vector(self._done).SetAtIndex(0, 1.0)
                state.get_mutable_vector(self._found).SetFromVector(
                    pose_to_vector(self._measured.Eval(context)))
            elif stable == 0:
                t_k = placed / c.rate_hz
                radius = c.radial_rate_m_s * t_k
                if radius > c.max_radius_m:
                    state.get_mutable_vector(self._status).SetAtIndex(0, EXHAUSTED)
                else:
                    angle = c.angular_rate_rad_s * t_k
                    x, y = radius * math.cos(angle), radius * math.sin(angle)
                    placed += 1
        state.get_mutable_vector(self._offset).SetFromVector([x, y, depth])
        state.get_mutable_vector(self._clock).SetFromVector([1.0, ticks, placed, stable, armed])

    def _at_entrance_depth(self, context):
        if self._entrance is None:
            return False
        z_S = context.get_discrete_state(self._axis).get_value()[:3]
        return z_S @ (self._measured.Eval(context).translation() - self._entrance) >= -self._c.drop_travel_m

    def _begin(self, context, state):
        X = self._start.Eval(context)
        R = X.rotation().matrix()
        rotvec = np.zeros(3) if self._direction is None else alignment_rotation(R, self._direction)
        state.get_mutable_vector(self._frame).SetFromVector(
            np.concatenate([pose_to_vector(X), rotvec, [0.0]]))
        state.get_mutable_vector(self._clock).SetFromVector([1.0, 0.0, 0.0, 0.0, 0.0])
        state.get_mutable_vector(self._offset).SetZero()
        state.get_mutable_vector(self._status).SetAtIndex(0, SEARCHING)
        state.get_mutable_vector(self._done).SetAtIndex(0, 0.0)

    def _calc_pose(self, context, output):
        if context.get_discrete_state(self._done).GetAtIndex(0) > 0.5:
            found = context.get_discrete_state(self._found).get_value()
            output.set_value(make_pose(found[:9].reshape(3, 3), found[9:12]))
            return
        f = context.get_discrete_state(self._frame).get_value()
        offset = context.get_discrete_state(self._offset).get_value()
        R_WS = rotvec_matrix(f[12:15] * f[15]) @ f[:9].reshape(3, 3)
        output.set_value(make_pose(R_WS, f[9:12] + R_WS @ offset))
