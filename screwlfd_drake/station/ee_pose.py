"""X_WE from the plant's body poses."""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem


class EndEffectorPose(LeafSystem):
    """Pose of a frame fixed on a body, in world.

    @system
    name: EndEffectorPose
    input_ports:
    - body_poses
    output_ports:
    - X_WE (abstract RigidTransform)
    @endsystem
    """

    def __init__(self, frame_E):
        super().__init__()
        self._body = int(frame_E.body().index())
        self._X_BE = frame_E.GetFixedPoseInBodyFrame()
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self.DeclareAbstractOutputPort("X_WE", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc)

    def _calc(self, context, output):
        output.set_value(self._poses.Eval(context)[self._body] @ self._X_BE)
