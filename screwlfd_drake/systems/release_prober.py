"""ReleaseProber: periodic circular dither and a median-load test for contact release."""

import math
from typing import NamedTuple

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from screwlfd_drake.controller.config import ReleaseProbingConfig
from screwlfd_drake.systems.modes import Flag

_ON = float(Flag.ON)


def orthonormal_pair(s):
    """Two unit vectors that complete the unit vector s to a right-handed basis."""
    s = np.asarray(s, float)
    helper = np.eye(3)[np.argmin(np.abs(s))]
    u = np.cross(helper, s)
    u /= np.linalg.norm(u)
    return u, np.cross(s, u)


class _Schedule(NamedTuple):
    """Where the probing schedule is; one discrete-state vector in this field order."""

    epoch: int = -1           # the latched primitive_epoch; -1 before the first
    ticks: int = 0            # enabled ticks since the epoch started

    @classmethod
    def read(cls, context, index):
        epoch, ticks = context.get_discrete_state(index).get_value().tolist()
        return cls(int(epoch), int(ticks))

    def write(self, state, index):
        state.set_value(index, np.array(self, float))


class _Basis(NamedTuple):
    """The running probe's circle plane: unit u, w orthogonal to the axis (one 6-vector)."""

    u: np.ndarray
    w: np.ndarray

    @classmethod
    def read(cls, context, index):
        v = context.get_discrete_state(index).get_value()
        return cls(v[:3], v[3:])

    def write(self, state, index):
        state.set_value(index, np.concatenate([self.u, self.w]))


class ReleaseProber(LeafSystem):
    """Dithers the pose in a small circle around the axis and tests whether the load is gone.

    @system
    name: ReleaseProber
    input_ports:
    - load
    - axis_E
    - X_WE_nominal
    - primitive_epoch
    - enable
    - load_floor (optional)
    output_ports:
    - X_WE_desired
    - offset_E
    - released
    - median_load
    @endsystem

    - load: the scalar load L (in the controller ProgressAdmittance's
      `probe_load`: L of the low-passed wrench about the active primitive's
      axis, decisions E14).
    - axis_E: 6-vector [s_E, q_E]; the dither is orthogonal to s_E.
    - X_WE_nominal: RigidTransform, the pose to dither about.
    - primitive_epoch: each change restarts the schedule and clears released.
    - enable: a `Flag`; OFF passes the nominal pose through untouched.
    - load_floor: what the sensor's noise alone adds to |L| (the controller
      ProgressAdmittance's `probe_floor`, decisions E27), read at each probe's
      start; unconnected: 0.
    - X_WE_desired: X_WE_nominal moved by offset_E in its own frame (direct
      feedthrough of the nominal pose).
    - offset_E: 3-vector, the current dither offset in the EE frame.
    - released: a `Flag`, ON once a probe found median |L| < load_threshold +
      load_floor (latched until the next epoch).
    - median_load: median |L| of the last finished probe (NaN before one).

    Schedule (ticks since the epoch started): the last window_s of every
    period_s is a probe. During a probe the offset runs round a circle of
    radius radius_m that starts and ends at zero offset, in the plane
    orthogonal to the axis, a whole number of turns (frequency_hz x window_s,
    at least one); |L| is sampled every tick and its median decides.
    """

    def __init__(self, config=ReleaseProbingConfig(), period_s=1e-3):
        super().__init__()
        self._period_ticks = max(2, round(config.period_s / period_s))
        self._window_ticks = min(max(1, round(config.window_s / period_s)), self._period_ticks)
        self._turns = max(1, round(config.frequency_hz * config.window_s))
        self._radius = config.radius_m
        self._threshold = config.load_threshold
        self._load = self.DeclareVectorInputPort("load", 1)
        self._axis = self.DeclareVectorInputPort("axis_E", 6)
        self._nominal = self.DeclareAbstractInputPort("X_WE_nominal", AbstractValue.Make(RigidTransform()))
        self._epoch = self.DeclareVectorInputPort("primitive_epoch", 1)
        self._enable = self.DeclareVectorInputPort("enable", 1)
        self._floor_in = self.DeclareVectorInputPort("load_floor", 1)
        self._schedule = self.DeclareDiscreteState(np.array(_Schedule(), float))
        self._basis = self.DeclareDiscreteState(6)
        self._samples = self.DeclareDiscreteState(self._window_ticks)
        self._offset = self.DeclareDiscreteState(3)
        self._released = self.DeclareDiscreteState(1)
        self._median = self.DeclareDiscreteState([math.nan])
        self._floor = self.DeclareDiscreteState(1)   # the running probe's load_floor
        self.DeclareAbstractOutputPort(
            "X_WE_desired", lambda: AbstractValue.Make(RigidTransform()), self._calc_pose,
            {self.discrete_state_ticket(self._offset), self.input_port_ticket(self._nominal.get_index())})
        self.DeclareStateOutputPort("offset_E", self._offset)
        self.DeclareStateOutputPort("released", self._released)
        self.DeclareStateOutputPort("median_load", self._median)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def _update(self, context, state):
        schedule = _Schedule.read(context, self._schedule)
        new_epoch = self._epoch.Eval(context)[0]
        if new_epoch != schedule.epoch:
            _Schedule(epoch=int(new_epoch)).write(state, self._schedule)
            state.get_mutable_vector(self._offset).SetZero()
            state.get_mutable_vector(self._released).SetAtIndex(0, 0.0)
            state.get_mutable_vector(self._median).SetAtIndex(0, math.nan)
            return
        enabled = self._enable.Eval(context)[0] == _ON
        released = context.get_discrete_state(self._released).GetAtIndex(0) == _ON
        if not enabled or released:
            # any() of a list: ndarray.any costs ten times more on 3 entries.
            if any(context.get_discrete_state(self._offset).get_value().tolist()):
                state.get_mutable_vector(self._offset).SetZero()
            return
        ticks = schedule.ticks + 1
        _Schedule(schedule.epoch, ticks).write(state, self._schedule)
        # j: the tick within the probe window at the end of each period (< 0: between probes).
        j = (ticks - 1) % self._period_ticks - (self._period_ticks - self._window_ticks)
        if j < 0:
            return
        if j == 0:
            basis = _Basis(*orthonormal_pair(self._axis.Eval(context)[:3]))
            basis.write(state, self._basis)
            if self._floor_in.HasValue(context):
                state.get_mutable_vector(self._floor).SetAtIndex(0, self._floor_in.Eval(context)[0])
        else:
            basis = _Basis.read(context, self._basis)
        state.get_mutable_vector(self._samples).SetAtIndex(j, abs(self._load.Eval(context)[0]))
        if j == self._window_ticks - 1:
            samples = np.array(context.get_discrete_state(self._samples).get_value())
            samples[j] = abs(self._load.Eval(context)[0])
            median = float(np.median(samples))
            state.get_mutable_vector(self._median).SetAtIndex(0, median)
            state.get_mutable_vector(self._offset).SetZero()
            if median < self._threshold + context.get_discrete_state(self._floor).GetAtIndex(0):
                state.get_mutable_vector(self._released).SetAtIndex(0, _ON)
            return
        phi = 2.0 * math.pi * self._turns * (j + 1) / self._window_ticks
        state.set_value(self._offset,
            self._radius * ((math.cos(phi) - 1.0) * basis.u + math.sin(phi) * basis.w))

    def _calc_pose(self, context, output):
        X = self._nominal.Eval(context)
        offset = context.get_discrete_state(self._offset).get_value()
        if not any(offset.tolist()):
            output.set_value(X)
            return
        output.set_value(RigidTransform(X.rotation(), X.translation() + X.rotation().matrix() @ offset))
