"""The paper's DMP baselines: the WHOLE demonstration as one DMP, with or without admittance.

"DMP only": the entire demonstrated trajectory, free space and contact, is
reproduced by one Cartesian DMP (the reverse skill: one DMP of the
time-reversed demonstration, started in contact). "DMP + admittance": the
same under the 6D admittance correction. Both stop at the demonstrated end,
which is why they cannot finish a task from an unfinished demonstration.
Wrench limits are the same as ours. Differences from the paper, ours: no
spiral search (the paper gives the baselines the same search as ours).
The hand opens and closes as the demonstration's gripper channel did, on
the DMP's clock (HandSchedule; the screw's regrasps), unless
`supervisor.dmp_replay_gripper` is off, which keeps it closed throughout
(the rows before decisions D5).

The controller has the ports of `controller.build_controller` that a trial
reads: in X_WE_measured, wrench_E_measured; out X_WE_command, hand.command,
mode, end_reason, primitive_index, theta (the last two constant zero: no
primitives).
"""

import numpy as np
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantVectorSource

from screwlfd_drake import geometry
from screwlfd_drake.baselines.dmp_supervisor import DmpBaselineSupervisor
from screwlfd_drake.learning.config import LearningConfig
from screwlfd_drake.learning.dmp import CartesianDmp
from screwlfd_drake.systems.cartesian_admittance import CartesianAdmittance
from screwlfd_drake.systems.dmp_source import DmpSource
from screwlfd_drake.systems.hand_schedule import HandSchedule, hand_schedule
from screwlfd_drake.systems.wrench_safety import WrenchSafety


def learn_whole_dmp(trace, direction, config=None):
    """One DMP over the whole (smoothed) demonstration, or over its time reversal."""
    cfg = config or LearningConfig()
    t = trace.demo.t
    quat = geometry.quaternion_sign_continuity(geometry.rotation_to_quaternion(trace.R))
    p = trace.p
    if direction == "reverse":
        p, quat = p[::-1], quat[::-1]
    return CartesianDmp.learn(t, p, quat, cfg.dmp)


def whole_demonstration_hand_schedules(trace):
    """{"forward": ..., "reverse": ...} switch lists of the demonstration's
    gripper channel on the whole-demonstration DMPs' clocks; {} if it has no
    channel or never opens (the hand stays closed anyway)."""
    closed = trace.demo.gripper_closed
    if closed is None or np.all(np.asarray(closed) > 0.5):
        return {}
    return {d: hand_schedule(trace.demo.t, closed, d) for d in ("forward", "reverse")}


def build_dmp_controller(dmp, with_admittance, config, schedule=None):
    """The baseline controller Diagram around `dmp` (ControllerConfig `config`);
    `schedule` the hand's (hand_schedule), None or replay off: always closed."""
    dt = config.timestep_s
    b = DiagramBuilder()
    supervisor = b.AddNamedSystem("supervisor", DmpBaselineSupervisor(
        with_admittance, config.supervisor.timeout_s, dt))
    source = b.AddNamedSystem("dmp", DmpSource(dmp, dt))
    safety = b.AddNamedSystem("wrench_safety", WrenchSafety(config.limits, dt))
    admittance = b.AddNamedSystem("cartesian_admittance",
                                  CartesianAdmittance(config.admittance_6d, dt))
    b.Connect(supervisor.GetOutputPort("dmp_enable"), source.GetInputPort("enable"))
    b.Connect(source.GetOutputPort("done"), supervisor.GetInputPort("dmp_done"))
    b.Connect(safety.GetOutputPort("abort"), supervisor.GetInputPort("abort"))
    b.Connect(source.GetOutputPort("X_WE_desired"), admittance.GetInputPort("X_WE_desired"))
    b.Connect(supervisor.GetOutputPort("admittance_mode"), admittance.GetInputPort("mode"))
    b.ExportInput(source.GetInputPort("X_WE_start"), "X_WE_measured")
    b.ExportInput(safety.GetInputPort("wrench_E"), "wrench_E_measured")
    b.ConnectInput("wrench_E_measured", admittance.GetInputPort("wrench_E"))
    b.ExportOutput(admittance.GetOutputPort("X_WE_command"), "X_WE_command")
    b.ExportOutput(supervisor.GetOutputPort("mode"), "mode")
    b.ExportOutput(supervisor.GetOutputPort("end_reason"), "end_reason")
    if schedule and config.supervisor.dmp_replay_gripper:
        hand = b.AddNamedSystem("hand_schedule", HandSchedule(schedule, dt))
        b.Connect(supervisor.GetOutputPort("dmp_enable"), hand.GetInputPort("enable"))
        b.ExportOutput(hand.GetOutputPort("hand.command"), "hand.command")
    else:
        closed = b.AddNamedSystem("hand_closed", ConstantVectorSource(np.ones(1)))
        b.ExportOutput(closed.get_output_port(), "hand.command")
    zero = b.AddNamedSystem("no_primitives", ConstantVectorSource(np.zeros(1)))
    b.ExportOutput(zero.get_output_port(), "primitive_index")
    b.ExportOutput(zero.get_output_port(), "theta")
    diagram = b.Build()
    diagram.set_name("dmp_admittance_controller" if with_admittance else "dmp_controller")
    return diagram
