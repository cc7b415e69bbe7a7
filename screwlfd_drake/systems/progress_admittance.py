"""ProgressAdmittance: the 1D admittance on the progress speed along a screw."""

import math
from typing import NamedTuple

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem, NumericParameterIndex

from screwlfd_drake.controller.config import LoadWeights, ProgressAdmittanceConfig
from screwlfd_drake.systems.modes import Flag, ProgressMode
from screwlfd_drake.wrench import contact_load, noise_load, scalar_load

_ON, _OFF = float(Flag.ON), float(Flag.OFF)
_FROZEN, _UNLOAD = float(ProgressMode.FROZEN), float(ProgressMode.UNLOAD)


def _axial(weights):
    """The weights of L's signed axial terms alone (UNLOAD's load)."""
    return LoadWeights(kF_par=weights.kF_par, kT_par=weights.kT_par, kF_perp=0.0, kT_perp=0.0)
# How often the window stall rule samples theta.
_CHECKPOINT_S = 0.01


def nominal_speed(primitive):
    """theta_dot_0 = theta_end / duration_s (rad/s for screws, m/s for translations)."""
    return abs(float(primitive.theta_end)) / float(primitive.duration_s)


class _Internal(NamedTuple):
    """The admittance's own state; one discrete-state vector in this field order."""

    v: float = 0.0            # theta_dot - theta_dot_0, the admittance's speed
    stall_ticks: int = 0      # consecutive ticks below the stall speed
    epoch: int = -1           # the latched primitive_epoch; -1 before the first
    index: int = 0            # the latched primitive_index

    @classmethod
    def read(cls, context, index):
        v, stall_ticks, epoch, primitive = context.get_discrete_state(index).get_value().tolist()
        return cls(v, int(stall_ticks), int(epoch), int(primitive))

    def write(self, state, index):
        state.set_value(index, np.array(self, float))


class ProgressAdmittance(LeafSystem):
    """Integrates the progress theta of the active primitive under the load L.

    @system
    name: ProgressAdmittance
    input_ports:
    - wrench_E
    - axis_E
    - primitive_index
    - primitive_epoch
    - enable
    - theta_measured (with measured_stall)
    output_ports:
    - theta
    - theta_dot
    - done
    - load
    - probe_load
    - probe_floor (with probe_filter_s or probe_unsigned)
    @endsystem

    - wrench_E: 6-vector [tx, ty, tz, fx, fy, fz], the wrench the environment
      applies to the tool, in the EE frame E about E's origin.
    - axis_E: 6-vector [s_E, q_E], the primitive's screw axis in the current
      EE frame (ScrewPrimitiveGenerator's output).
    - primitive_index: which primitive of the constructor's list is active.
    - primitive_epoch: a counter; every change restarts progress from
      theta = 0 for the primitive then at primitive_index.
    - enable: a `ProgressMode` (a `Flag` reads as FROZEN / DRIVE): DRIVE
      integrates, FROZEN freezes theta (e.g. while regrasping), UNLOAD
      drops the nominal speed and the perpendicular terms of L, so a
      primitive stalled against a stop backs off along its own axis until
      the axial load it built is gone (SkillSupervisor's UNLOAD, decisions
      E17); done then means |theta_dot| stayed below the stall speed.
    - theta, theta_dot: progress and its speed.
    - done: a `Flag`, ON once theta_dot has stayed below termination_speed_fraction of
      the nominal speed for termination_duration_s, or once theta has advanced
      less than window_stall_speed_fraction x nominal x window_stall_s over the
      last window_stall_s of enabled ticks (sampled every 10 ms; a bounce at
      a hard stop keeps resetting the first rule), or, with measured_stall
      (the controller's measured_window_stall, in reverse), once
      theta_measured (the generator's, from the measured pose) has advanced
      less than that (from its value 10 ms into the epoch); latched until
      restart.
    - load: the scalar load L of the last tick (see `wrench.scalar_load`).
    - probe_load: L of the wrench low-passed with time constant
      probe_filter_s (first order, restarted at the current wrench on every
      epoch; = load when probe_filter_s is 0), for the release test: a real
      wrist sensor's noise (0.3 N) alone gives a per-tick median |L| of
      0.2, above the 0.1 release threshold, while the 1 Hz dither's
      contact load passes a 50 ms filter almost whole. With
      probe_unsigned, the filtered wrench's `wrench.contact_load` instead
      (every term in magnitude: no term cancels another).
    - probe_floor: the mean of probe_load's function on the sensor's noise
      alone, through the probe's filter (`wrench.noise_load`, about the
      current axis, with the active primitive's weights): 0 until
      `set_sensor_noise` gives the noise a tare measured (decisions E27).
      Computed when read (once per probe).

    Per tick: L from the wrench about the axis, then the paper's
    M_theta v' + B_theta v = -L integrated exactly over the tick (L held),
    theta_dot = theta_dot_0 + v, theta += theta_dot dt. B_theta = 10 /
    theta_dot_0 and M_theta = 0.05 B_theta, so a steady load L = 10 stops
    progress whatever the primitive's speed. With past_end_speed > 0 a
    translation whose theta has reached its |theta_end| integrates
    r theta_dot instead, r = past_end_speed / theta_dot_0 (< 1): the same
    admittance, slowed in time, so L = 10 still stops it, and the stall
    rules compare theta_dot before r and the window's advance times r.
    All outputs but probe_floor are discrete state.
    """

    def __init__(self, primitives, load_translation=LoadWeights(), load_screw=LoadWeights(),
                 config=ProgressAdmittanceConfig(), period_s=1e-3, probe_filter_s=0.0,
                 probe_unsigned=False, measured_stall=False, past_end_speed=0.0):
        super().__init__()
        if not primitives:
            raise ValueError("ProgressAdmittance needs at least one primitive")
        self._dt = period_s
        self._speed, self._damping, self._decay, self._weights = [], [], [], []
        for primitive in primitives:
            speed = nominal_speed(primitive)
            damping = config.damping_speed_product / speed
            mass = config.mass_to_damping * damping
            self._speed.append(speed)
            self._damping.append(damping)
            self._decay.append(math.exp(-period_s * damping / mass))
            self._weights.append(load_screw if primitive.kind == "screw" else load_translation)
        self._axial_weights = [_axial(w) for w in self._weights]
        # Per primitive: (|theta_end|, the rate past it), or None (no limit).
        self._past_end = [
            (abs(float(p.theta_end)), past_end_speed / speed)
            if past_end_speed > 0 and p.kind == "translation" and speed > past_end_speed else None
            for p, speed in zip(primitives, self._speed)]
        self._stall_fraction = config.termination_speed_fraction
        self._stall_ticks = max(1, round(config.termination_duration_s / period_s))
        self._probe_alpha = period_s / (probe_filter_s + period_s) if probe_filter_s > 0 else None
        if probe_unsigned and self._probe_alpha is None:
            self._probe_alpha = 1.0   # unfiltered: the filter's state is the last wrench
        self._probe_fn = contact_load if probe_unsigned else scalar_load
        # The window rule: theta at every checkpoint of the last window_stall_s.
        self._checkpoint_ticks = max(1, round(_CHECKPOINT_S / period_s))
        self._window_slots = round(config.window_stall_s / (self._checkpoint_ticks * period_s))
        self._window_advance = [config.window_stall_speed_fraction * speed
                                * self._window_slots * self._checkpoint_ticks * period_s
                                for speed in self._speed]
        self._measured = measured_stall and self._window_slots > 0

        self._wrench = self.DeclareVectorInputPort("wrench_E", 6)
        self._axis = self.DeclareVectorInputPort("axis_E", 6)
        self._index = self.DeclareVectorInputPort("primitive_index", 1)
        self._epoch = self.DeclareVectorInputPort("primitive_epoch", 1)
        self._enable = self.DeclareVectorInputPort("enable", 1)
        self._theta = self.DeclareDiscreteState(1)
        self._theta_dot = self.DeclareDiscreteState(1)
        self._done = self.DeclareDiscreteState(1)
        self._load = self.DeclareDiscreteState(1)
        self._internal = self.DeclareDiscreteState(np.array(_Internal(), float))
        self.DeclareStateOutputPort("theta", self._theta)
        self.DeclareStateOutputPort("theta_dot", self._theta_dot)
        self.DeclareStateOutputPort("done", self._done)
        self.DeclareStateOutputPort("load", self._load)
        if self._probe_alpha is None:
            self.DeclareStateOutputPort("probe_load", self._load)
        else:
            self._wrench_filtered = self.DeclareDiscreteState(6)
            self._probe_load = self.DeclareDiscreteState(1)
            self.DeclareStateOutputPort("probe_load", self._probe_load)
            # Per channel, the std of the noise the filtered wrench carries.
            self._noise = self.DeclareNumericParameter(BasicVector(np.zeros(6)))
            self.DeclareVectorOutputPort(
                "probe_floor", 1, self._calc_probe_floor,
                {self.numeric_parameter_ticket(NumericParameterIndex(self._noise)),
                 self.discrete_state_ticket(self._internal),
                 self.input_port_ticket(self._axis.get_index())})
        if self._window_slots > 0:
            # [enabled ticks since the epoch, theta at checkpoints (ring)
            # (, theta_measured at checkpoints (ring))]
            self._window = self.DeclareDiscreteState(1 + self._window_slots * (1 + self._measured))
        if self._measured:
            self._theta_measured = self.DeclareVectorInputPort("theta_measured", 1)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def set_sensor_noise(self, context, std, lag1, tare_samples):
        """Sets probe_floor's noise from the sensor's, as a tare measures it.

        Per channel, raw std sigma and lag-1 autocorrelation rho (clipped
        to [0, 0.99]) taken as AR(1) noise: through the probe's filter y += a (x - y) its variance
        is sigma^2 a / (2 - a) (1 + b rho) / (1 - b rho), b = 1 - a; the
        tare's mean of n such samples adds sigma^2 (1 + rho) / ((1 - rho) n),
        an offset the trial carries throughout.
        """
        sigma2 = np.asarray(std, float) ** 2
        rho = np.clip(np.asarray(lag1, float), 0.0, 0.99)
        a = self._probe_alpha
        b = 1.0 - a
        filtered = sigma2 * a / (2.0 - a) * (1.0 + b * rho) / (1.0 - b * rho)
        offset = sigma2 * (1.0 + rho) / ((1.0 - rho) * max(int(tare_samples), 1))
        context.get_mutable_numeric_parameter(self._noise).SetFromVector(np.sqrt(filtered + offset))

    def _calc_probe_floor(self, context, output):
        sigma = context.get_numeric_parameter(self._noise).get_value()
        if not sigma.any():
            output.SetAtIndex(0, 0.0)
            return
        i = _Internal.read(context, self._internal).index
        axis = self._axis.Eval(context)
        output.SetAtIndex(0, noise_load(sigma, axis[:3], axis[3:], self._weights[i]))

    def _update(self, context, state):
        internal = _Internal.read(context, self._internal)
        new_epoch = self._epoch.Eval(context)[0]
        if new_epoch != internal.epoch:
            index = min(max(int(self._index.Eval(context)[0]), 0), len(self._speed) - 1)
            _Internal(epoch=int(new_epoch), index=index).write(state, self._internal)
            state.get_mutable_vector(self._theta).SetAtIndex(0, 0.0)
            state.get_mutable_vector(self._theta_dot).SetAtIndex(0, self._speed[index])
            state.get_mutable_vector(self._done).SetAtIndex(0, _OFF)
            state.get_mutable_vector(self._load).SetAtIndex(0, 0.0)
            if self._probe_alpha is not None:
                state.set_value(self._wrench_filtered, self._wrench.Eval(context))
                state.get_mutable_vector(self._probe_load).SetAtIndex(0, 0.0)
            if self._window_slots > 0:
                state.set_value(self._window, np.zeros(1 + self._window_slots * (1 + self._measured)))
            return
        mode = self._enable.Eval(context)[0]
        if internal.epoch < 0 or mode == _FROZEN:
            return
        unload = mode == _UNLOAD
        i = internal.index
        # The loads in Python floats (the same operations as on numpy scalars, faster).
        axis = self._axis.Eval(context).tolist()
        s_E, q_E = axis[:3], axis[3:]
        wrench = self._wrench.Eval(context)
        load = scalar_load(wrench.tolist(), s_E, q_E,
                           self._axial_weights[i] if unload else self._weights[i])
        if self._probe_alpha is not None:
            filtered = context.get_discrete_state(self._wrench_filtered).get_value()
            filtered = filtered + self._probe_alpha * (wrench - filtered)
            state.set_value(self._wrench_filtered, filtered)
            state.get_mutable_vector(self._probe_load).SetAtIndex(0, self._probe_fn(
                filtered.tolist(), s_E, q_E, self._weights[i]))
        # Exact step of v' = -(B v + L) / M with L held over the tick.
        steady = -load / self._damping[i]
        v = steady + (internal.v - steady) * self._decay[i]
        theta_dot = v if unload else self._speed[i] + v
        slow = (abs(theta_dot) if unload else theta_dot) < self._stall_fraction * self._speed[i]
        theta = context.get_discrete_state(self._theta).GetAtIndex(0)
        rate = 1.0
        past_end = self._past_end[i]
        if past_end is not None and not unload and theta >= past_end[0]:
            rate = past_end[1]
            theta_dot *= rate
        theta += theta_dot * self._dt
        stall = internal.stall_ticks + 1 if slow else 0
        _Internal(v, stall, internal.epoch, i).write(state, self._internal)
        state.get_mutable_vector(self._theta).SetAtIndex(0, theta)
        state.get_mutable_vector(self._theta_dot).SetAtIndex(0, theta_dot)
        state.get_mutable_vector(self._load).SetAtIndex(0, load)
        if stall >= self._stall_ticks or not unload and self._window_stalled(
                context, state, i, theta, rate):
            state.get_mutable_vector(self._done).SetAtIndex(0, _ON)

    def _window_stalled(self, context, state, i, theta, rate=1.0):
        """Counts the tick; at a checkpoint, whether theta advanced less than
        the window's bound since the checkpoint one window ago (the epoch's
        start, theta 0, for the first), and stores theta in that slot."""
        if self._window_slots == 0:
            return False
        ticks = context.get_discrete_state(self._window).GetAtIndex(0) + 1
        window = state.get_mutable_vector(self._window)
        window.SetAtIndex(0, ticks)
        checkpoint, rest = divmod(int(ticks), self._checkpoint_ticks)
        if rest:
            return False
        slot = 1 + checkpoint % self._window_slots
        full = checkpoint >= self._window_slots
        stalled = full and theta - window.GetAtIndex(slot) < rate * self._window_advance[i]
        window.SetAtIndex(slot, theta)
        if self._measured:
            measured = self._theta_measured.Eval(context)[0]
            m = slot + self._window_slots
            stalled = stalled or full and measured - window.GetAtIndex(m) < self._window_advance[i]
            window.SetAtIndex(m, measured)
            if checkpoint == 1:   # the reference of the first full window
                window.SetAtIndex(1 + self._window_slots, measured)
        return stalled
