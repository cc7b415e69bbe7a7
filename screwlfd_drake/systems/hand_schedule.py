"""HandSchedule: the demonstration's gripper channel replayed on the DMP's clock."""

import numpy as np
from pydrake.systems.framework import LeafSystem

from screwlfd_drake.systems.modes import Flag

_ON = float(Flag.ON)


def hand_schedule(t, closed, direction="forward"):
    """The gripper channel as switch times: [(s since the start, closed 0/1), ...].

    t, closed: the demonstration's times and gripper_closed samples. The
    reverse schedule is the time reversal: at T - t the hand takes the state
    it had just before t, so the time-reversed demonstration's DMP (started
    at the demonstration's end) opens and closes where the teacher did.
    """
    t = np.asarray(t, float) - float(t[0])
    g = (np.asarray(closed, float) > 0.5).astype(float)
    if len(t) != len(g) or len(t) == 0:
        raise ValueError(f"hand_schedule: {len(t)} times against {len(g)} gripper samples")
    change = np.flatnonzero(np.diff(g)) + 1
    if direction == "forward":
        switches = [(0.0, g[0])] + [(float(t[k]), g[k]) for k in change]
    else:
        T = float(t[-1])
        switches = [(0.0, g[-1])] + [(T - float(t[k]), g[k - 1]) for k in change[::-1]]
    out = []
    for s, c in switches:     # a switch at the same time replaces the one before
        if out and s <= out[-1][0]:
            out.pop()
        out.append((s, float(c)))
    return out


class HandSchedule(LeafSystem):
    """Opens and closes the hand at the schedule's times after the DMP starts.

    @system
    name: HandSchedule
    input_ports:
    - enable
    output_ports:
    - hand.command
    @endsystem

    - enable: the `Flag` that runs the DmpSource beside it; its clock starts
      on the same first enabled tick (elapsed 0) and steps with it.
    - hand.command: 1 closed, 0 open; the schedule's state at the elapsed
      time (`hand_schedule`), the first entry's before the start. Disabled
      (a hold) it keeps its last command: a safety hold does not let go.
    """

    def __init__(self, schedule, period_s=1e-3):
        super().__init__()
        if not schedule or schedule[0][0] != 0.0:
            raise ValueError("HandSchedule: the schedule must start at 0 s")
        self._times = np.array([s for s, _ in schedule], float)
        self._closed = np.array([c for _, c in schedule], float)
        self._dt = period_s
        self._enable = self.DeclareVectorInputPort("enable", 1)
        # [running, elapsed s, command]
        self._state = self.DeclareDiscreteState(np.array([0.0, 0.0, self._closed[0]]))
        self.DeclareVectorOutputPort(
            "hand.command", 1,
            lambda c, o: o.SetAtIndex(0, c.get_discrete_state(self._state).GetAtIndex(2)),
            {self.discrete_state_ticket(self._state)})
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def _update(self, context, state):
        running, elapsed, command = context.get_discrete_state(self._state).get_value()
        if self._enable.Eval(context)[0] != _ON:
            if running:
                state.set_value(self._state, np.array([0.0, elapsed, command]))
            return
        elapsed = elapsed + self._dt if running else 0.0
        k = int(np.searchsorted(self._times, elapsed + 1e-9, side="right")) - 1
        state.set_value(self._state, np.array([1.0, elapsed, self._closed[k]]))
