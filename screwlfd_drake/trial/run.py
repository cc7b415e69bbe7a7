"""Run a trial: one advance loop for the simulated and the real station.

    run_trial(e, skill)                     simulated: judged on the plant state
    run_hardware_trial(e, skill, ...)       real (or loopback) robot: the
                                            controller's own verdict

The loop advances in 0.5 s chunks until the controller's end_reason is set
(done, safe hold, timeout) or the experiment's duration (+1 s guard) passed.
"""

import sys
import time

from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import EventStatus

from screwlfd_drake.systems.modes import EndReason, SkillMode
from screwlfd_drake.trial.diagram import build_diagram
from screwlfd_drake.trial.result import ReleaseJudge, judge_hardware, judge_simulated
from screwlfd_drake.trial.scenario import Experiment
from screwlfd_drake.trial.skill_source import learn_experiment_skill
from screwlfd_drake.station.replay import make_meshcat
from screwlfd_drake.station.replay import write_html_replay

# Simulated seconds per AdvanceTo: the granularity of progress lines.
_CHUNK_S = 0.5
_REPORT_EVERY_S = 5.0


def _status_line(t, mode, index, theta, wall):
    name = SkillMode(int(mode)).name
    return (f"  t={t:6.2f} s  {name}[{int(index)}]  theta={theta:.4g}  "
            f"({t / max(wall, 1e-9):.2f}x real time)")


def advance_until_skill_ends(simulator, controller, duration_s, on_step=None, progress=False):
    """Advance until the controller's end_reason is set or duration_s (+1 s) passed.

    on_step(root context) runs in the monitor at every step, before the end
    check. progress: a status line on stderr every 5 simulated seconds.
    Returns the wall time spent, s.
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


def run_trial(e: Experiment, skill=None, html=None, progress=False):
    """Simulates one experiment; returns its TrialResult (html: write a Meshcat replay)."""
    skill = skill if skill is not None else learn_experiment_skill(e)
    meshcat = None
    if html:
        meshcat = make_meshcat()
    td = build_diagram(e, skill, meshcat=meshcat)
    simulator = Simulator(td.diagram)
    td.initialize(simulator)
    judge = ReleaseJudge(td)

    def on_step(root_context):
        td.station.on_step(root_context)
        judge.on_step(root_context)

    if td.station.visualizer is not None:
        td.station.visualizer.StartRecording()
    wall = advance_until_skill_ends(simulator, td.controller, e.simulation.duration_s, on_step,
                                    progress)
    if html:
        write_html_replay(meshcat, td.station.visualizer, html)
    return judge_simulated(td, skill, simulator.get_context(), wall, judge.released_clear)


def run_hardware_trial(e: Experiment, skill=None, lcm=None, loopback=False, q0=None,
                       realtime_rate=1.0, progress=False):
    """Runs one experiment on the hardware station; returns its TrialResult.

    There is no plant state to check the task on, so success here is the
    controller's own verdict (the skill completed); the person at the robot
    confirms the task. q0: the arm's joint positions now, read from the
    driver's status if None (a loopback run must give them). With
    `loopback=True` (or a make_station.Loopback with stream switches) a
    stand-in driver answers on an in-process LCM. The run stops at the tick
    the station's watchdog faults (the station then holds the arm): reason
    `stale_input`, the channel in `fault`.
    """
    skill = skill if skill is not None else learn_experiment_skill(e)
    td = build_diagram(e, skill, hardware=True, lcm=lcm, q0=q0, loopback=loopback)
    td.station.realtime_rate = realtime_rate
    simulator = Simulator(td.diagram)
    td.initialize(simulator)

    class StationFaulted(Exception):
        pass

    def on_step(root_context):
        if td.station.fault(root_context) is not None:
            raise StationFaulted()

    start = time.perf_counter()
    try:
        wall = advance_until_skill_ends(simulator, td.controller, e.simulation.duration_s,
                                        on_step, progress=progress)
    except StationFaulted:
        wall = time.perf_counter() - start
    return judge_hardware(td, skill, simulator.get_context(), wall)
