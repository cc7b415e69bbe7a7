"""DmpBaselineSupervisor: the phase machine of the DMP-only baselines."""

from pydrake.systems.framework import BasicVector, LeafSystem

from screwlfd_drake.systems.modes import AdmittanceMode, EndReason, SkillMode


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

    - dmp_done, abort: 1-vectors from DmpSource and WrenchSafety.
    - mode: a SkillMode code: FREE_SPACE while the DMP runs (the baselines
      know no contact phase), then DONE, SAFE_HOLD or TIMEOUT.
    - end_reason: an EndReason code, 0 while running.
    - dmp_enable: 1 while the DMP runs; 0 freezes it where it is (a hold).
    - admittance_mode: ACTIVE with admittance (DMP + admittance), RESET
      without (DMP only: the command is the DMP's pose); FROZEN in a hold.

    The state is [mode, end_reason], advanced every tick.
    """

    def __init__(self, with_admittance, timeout_s, period_s=1e-3):
        super().__init__()
        self._active = float(AdmittanceMode.ACTIVE if with_admittance else AdmittanceMode.RESET)
        self._timeout = float(timeout_s)
        self._dmp_done = self.DeclareVectorInputPort("dmp_done", 1)
        self._abort = self.DeclareVectorInputPort("abort", 1)
        state = self.DeclareDiscreteState([float(SkillMode.FREE_SPACE), float(EndReason.NONE)])
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)
        self.DeclareVectorOutputPort("mode", 1, lambda c, o: o.SetAtIndex(
            0, c.get_discrete_state(state).GetAtIndex(0)), {self.discrete_state_ticket(state)})
        self.DeclareVectorOutputPort("end_reason", 1, lambda c, o: o.SetAtIndex(
            0, c.get_discrete_state(state).GetAtIndex(1)), {self.discrete_state_ticket(state)})
        self.DeclareVectorOutputPort("dmp_enable", 1, self._calc_enable,
                                     {self.discrete_state_ticket(state)})
        self.DeclareVectorOutputPort("admittance_mode", 1, self._calc_admittance,
                                     {self.discrete_state_ticket(state)})
        self._state = state

    def _running(self, context):
        return context.get_discrete_state(self._state).GetAtIndex(0) == SkillMode.FREE_SPACE

    def _update(self, context, discrete_state):
        if not self._running(context):
            return
        if self._abort.Eval(context)[0] > 0.5:
            new = (SkillMode.SAFE_HOLD, EndReason.WRENCH_LIMIT)
        elif self._dmp_done.Eval(context)[0] > 0.5:
            new = (SkillMode.DONE, EndReason.COMPLETED)
        elif context.get_time() >= self._timeout:
            new = (SkillMode.TIMEOUT, EndReason.TIMEOUT)
        else:
            return
        discrete_state.get_mutable_vector(self._state).SetFromVector([float(new[0]), float(new[1])])

    def _calc_enable(self, context, output: BasicVector):
        output.SetAtIndex(0, 1.0 if self._running(context) else 0.0)

    def _calc_admittance(self, context, output: BasicVector):
        mode = context.get_discrete_state(self._state).GetAtIndex(0)
        if mode == SkillMode.FREE_SPACE or mode == SkillMode.DONE:
            output.SetAtIndex(0, self._active)
        else:
            output.SetAtIndex(0, float(AdmittanceMode.FROZEN))
