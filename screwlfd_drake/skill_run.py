"""Advance a diagram until its skill controller ends, on the simulated or the real station."""

import sys
import time

from pydrake.systems.framework import EventStatus

from screwlfd_drake.systems.modes import EndReason, SkillMode

# Simulated seconds per AdvanceTo: the granularity of progress lines.
_CHUNK_S = 0.5
_REPORT_EVERY_S = 5.0


def _status_line(t, mode, index, theta, wall):
    name = SkillMode(int(mode)).name
    return (f"  t={t:6.2f} s  {name}[{int(index)}]  theta={theta:.4g}  "
            f"({t / max(wall, 1e-9):.2f}x real time)")


def advance_until_skill_ends(simulator, controller, duration_s, on_step=None, progress=False):
    """Advance until the controller's end_reason is set or duration_s (+1 s) passed.

    The controller's own timeout (duration_s) ends the skill first; the extra
    second only guards against a controller that never ends. on_step(root
    context) runs in the monitor at every step, before the end check.
    progress: a status line on stderr every 5 simulated seconds. Returns the
    wall time spent, s.
    """
    context = simulator.get_mutable_context()
    controller_context = controller.GetMyContextFromRoot(context)
    end_port = controller.GetOutputPort("end_reason")

    def monitor(root_context):
        if on_step is not None:
            on_step(root_context)
        if end_port.Eval(controller_context)[0] != EndReason.NONE:
            return EventStatus.ReachedTermination(controller, "skill ended")
        return EventStatus.Succeeded()

    simulator.set_monitor(monitor)
    start = time.perf_counter()
    t_end = duration_s + 1.0
    next_report = _REPORT_EVERY_S
    while context.get_time() < t_end:
        status = simulator.AdvanceTo(min(t_end, context.get_time() + _CHUNK_S))
        if progress and context.get_time() >= next_report:
            out = [controller.GetOutputPort(name).Eval(controller_context)[0]
                   for name in ("mode", "primitive_index", "theta")]
            print(_status_line(context.get_time(), *out, time.perf_counter() - start),
                  file=sys.stderr, flush=True)
            next_report += _REPORT_EVERY_S
        if status.reason() == status.ReturnReason.kReachedTerminationCondition:
            break
    return time.perf_counter() - start
