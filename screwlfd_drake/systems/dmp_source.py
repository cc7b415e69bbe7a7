"""DmpSource: a Cartesian DMP integrated at the control rate."""

import math
from typing import NamedTuple

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from screwlfd_drake.systems.modes import Flag

_ON, _OFF = float(Flag.ON), float(Flag.OFF)


class _Clock(NamedTuple):
    """The rollout's clock; one discrete-state vector in this field order."""

    running: bool = False     # started; cleared when enable drops, so its rise restarts
    elapsed: float = 0.0      # s since the start
    approach: float = 0.0     # m moved along the approach axis after the DMP ended

    @classmethod
    def read(cls, context, index):
        running, elapsed, approach = context.get_discrete_state(index).get_value().tolist()
        return cls(bool(running), elapsed, approach)

    def write(self, state, index):
        state.set_value(index, np.array(self, float))

    @staticmethod
    def read_running(context, index):
        """The running field alone (read on every disabled tick)."""
        return bool(context.get_discrete_state(index).GetAtIndex(0))

    @staticmethod
    def read_approach(context, index):
        """The approach field alone (read by every pose output)."""
        return context.get_discrete_state(index).GetAtIndex(2)


class DmpSource(LeafSystem):
    """Rolls out a Cartesian DMP (position + quaternion) from the pose it is started at.

    @system
    name: DmpSource
    input_ports:
    - enable
    - X_WE_start
    output_ports:
    - X_WE_desired
    - done
    @endsystem

    - enable: a `Flag`; on the first enabled tick the DMP starts from
      X_WE_start, then it steps every tick while enabled; disabled, it holds
      its state, and the next enable starts it afresh.
    - X_WE_start: RigidTransform, read only on the starting tick (no
      feedthrough, so it may be wired to the pose command it feeds).
    - X_WE_desired: the DMP's pose, `dmp.pose(state)`, moved on along the
      approach axis once the DMP has ended (see below).
    - done: a `Flag`, ON once the rollout has run for `dmp.duration` seconds
      and any guarded approach has gone its whole distance.

    Guarded approach (forward DMP): a DMP learned up to the demonstrated
    contact ends where the surface was in the demonstration; a fixture that
    sits lower is never touched. With `approach_axis_E` given, after
    `dmp.duration` the pose keeps moving along that EE axis at
    `approach_speed_m_s`, up to `approach_max_m`, so contact can still be
    found; the supervisor stops the DMP at contact.

    `dmp` is any object with the pure API of `screwlfd_drake.learning.dmp`:
    `initial_state(p0, quat0) -> array`, `step(state, dt, goal_p=None,
    goal_quat=None, tau=None) -> array`, `pose(state) -> RigidTransform`,
    `duration` (and, if it has them, `position(state)` and
    `quaternion(state)`, used for a faster pose). Its state lives in this
    system's discrete state.
    """

    def __init__(self, dmp, period_s=1e-3, approach_axis_E=None, approach_speed_m_s=0.005,
                 approach_max_m=0.02):
        super().__init__()
        self._dmp = dmp
        self._dt = period_s
        self._duration = float(dmp.duration)
        self._split_pose = hasattr(dmp, "position") and hasattr(dmp, "quaternion")
        if approach_axis_E is None:
            self._axis, self._approach_step, self._approach_max = np.zeros(3), 0.0, 0.0
        else:
            axis = np.asarray(approach_axis_E, float)
            self._axis = axis / np.linalg.norm(axis)
            self._approach_step = approach_speed_m_s * period_s
            self._approach_max = approach_max_m
        initial = np.asarray(dmp.initial_state(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0])), float)
        self._enable = self.DeclareVectorInputPort("enable", 1)
        self._start = self.DeclareAbstractInputPort("X_WE_start", AbstractValue.Make(RigidTransform()))
        self._clock = self.DeclareDiscreteState(np.array(_Clock(), float))
        self._dmp_state = self.DeclareDiscreteState(initial)
        self._done = self.DeclareDiscreteState(1)
        self.DeclareAbstractOutputPort(
            "X_WE_desired", lambda: AbstractValue.Make(RigidTransform()), self._calc_pose,
            {self.discrete_state_ticket(self._dmp_state), self.discrete_state_ticket(self._clock)})
        self.DeclareStateOutputPort("done", self._done)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def _update(self, context, state):
        if self._enable.Eval(context)[0] != _ON:   # most ticks: read only `running`
            if _Clock.read_running(context, self._clock):
                _Clock.read(context, self._clock)._replace(running=False).write(state, self._clock)
            return
        clock = _Clock.read(context, self._clock)
        if not clock.running:
            X = self._start.Eval(context)
            x = self._dmp.initial_state(X.translation(), X.rotation().ToQuaternion().wxyz())
            clock = _Clock(running=True)
        else:
            x = self._dmp.step(context.get_discrete_state(self._dmp_state).get_value(), self._dt)
            elapsed = clock.elapsed + self._dt
            approach = clock.approach
            if elapsed > self._duration:
                approach = min(approach + self._approach_step, self._approach_max)
            clock = _Clock(True, elapsed, approach)
        state.set_value(self._dmp_state, x)
        clock.write(state, self._clock)
        ended = clock.elapsed >= self._duration - 1e-9 and clock.approach >= self._approach_max
        state.get_mutable_vector(self._done).SetAtIndex(0, _ON if ended else _OFF)

    def _pose(self, state):
        if self._split_pose:
            # Drake's own quaternion-to-matrix costs a tenth of a numpy one per call.
            q = self._dmp.quaternion(state)
            return RigidTransform(RotationMatrix(Quaternion(q / math.sqrt(q @ q))),
                                  self._dmp.position(state))
        return self._dmp.pose(state)

    def _calc_pose(self, context, output):
        X = self._pose(context.get_discrete_state(self._dmp_state).get_value())
        approach = _Clock.read_approach(context, self._clock)
        if approach > 0.0:
            X = RigidTransform(X.rotation(), X.translation() + X.rotation().matrix() @ (self._axis * approach))
        output.set_value(X)
