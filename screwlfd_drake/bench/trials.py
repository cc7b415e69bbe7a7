"""Full trials: real-time factor, and where the wall time goes (the `trials` section).

Per task and direction, experiments/TASK_DIRECTION.yaml (bundled demonstration
0, fixture seed 1) is learned, built and run as `screwlfd run` does
(trial/diagram.py, trial/run.py), with every Python LeafSystem's callbacks
timed by class (bench/timing.py). Reported per trial: simulated and wall
time, real-time factor, the wall time inside our Python (per class, and the
simulator monitor), and the rest, C++ (`AdvanceTo` minus Python callbacks).

Beside each task, in the same run: the station alone, its joint command held
at q0 and no controller (the ceiling a trial can reach), and once, a bare
arm, the same Panda and hand with no task objects and no Python systems
(the ceiling of the station). Quick: the peg only, 8 s of each trial.
"""

import time

import numpy as np

from screwlfd_drake.bench.timing import CallbackTimer
from screwlfd_drake.paths import EXPERIMENTS_DIR

TITLE = "Full trials (real-time factor; C++ vs our Python)"
TASKS = ["peg", "lock", "battery", "screw"]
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


def run_timed_trial(e, skill):
    """(TrialResult, simulated s, wall s, timer) of one trial built under a CallbackTimer."""
    from pydrake.systems.analysis import Simulator
    from screwlfd_drake.trial.diagram import build_diagram
    from screwlfd_drake.trial.result import ReleaseJudge, judge_simulated
    from screwlfd_drake.trial.run import advance_until_skill_ends

    with CallbackTimer() as timer:
        td = build_diagram(e, skill)
    simulator = Simulator(td.diagram)
    td.initialize(simulator)
    judge = ReleaseJudge(td)

    def on_step(root_context):
        td.station.on_step(root_context)
        judge.on_step(root_context)

    timer.reset()
    # The 1 s guard past the duration is the loop's (trial/run.py).
    wall = advance_until_skill_ends(simulator, td.controller, e.simulation.duration_s,
                                    timer.time("monitor (grasp sync, release judge)", on_step))
    context = simulator.get_context()
    result = judge_simulated(td, skill, context, wall, judge.released_clear)
    return result, context.get_time(), wall, timer


def station_alone_rtf(e, duration_s):
    """(real-time factor, timer): the trial's station, joint command held at q0."""
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource
    from screwlfd_drake.station.sim_station import build_sim_station, make_simulator
    from screwlfd_drake.tasks import make_task

    task = make_task(e.task)
    with CallbackTimer() as timer:
        builder = DiagramBuilder()
        station = build_sim_station(task, task.randomize(np.random.default_rng(e.randomization_seed)),
                                    config=e.station, reverse=e.direction == "reverse",
                                    builder=builder)
    q = builder.AddSystem(ConstantVectorSource(station.q0))
    builder.Connect(q.get_output_port(), station.diagram.GetInputPort("panda.position"))
    simulator = make_simulator(builder.Build(), station)
    timer.reset()
    start = time.perf_counter()
    simulator.AdvanceTo(duration_s)
    return duration_s / (time.perf_counter() - start), timer


def bare_arm_rtf(duration_s, config=None):
    """Real-time factor of the Panda and hand alone: the station's plant, joint
    PD and load feed-forward, no task objects, no Python system."""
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
    start = time.perf_counter()
    simulator.AdvanceTo(duration_s)
    return duration_s / (time.perf_counter() - start)


def _rows_for_trial(label, result, sim_s, wall, timer, ceiling_rtf):
    rtf = sim_s / wall
    python = timer.total_s
    rows = [(f"{label}: simulated / wall", f"{sim_s:.1f} s / {wall:.1f} s = {rtf:.2f}x real time "
                                           f"({result.reason}, success={result.success})"),
            (f"{label}: vs station alone", f"{rtf / ceiling_rtf:.2f} of the station's "
                                           f"{ceiling_rtf:.2f}x (target >= 0.7)"),
            (f"{label}: C++ (AdvanceTo minus Python callbacks)",
             f"{100 * (wall - python) / wall:.0f} % ({1e6 * (wall - python) / (sim_s * 1e3):.0f} "
             f"us per 1 ms step)"),
            (f"{label}: our Python, all callbacks",
             f"{100 * python / wall:.0f} % ({1e6 * python / (sim_s * 1e3):.0f} us per step; "
             f"timer overhead ~{1e6 * timer.overhead_s() / (sim_s * 1e3):.0f} us per step "
             f"included)")]
    for key, seconds in sorted(timer.seconds.items(), key=lambda kv: -kv[1]):
        if seconds >= _SHOWN_SHARE * wall:
            rows.append((f"{label}:   {key}",
                         f"{100 * seconds / wall:.1f} % ({1e6 * seconds / (sim_s * 1e3):.0f} us "
                         f"per step, {timer.calls[key] / (sim_s * 1e3):.1f} calls per step)"))
    return rows


def run(quick=False):
    from screwlfd_drake.trial.skill_source import learn_experiment_skill

    station_s = STATION_ALONE_S
    rows = [("bare arm (Panda + hand, no task objects, no Python systems)",
             f"{bare_arm_rtf(station_s):.2f}x real time")]
    for task in (["peg"] if quick else TASKS):
        for direction in ("forward", "reverse"):
            e = _experiment(task, direction, quick)
            label = f"{task} {direction}"
            ceiling, station_timer = station_alone_rtf(e, station_s)
            rows.append((f"{label}: station alone, joint command held ({station_s:.0f} s)",
                         f"{ceiling:.2f}x real time, our Python "
                         f"{100 * station_timer.total_s * ceiling / station_s:.0f} %"))
            skill = learn_experiment_skill(e)
            result, sim_s, wall, timer = run_timed_trial(e, skill)
            rows += _rows_for_trial(label, result, sim_s, wall, timer, ceiling)
    return rows
