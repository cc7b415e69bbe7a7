"""PoseSelector: passes one of several pose inputs on, or holds the last one."""

from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from screwlfd_drake.systems._pose import make_pose, pose_to_vector, vector_to_matrices
from screwlfd_drake.systems.modes import PoseSource


_HOLD = int(PoseSource.HOLD)


class PoseSelector(LeafSystem):
    """Selects the pose input named by `source`; HOLD repeats the last selection.

    @system
    name: PoseSelector
    input_ports:
    - source
    - X_WE_<names[0]>
    - ...
    output_ports:
    - X_WE_selected
    @endsystem

    - source: 1-vector, the index into `names` (the supervisor's
      `PoseSource` codes), or -1 (`PoseSource.HOLD`).
    - X_WE_<name>: RigidTransform candidates, one per constructor name.
    - X_WE_selected: the selected candidate (direct feedthrough), or under
      HOLD the pose selected on the last tick before the hold.
    """

    def __init__(self, names, period_s=1e-3):
        super().__init__()
        self._source = self.DeclareVectorInputPort("source", 1)
        self._inputs = [self.DeclareAbstractInputPort(f"X_WE_{name}", AbstractValue.Make(RigidTransform()))
                        for name in names]
        self._held = self.DeclareDiscreteState(pose_to_vector(RigidTransform()))
        tickets = {self.input_port_ticket(p.get_index()) for p in [self._source] + self._inputs}
        tickets.add(self.discrete_state_ticket(self._held))
        self.DeclareAbstractOutputPort(
            "X_WE_selected", lambda: AbstractValue.Make(RigidTransform()), self._calc, tickets)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def _selected_port(self, context):
        source = int(self._source.Eval(context)[0])
        if source == _HOLD:
            return None
        if not 0 <= source < len(self._inputs):
            raise ValueError(f"PoseSelector: no input for source {source}")
        return self._inputs[source]

    def _update(self, context, state):
        port = self._selected_port(context)
        if port is not None:
            state.set_value(self._held, pose_to_vector(port.Eval(context)))

    def _calc(self, context, output):
        port = self._selected_port(context)
        if port is None:
            output.set_value(make_pose(*vector_to_matrices(context.get_discrete_state(self._held).get_value())))
        else:
            output.set_value(port.Eval(context))
