"""The simulated station: its port list, holding still, the pose stage, grasp and release."""

import numpy as np
import pytest
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.framework import DiagramBuilder, PortDataType
from pydrake.systems.primitives import ConstantValueSource, ConstantVectorSource

from screwlfd_drake.station.cartesian_stage import make_pose_to_joint_stage
from screwlfd_drake.station.config import StationConfig, load_station_config
from screwlfd_drake.station.sim_station import build_sim_station, make_simulator
from screwlfd_drake.tasks import make_task


@pytest.fixture(scope="module")
def peg_station():
    return build_sim_station(make_task("peg"))


def test_ports_are_exactly_the_station_contract(peg_station):
    d = peg_station.diagram
    inputs = {d.get_input_port(i).get_name(): d.get_input_port(i) for i in range(d.num_input_ports())}
    outputs = {d.get_output_port(i).get_name(): d.get_output_port(i) for i in range(d.num_output_ports())}
    assert set(inputs) == {"panda.position", "hand.command"}
    assert set(outputs) == {"panda.state_estimated", "X_WE_measured", "wrench_E_measured", "hand.state"}
    assert inputs["panda.position"].size() == 7
    assert inputs["hand.command"].size() == 1
    assert outputs["panda.state_estimated"].size() == 14
    assert outputs["wrench_E_measured"].size() == 6
    assert outputs["hand.state"].size() == 2
    assert outputs["X_WE_measured"].get_data_type() == PortDataType.kAbstractValued
    context = d.CreateDefaultContext()
    assert isinstance(outputs["X_WE_measured"].Eval(context), RigidTransform)


def test_config_loads_from_yaml():
    c = load_station_config(data="{time_step: 0.002, ft_sensor: {force_noise_std: 0.1}}")
    assert c.time_step == 0.002 and c.ft_sensor.force_noise_std == 0.1
    assert c.joint_stiffness == StationConfig().joint_stiffness


def _run(station, builder, duration):
    diagram = builder.Build()
    simulator = make_simulator(diagram, station)
    simulator.AdvanceTo(duration)
    return simulator, diagram


def test_holding_the_start_configuration_keeps_E_still():
    builder = DiagramBuilder()
    station = build_sim_station(make_task("peg"), builder=builder)
    s = station.diagram
    q = builder.AddSystem(ConstantVectorSource(station.q0))
    builder.Connect(q.get_output_port(), s.GetInputPort("panda.position"))
    simulator, _ = _run(station, builder, 0.5)
    sc = s.GetMyContextFromRoot(simulator.get_context())
    X = s.GetOutputPort("X_WE_measured").Eval(sc)
    # Only the held peg's weight (0.1 kg) sags the stiff joints.
    assert np.linalg.norm(X.translation() - station.X_WE0.translation()) < 5e-4
    np.testing.assert_allclose(s.GetOutputPort("panda.state_estimated").Eval(sc)[:7], station.q0,
                               atol=2e-3)
    np.testing.assert_allclose(s.GetOutputPort("wrench_E_measured").Eval(sc), np.zeros(6), atol=0.05)


def test_pose_command_through_the_cartesian_stage():
    builder = DiagramBuilder()
    station = build_sim_station(make_task("peg"), builder=builder)
    s = station.diagram
    stage, ik = make_pose_to_joint_stage(station.q0)
    builder.AddSystem(stage)
    target = RigidTransform(station.X_WE0.rotation(), station.X_WE0.translation() + [0.03, -0.02, 0.01])
    src = builder.AddSystem(ConstantValueSource(AbstractValue.Make(target)))
    builder.Connect(src.get_output_port(), stage.GetInputPort("X_WE_command"))
    builder.Connect(stage.GetOutputPort("panda.position"), s.GetInputPort("panda.position"))
    diagram = builder.Build()
    simulator = make_simulator(diagram, station)
    ik.SetPositions(ik.GetMyMutableContextFromRoot(simulator.get_mutable_context()), station.q0)
    simulator.AdvanceTo(1.0)
    X = s.GetOutputPort("X_WE_measured").Eval(s.GetMyContextFromRoot(simulator.get_context()))
    assert np.linalg.norm(X.translation() - target.translation()) < 1e-3
    assert X.rotation().InvertAndCompose(target.rotation()).ToAngleAxis().angle() < 1e-2


def test_release_drops_the_object_and_closing_regrasps_it():
    builder = DiagramBuilder()
    station = build_sim_station(make_task("peg"), builder=builder)
    s = station.diagram
    q = builder.AddSystem(ConstantVectorSource(station.q0))
    builder.Connect(q.get_output_port(), s.GetInputPort("panda.position"))
    hand = builder.AddSystem(ConstantVectorSource([0.0]))
    builder.Connect(hand.get_output_port(), s.GetInputPort("hand.command"))
    diagram = builder.Build()
    simulator = make_simulator(diagram, station)
    context = simulator.get_mutable_context()
    plant, peg = station.plant, station.plant.GetBodyByName("peg")
    z0 = plant.EvalBodyPoseInWorld(station.plant_context(context), peg).translation()[2]
    simulator.AdvanceTo(0.1)
    pc = station.plant_context(context)
    assert station.grasp.active(pc) == []
    assert s.GetOutputPort("hand.state").Eval(s.GetMyContextFromRoot(context))[1] == 0.0
    assert plant.EvalBodyPoseInWorld(pc, peg).translation()[2] < z0 - 0.02   # it fell
    # Closing again far from the peg grasps nothing (out of reach).
    hand.get_mutable_source_value(hand.GetMyMutableContextFromRoot(context)).SetFromVector([1.0])
    simulator.AdvanceTo(0.12)
    assert station.grasp.active(station.plant_context(context)) == []


def test_grasp_sync_agrees_with_the_constraints_in_every_context():
    """sync tracks the welds set_grasp wrote; a context it never wrote is polled."""
    station = build_sim_station(make_task("peg"))
    grasp, plant = station.grasp, station.plant
    fixed = station.diagram.GetInputPort("hand.command")

    def run_sync(context, command):
        fixed.FixValue(station.diagram.GetMyMutableContextFromRoot(context), [command])
        grasp.sync(context)
        return grasp.active(plant.GetMyContextFromRoot(context))

    started = station.diagram.CreateDefaultContext()
    station.set_initial_state(started)
    held = grasp.active(plant.GetMyContextFromRoot(started))
    assert len(held) == 1
    assert run_sync(started, 1.0) == held            # still held, nothing rewritten
    assert run_sync(started, 0.0) == []
    # A new context has every weld active, whatever was last written elsewhere.
    fresh = station.diagram.CreateDefaultContext()
    assert grasp.active(plant.GetMyContextFromRoot(fresh)) == grasp.candidates
    assert run_sync(fresh, 0.0) == []
    assert run_sync(started, 1.0) == held            # the object did not move: regrasped


def test_hardware_station_over_lcm_loopback():
    """The hardware station against a loopback driver on memq:// (no network)."""
    from drake import lcmt_force_torque
    from pydrake.lcm import DrakeLcm
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.lcm import LcmInterfaceSystem
    from screwlfd_drake.station.loopback_driver import build_loopback_driver
    from screwlfd_drake.station.hardware_station import (
        HardwareStationConfig, build_hardware_station, tool_mass_properties)
    from screwlfd_drake.station.ik import solve_ik
    from screwlfd_drake.station.panda import (Q_HOME, X_FLANGE_SENSOR, X_link8_E,
                                              make_control_plant)
    from screwlfd_drake.tasks.base import X_E_down

    lcm = DrakeLcm("memq://")
    c = HardwareStationConfig(wait_for_first_message_s=0.0)  # this test publishes later
    b = DiagramBuilder()
    b.AddSystem(LcmInterfaceSystem(lcm))
    hw = b.AddSystem(build_hardware_station(lcm, c))
    # The loopback "driver": joint status echoes the command, gripper likewise;
    # the sensor message is this test's own (below).
    b.AddSystem(build_loopback_driver(lcm, c, Q_HOME, publish_sensor=False))

    plant, frame_E = make_control_plant()
    X_WE = RigidTransform(X_E_down(0.3), [0.45, 0.1, 0.3])
    q = solve_ik(plant, frame_E, X_WE, Q_HOME)
    b.Connect(b.AddSystem(ConstantVectorSource(q)).get_output_port(),
              hw.GetInputPort("panda.position"))
    b.Connect(b.AddSystem(ConstantVectorSource([1.0])).get_output_port(),
              hw.GetInputPort("hand.command"))
    diagram = b.Build()

    # The sensor's message: the tool's weight plus a push on E, as a load in S.
    mass, p_cm = tool_mass_properties()
    f_env_E = np.array([1.0, -2.0, 4.0])
    g_E = X_WE.rotation().inverse() @ np.array([0, 0, -9.81])
    X_ES = X_link8_E().inverse() @ X_FLANGE_SENSOR
    X_SE = X_ES.inverse()
    load_E = mass * g_E + f_env_E
    moment_E = np.cross(p_cm, mass * g_E)                       # about E
    f_S = X_SE.rotation() @ load_E
    tau_S = X_SE.rotation() @ moment_E + np.cross(X_SE.translation(), f_S)
    msg = lcmt_force_torque()
    msg.fx, msg.fy, msg.fz = f_S
    msg.tx, msg.ty, msg.tz = tau_S

    simulator = Simulator(diagram)
    lcm.Publish(c.ft_channel, msg.encode())
    simulator.AdvanceTo(0.02)
    context = hw.GetMyContextFromRoot(simulator.get_context())
    np.testing.assert_allclose(hw.GetOutputPort("panda.state_estimated").Eval(context)[:7], q)
    X = hw.GetOutputPort("X_WE_measured").Eval(context)
    np.testing.assert_allclose(X.GetAsMatrix4(), X_WE.GetAsMatrix4(), atol=1e-6)
    np.testing.assert_allclose(hw.GetOutputPort("wrench_E_measured").Eval(context),
                               np.concatenate([np.zeros(3), f_env_E]), atol=1e-5)
    np.testing.assert_allclose(hw.GetOutputPort("hand.state").Eval(context), [c.grasp_width, 1.0],
                               atol=1e-9)


def test_tared_sensor_message_adds_back_the_tare_pose_weight():
    from drake import lcmt_force_torque
    from pydrake.common.value import AbstractValue
    from pydrake.math import RollPitchYaw, RotationMatrix
    from screwlfd_drake.station.ft_message import FtMessageToWrench
    mass, p_cm = 0.8, np.array([0.0, 0.01, -0.06])
    X_ES = RigidTransform([0, 0, -0.13])
    R_tare = RotationMatrix.MakeXRotation(np.pi)
    system = FtMessageToWrench(X_ES, mass, p_cm, R_WE_tare=R_tare)
    context = system.CreateDefaultContext()
    # Tared at R_tare, then held still in another orientation, nothing touching:
    # the driver reports the change of the tool's weight between the two.
    R_now = RotationMatrix(RollPitchYaw(0.3, -0.4, 1.0))
    g = np.array([0, 0, -9.81])

    def weight_S(R_WE):
        f_E = mass * (R_WE.inverse() @ g)
        tau_E = np.cross(p_cm, f_E)
        R_SE = X_ES.inverse().rotation().matrix()
        f_S = R_SE @ f_E
        return np.cross(X_ES.inverse().translation(), f_S) + R_SE @ tau_E, f_S
    tau_now, f_now = weight_S(R_now)
    tau_tare, f_tare = weight_S(R_tare)
    msg = lcmt_force_torque()
    msg.fx, msg.fy, msg.fz = f_now - f_tare
    msg.tx, msg.ty, msg.tz = tau_now - tau_tare
    system.GetInputPort("lcmt_force_torque").FixValue(context, AbstractValue.Make(msg))
    system.GetInputPort("X_WE").FixValue(context, AbstractValue.Make(RigidTransform(R_now, [0.5, 0, 0.3])))
    np.testing.assert_allclose(system.get_output_port().Eval(context), np.zeros(6), atol=1e-9)
