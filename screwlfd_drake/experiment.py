"""Experiments: from an experiment YAML to a Drake Diagram and a simulated trial.

    demonstration (file, or the bundled teacher demo) ─► learn() ─► Skill
    Skill + task ─► build_diagram():

        station (plant, F/T, hand) ──X_WE_measured, wrench_E_measured──► controller
        controller ──X_WE_command──► pose_to_joint (DiffIK) ──panda.position──► station
        controller ──hand.command──► station

    run_trial() simulates it until the skill ends (done, safe hold, timeout)
    and checks the task's success on the plant state.

The fixture stands at its TRUE pose, the nominal one perturbed by an
AprilTag-like error (seeded by `randomization_seed`); the skill, learned
where the teacher saw the fixture at its nominal pose, is executed as
learned: the controller only knows the nominal pose, as it would only know
the tag's estimate.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from screwlfd_drake.errors import UserError
from screwlfd_drake.experiment_config import Experiment, controller_config, resolve, station_config
from screwlfd_drake.paths import DATA_DIR
from screwlfd_drake.pose_logging import PoseToVector
from screwlfd_drake.skill_run import advance_until_skill_ends
from screwlfd_drake.systems.modes import EndReason, SkillMode
from screwlfd_drake.trial_result import TrialResult


def bundled_demonstration_path(task, seed):
    path = DATA_DIR / f"{task}_{seed}.npz"
    if not path.is_file():
        known = sorted(p.name for p in DATA_DIR.glob(f"{task}_*.npz"))
        raise UserError(f"no bundled demonstration {path.name} for task {task!r} "
                        f"(bundled: {', '.join(known) or 'none'})")
    return path


def load_experiment_demonstration(e: Experiment):
    """The experiment's demonstration, truncated to its `unfinished` fraction."""
    from screwlfd_drake.demonstration import load_demonstration
    from screwlfd_drake.demonstration_editing import truncate
    src = e.demonstration
    path = resolve(e, src.file) if src.file else bundled_demonstration_path(e.task, src.teacher_seed)
    demo = load_demonstration(path)
    return truncate(demo, src.unfinished) if src.unfinished < 1.0 else demo


def learn_experiment_skill(e: Experiment):
    """The skill the experiment's method learns from its demonstration.

    ours: the learned Skill. dmp_twist_admittance: the same with each fitted
    primitive replaced by its segment's start-to-end twist. dmp,
    dmp_admittance: DMPs of the WHOLE demonstration (forward, and time
    reversed) in place of the free-space ones; the primitives stay only for
    the record.
    """
    import dataclasses
    from screwlfd_drake.learning.skill import learn
    from screwlfd_drake.tasks import make_task
    skill, trace = learn(load_experiment_demonstration(e), return_trace=True)
    if make_task(e.task).starts_in_contact:
        # The trial starts where the demonstration's contact phase starts (the
        # screw pre-inserted and grasped): no free-space motion, no approach
        # to check, as the paper runs it ("execution begins directly in the
        # contact phase"); the reverse skill ends at release.
        skill = dataclasses.replace(skill, forward_dmp=None, reverse_dmp=None,
                                    needs_alignment=False)
    if e.method == "dmp_twist_admittance":
        from screwlfd_drake.baselines.twist_primitives import twist_skill
        skill = twist_skill(skill, trace)
    elif e.method in ("dmp", "dmp_admittance"):
        from screwlfd_drake.baselines.dmp_controller import learn_whole_dmp
        skill = dataclasses.replace(skill, forward_dmp=learn_whole_dmp(trace, "forward"),
                                    reverse_dmp=learn_whole_dmp(trace, "reverse"))
    skill.provenance["method"] = e.method
    return skill


def build_method_controller(skill, e: Experiment, simulated=True):
    """The controller Diagram of the experiment's method and direction."""
    config = controller_config(e, simulated=simulated)
    if e.method in ("dmp", "dmp_admittance"):
        from screwlfd_drake.baselines.dmp_controller import build_dmp_controller
        if skill.provenance.get("method") != e.method:
            raise UserError(f"method {e.method}: needs a skill learned for it "
                            "(learn_experiment_skill), not one learned for "
                            f"{skill.provenance.get('method', 'ours')}")
        dmp = skill.forward_dmp if e.direction == "forward" else skill.reverse_dmp
        return build_dmp_controller(dmp, e.method == "dmp_admittance", config)
    from screwlfd_drake.controller import build_controller_for_skill
    return build_controller_for_skill(skill, e.direction, config)


@dataclass
class TrialDiagram:
    """The built Diagram and the handles run_trial needs."""

    diagram: object
    station: object      # station.sim_station.SimStation
    controller: object
    ik: object           # the DiffIK integrator of the pose-to-joint stage
    loggers: dict
    experiment: Experiment


def add_controller(builder, station_diagram, skill, e: Experiment, q0, simulated=True):
    """Adds the skill's controller and the pose-to-joint stage, wired to a station
    (simulated or hardware: the same ports), and the trial's loggers.

    Returns (controller, ik, loggers); start the DiffIK integrator at q0 with
    `ik.SetPositions(ik.GetMyMutableContextFromRoot(root_context), q0)`.
    """
    from screwlfd_drake.station.cartesian_stage import make_pose_to_joint_stage

    controller = builder.AddSystem(build_method_controller(skill, e, simulated))
    stage, ik = make_pose_to_joint_stage(q0, e.simulation.time_step_s)
    builder.AddSystem(stage)
    s = station_diagram
    builder.Connect(s.GetOutputPort("X_WE_measured"), controller.GetInputPort("X_WE_measured"))
    builder.Connect(s.GetOutputPort("wrench_E_measured"),
                    controller.GetInputPort("wrench_E_measured"))
    builder.Connect(controller.GetOutputPort("X_WE_command"), stage.GetInputPort("X_WE_command"))
    builder.Connect(stage.GetOutputPort("panda.position"), s.GetInputPort("panda.position"))
    builder.Connect(controller.GetOutputPort("hand.command"), s.GetInputPort("hand.command"))

    pose = builder.AddNamedSystem("X_WE_to_vector", PoseToVector())
    builder.Connect(s.GetOutputPort("X_WE_measured"), pose.get_input_port())
    period = e.simulation.log_period_s
    ports = {"pose": pose.get_output_port(), "wrench_E": s.GetOutputPort("wrench_E_measured")}
    for name in ("theta", "mode", "primitive_index"):
        ports[name] = controller.GetOutputPort(name)
    loggers = {name: LogVectorOutput(port, builder, publish_period=period)
               for name, port in ports.items()}
    return controller, ik, loggers


def build_diagram(e: Experiment, skill=None, meshcat=None) -> TrialDiagram:
    """Simulated station + controller + Cartesian-to-joint stage for one experiment."""
    from screwlfd_drake.station.sim_station import build_sim_station
    from screwlfd_drake.tasks import make_task

    skill = skill if skill is not None else learn_experiment_skill(e)
    task = make_task(e.task)
    X_WO = task.randomize(np.random.default_rng(e.randomization_seed))
    builder = DiagramBuilder()
    station = build_sim_station(task, X_WO, config=station_config(e),
                                reverse=e.direction == "reverse", meshcat=meshcat,
                                builder=builder)
    controller, ik, loggers = add_controller(builder, station.diagram, skill, e, station.q0)
    diagram = builder.Build()
    diagram.set_name(f"{e.task}_{e.direction}")
    return TrialDiagram(diagram, station, controller, ik, loggers, e)


def run_trial(e: Experiment, skill=None, html=None, progress=False) -> TrialResult:
    """Simulates one experiment; returns its TrialResult (html: write a Meshcat replay)."""
    from screwlfd_drake.station.sim_station import make_simulator

    skill = skill if skill is not None else learn_experiment_skill(e)
    meshcat = None
    if html:
        from screwlfd_drake.station.replay import make_meshcat
        meshcat = make_meshcat()
    td = build_diagram(e, skill, meshcat)
    station, controller = td.station, td.controller
    simulator = make_simulator(td.diagram, station)
    context = simulator.get_mutable_context()
    td.ik.SetPositions(td.ik.GetMyMutableContextFromRoot(context), station.q0)
    controller_context = controller.GetMyContextFromRoot(context)
    mode_port = controller.GetOutputPort("mode")
    # The paper's rule for the reverse skill of ours and of the twist baseline:
    # the extraction must be done by the contact primitives, so when they hand
    # over (release) the object must be clear of the fixture already; the
    # task's reverse check is then taken on the end state.
    at_release = {}
    judge_release = e.direction == "reverse" and e.method in ("ours", "dmp_twist_admittance")
    after_contact = (SkillMode.RELEASED, SkillMode.REVERSE_DMP, SkillMode.DONE)

    def on_step(root_context):
        station.grasp.sync(root_context)
        if (judge_release and not at_release
                and mode_port.Eval(controller_context)[0] in after_contact):
            at_release["ok"] = station.task.clear_of_fixture(
                station.plant, station.plant_context(root_context))
            at_release["t"] = root_context.get_time()

    if station.visualizer is not None:
        station.visualizer.StartRecording()
    wall = advance_until_skill_ends(simulator, controller, e.simulation.duration_s, on_step,
                                    progress)
    if html:
        from screwlfd_drake.station.replay import write_html_replay
        write_html_replay(meshcat, station.visualizer, html)
    return _result(td, skill, context, wall, at_release.get("ok", False) if judge_release else None)


def collect_log(loggers, context):
    """The trial's time series (see trial_result) from its loggers."""
    logs = {name: logger.FindLog(context) for name, logger in loggers.items()}
    t = logs["pose"].sample_times()
    n = min(log.data().shape[1] for log in logs.values())
    data = {name: log.data()[:, :n] for name, log in logs.items()}
    return {"t": t[:n], "p_WE": data["pose"][:3].T, "rpy_WE": data["pose"][3:].T,
            "wrench_E": data["wrench_E"].T, "theta": data["theta"][0],
            "mode": data["mode"][0].astype(int), "primitive_index": data["primitive_index"][0]}


def _progress_reached(log, k):
    """How far primitive k went: its largest |theta|, summed over the grasps
    when regrasps split it (theta restarts at each regrasp)."""
    in_k = (log["mode"] == SkillMode.PRIMITIVE) & (log["primitive_index"] == k)
    if not in_k.any():
        return 0.0
    # Runs of consecutive samples in primitive k; a regrasp ends a run.
    starts = np.flatnonzero(in_k & ~np.concatenate([[False], in_k[:-1]]))
    ends = np.flatnonzero(in_k & ~np.concatenate([in_k[1:], [False]])) + 1
    return float(sum(np.max(np.abs(log["theta"][a:b])) for a, b in zip(starts, ends)))


def trial_result(e, skill, log, reason, success, duration_s, wall, state_ok=True):
    """A TrialResult from a trial's log and outcome."""
    primitives = skill.primitives if e.direction == "forward" else skill.reverse_primitives()
    reached = [_progress_reached(log, k) for k in range(len(primitives))]
    wrench = log["wrench_E"]
    n = len(log["t"])
    return TrialResult(
        success=bool(success),
        reason=reason.name.lower() if state_ok or reason != EndReason.COMPLETED
        else "completed_but_task_not_done",
        duration_s=float(duration_s),
        peak_force_N=float(np.max(np.linalg.norm(wrench[:, 3:], axis=1))) if n else 0.0,
        peak_torque_Nm=float(np.max(np.linalg.norm(wrench[:, :3], axis=1))) if n else 0.0,
        theta_reached=reached,
        theta_demonstrated=[float(abs(p.theta_end)) for p in primitives],
        wall_time_s=wall, log=log, mode_names=[m.name for m in SkillMode])


def _result(td, skill, context, wall, released_out=None):
    """released_out: for the reverse skill, whether the object was clear of the
    fixture when the contact primitives handed over (None: not judged then);
    the end state is judged with the task's reverse check either way."""
    e, station = td.experiment, td.station
    log = collect_log(td.loggers, context)
    reason = EndReason(int(td.controller.GetOutputPort("end_reason").Eval(
        td.controller.GetMyContextFromRoot(context))[0]))
    plant_context = station.plant_context(context)
    task = station.task
    if e.direction == "forward":
        state_ok = task.forward_success(station.plant, plant_context)
        success = state_ok and reason == EndReason.COMPLETED
    else:
        state_ok = (task.reverse_success(station.plant, plant_context)
                    and released_out is not False)
        success = (state_ok and reason == EndReason.COMPLETED
                   and task.within_wrench_limits(log["wrench_E"]))
    return trial_result(e, skill, log, reason, success, context.get_time(), wall, state_ok)
