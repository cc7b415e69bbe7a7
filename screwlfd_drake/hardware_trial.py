"""A trial on the real robot: the same controller, the hardware station instead of the plant.

    hardware station (LCM: drake-franka-driver, wrist sensor, hand bridge)
        ──X_WE_measured, wrench_E_measured──► controller ──X_WE_command──► DiffIK
        ◄──────────────── panda.position, hand.command ─────────────────────┘

The diagram runs in real time; Franka's 1 kHz loop stays in the driver. There
is no plant state to check the task on, so success here is the controller's
own verdict (the skill completed); the person at the robot confirms the
task. With `loopback=True` a stand-in driver (station/loopback_driver.py)
answers on an in-process LCM: a dry run of the whole pipeline without a
robot or a network.
"""

import time

import numpy as np
from pydrake.lcm import DrakeLcm
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.lcm import LcmInterfaceSystem

from screwlfd_drake.errors import UserError
from screwlfd_drake.experiment import add_controller, collect_log, learn_experiment_skill, trial_result
from screwlfd_drake.skill_run import advance_until_skill_ends
from screwlfd_drake.systems.modes import EndReason


def wait_for_joint_positions(lcm, channel, timeout_s=5.0):
    """The arm's joint positions from its first status message on `channel`."""
    from drake import lcmt_panda_status
    received = []
    # (pydrake's Subscribe keeps the subscription for the LCM's lifetime; later
    # messages only append to a list nobody reads.)
    lcm.Subscribe(channel, lambda data: received.append(
        np.array(lcmt_panda_status.decode(data).joint_position)))
    deadline = time.monotonic() + timeout_s
    while not received and time.monotonic() < deadline:
        lcm.HandleSubscriptions(50)
    if not received:
        raise UserError(f"no robot status on LCM channel {channel} within {timeout_s:.0f} s "
                        "(is drake-franka-driver running?)")
    return received[0]


def build_hardware_diagram(e, skill, lcm, q0, config=None, loopback=False):
    """(diagram, controller, ik, loggers) of a trial on the hardware station."""
    from screwlfd_drake.station.hardware_station import (
        HardwareStationConfig, build_hardware_station)
    config = config or HardwareStationConfig()
    builder = DiagramBuilder()
    builder.AddSystem(LcmInterfaceSystem(lcm))
    station = builder.AddSystem(build_hardware_station(lcm, config))
    if loopback:
        from screwlfd_drake.station.loopback_driver import build_loopback_driver
        builder.AddSystem(build_loopback_driver(lcm, config, q0))
    controller, ik, loggers = add_controller(builder, station, skill, e, q0, simulated=False)
    diagram = builder.Build()
    diagram.set_name(f"{e.task}_{e.direction}_hardware")
    return diagram, controller, ik, loggers


def run_hardware_trial(e, skill=None, lcm=None, loopback=False, q0=None, realtime_rate=1.0,
                       progress=False):
    """Runs one experiment on the hardware station; returns its TrialResult.

    q0: the arm's joint positions now; read from the driver's status if None
    (for a loopback run, the joint positions the stand-in starts at).
    """
    from screwlfd_drake.station.hardware_station import HardwareStationConfig
    skill = skill if skill is not None else learn_experiment_skill(e)
    config = HardwareStationConfig(wait_for_first_message_s=5.0)
    if lcm is None:
        lcm = DrakeLcm("memq://") if loopback else DrakeLcm()
    if q0 is None:
        if loopback:
            raise UserError("a loopback run needs the joint positions to start at (q0)")
        q0 = wait_for_joint_positions(lcm, config.panda_status_channel)
    diagram, controller, ik, loggers = build_hardware_diagram(e, skill, lcm, q0, config, loopback)
    if loopback:
        from screwlfd_drake.station.loopback_driver import publish_first_messages
        publish_first_messages(lcm, config, q0)
    simulator = Simulator(diagram)
    simulator.set_target_realtime_rate(realtime_rate)
    context = simulator.get_mutable_context()
    ik.SetPositions(ik.GetMyMutableContextFromRoot(context), q0)
    simulator.Initialize()
    wall = advance_until_skill_ends(simulator, controller, e.simulation.duration_s,
                                    progress=progress)
    controller_context = controller.GetMyContextFromRoot(context)
    end_port = controller.GetOutputPort("end_reason")
    reason = EndReason(int(end_port.Eval(controller_context)[0]))
    log = collect_log(loggers, context)
    return trial_result(e, skill, log, reason, reason == EndReason.COMPLETED,
                        context.get_time(), wall)
