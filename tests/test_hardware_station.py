"""The hardware station against a loopback driver on an in-process LCM (memq://)."""

import numpy as np
from pydrake.lcm import DrakeLcm
from pydrake.math import RotationMatrix
from pydrake.systems.analysis import Simulator

from drake import lcmt_panda_command, lcmt_panda_status, lcmt_schunk_wsg_status
from screwlfd_drake.station.hardware_station import (
    HardwareStationConfig, build_hardware_station, ft_message)
from screwlfd_drake.station.panda import Q_HOME, make_control_plant

PORTS_IN = {"panda.position", "hand.command"}
PORTS_OUT = {"panda.state_estimated", "X_WE_measured", "wrench_E_measured", "hand.state"}


class LoopbackDriver:
    """Stands in for drake-franka-driver: the arm goes where it is commanded."""

    def __init__(self, lcm, config, q0, wrench_S):
        self.lcm, self.config, self.q = lcm, config, np.array(q0)
        self.wrench_S = wrench_S
        self.commands = 0
        lcm.Subscribe(config.arm_command_channel, self._on_command)

    def _on_command(self, data):
        msg = lcmt_panda_command.decode(data)
        self.q = np.array(msg.joint_position)
        self.commands += 1

    def publish(self):
        status = lcmt_panda_status()
        status.num_joints = 7
        status.joint_position = list(self.q)
        for name in ("joint_position_desired", "joint_velocity", "joint_velocity_desired",
                     "joint_acceleration_desired", "joint_torque", "joint_torque_desired",
                     "joint_torque_external"):
            setattr(status, name, [0.0] * 7)
        self.lcm.Publish(self.config.arm_status_channel, status.encode())
        self.lcm.Publish(self.config.ft_channel, ft_message(self.wrench_S).encode())
        hand = lcmt_schunk_wsg_status()
        hand.actual_position_mm = 20.0
        self.lcm.Publish(self.config.hand_status_channel, hand.encode())


def test_ports_and_loopback_round_trip():
    lcm = DrakeLcm("memq://")
    config = HardwareStationConfig(tool_mass_kg=0.0)
    station, _ = build_hardware_station(config, lcm=lcm)
    names_in = {station.get_input_port(i).get_name() for i in range(station.num_input_ports())}
    names_out = {station.get_output_port(i).get_name() for i in range(station.num_output_ports())}
    assert names_in == PORTS_IN and names_out == PORTS_OUT

    # A pure force of 5 N along the sensor's z, which is E's z too (the hand
    # is turned about the flange axis only).
    driver = LoopbackDriver(lcm, config, Q_HOME, [0, 0, 0, 0, 0, 5.0])
    simulator = Simulator(station)
    context = simulator.get_mutable_context()
    q_cmd = Q_HOME + 0.01
    station.GetInputPort("panda.position").FixValue(context, q_cmd)
    station.GetInputPort("hand.command").FixValue(context, [1.0])
    for k in range(1, 6):
        driver.publish()
        simulator.AdvanceTo(0.002 * k)
    assert driver.commands > 0
    np.testing.assert_allclose(driver.q, q_cmd)
    state = station.GetOutputPort("panda.state_estimated").Eval(context)
    np.testing.assert_allclose(state[:7], q_cmd)
    plant, frame_E = make_control_plant()
    pc = plant.CreateDefaultContext()
    plant.SetPositions(pc, q_cmd)
    X_WE = station.GetOutputPort("X_WE_measured").Eval(context)
    assert X_WE.IsNearlyEqualTo(frame_E.CalcPoseInWorld(pc), 1e-12)
    wrench = station.GetOutputPort("wrench_E_measured").Eval(context)
    # The tool pushes the sensor with +5 N along z: the environment pushes the tool
    # with +5 N along E's z (the tool is in equilibrium, weight excluded here).
    np.testing.assert_allclose(wrench[3:], [0, 0, 5.0], atol=1e-9)
    np.testing.assert_allclose(station.GetOutputPort("hand.state").Eval(context), [0.02, 1.0])


def test_tool_weight_is_compensated_against_the_tare_pose():
    lcm = DrakeLcm("memq://")
    mass = 0.8
    config = HardwareStationConfig(tool_mass_kg=mass, tool_com_E=[0.0, 0.0, -0.05])
    plant, frame_E = make_control_plant()
    pc = plant.CreateDefaultContext()
    plant.SetPositions(pc, Q_HOME)
    X_WE_tare = frame_E.CalcPoseInWorld(pc)
    station, _ = build_hardware_station(config, lcm=lcm, X_WE_tare=X_WE_tare)
    from screwlfd_drake.station.hardware_station import _X_sensor_E
    X_SE = _X_sensor_E()
    g = np.array([0.0, 0.0, -9.81])
    p_com_E = np.array(config.tool_com_E)

    def free_tool_reading_S(X_WE):
        """What a real sensor reads for a hanging tool: its weight, moved to S."""
        f_E = X_WE.rotation().inverse().matrix() @ (mass * g)
        tau_E = np.cross(p_com_E, f_E)
        R_SE, p_SE = X_SE.rotation().matrix(), X_SE.translation()
        f_S = R_SE @ f_E
        return np.concatenate([R_SE @ tau_E + np.cross(p_SE, f_S), f_S])

    q_tilted = Q_HOME + np.array([0.0, 0.2, 0.0, 0.3, 0.4, -0.5, 0.3])
    plant.SetPositions(pc, q_tilted)
    X_WE_tilted = frame_E.CalcPoseInWorld(pc)
    tared = free_tool_reading_S(X_WE_tilted) - free_tool_reading_S(X_WE_tare)
    assert np.linalg.norm(tared[3:]) > 1.0  # the tilt does change the reading
    driver = LoopbackDriver(lcm, config, q_tilted, tared)
    simulator = Simulator(station)
    context = simulator.get_mutable_context()
    station.GetInputPort("panda.position").FixValue(context, q_tilted)
    station.GetInputPort("hand.command").FixValue(context, [0.0])
    driver.publish()
    simulator.AdvanceTo(0.002)
    # A free tool: the environment applies nothing, whatever the orientation.
    np.testing.assert_allclose(station.GetOutputPort("wrench_E_measured").Eval(context),
                               np.zeros(6), atol=1e-9)
    assert RotationMatrix(X_WE_tare.rotation()).matrix()[2, 2] < -0.99  # tared pointing down
