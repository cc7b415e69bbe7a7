"""DmpBaselineSupervisor: the phase machine of the DMP-only baselines."""

from typing import NamedTuple

from pydrake.systems.framework import BasicVector, LeafSystem

from screwlfd_drake.systems.modes import AdmittanceMode, EndReason, Flag, SkillMode

_ON = float(Flag.ON)


class _Outcome(NamedTuple):
    """The supervisor's state; one discrete-state vector in this field order."""

    mode: SkillMode = SkillMode.FREE_SPACE
    end_reason: EndReason = EndReason.NONE

    @classmethod
    def read(cls, context, index):
        mode, end_reason = context.get_discrete_state(index).get_value()
        return cls(SkillMode(int(mode)), EndReason(int(end_reason)))

    def vector(self):
        return [float(self.mode), float(self.end_reason)]


class DmpBaselineSupervisor(LeafSystem):
    """Runs one DMP over the whole demonstration, then holds; aborts to a safe hold.

    @system
    name: DmpBaselineSupervisor
    input_ports:
    - dmp_done
    - abort
    output_ports:
    - mode
    - end_reason
    - dmp_enable
    - admittance_mode
    @endsystem

    - dmp_done, abort: `Flag`s from DmpSource and WrenchSafety.
    - mode: a SkillMode: FREE_SPACE while the DMP runs (the baselines know
      no contact phase), then DONE, SAFE_HOLD or TIMEOUT.
    - end_reason: an EndReason, NONE while running.
    - dmp_enable: a `Flag`, ON while the DMP runs; OFF freezes it where it
      is (a hold).
    - admittance_mode: ACTIVE with admittance (DMP + admittance), RESET
      without (DMP only: the command is the DMP's pose); FROZEN in a hold.

    While FREE_SPACE, each tick: abort -> SAFE_HOLD (WRENCH_LIMIT), else
    dmp_done -> DONE (COMPLETED), else t >= timeout_s -> TIMEOUT.
    """

    def __init__(self, with_admittance, timeout_s, period_s=1e-3):
        super().__init__()
        self._active = float(AdmittanceMode.ACTIVE if with_admittance else AdmittanceMode.RESET)
        self._timeout = float(timeout_s)
        self._dmp_done = self.DeclareVectorInputPort("dmp_done", 1)
        self._abort = self.DeclareVectorInputPort("abort", 1)
        state = self.DeclareDiscreteState(_Outcome().vector())
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)
        ticket = {self.discrete_state_ticket(state)}
        self.DeclareVectorOutputPort("mode", 1, lambda c, o: o.SetAtIndex(
            0, float(_Outcome.read(c, state).mode)), ticket)
        self.DeclareVectorOutputPort("end_reason", 1, lambda c, o: o.SetAtIndex(
            0, float(_Outcome.read(c, state).end_reason)), ticket)
        self.DeclareVectorOutputPort("dmp_enable", 1, self._calc_enable, ticket)
        self.DeclareVectorOutputPort("admittance_mode", 1, self._calc_admittance, ticket)
        self._state = state

    def _update(self, context, discrete_state):
        if _Outcome.read(context, self._state).mode != SkillMode.FREE_SPACE:
            return
        if self._abort.Eval(context)[0] == _ON:
            new = _Outcome(SkillMode.SAFE_HOLD, EndReason.WRENCH_LIMIT)
        elif self._dmp_done.Eval(context)[0] == _ON:
            new = _Outcome(SkillMode.DONE, EndReason.COMPLETED)
        elif context.get_time() >= self._timeout:
            new = _Outcome(SkillMode.TIMEOUT, EndReason.TIMEOUT)
        else:
            return
        discrete_state.get_mutable_vector(self._state).SetFromVector(new.vector())

    def _calc_enable(self, context, output: BasicVector):
        running = _Outcome.read(context, self._state).mode == SkillMode.FREE_SPACE
        output.SetAtIndex(0, float(Flag.ON if running else Flag.OFF))

    def _calc_admittance(self, context, output: BasicVector):
        mode = _Outcome.read(context, self._state).mode
        if mode in (SkillMode.FREE_SPACE, SkillMode.DONE):
            output.SetAtIndex(0, self._active)
        else:
            output.SetAtIndex(0, float(AdmittanceMode.FROZEN))
