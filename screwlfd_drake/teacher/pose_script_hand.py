"""PoseScriptHand: a stiff teacher's hand replaying a script of time, pose and grasp."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem


class PoseScriptHand(LeafSystem):
    """Replays `script(t) -> (X_WE, closed)` into the station's command ports.

    @system
    name: PoseScriptHand
    output_ports:
    - X_WE_command
    - hand.command
    - phase
    @endsystem

    - X_WE_command: abstract RigidTransform, the pose the hand leads E to
      (fed to the station's Cartesian-to-joint stage).
    - hand.command: 1-vector, 1 close and grasp, 0 open.
    - phase: 1-vector, the index of the script's phase at t (phases are
      spans [t0, t1) of time), len(phases) from `script.duration` on.

    Unlike the CompliantHand it feels nothing: the pose is a function of
    time alone, sampled at output evaluation, so the command is as smooth
    as the script is. The script also names its ground truth (see
    recorder.ground_truth): `contact_phase`, `contact_threshold_N`,
    `segment_phases`, `onset_starts_segment`.
    """

    def __init__(self, script):
        super().__init__()
        self._script = script
        self._starts = np.array([p.t0 for p in script.phases])
        self.DeclareAbstractOutputPort("X_WE_command", lambda: AbstractValue.Make(RigidTransform()),
                                       self._pose)
        self.DeclareVectorOutputPort("hand.command", 1, self._closed)
        self.DeclareVectorOutputPort("phase", 1, self._phase)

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

    def _pose(self, context, output):
        output.set_value(self._script(context.get_time())[0])

    def _closed(self, context, output):
        output.SetFromVector([1.0 if self._script(context.get_time())[1] else 0.0])

    def _phase(self, context, output):
        t = context.get_time()
        i = len(self._starts) if t >= self._script.duration else \
            max(0, int(np.searchsorted(self._starts, t, side="right")) - 1)
        output.SetFromVector([float(i)])
