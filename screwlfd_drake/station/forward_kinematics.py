"""X_WE from measured joint positions (the hardware station has no plant state)."""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem


class ForwardKinematics(LeafSystem):
    """Pose of E in W from the arm's joint positions, on the arm-only control plant.

    @system
    name: ForwardKinematics
    input_ports:
    - q      (7-vector, measured joint positions)
    output_ports:
    - X_WE   (abstract RigidTransform)
    @endsystem
    """

    def __init__(self, control_plant, frame_E):
        super().__init__()
        self._plant = control_plant
        self._frame_E = frame_E
        # One plant context reused every evaluation: no allocation at 1 kHz.
        self._plant_context = control_plant.CreateDefaultContext()
        self._q = self.DeclareVectorInputPort("q", control_plant.num_positions())
        self.DeclareAbstractOutputPort("X_WE", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc)

    def _calc(self, context, output):
        self._plant.SetPositions(self._plant_context, self._q.Eval(context))
        output.set_value(self._frame_E.CalcPoseInWorld(self._plant_context))
