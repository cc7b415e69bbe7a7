"""The wrist F/T sensor, read from the reaction force of the flange weld."""

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialForce
from pydrake.systems.framework import LeafSystem

# Ticks per block of the counter-based noise (one numpy Generator per block).
_NOISE_BLOCK = 1024


class FtSensor(LeafSystem):
    """Wrench the environment applies to the tool, in E about E's origin.

    @system
    name: FtSensor
    input_ports:
    - reaction_forces   (the plant's, one SpatialForce per joint)
    - X_WE              (abstract RigidTransform, the station's EndEffectorPose)
    output_ports:
    - wrench_E          (6-vector [tx, ty, tz, fx, fy, fz], Drake's SpatialForce order)
    @endsystem

    Drake reports a weld's reaction as the force the parent (flange) applies
    to the child (sensor body S) at S, in S. The tool is in equilibrium under
    that force r, gravity and the environment's wrench w, so (in E, about E)

        w = -(A r + B g_E),   B g = [M c x g; M g],   g_E = R_WE^T g_W,

    A the constant shift S -> E (S and E are welded), M the mass distal to
    the weld and c its centre of mass in E (its weight is compensated like a
    tared sensor's): the tool's, constant, plus the held object's at the pose
    of the active grasp while a grasp weld is active. B is a parameter that
    `set_held_object` sets: the GraspManager calls it on every grasp and
    release (default: held at the first grasp pose, as every task starts).
    Sampled every `period` (one-step lag, as a real sensor), then biased,
    noised, tared and low-passed per FtSensorConfig: the tare is a
    parameter, the bias estimate `set_tare` subtracts (the trial runner
    measures it at the start, station/tare.py). The noise is counter-based, a
    pure function of (config.seed, noise_stream, tick index), so every
    context, reset or new, in this process or another, replays the same
    noise; the tare's still window draws from its own stream.
    """

    def __init__(self, plant, ft_weld, frame_E, tool_bodies, object_bodies, config,
                 period=1e-3, X_EH=RigidTransform(), noise_stream=0):
        super().__init__()
        self._weld_index = int(ft_weld.index())
        context = plant.CreateDefaultContext()
        X_ES = plant.CalcRelativeTransform(context, frame_E, ft_weld.frame_on_child())
        R_ES, p_ES = X_ES.rotation().matrix(), X_ES.translation()
        self._A = np.block([[R_ES, _skew(p_ES) @ R_ES], [np.zeros((3, 3)), R_ES]])
        self._g_W = plant.gravity_field().gravity_vector()
        # (The fingers move symmetrically, so the tool's centre of mass in E
        # does not depend on the opening.)
        self._tool = (_load_in_E(plant, context, frame_E, tool_bodies)
                      if config.compensate_tool_weight else np.zeros(4))
        self._object_bodies = list(object_bodies) if config.compensate_grasped_object else []
        self._object_params = [(b.get_mass(context), b.CalcCenterOfMassInBodyFrame(context))
                               for b in self._object_bodies]
        self._config = config
        self._period = period
        self._bias = np.asarray(config.bias, float)
        self._noise_std = np.repeat([config.torque_noise_std, config.force_noise_std], 3)
        self._noisy = bool(np.any(self._noise_std > 0))
        self._noise_blocks = {}
        self._noise_stream = int(noise_stream)
        fc = config.lowpass_cutoff_hz
        self._alpha = 1.0 if fc <= 0 else 1.0 - np.exp(-2 * np.pi * fc * period)
        self._reactions = self.DeclareAbstractInputPort(
            "reaction_forces", AbstractValue.Make([SpatialForce()]))
        self._X_WE = self.DeclareAbstractInputPort("X_WE", AbstractValue.Make(RigidTransform()))
        # B of the tool and of what it holds, row-major 6x3.
        self._B_param = self.DeclareNumericParameter(_basic_vector(self._load_B(X_EH).ravel()))
        self._tare_param = self.DeclareNumericParameter(_basic_vector(np.zeros(6)))
        state = self.DeclareDiscreteState(6)
        self.DeclarePeriodicDiscreteUpdateEvent(period, 0.0, self._update)
        self.DeclareStateOutputPort("wrench_E", state)

    def object_load(self, X_EH):
        """[m, m c_E] of the held objects at grasp pose X_EH (zero if uncompensated)."""
        load = np.zeros(4)
        for m, p_BoBcm in self._object_params:
            load += m * np.concatenate([[1.0], X_EH @ p_BoBcm])
        return load

    def _load_B(self, X_EH):
        load = self._tool if X_EH is None else self._tool + self.object_load(X_EH)
        return _gravity_map(load)

    def set_held_object(self, context, X_EH):
        """The held object is now at X_EH in E, or released if None (a
        Simulator monitor may call this)."""
        context.get_mutable_numeric_parameter(self._B_param).SetFromVector(
            self._load_B(X_EH).ravel())

    def set_tare(self, context, bias):
        """From now on subtract `bias` ([tx, ty, tz, fx, fy, fz]) from every reading."""
        context.get_mutable_numeric_parameter(self._tare_param).SetFromVector(
            np.asarray(bias, float))

    def tare(self, context):
        return context.get_numeric_parameter(self._tare_param).value().copy()

    def raw_wrench_E(self, context):
        """The noiseless, unfiltered reading now: -(A r + B g_E)."""
        r = self._reactions.Eval(context)[self._weld_index].get_coeffs()
        g_E = self._X_WE.Eval(context).rotation().matrix().T @ self._g_W
        B = context.get_numeric_parameter(self._B_param).value().reshape(6, 3)
        return -(self._A @ r + B @ g_E)

    def noise(self, tick):
        """The noise sample of tick `tick` (a pure function of the seed and tick)."""
        block, row = divmod(tick, _NOISE_BLOCK)
        samples = self._noise_blocks.get(block)
        if samples is None:
            if len(self._noise_blocks) > 4:
                self._noise_blocks.clear()
            # (stream 0 keeps the entropy it had before streams existed)
            entropy = [self._config.seed, block] + ([self._noise_stream] if self._noise_stream else [])
            samples = self._noise_std * np.random.default_rng(entropy).standard_normal(
                (_NOISE_BLOCK, 6))
            self._noise_blocks[block] = samples
        return samples[row]

    def _update(self, context, state):
        w = self.raw_wrench_E(context)
        w += self._bias
        if self._noisy:
            w += self.noise(int(round(context.get_time() / self._period)))
        w -= context.get_numeric_parameter(self._tare_param).value()
        if self._alpha < 1.0:
            old = context.get_discrete_state_vector().value()
            w = old + self._alpha * (w - old)
        state.get_mutable_vector().SetFromVector(w)


def _load_in_E(plant, context, frame_E, bodies):
    load = np.zeros(4)
    for b in bodies:
        m = b.get_mass(context)
        X_EB = plant.CalcRelativeTransform(context, frame_E, b.body_frame())
        load += m * np.concatenate([[1.0], X_EB @ b.CalcCenterOfMassInBodyFrame(context)])
    return load


def _gravity_map(load):
    """B with [c x g; M g] = B g for the load [M, M c]."""
    return np.vstack([_skew(load[1:]), load[0] * np.eye(3)])


def _basic_vector(values):
    from pydrake.systems.framework import BasicVector
    return BasicVector(np.asarray(values, float))


def _skew(a):
    return np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
