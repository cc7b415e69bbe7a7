"""A pose port as a vector a LogVectorOutput can record."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.systems.framework import LeafSystem


class PoseToVector(LeafSystem):
    """[p (3), roll-pitch-yaw (3)] of a RigidTransform, for logs and plots.

    @system
    name: PoseToVector
    input_ports:
    - X   (abstract RigidTransform)
    output_ports:
    - p_rpy (6-vector: position m, then roll, pitch, yaw rad)
    @endsystem
    """

    def __init__(self):
        super().__init__()
        self._X = self.DeclareAbstractInputPort("X", AbstractValue.Make(RigidTransform()))
        # X alone (the default all-sources prerequisite recomputes it twice a step).
        self.DeclareVectorOutputPort("p_rpy", 6, self._calc,
                                     {self.input_port_ticket(self._X.get_index())})

    def _calc(self, context, output):
        X = self._X.Eval(context)
        output.SetFromVector(np.concatenate(
            [X.translation(), RollPitchYaw(X.rotation()).vector()]))
