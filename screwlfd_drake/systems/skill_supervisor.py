"""SkillSupervisor: the phase machine of a forward or reverse skill."""

import math
from typing import NamedTuple

from pydrake.common.value import AbstractValue
from pydrake.systems.framework import EventStatus, LeafSystem

from screwlfd_drake.controller.config import RegraspConfig, SupervisorConfig
from screwlfd_drake.systems.modes import (
    TERMINAL_MODES, AdmittanceMode, EarlyStallFallback, EndReason, Flag, PoseSource, ProgressMode,
    SkillMode, SpiralStatus)

_ON = float(Flag.ON)
# Per-tick checks: a set of the members (hashes as ints) and one reusable status.
_TERMINAL = frozenset(TERMINAL_MODES)
_NOTHING = EventStatus.DidNothing()
_FOUND, _EXHAUSTED = float(SpiralStatus.FOUND), float(SpiralStatus.EXHAUSTED)

_SOURCE = {
    SkillMode.START: PoseSource.MEASURED,
    SkillMode.FREE_SPACE: PoseSource.DMP,
    SkillMode.SPIRAL_SEARCH: PoseSource.SPIRAL,
    SkillMode.PRIMITIVE: PoseSource.PRIMITIVE,
    SkillMode.UNLOAD: PoseSource.PRIMITIVE,
    SkillMode.REGRASP_OPEN: PoseSource.PRIMITIVE,
    SkillMode.REGRASP_ROTATE: PoseSource.PRIMITIVE,
    SkillMode.REGRASP_CLOSE: PoseSource.PRIMITIVE,
    SkillMode.RELEASED: PoseSource.PRIMITIVE,
    SkillMode.REVERSE_DMP: PoseSource.DMP,
    SkillMode.DONE: PoseSource.HOLD,
    SkillMode.SAFE_HOLD: PoseSource.HOLD,
    SkillMode.TIMEOUT: PoseSource.HOLD,
}
_HAND_OPEN = (SkillMode.REGRASP_OPEN, SkillMode.REGRASP_ROTATE)
_EPOCH_MODES = (SkillMode.PRIMITIVE, SkillMode.UNLOAD)   # entering one starts an epoch


class Phase(NamedTuple):
    """The supervisor's abstract state (immutable; a transition makes a new one)."""

    mode: SkillMode = SkillMode.START
    epoch: int = 0
    index: int = 0
    entry_time: float = 0.0
    handover: bool = False       # the one tick between a transition and its pose switch
    source: PoseSource = PoseSource.MEASURED
    pending_source: PoseSource = PoseSource.MEASURED
    rewind: float = 0.0
    pending_rewind: float = 0.0
    end_reason: EndReason = EndReason.NONE
    mark: float = math.nan       # when the forward DMP was first seen done
    searched: bool = False       # the spiral search has run
    restart: bool = False        # this handover starts a primitive after another or the spiral
    probing: bool = True         # reverse: release probing is on (see probe_from)

    def __deepcopy__(self, memo):
        # Drake clones abstract state by deepcopy twice a tick; an immutable
        # tuple of numbers can be shared instead (saves ~60 us a tick).
        return self


class SkillSupervisor(LeafSystem):
    """Sequences DMP, contact, alignment and spiral, primitives, regrasp and release.

    @system
    name: SkillSupervisor
    input_ports:
    - contact
    - spiral_status
    - progress_done
    - released
    - abort
    - dmp_done
    - rotation
    - theta_measured
    output_ports:
    - mode
    - pose_source
    - primitive_index
    - primitive_epoch
    - progress_enable
    - probe_enable
    - spiral_enable
    - dmp_enable
    - admittance_mode
    - rewind_angle
    - hand.command
    - end_reason
    @endsystem

    Inputs (1-vectors): `Flag`s contact, progress_done, released, abort,
    dmp_done; spiral_status a `SpiralStatus`; rotation and theta_measured
    from the ScrewPrimitiveGenerator. An input a direction never reads may
    stay unconnected (forward: released; reverse: contact, spiral_status).
    Outputs: `mode` a SkillMode, `pose_source` a PoseSource for the
    PoseSelector, the active primitive's index and epoch (bumped at every
    primitive start: progress restarts, the generator latches its start
    pose), progress_enable a ProgressMode, `Flag` enables for the release prober,
    spiral search and DMP, `admittance_mode` an AdmittanceMode, the regrasp
    rewind angle, `hand.command` (1 close, 0 open) and `end_reason` an
    EndReason (NONE while running).

    Forward: START -> FREE_SPACE (DMP) -> on contact SPIRAL_SEARCH when the
    skill needs alignment, else straight on -> PRIMITIVE k for k = 0..N-1,
    each until progress stalls -> DONE. Reverse: START -> PRIMITIVE k (the
    reversed primitives), each until released or stalled -> RELEASED after
    the last -> REVERSE_DMP -> DONE; with `unload_after_stall`, a primitive
    listed in `unload` (the controller lists the rotations) before the last
    that stalls goes UNLOAD first (a new epoch of the same primitive;
    progress_enable UNLOAD: it backs off its axial load) until progress
    settles or unload_timeout_s, then on to the next. A reversed primitive k
    listed in `probe_from` {k: length} is probed for release only once its
    |theta_measured| has reached that length, its demonstrated motion undone;
    one listed in `bounds` {k: length} ends as released (on to the next, or
    RELEASED) once its |theta_measured| reaches that (decisions E20). With
    regrasp enabled, a primitive whose
    rotation passes trigger_rotation_rad goes REGRASP_OPEN -> REGRASP_ROTATE
    (rewinds rotate_back_rad about the axis) -> REGRASP_CLOSE -> the same
    primitive again from the new pose. From any mode: SAFE_HOLD on abort,
    TIMEOUT after timeout_s; both hold the last pose (admittance FROZEN).
    Without `free_space` (no DMP) the forward skill starts at PRIMITIVE 0
    and the reverse one is DONE once released.

    Early stall (ours; `early_stall_theta` None disables it): a first
    forward primitive that stalls with theta_measured below
    early_stall_theta, before any search, falls back by
    `early_stall_fallback` (an EarlyStallFallback, chosen from its evidence
    by controller/evidence.py): SPIRAL, to SPIRAL_SEARCH once, then
    PRIMITIVE 0 again; NEXT, on as any stall; APPROACH, to PRIMITIVE n (one
    past the last: the generator's extra translation along the tool's
    axis), then PRIMITIVE 1, or DONE (COMPLETED) when n is 1.

    Handover: every transition spends one tick in which the new epoch and
    enables are visible while pose_source and rewind_angle still hold, so a
    system that latches a start pose reads the pose still commanded. Into a
    different primitive, or from the spiral into a primitive, the start is
    the measured pose instead and admittance_mode is RESET on that tick.
    Reasons: docs/decisions.md E6, E9.
    """

    def __init__(self, direction, n_primitives, needs_alignment=False, regrasp=RegraspConfig(),
                 config=SupervisorConfig(), period_s=1e-3, free_space=True, early_stall_theta=None,
                 early_stall_fallback=EarlyStallFallback.SPIRAL, unload=(), probe_from=None,
                 bounds=None):
        super().__init__()
        if direction not in ("forward", "reverse"):
            raise ValueError(f"direction must be 'forward' or 'reverse', not {direction!r}")
        if n_primitives < 1:
            raise ValueError("a skill needs at least one primitive")
        self._forward = direction == "forward"
        self._has_dmp = bool(free_space)
        self._n = int(n_primitives)
        self._align = bool(needs_alignment)
        self._early_stall = None if early_stall_theta is None else float(early_stall_theta)
        self._fallback = EarlyStallFallback(early_stall_fallback)
        self._unload = frozenset(int(i) for i in unload) if config.unload_after_stall else frozenset()
        self._probe_from = {} if self._forward or not probe_from else {
            int(k): float(v) for k, v in dict(probe_from).items()}
        self._bounds = {} if self._forward or not bounds else {
            int(k): float(v) for k, v in dict(bounds).items()}
        self._regrasp = regrasp
        self._config = config
        self._inputs = {name: self.DeclareVectorInputPort(name, 1) for name in (
            "contact", "spiral_status", "progress_done", "released", "abort", "dmp_done", "rotation",
            "theta_measured")}
        self._phase = self.DeclareAbstractState(AbstractValue.Make(Phase()))
        self._fields = {
            "mode": lambda ph: ph.mode,
            "pose_source": lambda ph: ph.source,
            "primitive_index": lambda ph: ph.index,
            "primitive_epoch": lambda ph: ph.epoch,
            "progress_enable": lambda ph: (
                ProgressMode.DRIVE if ph.mode == SkillMode.PRIMITIVE
                else ProgressMode.UNLOAD if ph.mode == SkillMode.UNLOAD else ProgressMode.FROZEN),
            "probe_enable": lambda ph: (ph.mode == SkillMode.PRIMITIVE and not self._forward
                                        and ph.probing),
            "spiral_enable": lambda ph: ph.mode == SkillMode.SPIRAL_SEARCH,
            "dmp_enable": lambda ph: ph.mode in (SkillMode.FREE_SPACE, SkillMode.REVERSE_DMP),
            "admittance_mode": lambda ph: (
                AdmittanceMode.FROZEN if ph.mode in (SkillMode.SAFE_HOLD, SkillMode.TIMEOUT)
                else AdmittanceMode.RESET if ph.handover and ph.restart else AdmittanceMode.ACTIVE),
            "rewind_angle": lambda ph: ph.rewind,
            "hand.command": lambda ph: 0.0 if ph.mode in _HAND_OPEN else 1.0,
            "end_reason": lambda ph: ph.end_reason,
        }
        # Each output mirrors its field in a one-element discrete state, written
        # only when the Phase changes: state output ports cost no Python call
        # when the other systems read them every tick.
        initial = Phase()
        self._mirrors = []
        for name, field in self._fields.items():
            index = self.DeclareDiscreteState([float(field(initial))])
            self._mirrors.append((index, field))
            self.DeclareStateOutputPort(name, index)
        self.DeclarePeriodicUnrestrictedUpdateEvent(period_s, 0.0, self._update)

    def _value(self, context, name):
        return self._inputs[name].Eval(context)[0]

    def _on(self, context, name):
        return self._inputs[name].Eval(context)[0] == _ON

    def _update(self, context, state):
        # A tick that keeps the Phase says so, so that the Simulator need not
        # copy the state back. In a trial it copies anyway (the plant's own
        # unrestricted update has them all applied); the controller alone gains.
        ph = context.get_abstract_state(self._phase).get_value()
        if ph.handover:
            new = ph._replace(handover=False, source=ph.pending_source, rewind=ph.pending_rewind)
            if ph.mode not in _TERMINAL and self._on(context, "abort"):
                new = self._enter(ph, context.get_time(), SkillMode.SAFE_HOLD, EndReason.WRENCH_LIMIT)
        elif ph.mode in _TERMINAL:
            return _NOTHING
        else:
            new = self._next(ph, context, context.get_time())
            if new is None:
                return _NOTHING
        state.get_mutable_abstract_state(self._phase).set_value(new)
        for index, field in self._mirrors:
            state.get_mutable_discrete_state(index).SetAtIndex(0, float(field(new)))

    def _enter(self, ph, t, mode, reason=EndReason.NONE, index=None):
        """The handover Phase into `mode`; entering PRIMITIVE or UNLOAD starts a new epoch."""
        primitive = mode in _EPOCH_MODES
        keeps_rewind = mode in TERMINAL_MODES or mode == SkillMode.REGRASP_CLOSE
        index = ph.index if index is None else index
        return Phase(mode=mode, epoch=ph.epoch + primitive, index=index,
                     entry_time=t, handover=True, source=ph.source, pending_source=_SOURCE[mode],
                     rewind=ph.rewind, pending_rewind=ph.rewind if keeps_rewind else 0.0,
                     end_reason=reason, searched=ph.searched or mode == SkillMode.SPIRAL_SEARCH,
                     restart=primitive and (ph.mode == SkillMode.SPIRAL_SEARCH
                                            or ph.mode in _EPOCH_MODES and index != ph.index),
                     probing=not (mode == SkillMode.PRIMITIVE and index in self._probe_from))

    def _next(self, ph, context, t):
        """The next Phase, or None to stay."""
        if self._on(context, "abort"):
            return self._enter(ph, t, SkillMode.SAFE_HOLD, EndReason.WRENCH_LIMIT)
        if t >= self._config.timeout_s:
            return self._enter(ph, t, SkillMode.TIMEOUT, EndReason.TIMEOUT)
        mode, elapsed = ph.mode, t - ph.entry_time
        if mode == SkillMode.START:
            if self._forward and self._has_dmp:
                return self._enter(ph, t, SkillMode.FREE_SPACE)
            return self._enter(ph, t, SkillMode.PRIMITIVE, index=0)
        if mode == SkillMode.FREE_SPACE:
            return self._free_space(ph, context, t)
        if mode == SkillMode.SPIRAL_SEARCH:
            status = self._value(context, "spiral_status")
            if status == _FOUND:
                return self._enter(ph, t, SkillMode.PRIMITIVE, index=0)
            if status == _EXHAUSTED:
                return self._enter(ph, t, SkillMode.DONE, EndReason.SEARCH_FAILED)
            return None
        if mode == SkillMode.PRIMITIVE:
            return self._primitive(ph, context, t)
        if mode == SkillMode.UNLOAD:
            if self._on(context, "progress_done") or elapsed >= self._config.unload_timeout_s:
                return self._enter(ph, t, SkillMode.PRIMITIVE, index=ph.index + 1)
            return None
        rg = self._regrasp
        if mode == SkillMode.REGRASP_OPEN and elapsed >= rg.open_duration_s:
            return self._enter(ph, t, SkillMode.REGRASP_ROTATE)
        if mode == SkillMode.REGRASP_ROTATE:
            phi = min(rg.rotate_speed_rad_s * elapsed, rg.rotate_back_rad)
            if phi >= rg.rotate_back_rad:
                return self._enter(ph._replace(rewind=phi), t, SkillMode.REGRASP_CLOSE)
            return ph._replace(rewind=phi)
        if mode == SkillMode.REGRASP_CLOSE and elapsed >= rg.close_duration_s:
            return self._enter(ph, t, SkillMode.PRIMITIVE)
        if mode == SkillMode.RELEASED:
            if not self._has_dmp:
                return self._enter(ph, t, SkillMode.DONE, EndReason.COMPLETED)
            return self._enter(ph, t, SkillMode.REVERSE_DMP)
        if mode == SkillMode.REVERSE_DMP and self._on(context, "dmp_done"):
            return self._enter(ph, t, SkillMode.DONE, EndReason.COMPLETED)
        return None

    def _free_space(self, ph, context, t):
        if self._on(context, "contact"):
            if self._align:
                return self._enter(ph, t, SkillMode.SPIRAL_SEARCH)
            return self._enter(ph, t, SkillMode.PRIMITIVE, index=0)
        if self._on(context, "dmp_done"):
            if math.isnan(ph.mark):
                return ph._replace(mark=t)
            if t - ph.mark >= self._config.no_contact_grace_s:
                return self._enter(ph, t, SkillMode.DONE, EndReason.NO_CONTACT)
        return None

    def _primitive(self, ph, context, t):
        rg = self._regrasp
        if rg.enabled and abs(self._value(context, "rotation")) >= rg.trigger_rotation_rad:
            return self._enter(ph, t, SkillMode.REGRASP_OPEN)
        last = ph.index == self._n - 1
        stalled = self._on(context, "progress_done")
        if not ph.probing and ph.index in self._probe_from and (
                abs(self._value(context, "theta_measured")) >= self._probe_from[ph.index]):
            return ph._replace(probing=True)
        bound = self._bounds.get(ph.index)
        if not self._forward and (self._on(context, "released") or bound is not None and abs(
                self._value(context, "theta_measured")) >= bound):
            if last:
                return self._enter(ph, t, SkillMode.RELEASED)
            return self._enter(ph, t, SkillMode.PRIMITIVE, index=ph.index + 1)
        if stalled:
            if ph.index == self._n:  # the APPROACH fallback stalled: on as after the first
                if self._n > 1:
                    return self._enter(ph, t, SkillMode.PRIMITIVE, index=1)
                return self._enter(ph, t, SkillMode.DONE, EndReason.COMPLETED)
            if self._blocked_early(ph, context):
                if self._fallback == EarlyStallFallback.SPIRAL:
                    return self._enter(ph, t, SkillMode.SPIRAL_SEARCH)
                if self._fallback == EarlyStallFallback.APPROACH:
                    return self._enter(ph, t, SkillMode.PRIMITIVE, index=self._n)
            if not last:
                if not self._forward and ph.index in self._unload:
                    return self._enter(ph, t, SkillMode.UNLOAD)
                return self._enter(ph, t, SkillMode.PRIMITIVE, index=ph.index + 1)
            reason = EndReason.COMPLETED if self._forward else EndReason.STALLED
            return self._enter(ph, t, SkillMode.DONE, reason)
        return None

    def _blocked_early(self, ph, context):
        return (self._forward and self._early_stall is not None and ph.index == 0
                and not ph.searched and self._value(context, "theta_measured") < self._early_stall)
