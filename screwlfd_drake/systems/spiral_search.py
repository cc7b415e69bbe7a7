"""SpiralSearch: re-align the approach axis, then a sampled spiral until the peg drops in."""

import math
from typing import NamedTuple

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from screwlfd_drake.controller.config import SpiralSearchConfig
from screwlfd_drake.systems._pose import make_pose, pose_to_vector, rotvec_matrix, vector_to_matrices
from screwlfd_drake.systems.modes import Flag, SpiralStatus

_ON, _OFF = float(Flag.ON), float(Flag.OFF)
_SEARCHING = float(SpiralStatus.SEARCHING)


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


class _Progress(NamedTuple):
    """Where the search is; one discrete-state vector in this field order."""

    running: bool = False     # started; cleared when enable drops, so its rise restarts
    ticks: int = 0            # ticks since the start, the alignment included
    placed: int = 0           # spiral points placed
    stable: int = 0           # consecutive samples with the push low
    armed: bool = False       # from now on a push below the termination force is low

    @classmethod
    def read(cls, context, index):
        running, ticks, placed, stable, armed = context.get_discrete_state(index).get_value().tolist()
        return cls(bool(running), int(ticks), int(placed), int(stable), bool(armed))

    def write(self, state, index):
        state.set_value(index, np.array(self, float))


class _Frame(NamedTuple):
    """The search frame S: orientation R_WS = exp(f turn_W) R_W0 at alignment fraction f, origin p_W0."""

    R_W0: np.ndarray          # 3x3, the start orientation
    p_W0: np.ndarray          # the start position
    turn_W: np.ndarray        # rotation vector of the whole alignment, in W
    R_WS: np.ndarray          # 3x3, the orientation so far

    @classmethod
    def start(cls, X_W0, turn_W):
        R_W0 = X_W0.rotation().matrix()
        return cls(R_W0, X_W0.translation(), turn_W, R_W0)

    def aligned(self, fraction):
        """This frame with `fraction` (0 to 1) of the turn applied."""
        return self._replace(R_WS=rotvec_matrix(self.turn_W * fraction) @ self.R_W0)

    @classmethod
    def read(cls, context, index):
        v = context.get_discrete_state(index).get_value()
        return cls(v[:9].reshape(3, 3), v[9:12], v[12:15], v[15:].reshape(3, 3))

    def vector(self):
        return np.concatenate([self.R_W0.ravel(), self.p_W0, self.turn_W, self.R_WS.ravel()])

    def write(self, state, index):
        state.set_value(index, self.vector())


class _Axis(NamedTuple):
    """The aligned approach axis z_S in W and the measured tool's position along it when aligned."""

    z_S: np.ndarray
    depth0: float

    @classmethod
    def read(cls, context, index):
        v = context.get_discrete_state(index).get_value()
        return cls(v[:3], v[3])

    def write(self, state, index):
        state.set_value(index, np.append(self.z_S, self.depth0))


class _Probe(NamedTuple):
    """The set-down probe (E24): tick -1 idle; the moments of the measured lateral path in S."""

    tick: int = -1
    x: float = 0.0            # the spiral point it probes around
    y: float = 0.0
    press: float = 0.0        # the press depth when it started
    hold: float = 0.0         # the measured depth, held during the probe
    refuted: float = math.nan  # depth along z_S of a set-down refuted as a rim
    n: int = 0
    sx: float = 0.0
    sy: float = 0.0
    sxx: float = 0.0
    sxy: float = 0.0
    syy: float = 0.0

    @classmethod
    def read(cls, context, index):
        v = context.get_discrete_state(index).get_value()
        return cls(int(v[0]), *v[1:6].tolist(), int(v[6]), *v[7:].tolist())

    def write(self, state, index):
        state.set_value(index, np.array(self, float))

    def spread(self):
        """sqrt(2 lambda_min) of the path's covariance: r for a circle of radius r, 0 for a line."""
        n = max(self.n, 1)
        mx, my = self.sx / n, self.sy / n
        cov = np.array([[self.sxx / n - mx * mx, self.sxy / n - mx * my],
                        [self.sxy / n - mx * my, self.syy / n - my * my]])
        return math.sqrt(2.0 * max(np.linalg.eigvalsh(cov)[0], 0.0))


_NO_PROBE = _Probe()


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
    - realignment_E
    @endsystem

    - wrench_E: 6-vector [tx, ty, tz, fx, fy, fz], the wrench the environment
      applies to the tool, in the EE frame E about E's origin; push = -fz.
    - X_WE_start: RigidTransform X_W0, latched on the first enabled tick (no
      feedthrough).
    - X_WE_measured: RigidTransform, the measured EE pose (no feedthrough).
    - enable: a `Flag`; the search runs while ON and restarts on its next rise.
    - X_WE_desired: X_WS moved by offset_S in S; once found, the measured
      pose of the tick it was found on.
    - offset_S: 3-vector [x, y, depth] in S: the spiral point in the plane
      orthogonal to the approach axis z_S, and the pressing depth along it.
    - status: a `SpiralStatus` (SEARCHING, FOUND, EXHAUSTED).
    - done: a `Flag`, ON once found.
    - realignment_E: 3-vector, the alignment turn as a rotation vector in the
      tool frame at the start, R_W0^T r (zero before the first start): the
      ScrewPrimitiveGenerator keeps its twists' world directions across it.

    Phases, one per tick while SEARCHING:
    - align (the first align_duration_s): R_WS = exp(f r) R_W0 with f rising
      linearly from 0 to 1, r the smallest turn of the tool's z onto
      `insertion_direction_W` (none for None), shortened to at most
      `max_realignment_rad`; p_WS = p_W0.
    - press (every tick after): unless the push is low,
      depth += clamp(press_gain (press_force_N - push), +-press_max_speed) dt.
      The push is low when armed and below termination_force_N, or when the
      tool is `past_entrance_m` or further beyond the depth of
      `entrance_point_W` along z_S (negative: short of it). Armed: the push has reached press_force_N, or the tool has
      advanced drop_travel_m along z_S since the alignment.
    - sample (every 1 / rate_hz): termination_stable_samples consecutive
      low samples: FOUND. A sample that is not low places spiral point k at
      t_k = k / rate_hz: radius radial_rate t_k, angle angular_rate t_k;
      a radius past max_radius_m: EXHAUSTED.
    - set-down (set_down_probe_radius_m > 0, no insertion direction, an
      entrance point given: the object is set down, E24): in place of the
      drop and entrance-depth tests, the push is low when it is at least
      termination_force_N (at rest under the press) and the tool is past
      any refuted rim by drop_travel_m. termination_stable_samples such
      samples start the probe: the depth taken to the measured one (the
      push released) over its first sixth, the offset runs one circle of
      that radius around the spiral point in set_down_probe_duration_s (the
      radius ramped over the first and last sixth). Confined, FOUND: the
      measured lateral path's spread across its narrowest direction
      (sqrt(2 lambda_min) of its covariance) is below
      set_down_confined_fraction of the radius.
      Otherwise the rest was a rim: its depth is kept, the press resumes
      (disarmed), the spiral goes on.
    Reasons for each rule: docs/decisions.md E3-E6, E24.
    """

    def __init__(self, config=SpiralSearchConfig(), insertion_direction_W=None, period_s=1e-3,
                 entrance_point_W=None, max_realignment_rad=math.pi, past_entrance_m=None):
        super().__init__()
        self._past_entrance = -config.drop_travel_m if past_entrance_m is None else past_entrance_m
        self._max_turn = float(max_realignment_rad)
        self._entrance = None if entrance_point_W is None else np.asarray(entrance_point_W, float)
        # A set-down (E5: no insertion along the tool axis) confirmed by the probe (E24).
        self._sets_down = (config.set_down_probe_radius_m > 0.0 and self._entrance is not None
                           and insertion_direction_W is None)
        self._c = config
        self._dt = period_s
        self._direction = None if insertion_direction_W is None else np.asarray(insertion_direction_W, float)
        self._sample_ticks = max(1, round(1.0 / (config.rate_hz * period_s)))
        self._align_ticks = max(1, round(config.align_duration_s / period_s))
        self._wrench = self.DeclareVectorInputPort("wrench_E", 6)
        self._start = self.DeclareAbstractInputPort("X_WE_start", AbstractValue.Make(RigidTransform()))
        self._measured = self.DeclareAbstractInputPort("X_WE_measured", AbstractValue.Make(RigidTransform()))
        self._enable = self.DeclareVectorInputPort("enable", 1)
        self._progress = self.DeclareDiscreteState(np.array(_Progress(), float))
        self._frame = self.DeclareDiscreteState(_Frame.start(RigidTransform(), np.zeros(3)).vector())
        self._axis = self.DeclareDiscreteState(4)
        self._offset = self.DeclareDiscreteState(3)
        self._status = self.DeclareDiscreteState([_SEARCHING])
        self._done = self.DeclareDiscreteState([_OFF])
        self._found = self.DeclareDiscreteState(pose_to_vector(RigidTransform()))
        self._probe = self.DeclareDiscreteState(np.array(_Probe(), float))
        self._probe_ticks = max(6, round(config.set_down_probe_duration_s / period_s))
        self.DeclareAbstractOutputPort(
            "X_WE_desired", lambda: AbstractValue.Make(RigidTransform()), self._calc_pose,
            {self.discrete_state_ticket(i) for i in (self._frame, self._offset, self._done, self._found)})
        self.DeclareStateOutputPort("offset_S", self._offset)
        self.DeclareStateOutputPort("status", self._status)
        self.DeclareStateOutputPort("done", self._done)
        self.DeclareVectorOutputPort("realignment_E", 3, self._calc_realignment,
                                     {self.discrete_state_ticket(self._frame)})
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def _update(self, context, state):
        if self._enable.Eval(context)[0] != _ON:   # most ticks: read only `running`
            if context.get_discrete_state(self._progress).GetAtIndex(0):
                progress = _Progress.read(context, self._progress)
                progress._replace(running=False).write(state, self._progress)
            return
        progress = _Progress.read(context, self._progress)
        if not progress.running:
            self._begin(context, state)
            return
        if context.get_discrete_state(self._status).GetAtIndex(0) != _SEARCHING:
            return
        ticks = progress.ticks + 1
        if ticks <= self._align_ticks:
            self._align(context, state, ticks)
            progress._replace(ticks=ticks).write(state, self._progress)
            return
        # Only a set-down search ever probes: the others skip the state read.
        probe = _Probe.read(context, self._probe) if self._sets_down else _NO_PROBE
        if probe.tick >= 0:
            if self._probe_step(context, state, probe):
                # A rim: the push must build up again before a low one counts.
                progress = progress._replace(armed=False, stable=0)
            progress._replace(ticks=ticks).write(state, self._progress)
            return
        x, y, depth = context.get_discrete_state(self._offset).get_value()
        low, confirm, armed, depth = self._press(context, progress.armed, depth, probe.refuted)
        placed, stable = progress.placed, progress.stable
        if (ticks - self._align_ticks - 1) % self._sample_ticks == 0:
            x, y, placed, stable = self._sample(context, state, low, placed, stable, x, y, confirm)
            if confirm and stable >= self._c.termination_stable_samples:
                stable = 0
                hold = float(_Axis.read(context, self._axis).z_S
                             @ (self._measured.Eval(context).translation()
                                - _Frame.read(context, self._frame).p_W0))
                _Probe(0, x, y, depth, hold, probe.refuted).write(state, self._probe)
        state.set_value(self._offset, [x, y, depth])
        _Progress(True, ticks, placed, stable, armed).write(state, self._progress)

    def _begin(self, context, state):
        X = self._start.Eval(context)
        R = X.rotation().matrix()
        turn = np.zeros(3) if self._direction is None else alignment_rotation(R, self._direction)
        angle = np.linalg.norm(turn)
        if angle > self._max_turn:
            turn = turn * (self._max_turn / angle)
        frame = _Frame.start(X, turn).aligned(0.0)
        frame.write(state, self._frame)
        # depth0 is measured when the alignment ends.
        _Axis(frame.aligned(1.0).R_WS[:, 2], math.nan).write(state, self._axis)
        _Progress(running=True).write(state, self._progress)
        state.get_mutable_vector(self._offset).SetZero()
        state.get_mutable_vector(self._status).SetAtIndex(0, _SEARCHING)
        state.get_mutable_vector(self._done).SetAtIndex(0, _OFF)

    def _align(self, context, state, ticks):
        """The turn grows linearly with the ticks; at its end the axial depth is taken."""
        _Frame.read(context, self._frame).aligned(ticks / self._align_ticks).write(state, self._frame)
        if ticks == self._align_ticks:
            axis = _Axis.read(context, self._axis)
            axis._replace(depth0=axis.z_S @ self._measured.Eval(context).translation()).write(
                state, self._axis)

    def _press(self, context, armed, depth, refuted):
        """(low, to be confirmed, armed, depth): the drop tests, then the integral force loop on the depth."""
        c = self._c
        push = -self._wrench.Eval(context)[5]
        if not armed:
            axis = _Axis.read(context, self._axis)
            advance = axis.z_S @ self._measured.Eval(context).translation() - axis.depth0
            armed = push >= c.press_force_N or advance >= c.drop_travel_m
        if self._sets_down:
            # E24: rest under the press, past any refuted rim; the probe decides.
            low = push >= c.termination_force_N and self._past_rim(context, refuted)
            confirm = low
        else:
            low = armed and push < c.termination_force_N or self._at_entrance_depth(context)
            confirm = False
        if not low:
            rate = min(max(c.press_gain_m_per_Ns * (c.press_force_N - push), -c.press_max_speed_m_s),
                       c.press_max_speed_m_s)
            depth += rate * self._dt
        return low, confirm, armed, depth

    def _sample(self, context, state, low, placed, stable, x, y, confirm=False):
        """(x, y, placed, stable) after a sample: found (unless it is to be confirmed first),
        exhausted, or the next spiral point."""
        c = self._c
        stable = stable + 1 if low else 0
        if stable >= c.termination_stable_samples:
            if not confirm:
                self._set_found(context, state)
        elif stable == 0:
            t_k = placed / c.rate_hz
            radius = c.radial_rate_m_s * t_k
            if radius > c.max_radius_m:
                state.get_mutable_vector(self._status).SetAtIndex(0, float(SpiralStatus.EXHAUSTED))
            else:
                angle = c.angular_rate_rad_s * t_k
                x, y = radius * math.cos(angle), radius * math.sin(angle)
                placed += 1
        return x, y, placed, stable

    def _set_found(self, context, state):
        state.get_mutable_vector(self._status).SetAtIndex(0, float(SpiralStatus.FOUND))
        state.get_mutable_vector(self._done).SetAtIndex(0, _ON)
        state.set_value(self._found, pose_to_vector(self._measured.Eval(context)))

    def _probe_step(self, context, state, probe):
        """One tick of the set-down probe: the circle's point, the path's moments, at its end the
        verdict. True when the set-down was refuted (a rim)."""
        n_ticks, k = self._probe_ticks, probe.tick
        ramp = n_ticks // 6
        frame = _Frame.read(context, self._frame)
        if k >= n_ticks:
            state.set_value(self._offset, [probe.x, probe.y, probe.hold])
            refuted = probe.spread() >= self._c.set_down_confined_fraction * self._c.set_down_probe_radius_m
            if refuted:
                # The rim's depth as the set-down test saw it, under the push.
                probe = _Probe(refuted=float(frame.R_WS[:, 2] @ frame.p_W0) + probe.hold)
            else:
                self._set_found(context, state)
            probe._replace(tick=-1).write(state, self._probe)
            return refuted
        scale = min(1.0, k / ramp, (n_ticks - k) / ramp)
        angle = 2.0 * math.pi * (k - ramp) / (n_ticks - 2 * ramp)
        r = self._c.set_down_probe_radius_m * scale
        # The push is released over the first ramp too: a step back to the
        # measured depth jolted the arm (16.6 N in one sample, 18650 seed 4).
        release = min(1.0, k / ramp)
        depth = probe.press + release * (probe.hold - probe.press)
        state.set_value(self._offset, [probe.x + r * math.cos(angle), probe.y + r * math.sin(angle),
                                       depth])
        if ramp <= k < n_ticks - ramp:
            d = frame.R_WS.T @ (self._measured.Eval(context).translation() - frame.p_W0)
            probe = probe._replace(n=probe.n + 1, sx=probe.sx + d[0], sy=probe.sy + d[1],
                                   sxx=probe.sxx + d[0] * d[0], sxy=probe.sxy + d[0] * d[1],
                                   syy=probe.syy + d[1] * d[1])
        probe._replace(tick=k + 1).write(state, self._probe)
        return False

    def _at_entrance_depth(self, context):
        if self._entrance is None:
            return False
        z_S = _Axis.read(context, self._axis).z_S
        return z_S @ (self._measured.Eval(context).translation() - self._entrance) >= self._past_entrance

    def _past_rim(self, context, refuted):
        """No set-down refuted yet, or the tool a drop's travel past the refuted rim along z_S."""
        if math.isnan(refuted):
            return True
        z_S = _Axis.read(context, self._axis).z_S
        return z_S @ self._measured.Eval(context).translation() - refuted >= self._c.drop_travel_m

    def _calc_realignment(self, context, output):
        frame = _Frame.read(context, self._frame)
        output.SetFromVector(frame.R_W0.T @ frame.turn_W)

    def _calc_pose(self, context, output):
        if context.get_discrete_state(self._done).GetAtIndex(0) == _ON:
            output.set_value(make_pose(*vector_to_matrices(context.get_discrete_state(self._found).get_value())))
            return
        frame = _Frame.read(context, self._frame)
        offset = context.get_discrete_state(self._offset).get_value()
        output.set_value(make_pose(frame.R_WS, frame.p_W0 + frame.R_WS @ offset))
