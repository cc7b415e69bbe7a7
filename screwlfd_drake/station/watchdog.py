"""StreamWatchdog: the hardware station's guard against stale or disordered messages."""

from enum import IntEnum

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem


class Stream(IntEnum):
    """The watched streams; a `fault` output of k names stream k (0: none)."""

    NONE = 0
    PANDA_STATUS = 1
    FT_SENSOR = 2
    HAND_STATUS = 3


class FaultKind(IntEnum):
    NONE = 0
    STALE = 1           # no newer message for longer than the stream's max age
    BACKWARDS = 2       # a message older than one already received


# The field each message stamps its sample time with, in microseconds.
_STAMP_FIELD = {Stream.PANDA_STATUS: "utime", Stream.FT_SENSOR: "timestamp",
                Stream.HAND_STATUS: "utime"}
_PORTS = {Stream.PANDA_STATUS: "panda_status", Stream.FT_SENSOR: "ft_sensor",
          Stream.HAND_STATUS: "hand_status"}


class StreamWatchdog(LeafSystem):
    """Passes the joint and hand commands on until a watched stream fails,
    then holds the last ones for good (until a restart).

    @system
    name: StreamWatchdog
    input_ports:
    - position_command   (7-vector, rad)
    - hand_command       (1-vector)
    - panda_status       (abstract lcmt_panda_status)
    - ft_sensor          (abstract lcmt_force_torque)
    - hand_status        (abstract lcmt_schunk_wsg_status)
    output_ports:
    - position_command_out
    - hand_command_out
    - fault              (1-vector, a Stream code; latched)
    - fault_kind         (1-vector, a FaultKind code; latched)
    - fault_age          (1-vector, s: the stream's age when it failed)
    - stamps             (3-vector, s: the stamps of the messages on the inputs now)
    @endsystem

    Rule, every `period_s` tick at station time t: a message whose stamp is
    greater than the stream's newest is new (its arrival time is t); an
    equal stamp is no news; a smaller one is a BACKWARDS fault. A stream
    whose last new message arrived more than max_age_s[k] before t is STALE.
    Ages are counted in the station's own time, never against the driver's
    clock, so a driver's clock offset does not matter; on hardware the
    simulator is paced to real time, so this is wall time while it keeps up.
    On a fault the command outputs hold the command of the fault's tick.
    """

    def __init__(self, max_age_s, period_s=1e-3, num_joints=7):
        super().__init__()
        from drake import lcmt_force_torque, lcmt_panda_status, lcmt_schunk_wsg_status
        self._max_age = np.asarray(max_age_s, dtype=float)
        assert self._max_age.shape == (3,)
        self._q = self.DeclareVectorInputPort("position_command", num_joints)
        self._hand = self.DeclareVectorInputPort("hand_command", 1)
        models = {Stream.PANDA_STATUS: lcmt_panda_status(), Stream.FT_SENSOR: lcmt_force_torque(),
                  Stream.HAND_STATUS: lcmt_schunk_wsg_status()}
        self._messages = [self.DeclareAbstractInputPort(_PORTS[s], AbstractValue.Make(models[s]))
                          for s in (Stream.PANDA_STATUS, Stream.FT_SENSOR, Stream.HAND_STATUS)]
        self._stamp = self.DeclareDiscreteState(np.full(3, -np.inf))
        self._arrival = self.DeclareDiscreteState(3)
        self._fault = self.DeclareDiscreteState(3)       # [stream, kind, age]
        self._held = self.DeclareDiscreteState(num_joints + 1)
        self._n = num_joints
        self.DeclareVectorOutputPort("position_command_out", num_joints, self._calc_q)
        self.DeclareVectorOutputPort("hand_command_out", 1, self._calc_hand)
        for i, name in enumerate(("fault", "fault_kind", "fault_age")):
            self.DeclareVectorOutputPort(
                name, 1, lambda context, out, i=i: out.SetAtIndex(
                    0, context.get_discrete_state(self._fault).GetAtIndex(i)),
                prerequisites_of_calc={self.xd_ticket()})
        self.DeclareVectorOutputPort("stamps", 3, self._calc_stamps)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def _faulted(self, context):
        return context.get_discrete_state(self._fault).GetAtIndex(0) != Stream.NONE

    def _calc_q(self, context, output):
        if self._faulted(context):
            output.SetFromVector(context.get_discrete_state(self._held).value()[:self._n])
        else:
            output.SetFromVector(self._q.Eval(context))

    def _calc_hand(self, context, output):
        if self._faulted(context):
            output.SetAtIndex(0, context.get_discrete_state(self._held).GetAtIndex(self._n))
        else:
            output.SetFromVector(self._hand.Eval(context))

    def _stamps(self, context):
        return [getattr(port.Eval(context), _STAMP_FIELD[stream]) * 1e-6
                for port, stream in zip(self._messages, (Stream.PANDA_STATUS, Stream.FT_SENSOR,
                                                         Stream.HAND_STATUS))]

    def _calc_stamps(self, context, output):
        output.SetFromVector(self._stamps(context))

    def _update(self, context, state):
        if self._faulted(context):
            return
        t = context.get_time()
        stamp = context.get_discrete_state(self._stamp).value().copy()
        arrival = context.get_discrete_state(self._arrival).value().copy()
        fault = None
        for k, (stream, s) in enumerate(zip((Stream.PANDA_STATUS, Stream.FT_SENSOR,
                                             Stream.HAND_STATUS), self._stamps(context))):
            if s > stamp[k]:
                stamp[k], arrival[k] = s, t
            elif s < stamp[k] and fault is None:
                fault = (stream, FaultKind.BACKWARDS, t - arrival[k])
            # (+0.1 us: an age of exactly max_age, in floating point, is not stale)
            if t - arrival[k] > self._max_age[k] + 1e-7 and fault is None:
                fault = (stream, FaultKind.STALE, t - arrival[k])
        state.get_mutable_vector(self._stamp).SetFromVector(stamp)
        state.get_mutable_vector(self._arrival).SetFromVector(arrival)
        state.get_mutable_vector(self._held).SetFromVector(
            np.concatenate([self._q.Eval(context), self._hand.Eval(context)]))
        if fault is not None:
            state.get_mutable_vector(self._fault).SetFromVector([float(x) for x in fault])
