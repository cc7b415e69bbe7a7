"""X_WE from measured joint positions (the hardware station's pose output)."""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem


class ForwardKinematicsPose(LeafSystem):
    """Pose of frame E of the arm-only control plant at the given joints.

    @system
    name: ForwardKinematicsPose
    input_ports:
    - position   (7-vector, rad)
    output_ports:
    - X_WE       (abstract RigidTransform)
    @endsystem
    """

    def __init__(self, plant, frame_E):
        super().__init__()
        self._plant = plant
        self._frame_E = frame_E
        self._plant_context = plant.CreateDefaultContext()
        self._q = self.DeclareVectorInputPort("position", plant.num_positions())
        self.DeclareAbstractOutputPort("X_WE", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc)

    def _calc(self, context, output):
        self._plant.SetPositions(self._plant_context, self._q.Eval(context))
        output.set_value(self._plant.CalcRelativeTransform(
            self._plant_context, self._plant.world_frame(), self._frame_E))
