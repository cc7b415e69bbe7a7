"""The simulated station: Panda + F/T sensor + hand + a task, as one Diagram.

Ports (the same names as the hardware station's):
  in  panda.position         7-vector joint position command (rad)
  in  hand.command           1-vector: 1 close and grasp, 0 open and release
  out panda.state_estimated  14-vector [q, v] of the arm
  out X_WE_measured          abstract RigidTransform, E = TCP (station/panda.py)
  out wrench_E_measured      6-vector [tx, ty, tz, fx, fy, fz], environment on
                             tool, in E about E's origin
  out hand.state             2-vector [finger opening m, grasp commanded 0/1]
With `disturbance_port=True` the plant's applied_spatial_force is exported as
`tool.applied_spatial_force` too (for tests that push the tool).
"""

from dataclasses import dataclass

import numpy as np
from pydrake.geometry import CollisionFilterDeclaration
from pydrake.math import RigidTransform
from pydrake.multibody.plant import (AddMultibodyPlant, MultibodyPlantConfig)
from pydrake.multibody.tree import JointActuatorIndex, PdControllerGains
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.controllers import InverseDynamics
from pydrake.systems.primitives import DiscreteDerivative, MatrixGain, Multiplexer

from screwlfd_drake.station.config import StationConfig
from screwlfd_drake.station.ee_pose import EndEffectorPose
from screwlfd_drake.station.ft_sensor import FtSensor
from screwlfd_drake.station.grasp import GraspManager, ring_grasp_poses
from screwlfd_drake.station.hand import HandDriver
from screwlfd_drake.station.ik import solve_ik
from screwlfd_drake.station.replay import stage_task
from screwlfd_drake.station.panda import Q_HOME, add_panda, make_control_plant, make_parser
from screwlfd_drake.tasks.shapes import contact_properties


@dataclass
class SimStation:
    diagram: object
    plant: object
    scene_graph: object
    task: object
    panda: object            # PandaHandles
    grasp: GraspManager
    ft_sensor: FtSensor
    q0: np.ndarray           # arm start configuration
    X_WE0: RigidTransform    # E's start pose
    X_WO: RigidTransform     # the true fixture pose
    reverse: bool
    meshcat: object = None
    visualizer: object = None

    def set_initial_state(self, root_context):
        """Arm at q0, fingers closed, held object in the hand, fixtures set."""
        plant = self.plant
        pc = plant.GetMyMutableContextFromRoot(root_context)
        plant.SetPositions(pc, self.panda.arm, self.q0)
        q_f = self.task.grasp_width / 2
        plant.SetPositions(pc, self.panda.hand, [q_f, q_f])
        first = self.grasp.candidates[0]
        if first.body.is_floating_base_body():
            plant.SetFreeBodyPose(pc, first.body, self.X_WE0 @ first.X_EH)
        # A held body on a joint (e.g. a screw) is placed by the task instead.
        self.task.set_initial_state(plant, pc, self.reverse)
        self.grasp.set_grasp(pc, self.grasp.nearest(pc) or first, root_context)

    def plant_context(self, root_context):
        return self.plant.GetMyContextFromRoot(root_context)


def build_sim_station(task, X_WO=None, config=None, reverse=False, meshcat=None,
                      disturbance_port=False, builder=None, X_WE0=None, ft_noise_stream=0):
    """Builds the station Diagram for `task` with its fixture at X_WO (true pose).

    The arm starts with E at `X_WE0` (default: the task's start pose, above
    the entrance, or at the done state if `reverse`).

    `ft_noise_stream`: the F/T noise stream (the tare's station draws its own).
    The station is added to `builder` if given (returns the SimStation whose
    `diagram` is the station subsystem), else built as a standalone Diagram.
    """
    config = config or StationConfig()
    X_WO = X_WO if X_WO is not None else task.default_object_pose()
    inner = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(MultibodyPlantConfig(
        time_step=config.time_step, contact_model=config.contact_model,
        discrete_contact_approximation=config.discrete_contact_approximation), inner)
    parser = make_parser(plant)
    panda = add_panda(plant, parser)
    # Franka compensates the arm's own gravity; the hand's weight stays so the
    # F/T sensor feels it.
    plant.set_gravity_enabled(panda.arm, False)
    props = contact_properties(config.point_contact_stiffness,
                               config.hunt_crossley_dissipation, config.friction,
                               config.relaxation_time)
    task.add_to_plant(plant, X_WO, props)
    grasp = GraspManager(plant, panda.frame_E, config.grasp_where_closed, config.grasp_reach_m)
    held = task.held_bodies(plant)
    for X_EH in ring_grasp_poses(task.grasp_poses(), config.grasp_step_deg):
        grasp.add_candidate(held[0], X_EH)
    set_panda_gains(plant, panda, config)
    plant.Finalize()
    filter_collisions(plant, scene_graph, panda, held)

    task.add_systems(inner, plant)
    add_joint_command(inner, plant, panda, config)
    add_load_compensation(inner, plant, panda)
    hand = inner.AddSystem(HandDriver(task.grasp_width))
    inner.Connect(plant.get_state_output_port(panda.hand), hand.GetInputPort("finger_state"))
    inner.Connect(hand.GetOutputPort("finger_desired_state"),
                  plant.get_desired_state_input_port(panda.hand))
    inner.ExportInput(hand.GetInputPort("hand.command"), "hand.command")
    inner.ExportOutput(hand.GetOutputPort("hand.state"), "hand.state")
    grasp.set_command_port(hand.GetOutputPort("grasped"))
    inner.ExportOutput(plant.get_state_output_port(panda.arm), "panda.state_estimated")

    ee = inner.AddSystem(EndEffectorPose())
    inner.Connect(plant.get_state_output_port(panda.arm), ee.get_input_port())
    inner.ExportOutput(ee.get_output_port(), "X_WE_measured")
    tool = [plant.get_body(i) for m in (panda.hand,) for i in plant.GetBodyIndices(m)]
    ft = inner.AddSystem(FtSensor(plant, plant.get_joint(panda.ft_weld.index()), panda.frame_E,
                                  tool, held, config.ft_sensor, config.time_step,
                                  grasp.candidates[0].X_EH, ft_noise_stream))
    inner.Connect(plant.get_reaction_forces_output_port(), ft.GetInputPort("reaction_forces"))
    inner.Connect(ee.get_output_port(), ft.GetInputPort("X_WE"))
    grasp.add_listener(lambda root_context, candidate: ft.set_held_object(
        ft.GetMyMutableContextFromRoot(root_context), candidate and candidate.X_EH))
    inner.ExportOutput(ft.get_output_port(), "wrench_E_measured")
    if disturbance_port:
        inner.ExportInput(plant.get_applied_spatial_force_input_port(), "tool.applied_spatial_force")
    visualizer = None
    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams, Role
        visualizer = MeshcatVisualizer.AddToBuilder(
            inner, scene_graph, meshcat, MeshcatVisualizerParams(role=Role.kIllustration))
        stage_task(meshcat, plant, scene_graph, X_WO)   # the same view in every replay
    diagram = inner.Build()
    diagram.set_name("sim_station")

    control_plant, frame_E = make_control_plant()
    X_WE0 = X_WE0 if X_WE0 is not None else task.initial_X_WE(X_WO, reverse)
    q0 = solve_ik(control_plant, frame_E, X_WE0, Q_HOME)
    station = SimStation(diagram, plant, scene_graph, task, panda, grasp, ft, q0, X_WE0, X_WO,
                         reverse, meshcat, visualizer)
    if builder is not None:
        builder.AddSystem(diagram)
    return station


def set_panda_gains(plant, panda, config):
    """The implicit joint PD of the arm and the fingers; before Finalize."""
    # (GetJointActuatorIndices is empty before Finalize, so look them up by index.)
    actuators = [plant.get_mutable_joint_actuator(JointActuatorIndex(i))
                 for i in range(plant.num_actuators())]
    arm = [a for a in actuators if a.model_instance() == panda.arm]
    for a, kp, kd in zip(arm, config.joint_stiffness, config.joint_damping):
        a.set_controller_gains(PdControllerGains(p=kp, d=kd))
    for a in actuators:
        if a.model_instance() == panda.hand:
            a.set_controller_gains(PdControllerGains(p=config.finger_stiffness, d=config.finger_damping))


def add_joint_command(builder, plant, panda, config):
    """panda.position -> the arm's desired state [q_cmd, v_desired].

    v_desired is zero by default: the PD's damping then brakes every motion,
    a tracking lag of about kd / kp (~40 ms on the big joints). With
    `joint_velocity_feedforward` it is the command's backward difference
    over one step (the DiffIK changes the command once per step), as
    Franka's joint controller tracks with velocity feed-forward; see
    StationConfig for why that is not the default yet.
    """
    if not config.joint_velocity_feedforward:
        to_desired = builder.AddSystem(MatrixGain(np.vstack([np.eye(7), np.zeros((7, 7))])))
        builder.Connect(to_desired.get_output_port(), plant.get_desired_state_input_port(panda.arm))
        builder.ExportInput(to_desired.get_input_port(), "panda.position")
        return
    velocity = builder.AddSystem(DiscreteDerivative(7, config.time_step,
                                                    suppress_initial_transient=True))
    velocity.set_name("joint_command_velocity")
    desired = builder.AddSystem(Multiplexer([7, 7]))
    builder.Connect(velocity.get_output_port(), desired.get_input_port(1))
    builder.Connect(desired.get_output_port(), plant.get_desired_state_input_port(panda.arm))
    index = builder.ExportInput(desired.get_input_port(0), "panda.position")
    builder.ConnectInput(index, velocity.get_input_port())


def add_load_compensation(builder, plant, panda):
    """Feed-forward of the hand's weight on the arm joints, as Franka does for a
    configured end-effector load (the arm's own gravity is off altogether)."""
    gravity = builder.AddSystem(InverseDynamics(
        plant, InverseDynamics.InverseDynamicsMode.kGravityCompensation))
    builder.Connect(plant.get_state_output_port(), gravity.get_input_port_estimated_state())
    select = np.zeros((7, plant.num_velocities()))
    for row, i in enumerate(plant.GetJointActuatorIndices(panda.arm)):
        select[row, plant.get_joint_actuator(i).joint().velocity_start()] = 1.0
    to_arm = builder.AddSystem(MatrixGain(select))
    builder.Connect(gravity.get_output_port_generalized_force(), to_arm.get_input_port())
    builder.Connect(to_arm.get_output_port(), plant.get_actuation_input_port(panda.arm))


def filter_collisions(plant, scene_graph, panda, held):
    """The robot never collides with itself, nor with what it holds.

    A held body is welded below the hand, so no arm link reaches it (none
    touched it in the peg and battery trials, sampled every 10 steps); the
    fingers do touch fixtures (peg forward), so robot vs fixture stays.
    """
    robot = [plant.get_body(i) for m in (panda.arm, panda.hand) for i in plant.GetBodyIndices(m)]
    robot_set = plant.CollectRegisteredGeometries(robot)
    held_set = plant.CollectRegisteredGeometries(held)
    manager = scene_graph.collision_filter_manager()
    manager.Apply(CollisionFilterDeclaration().ExcludeWithin(robot_set)
                  .ExcludeBetween(robot_set, held_set))


def make_simulator(diagram, station):
    """A Simulator for `diagram` (the station or a diagram containing it),
    initialised to the station's start state with the grasp monitor installed."""
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    station.set_initial_state(context)
    station.grasp.install(simulator)
    simulator.Initialize()
    return simulator
