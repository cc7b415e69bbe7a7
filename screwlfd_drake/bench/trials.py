"""Full trials: real-time factor, and where the wall time goes (the `trials` section).

Per task and direction, experiments/TASK_DIRECTION.yaml (bundled demonstration
0, fixture seed 1) is learned, built and run as `screwlfd run` does
(trial/diagram.py, trial/run.py), with every Python LeafSystem's callbacks
timed by class (bench/timing.py). Reported per trial: simulated and wall
time and their ratio, the real-time factor; the same ratio on this thread's
CPU time, which the other users of a shared machine do not inflate; and the
split of that CPU time between our Python (per class, and the simulator
monitor) and the rest, C++ (`AdvanceTo` minus Python callbacks; it includes
the few microseconds Drake takes to dispatch each Python callback).

Beside each task, in the same run: the station alone, its joint command held
at q0 and no controller (the ceiling a trial can reach), and once, a bare
arm, the same Panda and hand with no task objects and no Python systems
(the ceiling of the station). Quick: the peg only, each trial cut after 8 s
(+1 s guard), so it ends unjudged (reason none) unless the skill ended first.
Once, the floor of a Python LeafSystem (bench/floor.py): what each of our
stages would cost per step if its callbacks did no work.
"""

import time
from dataclasses import dataclass

import numpy as np

from screwlfd_drake.bench.timing import CallbackTimer
from screwlfd_drake.paths import EXPERIMENTS_DIR
from screwlfd_drake.tasks import TASK_NAMES

TITLE = "Full trials (real-time factor; C++ vs our Python)"
TASKS = list(TASK_NAMES)
QUICK_DURATION_S = 8.0
STATION_ALONE_S = 2.0
# Systems whose share is at least this fraction of the wall time get a row.
_SHOWN_SHARE = 0.01


def _experiment(task, direction, quick):
    from screwlfd_drake.trial.scenario import load_experiment
    e = load_experiment(EXPERIMENTS_DIR / f"{task}_{direction}.yaml")
    e.demonstration.teacher_seed = 0
    e.randomization_seed = 1
    if quick:
        e.simulation.duration_s = QUICK_DURATION_S
    return e


@dataclass
class Run:
    sim_s: float
    wall_s: float
    cpu_s: float
    timer: CallbackTimer

    @property
    def rtf(self):
        return self.sim_s / self.wall_s

    @property
    def cpu_rtf(self):
        return self.sim_s / self.cpu_s


def _timed(advance, timer, sim_s=None):
    """Run(...) of advance() -> simulated seconds, timed on the wall and the CPU."""
    timer.reset()
    wall0, cpu0 = time.perf_counter(), time.thread_time()
    advanced = advance()
    cpu, wall = time.thread_time() - cpu0, time.perf_counter() - wall0
    return Run(advanced if sim_s is None else sim_s, wall, cpu, timer)


def run_timed_trial(e, skill):
    """(TrialResult, Run) of one trial built under a CallbackTimer."""
    from screwlfd_drake.trial.diagram import build_diagram
    from screwlfd_drake.trial.result import judge_simulated
    from screwlfd_drake.trial.run import advance_until_skill_ends, start_simulated_trial

    with CallbackTimer() as timer:
        td = build_diagram(e, skill)
    simulator, judge, on_step = start_simulated_trial(td)

    def advance():
        # The 1 s guard past the duration is the loop's (trial/run.py).
        advance_until_skill_ends(simulator, td.controller, e.simulation.duration_s,
                                 timer.time("monitor (grasp sync, release judge)", on_step))
        return simulator.get_context().get_time()

    run = _timed(advance, timer)
    result = judge_simulated(td, skill, simulator.get_context(), run.wall_s, judge.released_clear)
    return result, run


def station_alone(e, duration_s):
    """Run of the trial's station alone, its joint command held at q0."""
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource
    from screwlfd_drake.station.sim_station import build_sim_station, make_simulator
    from screwlfd_drake.tasks import make_task

    task = make_task(e.task)
    with CallbackTimer() as timer:
        builder = DiagramBuilder()
        station = build_sim_station(task, task.randomize(np.random.default_rng(e.randomization_seed),
                                                             e.fixture_error_scale),
                                    config=e.station, reverse=e.direction == "reverse",
                                    builder=builder)
    q = builder.AddSystem(ConstantVectorSource(station.q0))
    builder.Connect(q.get_output_port(), station.diagram.GetInputPort("panda.position"))
    simulator = make_simulator(builder.Build(), station)
    return _timed(lambda: simulator.AdvanceTo(duration_s), timer, duration_s)


def bare_arm(duration_s, config=None):
    """Run of the Panda and hand alone: the station's plant, joint PD and load
    feed-forward, no task objects, no Python system."""
    from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource
    from screwlfd_drake.station.config import StationConfig
    from screwlfd_drake.station.panda import Q_HOME, add_panda, make_parser
    from screwlfd_drake.station.sim_station import (add_joint_command, add_load_compensation,
                                                    filter_collisions, set_panda_gains)

    config = config or StationConfig()
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(
        time_step=config.time_step, contact_model=config.contact_model,
        discrete_contact_approximation=config.discrete_contact_approximation), builder)
    panda = add_panda(plant, make_parser(plant))
    plant.set_gravity_enabled(panda.arm, False)
    set_panda_gains(plant, panda, config)
    plant.Finalize()
    filter_collisions(plant, scene_graph, panda, [])
    add_joint_command(builder, plant, panda, config)
    add_load_compensation(builder, plant, panda)
    fingers = builder.AddSystem(ConstantVectorSource([0.01, 0.01, 0.0, 0.0]))
    builder.Connect(fingers.get_output_port(), plant.get_desired_state_input_port(panda.hand))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    plant.SetPositions(plant.GetMyMutableContextFromRoot(context), panda.arm, Q_HOME)
    diagram.GetInputPort("panda.position").FixValue(context, Q_HOME)
    simulator.Initialize()
    return _timed(lambda: simulator.AdvanceTo(duration_s), CallbackTimer(), duration_s)


def _python_rows(label, run):
    python = run.timer.total_s
    per_step = 1e6 / (run.sim_s * 1e3)
    rows = [(f"{label}: C++ (AdvanceTo minus Python callbacks)",
             f"{100 * (run.cpu_s - python) / run.cpu_s:.0f} % of CPU "
             f"({per_step * (run.cpu_s - python):.0f} us per 1 ms step)"),
            (f"{label}: our Python, all callbacks",
             f"{100 * python / run.cpu_s:.0f} % of CPU ({per_step * python:.0f} us per step, "
             f"~{per_step * run.timer.overhead_s():.0f} us of it the timer's)")]
    for key, seconds in sorted(run.timer.seconds.items(), key=lambda kv: -kv[1]):
        if seconds >= _SHOWN_SHARE * run.cpu_s:
            rows.append((f"{label}:   {key}",
                         f"{100 * seconds / run.cpu_s:.1f} % ({per_step * seconds:.0f} us per step, "
                         f"{run.timer.calls[key] / (run.sim_s * 1e3):.1f} calls per step, "
                         f"longest call {1e6 * run.timer.longest[key]:.0f} us)"))
    return rows


def _rtf_text(run):
    return (f"{run.sim_s:.1f} s simulated in {run.wall_s:.1f} s = {run.rtf:.2f}x real time; "
            f"CPU {run.cpu_s:.1f} s = {run.cpu_rtf:.2f}x")


def run(quick=False):
    from screwlfd_drake.trial.skill_source import learn_experiment_skill

    station_s = STATION_ALONE_S
    arm = bare_arm(station_s)
    from screwlfd_drake.bench.simulation import diff_ik_rtf
    ik, closed = diff_ik_rtf(station_s), diff_ik_rtf(station_s, "closed_form")
    rows = [("bare arm (Panda + hand, no task objects, no Python systems)", _rtf_text(arm)),
            ("DiffIK stage alone (C++, part of every trial)",
             f"{ik:.1f}x real time on the wall ({1e3 / ik:.0f} us per step)"),
            ("DiffIK stage alone, controller.diff_ik: closed_form (Python)",
             f"{closed:.1f}x real time on the wall ({1e3 / closed:.0f} us per step)")]
    from screwlfd_drake.bench.floor import floor_rows
    rows += floor_rows(station_s)
    for task in (["peg"] if quick else TASKS):
        for direction in ("forward", "reverse"):
            e = _experiment(task, direction, quick)
            label = f"{task} {direction}"
            station = station_alone(e, station_s)
            rows += [(f"{label}: station alone, joint command held", _rtf_text(station)),
                     (f"{label}: station alone vs bare arm",
                      f"{station.cpu_rtf / arm.cpu_rtf:.2f} on CPU (target >= 0.5)")]
            rows += _python_rows(f"{label}: station alone", station)
            skill = learn_experiment_skill(e)
            result, trial = run_timed_trial(e, skill)
            rows += [(f"{label}: trial ({result.reason}, success={result.success})",
                      _rtf_text(trial)),
                     (f"{label}: trial vs station alone",
                      f"{trial.cpu_rtf / station.cpu_rtf:.2f} on CPU, {trial.rtf / station.rtf:.2f} "
                      "on the wall (target >= 0.7)")]
            rows += _python_rows(label, trial)
            rows += _closed_form_rows(label, e, skill, result, trial)
    return rows


def _closed_form_rows(label, e, skill, result, trial):
    """The same trial again with controller.diff_ik: closed_form, side by side."""
    import copy
    e = copy.deepcopy(e)
    e.controller.diff_ik = "closed_form"
    other, run = run_timed_trial(e, skill)
    same = (other.success == result.success and other.reason == result.reason)
    return [(f"{label}: trial with controller.diff_ik: closed_form",
             f"{_rtf_text(run)}; CPU per step x{run.cpu_s / run.sim_s / (trial.cpu_s / trial.sim_s):.2f} "
             f"of drake's; {'same' if same else 'DIFFERENT'} outcome ({other.reason}, "
             f"success={other.success}), duration {other.duration_s:.3f} vs {result.duration_s:.3f} s, "
             f"peak force {other.peak_force_N:.2f} vs {result.peak_force_N:.2f} N")]
