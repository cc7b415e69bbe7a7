"""The lock's latch: the plug turns only while the key is fully inserted."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem


class LockLatch(LeafSystem):
    """Set point of the plug's implicit PD actuator.

    @system
    name: LockLatch
    input_ports:
    - body_poses   (the plant's)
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
    """

    def __init__(self, housing_body, key_body, tip_in_key, full_depth, kp, spring,
                 catch_angle=np.deg2rad(3)):
        super().__init__()
        self._housing = int(housing_body.index())
        self._key = int(key_body.index())
        self._tip = np.asarray(tip_in_key)
        self._full_depth = full_depth
        self._ratio = spring / kp
        self._catch = catch_angle
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self._plug = self.DeclareVectorInputPort("plug_state", 2)
        self.DeclareVectorOutputPort("plug_desired_state", 2, self._calc)

    def key_depth(self, context):
        poses = self._poses.Eval(context)
        p_O = poses[self._housing].inverse() @ (poses[self._key] @ self._tip)
        return -p_O[2]

    def _calc(self, context, output):
        angle, rate = self._plug.Eval(context)
        if self.key_depth(context) >= self._full_depth or abs(angle) > self._catch:
            output.SetFromVector([angle * (1.0 - self._ratio), rate])
        else:
            output.SetFromVector([0.0, 0.0])
