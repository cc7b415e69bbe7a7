"""DmpSource: a Cartesian DMP integrated at the control rate."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem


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

    - enable: 1-vector; on the first enabled tick the DMP starts from
      X_WE_start, then it steps every tick while enabled; disabled, it holds
      its state, and the next enable starts it afresh.
    - X_WE_start: RigidTransform, read only on the starting tick (no
      feedthrough, so it may be wired to the pose command it feeds).
    - X_WE_desired: the DMP's pose, `dmp.pose(state)`, moved on along the
      approach axis once the DMP has ended (see below).
    - done: 1-vector, 1 once the rollout has run for `dmp.duration` seconds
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
        self._clock = self.DeclareDiscreteState(3)  # [running, elapsed s, approach m]
        self._dmp_state = self.DeclareDiscreteState(initial)
        self._done = self.DeclareDiscreteState(1)
        self.DeclareAbstractOutputPort(
            "X_WE_desired", lambda: AbstractValue.Make(RigidTransform()), self._calc_pose,
            {self.discrete_state_ticket(self._dmp_state), self.discrete_state_ticket(self._clock)})
        self.DeclareStateOutputPort("done", self._done)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def _update(self, context, state):
        running, elapsed, approach = context.get_discrete_state(self._clock).get_value()
        if self._enable.Eval(context)[0] < 0.5:
            if running:
                state.get_mutable_vector(self._clock).SetAtIndex(0, 0.0)
            return
        if not running:
            X = self._start.Eval(context)
            x = self._dmp.initial_state(X.translation(), X.rotation().ToQuaternion().wxyz())
            elapsed, approach = 0.0, 0.0
        else:
            x = self._dmp.step(context.get_discrete_state(self._dmp_state).get_value(), self._dt)
            elapsed += self._dt
            if elapsed > self._duration:
                approach = min(approach + self._approach_step, self._approach_max)
        state.get_mutable_vector(self._dmp_state).SetFromVector(x)
        state.get_mutable_vector(self._clock).SetFromVector([1.0, elapsed, approach])
        ended = elapsed >= self._duration - 1e-9 and approach >= self._approach_max
        state.get_mutable_vector(self._done).SetAtIndex(0, float(ended))

    def _pose(self, state):
        if self._split_pose:
            # Drake's own quaternion-to-matrix costs a tenth of a numpy one per call.
            q = self._dmp.quaternion(state)
            return RigidTransform(RotationMatrix(Quaternion(q / np.linalg.norm(q))),
                                  self._dmp.position(state))
        return self._dmp.pose(state)

    def _calc_pose(self, context, output):
        X = self._pose(context.get_discrete_state(self._dmp_state).get_value())
        approach = context.get_discrete_state(self._clock).GetAtIndex(2)
        if approach > 0.0:
            X = RigidTransform(X.rotation(), X.translation() + X.rotation().matrix() @ (self._axis * approach))
        output.set_value(X)
