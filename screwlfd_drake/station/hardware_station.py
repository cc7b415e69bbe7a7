"""The hardware station: the same ports as the simulated one, over LCM.

  in  panda.position         -> PandaCommandSender (position mode) -> PANDA_COMMAND
  in  hand.command           -> gripper width -> SchunkWsgCommandSender -> HAND_COMMAND
  out panda.state_estimated  <- PANDA_STATUS (position and velocity measured)
  out X_WE_measured          <- forward kinematics of the measured joints
  out wrench_E_measured      <- FT_SENSOR (lcmt_force_torque), tool weight removed
  out hand.state             [opening m, grasp commanded 0/1] <- HAND_STATUS
  out fault                  a watchdog.Stream code (0 none), latched
  out fault_kind, fault_age  watchdog.FaultKind code; the stream's age, s
  out stamps                 the stamps of the three streams' current messages, s

The StreamWatchdog sits between the command inputs and their senders: if
PANDA_STATUS, FT_SENSOR or HAND_STATUS is older than its max age
(HardwareStationConfig) or its stamps go backwards, the station sends the
last joint and hand command from then on, whatever comes in, until it is
rebuilt. With `commands=False` (recording a demonstration while the driver
guides the arm) nothing is ever sent: no command inputs, no publishers, and
hand.state's second entry is 0 (nothing commanded).

drake-franka-driver speaks lcmt_panda_command/status and owns Franka's 1 kHz
loop; the gripper is driven with Drake's lcmt_schunk_wsg_* messages (a
small bridge maps them to the Franka hand). Add an LcmInterfaceSystem for
`lcm` to the outer diagram (or call lcm.HandleSubscriptions) so messages
are received.
"""


import numpy as np
from pydrake.math import RollPitchYaw, RotationMatrix
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.lcm import LcmPublisherSystem, LcmSubscriberSystem
from pydrake.systems.primitives import (AffineSystem, ConstantVectorSource, Demultiplexer,
                                        Multiplexer)

from screwlfd_drake.station.config import HardwareStationConfig
from screwlfd_drake.station.fk_pose import ForwardKinematicsPose
from screwlfd_drake.station.ft_message import FtMessageToWrench
from screwlfd_drake.station.watchdog import StreamWatchdog
from screwlfd_drake.station.panda import FINGER_OPEN, X_FLANGE_SENSOR, X_link8_E, make_control_plant
from screwlfd_drake.station.panda import HAND_URL, make_parser


def tool_mass_properties():
    """Mass and centre of mass (in E) of everything beyond the sensor's plate."""
    from pydrake.multibody.plant import MultibodyPlant
    plant = MultibodyPlant(0.0)
    hand, = make_parser(plant).AddModels(url=HAND_URL)
    plant.Finalize()
    context = plant.CreateDefaultContext()
    E = plant.GetFrameByName("panda_hand_tcp")
    bodies = [plant.get_body(i) for i in plant.GetBodyIndices(hand)
              if plant.get_body(i).name() != "ft_sensor"]
    mass = sum(b.get_mass(context) for b in bodies)
    moment = sum(b.get_mass(context) * (plant.CalcRelativeTransform(context, E, b.body_frame())
                                        @ b.CalcCenterOfMassInBodyFrame(context)) for b in bodies)
    return mass, moment / mass


def build_hardware_station(lcm, config=None, commands=True):
    """The hardware station Diagram on `lcm` (e.g. DrakeLcm() or DrakeLcm("memq://"));
    `commands=False`: receive only (see the module docstring)."""
    from drake import (lcmt_force_torque, lcmt_panda_command, lcmt_panda_status,
                       lcmt_schunk_wsg_command, lcmt_schunk_wsg_status)
    from pydrake.manipulation import (PandaCommandSender, PandaControlMode, PandaStatusReceiver,
                                      SchunkWsgCommandSender, SchunkWsgStatusReceiver)
    config = config or HardwareStationConfig()
    b = DiagramBuilder()
    period = config.publish_period

    watchdog = b.AddSystem(StreamWatchdog(
        [config.panda_status_max_age_s, config.ft_max_age_s, config.hand_status_max_age_s],
        period_s=period))
    for name in ("fault", "fault_kind", "fault_age", "stamps"):
        b.ExportOutput(watchdog.GetOutputPort(name), name)
    # Python-serialized copies of the status streams, for their stamps.
    for port, channel, message in (("panda_status", config.panda_status_channel, lcmt_panda_status),
                                   ("hand_status", config.hand_status_channel,
                                    lcmt_schunk_wsg_status)):
        stamp_sub = b.AddNamedSystem(f"{channel}_stamps",
                                     LcmSubscriberSystem.Make(channel, message, lcm))
        b.Connect(stamp_sub.get_output_port(), watchdog.GetInputPort(port))
    if commands:
        sender = b.AddSystem(PandaCommandSender(7, PandaControlMode.kPosition))
        b.ExportInput(watchdog.GetInputPort("position_command"), "panda.position")
        b.Connect(watchdog.GetOutputPort("position_command_out"), sender.get_input_port())
        pub = b.AddSystem(LcmPublisherSystem.Make(
            config.panda_command_channel, lcmt_panda_command, lcm, publish_period=period,
            use_cpp_serializer=True))
        b.Connect(sender.get_output_port(), pub.get_input_port())
    else:
        b.Connect(b.AddSystem(ConstantVectorSource(np.zeros(7))).get_output_port(),
                  watchdog.GetInputPort("position_command"))
        b.Connect(b.AddSystem(ConstantVectorSource([0.0])).get_output_port(),
                  watchdog.GetInputPort("hand_command"))

    wait = config.wait_for_first_message_s
    sub = b.AddSystem(LcmSubscriberSystem.Make(
        config.panda_status_channel, lcmt_panda_status, lcm, use_cpp_serializer=True,
        wait_for_message_on_initialization_timeout=wait))
    status = b.AddSystem(PandaStatusReceiver(7))
    b.Connect(sub.get_output_port(), status.get_input_port())
    state = b.AddSystem(Multiplexer([7, 7]))
    b.Connect(status.GetOutputPort("position_measured"), state.get_input_port(0))
    b.Connect(status.GetOutputPort("velocity_measured"), state.get_input_port(1))
    b.ExportOutput(state.get_output_port(), "panda.state_estimated")

    plant, frame_E = make_control_plant()
    fk = b.AddSystem(ForwardKinematicsPose(plant, frame_E))
    b.Connect(status.GetOutputPort("position_measured"), fk.get_input_port())
    b.ExportOutput(fk.get_output_port(), "X_WE_measured")

    ft_sub = b.AddSystem(LcmSubscriberSystem.Make(
        config.ft_channel, lcmt_force_torque, lcm, wait_for_message_on_initialization_timeout=wait))
    X_ES = X_link8_E().inverse() @ X_FLANGE_SENSOR
    mass, p_cm = tool_mass_properties()
    tare = (RotationMatrix(RollPitchYaw(config.ft_tare_rpy)) if config.ft_tare_rpy else None)
    ft = b.AddSystem(FtMessageToWrench(X_ES, mass, p_cm, config.ft_bias, R_WE_tare=tare))
    b.Connect(ft_sub.get_output_port(), ft.GetInputPort("lcmt_force_torque"))
    b.Connect(ft_sub.get_output_port(), watchdog.GetInputPort("ft_sensor"))
    b.Connect(fk.get_output_port(), ft.GetInputPort("X_WE"))
    b.ExportOutput(ft.get_output_port(), "wrench_E_measured")

    open_width = 2 * FINGER_OPEN
    hand_sub = b.AddSystem(LcmSubscriberSystem.Make(config.hand_status_channel,
                                                    lcmt_schunk_wsg_status, lcm,
                                                    use_cpp_serializer=True))
    wsg_status = b.AddSystem(SchunkWsgStatusReceiver())
    b.Connect(hand_sub.get_output_port(), wsg_status.get_input_port())
    split = b.AddSystem(Demultiplexer([1, 1]))
    b.Connect(wsg_status.GetOutputPort("state"), split.get_input_port())
    hand_state = b.AddSystem(Multiplexer([1, 1]))
    b.Connect(split.get_output_port(0), hand_state.get_input_port(0))
    b.ExportOutput(hand_state.get_output_port(), "hand.state")
    if not commands:
        b.Connect(b.AddSystem(ConstantVectorSource([0.0])).get_output_port(),
                  hand_state.get_input_port(1))
        diagram = b.Build()
        diagram.set_name("hardware_station_receive_only")
        return diagram

    # hand.command 1 -> the grasp width, 0 -> fully open.
    width = b.AddSystem(AffineSystem(D=[[config.grasp_width - open_width]], y0=[open_width]))
    b.Connect(watchdog.GetOutputPort("hand_command_out"), width.get_input_port())
    wsg = b.AddSystem(SchunkWsgCommandSender(config.gripper_force_limit))
    b.Connect(width.get_output_port(), wsg.GetInputPort("position"))
    hand_pub = b.AddSystem(LcmPublisherSystem.Make(config.hand_command_channel,
                                                   lcmt_schunk_wsg_command, lcm, use_cpp_serializer=True,
                                                   publish_period=period))
    b.Connect(wsg.get_output_port(), hand_pub.get_input_port())
    # One input feeds the watchdog (then the width) and the grasp flag of hand.state.
    b.ExportInput(watchdog.GetInputPort("hand_command"), "hand.command")
    b.ConnectInput("hand.command", hand_state.get_input_port(1))
    diagram = b.Build()
    diagram.set_name("hardware_station")
    return diagram
