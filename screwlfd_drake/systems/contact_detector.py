"""ContactDetector: a debounced, hysteretic threshold on the contact force."""

import math

from pydrake.systems.framework import LeafSystem

from screwlfd_drake.controller.config import ContactDetectionConfig
from screwlfd_drake.systems.modes import Flag
from screwlfd_drake.wrench import force_norm

_ON, _OFF = float(Flag.ON), float(Flag.OFF)


class ContactDetector(LeafSystem):
    """Reports contact once |F| has stayed at or above the threshold long enough.

    @system
    name: ContactDetector
    input_ports:
    - wrench_E
    output_ports:
    - contact
    - onset_time
    @endsystem

    - wrench_E: 6-vector [tx, ty, tz, fx, fy, fz], the wrench the environment
      applies to the tool, in the EE frame E about E's origin.
    - contact: a `Flag`, ON while in contact.
    - onset_time: 1-vector, the time of the first sample of the latest
      contact (the start of the debounce window), NaN before any contact.

    Contact starts when |F| >= force_threshold_N on `debounce_s` worth of
    consecutive ticks, and ends when |F| < release_fraction * threshold on
    as many consecutive ticks. Both outputs are discrete state (no feedthrough).
    """

    def __init__(self, config=ContactDetectionConfig(), period_s=1e-3):
        super().__init__()
        self._on = config.force_threshold_N
        self._off = config.release_fraction * config.force_threshold_N
        self._ticks = max(1, round(config.debounce_s / period_s))
        self._period = period_s
        self._wrench = self.DeclareVectorInputPort("wrench_E", 6)
        self._contact = self.DeclareDiscreteState(1)
        self._onset = self.DeclareDiscreteState([math.nan])
        self._count = self.DeclareDiscreteState(1)  # consecutive ticks toward a switch
        self.DeclareStateOutputPort("contact", self._contact)
        self.DeclareStateOutputPort("onset_time", self._onset)
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def _update(self, context, state):
        f = force_norm(self._wrench.Eval(context))
        in_contact = context.get_discrete_state(self._contact).GetAtIndex(0) == _ON
        count = context.get_discrete_state(self._count).GetAtIndex(0)
        toward_switch = f < self._off if in_contact else f >= self._on
        count = count + 1 if toward_switch else 0
        if count >= self._ticks:
            if not in_contact:
                onset = context.get_time() - (self._ticks - 1) * self._period
                state.get_mutable_vector(self._onset).SetAtIndex(0, onset)
            state.get_mutable_vector(self._contact).SetAtIndex(0, _OFF if in_contact else _ON)
            count = 0
        state.get_mutable_vector(self._count).SetAtIndex(0, count)
