"""The wrist F/T sensor, read from the reaction force of the flange weld."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialForce
from pydrake.systems.framework import BasicVector, LeafSystem


class FtSensor(LeafSystem):
    """Wrench the environment applies to the tool, in E about E's origin.

    @system
    name: FtSensor
    input_ports:
    - reaction_forces   (the plant's, one SpatialForce per joint)
    - body_poses        (the plant's)
    - grasped           (1-vector, >0.5 while an object is held)
    output_ports:
    - wrench_E          (6-vector [tx, ty, tz, fx, fy, fz], Drake's SpatialForce order)
    @endsystem

    Drake reports a weld's reaction as the force the parent (flange) applies
    to the child (sensor body) at the child frame, in the child frame. The
    tool is in equilibrium under that force, gravity and the environment's
    wrench, so the environment's wrench is minus the reaction minus the
    weight of everything distal to the weld (compensated like a tared
    sensor). The reading is sampled every `period` (one-step lag, as a real
    sensor), then biased, noised and low-passed per FtSensorConfig.
    """

    def __init__(self, plant, ft_weld, frame_E, tool_bodies, object_bodies, config,
                 period=1e-3):
        super().__init__()
        self._weld_index = int(ft_weld.index())
        self._sensor_body = int(ft_weld.child_body().index())
        self._E_body = int(frame_E.body().index())
        self._X_BE = frame_E.GetFixedPoseInBodyFrame()
        self._g_W = plant.gravity_field().gravity_vector()
        context = plant.CreateDefaultContext()

        def masses(bodies):
            return [(int(b.index()), b.get_mass(context), b.CalcCenterOfMassInBodyFrame(context))
                    for b in bodies]
        self._tool = masses(tool_bodies) if config.compensate_tool_weight else []
        self._objects = masses(object_bodies) if config.compensate_grasped_object else []
        self._config = config
        self._rng = np.random.default_rng(config.seed)
        fc = config.lowpass_cutoff_hz
        self._alpha = 1.0 if fc <= 0 else 1.0 - np.exp(-2 * np.pi * fc * period)
        self._reactions = self.DeclareAbstractInputPort(
            "reaction_forces", AbstractValue.Make([SpatialForce()]))
        self._poses = self.DeclareAbstractInputPort(
            "body_poses", AbstractValue.Make([RigidTransform()]))
        self._grasped = self.DeclareVectorInputPort("grasped", 1)
        state = self.DeclareDiscreteState(6)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareStateOutputPort("wrench_E", state)

    def raw_wrench_E(self, context):
        """The noiseless, unfiltered reading now."""
        poses = self._poses.Eval(context)
        F = self._reactions.Eval(context)[self._weld_index]
        X_WS = poses[self._sensor_body]
        X_WE = poses[self._E_body] @ self._X_BE
        p_WE = X_WE.translation()
        R_WS = X_WS.rotation().matrix()
        f = R_WS @ F.translational()
        tau = R_WS @ F.rotational() + _cross(X_WS.translation() - p_WE, f)
        bodies = self._tool + (self._objects if self._grasped.Eval(context)[0] > 0.5 else [])
        if bodies:
            # Uniform gravity: the weights act as one force M g at the common
            # centre of mass.
            mass = sum(m for _, m, _ in bodies)
            moment = sum(m * (poses[i] @ p_BoBcm) for i, m, p_BoBcm in bodies)
            fg = mass * self._g_W
            f = f + fg
            tau = tau + _cross(moment / mass - p_WE, fg)
        R_EW = X_WE.rotation().matrix().T
        return -np.concatenate([R_EW @ tau, R_EW @ f])

    def _update(self, context, state):
        c = self._config
        w = self.raw_wrench_E(context) + np.asarray(c.bias)
        if c.torque_noise_std > 0 or c.force_noise_std > 0:
            w = w + self._rng.normal(size=6) * np.repeat([c.torque_noise_std, c.force_noise_std], 3)
        old = context.get_discrete_state_vector().value()
        state.get_mutable_vector().SetFromVector(old + self._alpha * (w - old))


def _cross(a, b):
    # np.cross costs ~15 us per call in argument handling; this runs at 1 kHz.
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])
