"""A stand-in for drake-franka-driver and the hand bridge, for dry runs and tests.

The arm goes exactly where it is commanded (its status echoes the last
position command), the hand reports the width it was sent, and the wrist
sensor reports the load of a tool hanging free (its weight, in the sensor
frame, for the commanded pose), so nothing is touching it. It talks
the same LCM messages as the real drivers, so the hardware station and
everything above it run unchanged; use it on `DrakeLcm("memq://")`, which
never touches the network.

Its status and sensor messages go out on a wire of their own (a second
memq:// LCM) and reach the station through a StreamRelay, whose switches
(`StreamSwitch`: pause, delay or rewind a channel for a while) stand in for
a driver or a cable that fails.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.trajectories import PiecewisePolynomial
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.lcm import LcmPublisherSystem, LcmSubscriberSystem
from pydrake.systems.primitives import ConstantVectorSource, Multiplexer, TrajectorySource
from screwlfd_drake.station.hardware_station import tool_mass_properties
from screwlfd_drake.station.panda import X_FLANGE_SENSOR, X_link8_E, make_control_plant
from screwlfd_drake.station.stream_relay import StreamRelay


class FreeToolSensor(LeafSystem):
    """The wrist sensor's message for the tool under its weight (and a wrench).

    @system
    name: FreeToolSensor
    input_ports:
    - q                  (7-vector, the arm's joint positions)
    - wrench_E           (6-vector, only with with_wrench=True)
    output_ports:
    - lcmt_force_torque  (abstract: the tool's load in S, about S)
    @endsystem

    The load is the tool's weight (for the pose at q) plus the environment's
    wrench on the tool `wrench_E` ([tx, ty, tz, fx, fy, fz], in E about E;
    zero without the input: a free tool), moved to the sensor frame S: the
    inverse of FtMessageToWrench. Stamped with the time in microseconds.
    """

    def __init__(self, gravity=9.81, with_wrench=False):
        super().__init__()
        from drake import lcmt_force_torque
        self._plant, self._frame_E = make_control_plant()
        self._plant_context = self._plant.CreateDefaultContext()
        self._mass, self._p_E_cm = tool_mass_properties()
        self._X_SE = (X_link8_E().inverse() @ X_FLANGE_SENSOR).inverse()
        self._g = gravity
        self._q = self.DeclareVectorInputPort("q", 7)
        self._wrench = self.DeclareVectorInputPort("wrench_E", 6) if with_wrench else None
        self.DeclareAbstractOutputPort(
            "lcmt_force_torque", lambda: AbstractValue.Make(lcmt_force_torque()), self._calc)

    def _calc(self, context, output):
        self._plant.SetPositions(self._plant_context, self._q.Eval(context))
        R_WE = self._frame_E.CalcPoseInWorld(self._plant_context).rotation()
        weight_E = self._mass * (R_WE.inverse() @ np.array([0.0, 0.0, -self._g]))
        tau_E, f_E = np.cross(self._p_E_cm, weight_E), weight_E
        if self._wrench is not None:
            w = self._wrench.Eval(context)
            tau_E, f_E = tau_E + w[:3], f_E + w[3:]
        R_SE, p_SE = self._X_SE.rotation(), self._X_SE.translation()
        f_S = R_SE @ f_E
        tau_S = R_SE @ tau_E + np.cross(p_SE, f_S)
        msg = output.get_mutable_value()
        msg.timestamp = round(context.get_time() * 1e6)
        msg.fx, msg.fy, msg.fz = (float(x) for x in f_S)
        msg.tx, msg.ty, msg.tz = (float(x) for x in tau_S)


@dataclass
class Playback:
    """What a teacher did, for the loopback driver to report instead of
    echoing commands: from time 0, sample k of t - t[0]."""

    t: np.ndarray          # (N,) s
    q: np.ndarray          # (N, 7) joint positions, rad
    wrench_E: np.ndarray   # (N, 6) environment on tool, [tx, ty, tz, fx, fy, fz] in E
    opening: np.ndarray    # (N,) finger opening, m


def build_loopback_driver(lcm, config, q0, period=1e-3, publish_sensor=True, switches=(),
                          playback=None):
    """Diagram publishing arm and hand status for the commands on `lcm`.

    q0: what the arm reports before its first command. publish_sensor: also
    the free tool's sensor message (off: the caller publishes its own).
    switches: StreamSwitches applied to the status and sensor channels.
    playback: a Playback the arm, sensor and hand report instead (commands
    are then not listened to).
    Returns the Diagram; add it beside the hardware station (and an
    LcmInterfaceSystem) in one builder.
    """
    from pydrake.lcm import DrakeLcm
    wire = DrakeLcm("memq://")
    from drake import (lcmt_force_torque, lcmt_panda_command, lcmt_panda_status,
                       lcmt_schunk_wsg_command, lcmt_schunk_wsg_status)
    from pydrake.manipulation import (PandaCommandReceiver, PandaControlMode, PandaStatusSender,
                                      SchunkWsgCommandReceiver, SchunkWsgStatusSender)
    b = DiagramBuilder()
    if playback is not None:
        t = np.asarray(playback.t, float) - playback.t[0]

        def source(values):
            return b.AddSystem(TrajectorySource(PiecewisePolynomial.FirstOrderHold(
                t, np.asarray(values, float).reshape(len(t), -1).T))).get_output_port()
        q_port, hand_port = source(playback.q), source(playback.opening)
    else:
        commands = b.AddSystem(LcmSubscriberSystem.Make(
            config.panda_command_channel, lcmt_panda_command, lcm, use_cpp_serializer=True))
        receiver = b.AddSystem(PandaCommandReceiver(7, PandaControlMode.kPosition))
        b.Connect(commands.get_output_port(), receiver.GetInputPort("lcmt_panda_command"))
        b.Connect(b.AddSystem(ConstantVectorSource(np.asarray(q0, float))).get_output_port(),
                  receiver.GetInputPort("position_measured"))
        q_port = receiver.get_output_port()
        hand_commands = b.AddSystem(LcmSubscriberSystem.Make(
            config.hand_command_channel, lcmt_schunk_wsg_command, lcm, use_cpp_serializer=True))
        hand = b.AddSystem(SchunkWsgCommandReceiver())
        b.Connect(hand_commands.get_output_port(), hand.get_input_port())
        hand_port = hand.GetOutputPort("position")
    status = b.AddSystem(PandaStatusSender(7))
    zeros = b.AddSystem(ConstantVectorSource(np.zeros(7)))
    for name in ("position_commanded", "position_measured"):
        b.Connect(q_port, status.GetInputPort(name))
    for name in ("velocity_commanded", "velocity_measured", "acceleration_commanded",
                 "torque_commanded", "torque_measured", "torque_external"):
        b.Connect(zeros.get_output_port(), status.GetInputPort(name))
    b.Connect(status.get_output_port(), b.AddSystem(LcmPublisherSystem.Make(
        config.panda_status_channel, lcmt_panda_status, wire, publish_period=period,
        use_cpp_serializer=True)).get_input_port())

    if publish_sensor:
        sensor = b.AddSystem(FreeToolSensor(with_wrench=playback is not None))
        b.Connect(q_port, sensor.GetInputPort("q"))
        if playback is not None:
            b.Connect(source(playback.wrench_E), sensor.GetInputPort("wrench_E"))
        b.Connect(sensor.get_output_port(), b.AddSystem(LcmPublisherSystem.Make(
            config.ft_channel, lcmt_force_torque, wire, publish_period=period)).get_input_port())

    hand_state = b.AddSystem(Multiplexer([1, 1]))
    b.Connect(hand_port, hand_state.get_input_port(0))
    b.Connect(b.AddSystem(ConstantVectorSource([0.0])).get_output_port(),
              hand_state.get_input_port(1))
    hand_status = b.AddSystem(SchunkWsgStatusSender())
    b.Connect(hand_state.get_output_port(), hand_status.GetInputPort("u0"))
    b.Connect(b.AddSystem(ConstantVectorSource([config.gripper_force_limit])).get_output_port(),
              hand_status.GetInputPort("u1"))
    b.Connect(hand_status.get_output_port(), b.AddSystem(LcmPublisherSystem.Make(
        config.hand_status_channel, lcmt_schunk_wsg_status, wire, publish_period=period,
        use_cpp_serializer=True)).get_input_port())
    b.AddSystem(StreamRelay(wire, lcm, [config.panda_status_channel, config.ft_channel,
                                        config.hand_status_channel], switches, period))
    diagram = b.Build()
    diagram.set_name("loopback_driver")
    return diagram


def publish_first_messages(lcm, config, q0, wrench_E=None):
    """What a running driver would already have sent: one arm status at q0 and
    the tool's sensor message under `wrench_E` (default: free), stamped 0,
    for the station's initialization wait."""
    from drake import lcmt_panda_status
    status = lcmt_panda_status()
    status.num_joints = 7
    status.joint_position = [float(x) for x in q0]
    for name in ("joint_position_desired", "joint_velocity", "joint_velocity_desired",
                 "joint_acceleration_desired", "joint_torque", "joint_torque_desired",
                 "joint_torque_external"):
        setattr(status, name, [0.0] * 7)
    lcm.Publish(config.panda_status_channel, status.encode())
    sensor = FreeToolSensor(with_wrench=True)
    context = sensor.CreateDefaultContext()
    sensor.GetInputPort("q").FixValue(context, np.asarray(q0, float))
    sensor.GetInputPort("wrench_E").FixValue(
        context, np.zeros(6) if wrench_E is None else np.asarray(wrench_E, float))
    lcm.Publish(config.ft_channel, sensor.get_output_port().Eval(context).encode())
