"""The lock's latch: the plug turns only while the key is fully inserted."""

import numpy as np
from pydrake.systems.framework import LeafSystem


class LockLatch(LeafSystem):
    """Set point of the plug's implicit PD actuator.

    @system
    name: LockLatch
    input_ports:
    - plant_state  (the plant's full state [q; v])
    - plug_state   ([angle, rate] of the plug joint)
    output_ports:
    - plug_desired_state (to the plant's desired state input of the lock)
    @endsystem

    Latched (key not fully in and the plug within `catch_angle` of shut):
    the set point is angle 0, so the stiff PD (torque capped by the
    actuator's effort limit) holds the plug shut. Free (key fully in, or the
    plug still turned): the set point trails the plug so that the PD leaves
    only a weak return spring of `spring` Nm/rad; a plug left turned
    springs back until the latch catches it near 0, as pins drop only there. An implicit PD is used instead of an
    explicit latch torque because the plug's inertia is tiny and a stiff
    explicit spring on it would be unstable at 1 ms.

    The key's depth is read only while the plug is near shut, from the key's
    pose on a scratch context of the plant at the state's positions (the
    plant's own kinematics, so the same pose as its body_poses) and the
    housing's constant welded pose, not from a Python list of every body's
    pose per tick.
    """

    def __init__(self, plant, housing_body, key_body, tip_in_key, full_depth, kp, spring,
                 catch_angle=np.deg2rad(3)):
        super().__init__()
        self._plant, self._key = plant, key_body
        self._nq = plant.num_positions()
        # Scratch only: every read sets all of its positions first.
        self._plant_context = plant.CreateDefaultContext()
        self._X_HW = plant.EvalBodyPoseInWorld(self._plant_context, housing_body).inverse()
        self._tip = np.asarray(tip_in_key)
        self._full_depth = full_depth
        self._ratio = spring / kp
        self._catch = catch_angle
        self._state = self.DeclareVectorInputPort(
            "plant_state", plant.num_positions() + plant.num_velocities())
        self._plug = self.DeclareVectorInputPort("plug_state", 2)
        self.DeclareVectorOutputPort(
            "plug_desired_state", 2, self._calc,
            {self.input_port_ticket(self._state.get_index()),
             self.input_port_ticket(self._plug.get_index())})

    def X_WK(self, context):
        """The key body's pose at the plant_state input."""
        self._plant.SetPositions(self._plant_context, self._state.Eval(context)[:self._nq])
        return self._plant.EvalBodyPoseInWorld(self._plant_context, self._key)

    def key_depth(self, context):
        return -(self._X_HW @ (self.X_WK(context) @ self._tip))[2]

    def _calc(self, context, output):
        angle, rate = self._plug.Eval(context)
        if abs(angle) > self._catch or self.key_depth(context) >= self._full_depth:
            output.SetFromVector([angle * (1.0 - self._ratio), rate])
        else:
            output.SetFromVector([0.0, 0.0])
