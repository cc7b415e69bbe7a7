"""DmpSource: a Cartesian DMP integrated at the control rate."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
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
    - X_WE_desired: the DMP's pose, `dmp.pose(state)`.
    - done: 1-vector, 1 once the rollout has run for `dmp.duration` seconds.

    `dmp` is any object with the pure API of `screwlfd_drake.learning.dmp`:
    `initial_state(p0, quat0) -> array`, `step(state, dt, goal_p=None,
    goal_quat=None, tau=None) -> array`, `pose(state) -> RigidTransform`,
    `duration`. Its state lives in this system's discrete state.
    """

    def __init__(self, dmp, period_s=1e-3):
        super().__init__()
        self._dmp = dmp
        self._dt = period_s
        self._duration = float(dmp.duration)
        initial = np.asarray(dmp.initial_state(np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0])), float)
        self._enable = self.DeclareVectorInputPort("enable", 1)
        self._start = self.DeclareAbstractInputPort("X_WE_start", AbstractValue.Make(RigidTransform()))
        self._clock = self.DeclareDiscreteState(2)  # [running, elapsed s]
        self._dmp_state = self.DeclareDiscreteState(initial)
        self._done = self.DeclareDiscreteState(1)
        self.DeclareAbstractOutputPort(
            "X_WE_desired", lambda: AbstractValue.Make(RigidTransform()), self._calc_pose,
            {self.discrete_state_ticket(self._dmp_state)})
        self.DeclareStateOutputPort("done", self._done)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def _update(self, context, state):
        running, elapsed = context.get_discrete_state(self._clock).get_value()
        if self._enable.Eval(context)[0] < 0.5:
            if running:
                state.get_mutable_vector(self._clock).SetAtIndex(0, 0.0)
            return
        if not running:
            X = self._start.Eval(context)
            x = self._dmp.initial_state(X.translation(), X.rotation().ToQuaternion().wxyz())
            elapsed = 0.0
        else:
            x = self._dmp.step(context.get_discrete_state(self._dmp_state).get_value(), self._dt)
            elapsed += self._dt
        state.get_mutable_vector(self._dmp_state).SetFromVector(x)
        state.get_mutable_vector(self._clock).SetFromVector([1.0, elapsed])
        state.get_mutable_vector(self._done).SetAtIndex(0, float(elapsed >= self._duration - 1e-9))

    def _calc_pose(self, context, output):
        output.set_value(self._dmp.pose(context.get_discrete_state(self._dmp_state).get_value()))
