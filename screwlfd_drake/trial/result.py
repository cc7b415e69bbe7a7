"""What a trial returns, and how it is judged.

The log (sampled every `log_period_s`): t, p_WE, rpy_WE, wrench_E (Drake
order [tx, ty, tz, fx, fy, fz], in E), theta of the active primitive, mode
and primitive_index of the supervisor.

Judgement in simulation, on the plant state at the end:
  forward  the task's forward check and the skill COMPLETED;
  reverse  the task's reverse check, the skill COMPLETED, the wrench within
           the task's limits, and, for ours and the twist baseline, the
           object clear of the fixture when the contact primitives handed
           over (the paper counts an extraction only if the primitives did
           it, not the reverse DMP after them).
On hardware there is no plant: success is the skill COMPLETED.
"""

from dataclasses import dataclass, field
from typing import Dict, List

import numpy as np

from screwlfd_drake.systems.modes import EndReason, SkillMode
from screwlfd_drake.display.units import progress_text


@dataclass
class TrialResult:
    success: bool
    # Why the trial ended: done, wrench_limit, timeout, ...
    reason: str
    duration_s: float
    peak_force_N: float
    peak_torque_Nm: float
    # Hardware, reason stale_input: the watchdog's fault (channel, kind, age).
    fault: str = ""
    # Largest progress reached per primitive (index -> theta) and the
    # demonstrated theta_end of each, to show extrapolation past the demo.
    theta_reached: List[float] = field(default_factory=list)
    theta_demonstrated: List[float] = field(default_factory=list)
    wall_time_s: float = 0.0
    log: Dict[str, np.ndarray] = field(default_factory=dict)
    # Names of the supervisor modes, indexed by the integers in log["mode"].
    mode_names: List[str] = field(default_factory=list)
    # Per primitive 'translation' (theta in m) or 'screw' (rad), and the
    # WrenchLimits the controller ran under (force_limit_N, ...), for plots.
    primitive_kinds: List[str] = field(default_factory=list)
    wrench_limits: Dict[str, float] = field(default_factory=dict)
    # Simulated: per close of the hand that took hold in the trial, its
    # (mm, deg) from the grasp pose it matched (station/grasp.py).
    close_offsets: List[tuple] = field(default_factory=list)

    def summary(self):
        kinds = self.primitive_kinds or [""] * len(self.theta_reached)
        past = [f"{progress_text(k, r)} / {progress_text(k, d)}"
                for k, r, d in zip(kinds, self.theta_reached, self.theta_demonstrated)]
        return (f"success={self.success} reason={self.reason} duration={self.duration_s:.2f} s "
                f"peak |F|={self.peak_force_N:.1f} N peak |tau|={self.peak_torque_Nm:.2f} Nm "
                f"progress reached / demonstrated=[{', '.join(past)}] "
                f"(simulated in {self.wall_time_s:.1f} s)")

    def save_log(self, path):
        """The log as .npz (keys as in `log`, plus mode_names)."""
        np.savez_compressed(path, mode_names=np.array(self.mode_names), **self.log)


def collect_log(loggers, context):
    """The trial's time series from its loggers."""
    logs = {name: logger.FindLog(context) for name, logger in loggers.items()}
    t = logs["pose"].sample_times()
    n = min(log.data().shape[1] for log in logs.values())
    data = {name: log.data()[:, :n] for name, log in logs.items()}
    return {"t": t[:n], "p_WE": data["pose"][:3].T, "rpy_WE": data["pose"][3:].T,
            "wrench_E": data["wrench_E"].T, "theta": data["theta"][0],
            "mode": data["mode"][0].astype(int), "primitive_index": data["primitive_index"][0]}


def progress_reached(log, k):
    """How far primitive k went: its largest |theta|, summed over the grasps
    when regrasps split it (theta restarts at each regrasp)."""
    in_k = (log["mode"] == SkillMode.PRIMITIVE) & (log["primitive_index"] == k)
    if not in_k.any():
        return 0.0
    starts = np.flatnonzero(in_k & ~np.concatenate([[False], in_k[:-1]]))
    ends = np.flatnonzero(in_k & ~np.concatenate([in_k[1:], [False]])) + 1
    return float(sum(np.max(np.abs(log["theta"][a:b])) for a, b in zip(starts, ends)))


def trial_result(e, skill, log, reason, success, duration_s, wall, state_ok=True):
    """A TrialResult from a trial's log and outcome."""
    primitives = skill.primitives if e.direction == "forward" else skill.reverse_primitives()
    wrench = log["wrench_E"]
    n = len(log["t"])
    return TrialResult(
        success=bool(success),
        reason=reason.name.lower() if state_ok or reason != EndReason.COMPLETED
        else "completed_but_task_not_done",
        duration_s=float(duration_s),
        peak_force_N=float(np.max(np.linalg.norm(wrench[:, 3:], axis=1))) if n else 0.0,
        peak_torque_Nm=float(np.max(np.linalg.norm(wrench[:, :3], axis=1))) if n else 0.0,
        theta_reached=[progress_reached(log, k) for k in range(len(primitives))],
        theta_demonstrated=[float(abs(p.theta_end)) for p in primitives],
        wall_time_s=wall, log=log, mode_names=[m.name for m in SkillMode],
        primitive_kinds=[p.kind for p in primitives],
        wrench_limits={k: float(getattr(e.controller.limits, k))
                       for k in ("force_limit_N", "torque_limit_Nm", "tz_limit_Nm")})


def _end_reason(td, context):
    port = td.controller.GetOutputPort("end_reason")
    return EndReason(int(port.Eval(td.controller.GetMyContextFromRoot(context))[0]))


class ReleaseJudge:
    """Takes the task's clear_of_fixture check once, when the reverse skill's
    contact primitives hand over (released, reverse DMP or done)."""

    # As floats, the mode port's values: on_step runs every step.
    _AFTER_CONTACT = frozenset(float(m) for m in (SkillMode.RELEASED, SkillMode.REVERSE_DMP,
                                                  SkillMode.DONE))

    def __init__(self, td):
        e = td.experiment
        self.active = e.direction == "reverse" and e.method in ("ours", "dmp_twist_admittance")
        self._td = td
        self._mode_port = td.controller.GetOutputPort("mode")
        self._controller = td.controller
        self.clear = None    # not judged yet
        self.t = None

    def on_step(self, root_context):
        if not self.active or self.clear is not None:
            return
        mode = self._mode_port.Eval(self._controller.GetMyContextFromRoot(root_context))[0]
        if mode in self._AFTER_CONTACT:
            sim = self._td.station.sim
            self.clear = sim.task.clear_of_fixture(sim.plant, sim.plant_context(root_context))
            self.t = root_context.get_time()

    @property
    def released_clear(self):
        """None if not judged at release; else whether the object was clear."""
        return bool(self.clear) if self.active else None


def judge_simulated(td, skill, context, wall, released_clear=None):
    """The TrialResult of a simulated trial, judged on the plant state."""
    e, sim = td.experiment, td.station.sim
    log = collect_log(td.loggers, context)
    reason = _end_reason(td, context)
    plant_context = sim.plant_context(context)
    if e.direction == "forward":
        state_ok = sim.task.forward_success(sim.plant, plant_context)
        success = state_ok and reason == EndReason.COMPLETED
    else:
        state_ok = (sim.task.reverse_success(sim.plant, plant_context)
                    and released_clear is not False)
        success = (state_ok and reason == EndReason.COMPLETED
                   and sim.task.within_wrench_limits(log["wrench_E"]))
    result = trial_result(e, skill, log, reason, success, context.get_time(), wall, state_ok)
    result.close_offsets = list(sim.grasp.close_offsets)
    return result


def judge_hardware(td, skill, context, wall):
    """The TrialResult of a hardware trial: the controller's own verdict, or
    `stale_input` (failed, the channel in `fault`) if the station's watchdog
    faulted, whatever the controller said."""
    reason = _end_reason(td, context)
    log = collect_log(td.loggers, context)
    result = trial_result(td.experiment, skill, log, reason, reason == EndReason.COMPLETED,
                          context.get_time(), wall)
    fault = td.station.fault(context)
    if fault is not None:
        result.success, result.reason, result.fault = False, "stale_input", str(fault)
    return result

