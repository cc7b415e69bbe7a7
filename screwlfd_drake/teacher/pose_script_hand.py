"""PoseScriptHand: a teacher's hand replaying a script of time, pose and grasp, giving in tilt."""

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem


class PoseScriptHand(LeafSystem):
    """Replays `script(t) -> (X_WE, closed)` into the station's command ports.

    @system
    name: PoseScriptHand
    input_ports:
    - wrench_E
    output_ports:
    - X_WE_command
    - hand.command
    - phase
    @endsystem

    - wrench_E: 6-vector [tx, ty, tz, fx, fy, fz], environment on tool, in E
      (the station's wrench_E_measured).
    - X_WE_command: abstract RigidTransform, the pose the hand leads E to
      (fed to the station's Cartesian-to-joint stage).
    - hand.command: 1-vector, 1 close and grasp, 0 open.
    - phase: 1-vector, the index of the script's phase at t (phases are
      spans [t0, t1) of time), len(phases) from `script.duration` on.

    The pose is the script's, a function of time alone, but for the give: a
    person bends a held part with at most `bend_limit_Nm`; beyond it the
    wrist gives way in tilt about E's x and y, in the moment's direction,

        dg/dt = give_rate (|t_xy| - bend_limit_Nm) t_xy / |t_xy|,

    and straightens (g decays with `give_tau`) once the moment is below it;
    X_WE_command = X_WE_script R(g). A script that never bends past the
    limit is replayed exactly. The script also names its ground truth (see
    recorder.ground_truth): `contact_phase`, `contact_threshold_N`,
    `segment_phases`, `onset_starts_segment`.
    """

    bend_limit_Nm = 1.5
    give_rate = 0.2              # rad/(N m s)
    give_tau = 0.2               # s
    max_give = np.deg2rad(5.0)   # rad

    def __init__(self, script, period=1e-3):
        super().__init__()
        self._script = script
        self._period = period
        self._starts = np.array([p.t0 for p in script.phases])
        self._wrench = self.DeclareVectorInputPort("wrench_E", 6)
        self._give = self.DeclareDiscreteState(2)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareAbstractOutputPort("X_WE_command", lambda: AbstractValue.Make(RigidTransform()),
                                       self._pose, {self.time_ticket(), self.xd_ticket()})
        self.DeclareVectorOutputPort("hand.command", 1, self._closed, {self.time_ticket()})
        self.DeclareVectorOutputPort("phase", 1, self._phase, {self.time_ticket()})

    @property
    def phases(self):
        return self._script.phases

    @property
    def end_time(self):
        return self._script.duration

    @property
    def contact_phase(self):
        return self._script.contact_phase

    @property
    def contact_threshold_N(self):
        return self._script.contact_threshold_N

    @property
    def segment_phases(self):
        return self._script.segment_phases

    @property
    def onset_starts_segment(self):
        return self._script.onset_starts_segment

    def _update(self, context, discrete_state):
        g = context.get_discrete_state(self._give).get_value()
        t_xy = self._wrench.Eval(context)[:2]
        bend = np.linalg.norm(t_xy)
        if bend > self.bend_limit_Nm:
            g = g + self._period * self.give_rate * (bend - self.bend_limit_Nm) * t_xy / bend
            n = np.linalg.norm(g)
            g = g if n <= self.max_give else g * (self.max_give / n)
        else:
            g = g * (1.0 - self._period / self.give_tau)
        discrete_state.get_mutable_vector(self._give).SetFromVector(g)

    def _pose(self, context, output):
        X_WE = self._script(context.get_time())[0]
        g = context.get_discrete_state(self._give).get_value()
        angle = np.linalg.norm(g)
        if angle > 0.0:
            axis = np.array([g[0], g[1], 0.0]) / angle
            X_WE = X_WE @ RigidTransform(RotationMatrix(AngleAxis(angle, axis)), np.zeros(3))
        output.set_value(X_WE)

    def _closed(self, context, output):
        output.SetFromVector([1.0 if self._script(context.get_time())[1] else 0.0])

    def _phase(self, context, output):
        t = context.get_time()
        i = len(self._starts) if t >= self._script.duration else \
            max(0, int(np.searchsorted(self._starts, t, side="right")) - 1)
        output.SetFromVector([float(i)])
