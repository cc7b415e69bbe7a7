"""Simulation speed: real-time factor of the station per task, and what limits it.

The DiffIK stage alone, then per task: the station alone holding the arm
still (the plant with SAP, the F/T sensor, hand and pose systems), the teacher's full
demonstration (station + DiffIK + the Python TeacherHand at 1 kHz), and,
under cProfile, the share of the demonstration's time spent inside our
Python LeafSystem callbacks (cProfile slows Python, so that share is an
upper bound).
"""

import cProfile
import pstats
import time
from screwlfd_drake.station.sim_station import build_sim_station, make_simulator
from screwlfd_drake.tasks import TASK_NAMES, make_task, task_info
from screwlfd_drake.station.cartesian_stage import make_pose_to_joint_stage
from screwlfd_drake.station.panda import Q_HOME, make_control_plant
from screwlfd_drake.teacher.demonstrate import record_demonstration

TITLE = "Simulation (station real-time factor)"
# The tasks whose demonstrations the TeacherHand plays from a script.
TASKS = [name for name in TASK_NAMES if task_info(name).teacher_script]


def station_rtf(task_name, duration):
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantVectorSource

    builder = DiagramBuilder()
    station = build_sim_station(make_task(task_name), builder=builder)
    q = builder.AddSystem(ConstantVectorSource(station.q0))
    builder.Connect(q.get_output_port(), station.diagram.GetInputPort("panda.position"))
    simulator = make_simulator(builder.Build(), station)
    start = time.perf_counter()
    simulator.AdvanceTo(duration)
    return duration / (time.perf_counter() - start)


def diff_ik_rtf(duration, kind="drake"):
    """The Cartesian-to-joint stage alone (DiffIK at 1 kHz; `kind` as
    controller.diff_ik), tracking a fixed pose."""
    from pydrake.common.value import AbstractValue
    from pydrake.math import RigidTransform
    from pydrake.systems.analysis import Simulator
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import ConstantValueSource

    plant, frame_E = make_control_plant()
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, Q_HOME)
    X = plant.CalcRelativeTransform(context, plant.world_frame(), frame_E)
    builder = DiagramBuilder()
    stage, ik = make_pose_to_joint_stage(Q_HOME, kind=kind)
    builder.AddSystem(stage)
    target = RigidTransform(X.rotation(), X.translation() + [0.01, 0.0, 0.0])
    source = builder.AddSystem(ConstantValueSource(AbstractValue.Make(target)))
    builder.Connect(source.get_output_port(), stage.GetInputPort("X_WE_command"))
    simulator = Simulator(builder.Build())
    ik.SetPositions(ik.GetMyMutableContextFromRoot(simulator.get_mutable_context()), Q_HOME)
    start = time.perf_counter()
    simulator.AdvanceTo(duration)
    return duration / (time.perf_counter() - start)


def python_share(task_name, seed):
    """Fraction of a demonstration's wall time inside screwlfd_drake Python code."""
    profile = cProfile.Profile()
    profile.enable()
    record_demonstration(task_name, seed)
    profile.disable()
    stats = pstats.Stats(profile)
    total = stats.total_tt
    ours = sum(tt for (file, _, _), (_, _, tt, _, _) in stats.stats.items()
               if "screwlfd_drake" in file and "/bench/" not in file)
    return ours / total


def run(quick):
    # (The load average, beside the CPU calibration, is the command's first row.)
    rows = [("DiffIK stage alone (controller side, 1 kHz)",
             f"{diff_ik_rtf(1.0 if quick else 3.0):.1f}x real time")]
    for name in TASKS:
        rows.append((f"{name}: station alone, arm held still (1 ms SAP, F/T, hand)",
                     f"{station_rtf(name, 1.0 if quick else 3.0):.2f}x real time"))
        demo, report = record_demonstration(name, 0)
        rows.append((f"{name}: teacher demonstration, station + DiffIK + TeacherHand "
                     f"({report.duration_s:.1f} s simulated)",
                     f"{report.real_time_factor:.2f}x real time"))
        if not quick:
            rows.append((f"{name}: wall time inside our Python systems (cProfile, upper bound)",
                         f"{100 * python_share(name, 0):.0f} %"))
    return rows
