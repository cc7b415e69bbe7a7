"""The hand's driver: open/close command to finger set points and hand.state."""

import numpy as np
from pydrake.systems.framework import LeafSystem

from screwlfd_drake.station.panda import FINGER_OPEN


class HandDriver(LeafSystem):
    """Parallel gripper: 1 closes (and grasps), 0 opens (and releases).

    @system
    name: HandDriver
    input_ports:
    - hand.command   (1-vector: > 0.5 close and grasp, else open and release;
                      unconnected: closed)
    - finger_state   (the hand instance's [q_left, q_right, v_left, v_right])
    output_ports:
    - finger_desired_state (to the plant's implicit finger PD)
    - hand.state     (2-vector: [finger opening m, grasp commanded 0/1])
    - grasped        (1-vector, the grasp command latched per step)
    @endsystem

    The grasp itself is a weld constraint the station's GraspManager
    switches to follow `grasped`; the fingers only close for the picture
    and are kept out of contact with the held object. Each output depends
    only on the inputs it reads (its tickets), so it is computed once per
    change of them, not on every step.
    """

    def __init__(self, grasp_width):
        super().__init__()
        closed = grasp_width / 2
        # Keyed by whether the hand closes: the plant reads one every step.
        self._set_points = {True: np.array([closed, closed, 0.0, 0.0]),
                            False: np.array([FINGER_OPEN, FINGER_OPEN, 0.0, 0.0])}
        self._command = self.DeclareVectorInputPort("hand.command", 1)
        self._fingers = self.DeclareVectorInputPort("finger_state", 4)
        command = {self.input_port_ticket(self._command.get_index())}
        fingers = {self.input_port_ticket(self._fingers.get_index())}
        self.DeclareVectorOutputPort("finger_desired_state", 4, self._desired, command)
        self.DeclareVectorOutputPort("hand.state", 2, self._state, command | fingers)
        self.DeclareVectorOutputPort("grasped", 1, self._grasped, command)

    def _closing(self, context):
        # Unconnected means "keep holding": every task starts pre-grasped.
        return not self._command.HasValue(context) or self._command.Eval(context)[0] > 0.5

    def _desired(self, context, output):
        output.SetFromVector(self._set_points[self._closing(context)])

    def _state(self, context, output):
        q = self._fingers.Eval(context)
        output.SetFromVector([q[0] + q[1], float(self._closing(context))])

    def _grasped(self, context, output):
        output.SetAtIndex(0, float(self._closing(context)))
