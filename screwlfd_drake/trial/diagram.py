"""The trial diagram: station (simulated or real) + the method's controller.

    station ──X_WE_measured, wrench_E_measured──► controller
    controller ──X_WE_command──► pose_to_joint (DiffIK) ──panda.position──► station
    controller ──hand.command──► station

The simulated fixture stands at its TRUE pose, the nominal one perturbed by
an AprilTag-like error (seeded by `randomization_seed`); the skill, learned
where the teacher saw the fixture at its nominal pose, runs as learned: the
controller knows only the nominal pose, as it would know only the tag's
estimate. Loggers sample pose, wrench, progress, mode and primitive index
every `simulation.log_period_s`.
"""

import dataclasses
from dataclasses import dataclass

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import LogVectorOutput

from screwlfd_drake.baselines.dmp_controller import build_dmp_controller
from screwlfd_drake.controller.diagram import build_controller_for_skill
from screwlfd_drake.errors import UserError
from screwlfd_drake.station.cartesian_stage import make_pose_to_joint_stage
from screwlfd_drake.station.make_station import Station, make_station
from screwlfd_drake.systems.pose_to_vector import PoseToVector
from screwlfd_drake.tasks import make_task
from screwlfd_drake.trial.scenario import DMP_METHODS, Experiment

LOGGED_CONTROLLER_PORTS = ("theta", "mode", "primitive_index")


def build_method_controller(skill, e: Experiment):
    """The controller Diagram of the experiment's method and direction."""
    if e.method in DMP_METHODS:
        if skill.provenance.get("method") != e.method:
            raise UserError(f"method {e.method}: needs a skill learned for it "
                            "(learn_experiment_skill), not one learned for "
                            f"{skill.provenance.get('method', 'ours')}")
        dmp = skill.forward_dmp if e.direction == "forward" else skill.reverse_dmp
        return build_dmp_controller(dmp, e.method == "dmp_admittance", e.controller,
                                    skill.hand_schedules.get(e.direction))
    config = e.controller
    if e.method != "ours":   # the online adaptation is ours: a baseline never runs it
        config = dataclasses.replace(config, adaptation=dataclasses.replace(
            config.adaptation, enabled=False))
    return build_controller_for_skill(skill, e.direction, config)


@dataclass
class TrialDiagram:
    """The built Diagram and the handles a run needs."""

    diagram: object
    station: Station
    controller: object
    ik: object           # the DiffIK integrator of the pose-to-joint stage
    loggers: dict
    experiment: Experiment
    # The F/T bias the trial's tare removed (trial/run.start_simulated_trial).
    ft_tare: np.ndarray = None

    def initialize(self, simulator):
        """Start state: the station's, and DiffIK's integrator at the arm's q0."""
        context = simulator.get_mutable_context()
        self.station.prepare(simulator)
        self.ik.SetPositions(self.ik.GetMyMutableContextFromRoot(context), self.station.q0)
        simulator.Initialize()


def build_diagram(e: Experiment, skill, hardware=False, meshcat=None, lcm=None, q0=None,
                  loopback=False, task=None) -> TrialDiagram:
    """Station + controller + Cartesian-to-joint stage + loggers for one experiment.

    `task`: the simulated task object (default: a fresh `make_task(e.task)`),
    e.g. a fixture variant the bench measures."""
    builder = DiagramBuilder()
    if hardware:
        station = make_station(builder, e.station, hardware=True, lcm=lcm, q0=q0,
                               loopback=loopback)
    else:
        task = task if task is not None else make_task(e.task)
        station = make_station(builder, e.station, task=task,
                               X_WO=task.randomize(np.random.default_rng(e.randomization_seed),
                                                  e.fixture_error_scale),
                               reverse=e.direction == "reverse", meshcat=meshcat)
    controller = builder.AddSystem(build_method_controller(skill, e))
    stage, ik = make_pose_to_joint_stage(station.q0, e.simulation.time_step_s,
                                         kind=e.controller.diff_ik)
    builder.AddSystem(stage)
    s = station.diagram
    builder.Connect(s.GetOutputPort("X_WE_measured"), controller.GetInputPort("X_WE_measured"))
    builder.Connect(s.GetOutputPort("wrench_E_measured"),
                    controller.GetInputPort("wrench_E_measured"))
    builder.Connect(controller.GetOutputPort("X_WE_command"), stage.GetInputPort("X_WE_command"))
    builder.Connect(stage.GetOutputPort("panda.position"), s.GetInputPort("panda.position"))
    builder.Connect(controller.GetOutputPort("hand.command"), s.GetInputPort("hand.command"))

    pose = builder.AddNamedSystem("X_WE_to_vector", PoseToVector())
    builder.Connect(s.GetOutputPort("X_WE_measured"), pose.get_input_port())
    ports = {"pose": pose.get_output_port(), "wrench_E": s.GetOutputPort("wrench_E_measured")}
    ports.update({name: controller.GetOutputPort(name) for name in LOGGED_CONTROLLER_PORTS})
    loggers = {name: LogVectorOutput(port, builder, publish_period=e.simulation.log_period_s)
               for name, port in ports.items()}
    diagram = builder.Build()
    diagram.set_name(f"{e.task}_{e.direction}" + ("_hardware" if hardware else ""))
    return TrialDiagram(diagram, station, controller, ik, loggers, e)
