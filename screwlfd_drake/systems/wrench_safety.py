"""WrenchSafety: latched abort on the task's wrench limits."""

import math

from pydrake.systems.framework import LeafSystem

from screwlfd_drake.controller.config import WrenchLimits
from screwlfd_drake.systems.modes import Flag, LimitReason

_ON = float(Flag.ON)
_REASONS = (LimitReason.FORCE, LimitReason.TORQUE, LimitReason.TZ)  # the order of the limits


class WrenchSafety(LeafSystem):
    """Latches an abort when the measured wrench exceeds a task limit.

    @system
    name: WrenchSafety
    input_ports:
    - wrench_E
    output_ports:
    - abort
    - reason
    @endsystem

    - wrench_E: 6-vector [tx, ty, tz, fx, fy, fz], the wrench the environment
      applies to the tool, in the EE frame E about E's origin.
    - abort: a `Flag`, ON from the tick a limit tripped on, latched.
    - reason: 1-vector, a `LimitReason` code (0 while no limit tripped).

    The three limits, read on the EE frame whose z axis is the tool axis:
    force_limit_N on |F|; torque_limit_Nm on sqrt(tx^2 + ty^2), the bending
    torque perpendicular to the tool axis; tz_limit_Nm on |tz|, the twist
    about the tool axis (the lock's key, the screw's driver). A limit trips
    after `debounce_samples` consecutive ticks above it; when several trip on
    the same tick the reason is the first in that order.
    """

    def __init__(self, limits=WrenchLimits(), period_s=1e-3):
        super().__init__()
        self._limits = (limits.force_limit_N, limits.torque_limit_Nm, limits.tz_limit_Nm)
        self._ticks = max(1, int(limits.debounce_samples))
        self._wrench = self.DeclareVectorInputPort("wrench_E", 6)
        self._abort = self.DeclareDiscreteState(1)
        self._reason = self.DeclareDiscreteState(1)
        self._counts = self.DeclareDiscreteState(3)  # consecutive ticks above each limit, in _REASONS order
        self.DeclareStateOutputPort("abort", self._abort)
        self.DeclareStateOutputPort("reason", self._reason)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def _update(self, context, state):
        if context.get_discrete_state(self._abort).GetAtIndex(0) == _ON:
            return
        # Python floats: numpy scalars cost several times more per operation.
        tx, ty, tz, fx, fy, fz = self._wrench.Eval(context).tolist()
        values = (math.sqrt(fx * fx + fy * fy + fz * fz), math.sqrt(tx * tx + ty * ty), abs(tz))
        counts = context.get_discrete_state(self._counts).get_value().tolist()
        new_counts = [c + 1 if v > lim else 0 for c, v, lim in zip(counts, values, self._limits)]
        if not any(new_counts) and not any(counts):
            return  # the usual tick: nothing above a limit, nothing to write
        state.set_value(self._counts, new_counts)
        for reason, count in zip(_REASONS, new_counts):
            if count >= self._ticks:
                state.get_mutable_vector(self._abort).SetAtIndex(0, _ON)
                state.get_mutable_vector(self._reason).SetAtIndex(0, float(reason))
                return
