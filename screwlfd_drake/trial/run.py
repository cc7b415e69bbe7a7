"""Run a trial: one advance loop for the simulated and the real station.

    run_trial(e, skill)                     simulated: judged on the plant state
    run_hardware_trial(e, skill, ...)       real (or loopback) robot: the
                                            controller's own verdict

The loop advances in 0.5 s chunks until the controller's end_reason is set
(done, safe hold, timeout) or the experiment's duration (+1 s guard) passed.
"""

import time

from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import EventStatus

from screwlfd_drake.display.progress import SimProgress
from screwlfd_drake.systems.modes import TERMINAL_MODES, EndReason, SkillMode
from screwlfd_drake.trial.diagram import build_diagram
from screwlfd_drake.trial.result import ReleaseJudge, judge_hardware, judge_simulated
from screwlfd_drake.trial.scenario import Experiment
from screwlfd_drake.trial.skill_source import learn_experiment_skill
from screwlfd_drake.station.replay import live_viewer, make_meshcat
from screwlfd_drake.station.replay import write_html_replay
from screwlfd_drake.display.units import progress_text

# Simulated seconds per AdvanceTo: the granularity of the progress bar.
_CHUNK_S = 0.5
# The monitor runs every step: an enum member lookup costs more than a float.
_RUNNING = float(EndReason.NONE)


def _primitive_kinds(controller):
    """The kind of each primitive the controller runs ([] for the DMP baselines)."""
    if not controller.HasSubsystemNamed("primitive_generator"):
        return []
    axes = getattr(controller.GetSubsystemByName("primitive_generator"), "_axes", [])
    return ["screw" if axis.screw else "translation" for axis in axes]


def _status_line(mode, index, theta, kinds):
    """The mode as a user reads it: 'primitive 2 of 2: 45.3 deg', 'spiral search'."""
    mode = SkillMode(int(mode))
    if mode == SkillMode.PRIMITIVE and kinds:
        k = int(index)
        kind = kinds[k] if k < len(kinds) else ""
        return f"primitive {k + 1} of {len(kinds)}: {progress_text(kind, abs(theta))}"
    return mode.name.replace("_", " ").lower()


def advance_until_skill_ends(simulator, controller, duration_s, on_step=None, progress=False):
    """Advance until the controller's end_reason is set or duration_s (+1 s) passed.

    on_step(root context) runs in the monitor at every step, before the end
    check. progress: a tqdm bar on stderr (simulated time out of duration_s,
    mode, real-time factor); its last line says how the skill ended.
    Returns the wall time spent, s.
    """
    context = simulator.get_mutable_context()
    controller_context = controller.GetMyContextFromRoot(context)
    end_port = controller.GetOutputPort("end_reason")
    status_ports = [controller.GetOutputPort(name) for name in
                    ("mode", "primitive_index", "theta")]
    kinds = _primitive_kinds(controller)
    succeeded = EventStatus.Succeeded()

    def monitor(root_context):
        if on_step is not None:
            on_step(root_context)
        if end_port.Eval(controller_context)[0] != _RUNNING:
            return EventStatus.ReachedTermination(controller, "skill ended")
        return succeeded

    def status():
        return _status_line(*(port.Eval(controller_context)[0] for port in status_ports), kinds)

    simulator.set_monitor(monitor)
    bar = SimProgress(duration_s, simulator.get_system().get_name()) if progress else None
    start = time.perf_counter()
    t_end = duration_s + 1.0
    try:
        while context.get_time() < t_end:
            advanced = simulator.AdvanceTo(min(t_end, context.get_time() + _CHUNK_S))
            if bar is not None:
                bar.update(context.get_time(), status())
            if advanced.reason() == advanced.ReturnReason.kReachedTerminationCondition:
                break
        if bar is not None:
            reason = EndReason(int(end_port.Eval(controller_context)[0])).name.lower()
            mode = SkillMode(int(status_ports[0].Eval(controller_context)[0]))
            where = "" if mode in TERMINAL_MODES else f"{status()}, "
            bar.finish(f"{where}ended: {reason}", context.get_time())
    finally:
        if bar is not None:
            bar.close()
    return time.perf_counter() - start


def tare_simulated_sensor(td, root_context):
    """Tares the trial's FtSensor as a user tares a real one (station/tare.py:
    a still window at the forward start, in free space); returns the bias
    removed, [tx, ty, tz, fx, fy, fz] (zeros if ft_sensor.tare_window_s is 0)."""
    import numpy as np

    from screwlfd_drake.station.tare import measure_simulated_tare
    from screwlfd_drake.tasks import make_task
    e, sim = td.experiment, td.station.sim
    if e.station.ft_sensor.tare_window_s <= 0:
        return np.zeros(6)
    task = make_task(e.task)
    # The same draws as the trial's task (the screw's threads too), on a fresh object.
    task.randomize(np.random.default_rng(e.randomization_seed), e.fixture_error_scale)
    tare = measure_simulated_tare(task, sim.X_WO, e.station)
    sim.ft_sensor.set_tare(sim.ft_sensor.GetMyMutableContextFromRoot(root_context), tare.bias)
    give_release_test_the_noise(td, root_context, tare)
    return tare.bias


def give_release_test_the_noise(td, root_context, tare):
    """The reverse controller's release test reads its threshold above the
    noise `tare` measured (ProgressAdmittance.set_sensor_noise, decisions
    E27); nothing for a forward or baseline controller, or with
    controller.probing.noise_floor off."""
    if not td.experiment.controller.probing.noise_floor or not td.controller.HasSubsystemNamed(
            "progress_admittance"):
        return
    progress = td.controller.GetSubsystemByName("progress_admittance")
    if progress.HasOutputPort("probe_floor"):
        progress.set_sensor_noise(progress.GetMyMutableContextFromRoot(root_context),
                                  tare.std, tare.lag1, tare.samples)


def start_simulated_trial(td):
    """(simulator, judge, on_step) of a built simulated trial: the sensor tared
    (td.ft_tare), initialized, with the per-step work (grasp welds, the
    release judgement) for the loop."""
    simulator = Simulator(td.diagram)
    td.ft_tare = tare_simulated_sensor(td, simulator.get_mutable_context())
    td.initialize(simulator)
    judge = ReleaseJudge(td)

    def on_step(root_context):
        td.station.on_step(root_context)
        judge.on_step(root_context)

    return simulator, judge, on_step


def run_trial(e: Experiment, skill=None, html=None, progress=False):
    """Simulates one experiment; returns its TrialResult (html: write a Meshcat replay)."""
    skill = skill if skill is not None else learn_experiment_skill(e)
    meshcat = None
    if html or live_viewer():
        meshcat = make_meshcat()
    td = build_diagram(e, skill, meshcat=meshcat)
    simulator, judge, on_step = start_simulated_trial(td)
    if td.station.visualizer is not None:
        td.station.visualizer.StartRecording()
    wall = advance_until_skill_ends(simulator, td.controller, e.simulation.duration_s, on_step,
                                    progress)
    if html:
        write_html_replay(meshcat, td.station.visualizer, html)
    result = judge_simulated(td, skill, simulator.get_context(), wall, judge.released_clear)
    result.log["ft_tare"] = td.ft_tare
    return result


def run_hardware_trial(e: Experiment, skill=None, lcm=None, loopback=False, q0=None,
                       realtime_rate=1.0, progress=False):
    """Runs one experiment on the hardware station; returns its TrialResult.

    There is no plant state to check the task on, so success here is the
    controller's own verdict (the skill completed); the person at the robot
    confirms the task. q0: the arm's joint positions now, read from the
    driver's status if None (a loopback run must give them). With
    `loopback=True` (or a make_station.Loopback with stream switches) a
    stand-in driver answers on an in-process LCM. First the F/T sensor is
    tared with the arm held still (station/tare.py; the bias removed is
    log["ft_tare"]). The run stops at the tick the station's watchdog
    faults (the station then holds the arm): reason `stale_input`, the
    channel in `fault`.
    """
    import dataclasses
    import sys

    import numpy as np

    from screwlfd_drake.station.make_station import initialize_hardware
    from screwlfd_drake.station.tare import measure_tare, tare_with_hand_open, tared
    from screwlfd_drake.tasks import make_task
    skill = skill if skill is not None else learn_experiment_skill(e)
    tare = None
    if e.station.hardware.tare_window_s > 0:
        tare = measure_tare(e.station, q0, lcm=lcm, loopback=bool(loopback),
                            hand_open=tare_with_hand_open(make_task(e.task), e.station))
        e = dataclasses.replace(e, station=tared(e.station, tare))
        q0 = tare.q0
        if progress:
            print(tare, file=sys.stderr, flush=True)
    td = build_diagram(e, skill, hardware=True, lcm=lcm, q0=q0, loopback=loopback)
    td.station.realtime_rate = realtime_rate
    simulator = Simulator(td.diagram)
    if tare is not None:
        give_release_test_the_noise(td, simulator.get_mutable_context(), tare)
    initialize_hardware(lambda: td.initialize(simulator),
                        e.station.hardware.wait_for_first_message_s)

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
    result = judge_hardware(td, skill, simulator.get_context(), wall)
    result.log["ft_tare"] = np.zeros(6) if tare is None else tare.bias
    return result
