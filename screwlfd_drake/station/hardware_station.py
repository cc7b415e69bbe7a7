"""The hardware station: the real Panda behind the same ports as the simulation.

Ports (identical names to build_sim_station's diagram):
  in  panda.position         7-vector joint position command (rad)
  in  hand.command           1-vector: 1 close and grasp, 0 open
  out panda.state_estimated  14-vector [q, v] measured
  out X_WE_measured          abstract RigidTransform (forward kinematics of q)
  out wrench_E_measured      6-vector [tx, ty, tz, fx, fy, fz], environment on
                             tool, in E about E's origin
  out hand.state             2-vector [finger opening m, grasp commanded 0/1]

Transport is LCM, the messages drake-franka-driver speaks: the arm on
`lcmt_panda_command` / `lcmt_panda_status` (position mode), the wrist sensor
on `lcmt_force_torque` (in the sensor frame S, tared by its driver), and the
hand on `lcmt_schunk_wsg_command` / `lcmt_schunk_wsg_status`, the one gripper
message pair Drake ships (a small bridge maps it to the Franka hand). Python
does not own the 1 kHz loop: the driver does; the diagram only publishes
commands and reads the latest status.
"""

from dataclasses import dataclass, field

from pydrake.lcm import DrakeLcm
from pydrake.manipulation import PandaCommandSender, PandaControlMode, PandaStatusReceiver
from pydrake.math import RigidTransform
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from pydrake.systems.lcm import LcmInterfaceSystem, LcmPublisherSystem, LcmSubscriberSystem
from pydrake.systems.primitives import Multiplexer

from drake import (lcmt_force_torque, lcmt_panda_command, lcmt_panda_status,
                   lcmt_schunk_wsg_command, lcmt_schunk_wsg_status)
from screwlfd_drake.station.forward_kinematics import ForwardKinematics
from screwlfd_drake.station.ft_receiver import FtReceiver
from screwlfd_drake.station.panda import FINGER_OPEN, make_control_plant


@dataclass
class HardwareStationConfig:
    lcm_url: str = ""                  # "" = Drake's default UDP multicast
    arm_command_channel: str = "PANDA_COMMAND"
    arm_status_channel: str = "PANDA_STATUS"
    ft_channel: str = "FT_SENSOR"
    hand_command_channel: str = "PANDA_HAND_COMMAND"
    hand_status_channel: str = "PANDA_HAND_STATUS"
    publish_period_s: float = 0.001
    # The tool distal of the sensor (hand + held object), for weight compensation.
    tool_mass_kg: float = 0.88
    tool_com_E: list = field(default_factory=lambda: [0.0, 0.0, -0.04])
    grasp_force_N: float = 40.0


class _HandBridge(LeafSystem):
    """hand.command (1 = close) <-> gripper LCM messages.

    @system
    name: HandBridge
    input_ports:
    - hand.command            (1-vector)
    - lcmt_schunk_wsg_status  (abstract)
    output_ports:
    - lcmt_schunk_wsg_command (abstract)
    - hand.state              (2-vector [opening m, commanded 0/1])
    @endsystem
    """

    def __init__(self, grasp_force_N):
        super().__init__()
        from pydrake.common.value import AbstractValue
        self._force = grasp_force_N
        self._command = self.DeclareVectorInputPort("hand.command", 1)
        self._status = self.DeclareAbstractInputPort(
            "lcmt_schunk_wsg_status", AbstractValue.Make(lcmt_schunk_wsg_status()))
        self.DeclareAbstractOutputPort(
            "lcmt_schunk_wsg_command", lambda: AbstractValue.Make(lcmt_schunk_wsg_command()),
            self._calc_command)
        self.DeclareVectorOutputPort("hand.state", 2, self._calc_state)

    def _closed(self, context):
        return self._command.Eval(context)[0] > 0.5

    def _calc_command(self, context, output):
        msg = lcmt_schunk_wsg_command()
        msg.utime = int(context.get_time() * 1e6)
        msg.target_position_mm = 0.0 if self._closed(context) else 2000.0 * FINGER_OPEN
        msg.force = self._force
        output.set_value(msg)

    def _calc_state(self, context, output):
        opening = self._status.Eval(context).actual_position_mm / 1000.0
        output.SetFromVector([opening, float(self._closed(context))])


def build_hardware_station(config=None, lcm=None, X_WBase=RigidTransform(),
                           X_WE_tare=None, builder=None):
    """The hardware station Diagram. Returns (diagram, lcm)."""
    config = config or HardwareStationConfig()
    if lcm is None:
        lcm = DrakeLcm(config.lcm_url) if config.lcm_url else DrakeLcm()
    inner = DiagramBuilder()
    inner.AddSystem(LcmInterfaceSystem(lcm))

    status_sub = inner.AddSystem(LcmSubscriberSystem.Make(
        config.arm_status_channel, lcmt_panda_status, lcm, use_cpp_serializer=True))
    status = inner.AddSystem(PandaStatusReceiver(7))
    inner.Connect(status_sub.get_output_port(), status.get_input_port())
    state = inner.AddSystem(Multiplexer([7, 7]))
    inner.Connect(status.GetOutputPort("position_measured"), state.get_input_port(0))
    inner.Connect(status.GetOutputPort("velocity_measured"), state.get_input_port(1))
    inner.ExportOutput(state.get_output_port(), "panda.state_estimated")

    sender = inner.AddSystem(PandaCommandSender(7, PandaControlMode.kPosition))
    command_pub = inner.AddSystem(LcmPublisherSystem.Make(
        config.arm_command_channel, lcmt_panda_command, lcm, config.publish_period_s,
        use_cpp_serializer=True))
    inner.Connect(sender.get_output_port(), command_pub.get_input_port())
    inner.ExportInput(sender.GetInputPort("position"), "panda.position")

    plant, frame_E = make_control_plant(X_WBase)
    fk = inner.AddSystem(ForwardKinematics(plant, frame_E))
    inner.Connect(status.GetOutputPort("position_measured"), fk.get_input_port())
    inner.ExportOutput(fk.get_output_port(), "X_WE_measured")

    ft_sub = inner.AddSystem(LcmSubscriberSystem.Make(config.ft_channel, lcmt_force_torque, lcm))
    X_SE = _X_sensor_E()
    ft = inner.AddSystem(FtReceiver(X_SE, config.tool_mass_kg, config.tool_com_E, X_WE_tare))
    inner.Connect(ft_sub.get_output_port(), ft.GetInputPort("lcmt_force_torque"))
    inner.Connect(fk.get_output_port(), ft.GetInputPort("X_WE"))
    inner.ExportOutput(ft.get_output_port(), "wrench_E_measured")

    hand = inner.AddSystem(_HandBridge(config.grasp_force_N))
    hand_sub = inner.AddSystem(LcmSubscriberSystem.Make(
        config.hand_status_channel, lcmt_schunk_wsg_status, lcm))
    hand_pub = inner.AddSystem(LcmPublisherSystem.Make(
        config.hand_command_channel, lcmt_schunk_wsg_command, lcm, config.publish_period_s))
    inner.Connect(hand_sub.get_output_port(), hand.GetInputPort("lcmt_schunk_wsg_status"))
    inner.Connect(hand.GetOutputPort("lcmt_schunk_wsg_command"), hand_pub.get_input_port())
    inner.ExportInput(hand.GetInputPort("hand.command"), "hand.command")
    inner.ExportOutput(hand.GetOutputPort("hand.state"), "hand.state")

    diagram = inner.Build()
    diagram.set_name("hardware_station")
    if builder is not None:
        builder.AddSystem(diagram)
    return diagram, lcm


def _X_sensor_E():
    """Pose of E in the sensor frame S, from our hand model."""
    from screwlfd_drake.station.panda import X_FLANGE_SENSOR, X_link8_E
    return X_FLANGE_SENSOR.inverse() @ X_link8_E()


def ft_message(wrench_S):
    """An lcmt_force_torque from a [tx, ty, tz, fx, fy, fz] reading in S (for drivers and tests)."""
    msg = lcmt_force_torque()
    msg.tx, msg.ty, msg.tz, msg.fx, msg.fy, msg.fz = (float(x) for x in wrench_S)
    return msg

