"""X_WE of the simulated arm, from its joint state."""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from screwlfd_drake.station.panda import make_control_plant


class EndEffectorPose(LeafSystem):
    """Pose of E in world at the arm's joint positions.

    @system
    name: EndEffectorPose
    input_ports:
    - arm_state  (14-vector [q, v], the plant's arm instance)
    output_ports:
    - X_WE (abstract RigidTransform)
    @endsystem

    E is rigid on the flange, so its pose is the forward kinematics of the
    7 arm joints on the arm-only control plant (the same model, the same E;
    it agrees with the full plant's body poses to 1e-16). Reading the full
    plant's `body_poses` instead costs a Python list of every body's pose
    per tick. The pose depends on arm_state alone (its ticket): with the
    default all-sources prerequisite it would be recomputed twice a step.
    """

    def __init__(self, X_WBase=RigidTransform()):
        super().__init__()
        self._plant, self._frame_E = make_control_plant(X_WBase)
        self._frame_W = self._plant.world_frame()
        # Scratch only: every calc sets all of its positions first.
        self._plant_context = self._plant.CreateDefaultContext()
        self._state = self.DeclareVectorInputPort("arm_state", 14)
        self.DeclareAbstractOutputPort("X_WE", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc, {self.input_port_ticket(self._state.get_index())})

    def _calc(self, context, output):
        self._plant.SetPositions(self._plant_context, self._state.Eval(context)[:7])
        output.set_value(self._plant.CalcRelativeTransform(
            self._plant_context, self._frame_W, self._frame_E))
