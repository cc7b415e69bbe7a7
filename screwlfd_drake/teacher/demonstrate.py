"""Scripted kinesthetic demonstrations, executed in the simulated station.

`record_demonstration(task_name, seed)` plays the task's script (script.py)
through the TeacherHand (compliant pose commands) -> DiffIK -> the station,
and records X_WE and the simulated F/T reading at 1 kHz into a
Demonstration with ground truth: contact_onset is the sample where the
teacher felt contact (its guarded touch ended), boundaries the samples where
its contact segments began. The fixture is at its nominal pose; the seed
varies the person (timing, speed profiles, misses, tremor, forces).
"""

import time
from dataclasses import dataclass

import numpy as np

from screwlfd_drake.demonstrations.demonstration import from_poses
from screwlfd_drake.demonstrations.editing import truncate
from screwlfd_drake.errors import UserError
from screwlfd_drake.station.panda import make_control_plant
from screwlfd_drake.tasks import make_task
from screwlfd_drake.teacher.hand import TeacherHand
from screwlfd_drake.teacher.motion import Tremor
from screwlfd_drake.tasks import task_info
from screwlfd_drake.teacher import script as scripts
from screwlfd_drake.station.cartesian_stage import make_pose_to_joint_stage
from screwlfd_drake.station.sim_station import build_sim_station
from screwlfd_drake.station.sim_station import make_simulator
from screwlfd_drake.station.replay import make_meshcat
from screwlfd_drake.station.replay import write_html_replay



@dataclass
class DemoReport:
    success: bool            # the task's forward success check at the end
    peak_force_N: float
    onset_force_N: float     # |F| at the ground-truth contact onset
    duration_s: float
    wall_time_s: float

    @property
    def real_time_factor(self):
        return self.duration_s / self.wall_time_s


def teacher_script(task_name):
    """The task's script: (task, rng) -> the teacher's phases."""
    return getattr(scripts, task_info(task_name).teacher_script)


def build_teacher_diagram(task, seed, config=None, meshcat=None):
    """(diagram, station, teacher, loggers) for one scripted demonstration."""
    from pydrake.systems.framework import DiagramBuilder
    from pydrake.systems.primitives import LogVectorOutput

    rng = np.random.default_rng(seed)
    builder = DiagramBuilder()
    X_WO = task.default_object_pose()
    station = build_sim_station(task, X_WO, config=config, meshcat=meshcat, builder=builder)
    stage, ik = make_pose_to_joint_stage(station.q0)
    builder.AddSystem(stage)
    station.diff_ik = ik
    teacher = builder.AddSystem(TeacherHand(teacher_script(task.name)(task, rng), X_WO,
                                            task.X_OE_start(False), Tremor(rng)))
    s = station.diagram
    builder.Connect(s.GetOutputPort("wrench_E_measured"), teacher.GetInputPort("wrench_E"))
    builder.Connect(teacher.GetOutputPort("X_WE_command"), stage.GetInputPort("X_WE_command"))
    builder.Connect(stage.GetOutputPort("panda.position"), s.GetInputPort("panda.position"))
    logs = {name: LogVectorOutput(port, builder, publish_period=1e-3) for name, port in (
        ("wrench", s.GetOutputPort("wrench_E_measured")),
        ("state", s.GetOutputPort("panda.state_estimated")),
        ("phase", teacher.GetOutputPort("phase")))}
    return builder.Build(), station, teacher, logs


def record_demonstration(task_name, seed=0, unfinished=None, html=None, config=None,
                         time_limit=40.0):
    """Runs the teacher; returns (Demonstration, DemoReport)."""
    task = make_task(task_name)
    if not task_info(task.name).teacher_script:
        raise UserError(f"no teacher script for task {task_name!r}")
    meshcat = None
    if html:
        meshcat = make_meshcat()
    diagram, station, teacher, logs = build_teacher_diagram(task, seed, config, meshcat)
    simulator = make_simulator(diagram, station)
    station.diff_ik.SetPositions(station.diff_ik.GetMyMutableContextFromRoot(
        simulator.get_mutable_context()), station.q0)
    if station.visualizer is not None:
        station.visualizer.StartRecording()
    context = simulator.get_mutable_context()
    teacher_context = teacher.GetMyContextFromRoot(context)
    n_phases = len(teacher.phases)
    start = time.perf_counter()
    while teacher.GetOutputPort("phase").Eval(teacher_context)[0] < n_phases:
        if context.get_time() >= time_limit:
            raise RuntimeError(f"teacher did not finish the {task_name} script in {time_limit} s")
        simulator.AdvanceTo(context.get_time() + 0.25)
    wall = time.perf_counter() - start
    plant_context = station.plant_context(context)
    success = task.forward_success(station.plant, plant_context)
    if html:
        write_html_replay(meshcat, station.visualizer, html)
    demo = _to_demonstration(teacher, logs, context)
    report = DemoReport(success, float(demo.force_norm().max()),
                        float(demo.force_norm()[demo.contact_onset]), float(demo.t[-1]), wall)
    if unfinished is not None:
        demo = truncate(demo, unfinished)
    return demo, report


def _to_demonstration(teacher, logs, context):
    wrench = logs["wrench"].FindLog(context)
    state = logs["state"].FindLog(context)
    phase = logs["phase"].FindLog(context).data()[0]
    t = wrench.sample_times()
    n = min(len(t), state.data().shape[1], len(phase))
    t, w, q, phase = t[:n], wrench.data()[:, :n].T, state.data()[:7, :n].T, phase[:n]
    plant, frame_E = make_control_plant()
    pc = plant.CreateDefaultContext()
    R = np.empty((n, 3, 3))
    p = np.empty((n, 3))
    for k in range(n):
        plant.SetPositions(pc, q[k])
        X = plant.CalcRelativeTransform(pc, plant.world_frame(), frame_E)
        R[k], p[k] = X.rotation().matrix(), X.translation()
    phases = teacher.phases
    guarded = next(i for i, ph in enumerate(phases) if ph.until_contact_N > 0)
    switch = int(np.argmax(phase > guarded))
    # The logged phase changes one sample after the reading that ended the
    # guarded move; the onset is that reading.
    force = np.linalg.norm(w[:, 3:], axis=1)
    onset = switch
    while onset > 0 and force[onset - 1] >= phases[guarded].until_contact_N:
        onset -= 1
    starts = [onset] + [int(np.argmax(phase >= i)) for i, ph in enumerate(phases) if ph.segment_start]
    # Drop the sample at t = 0 duplicated by the logger's initial publish, if any.
    keep = np.concatenate([[True], np.diff(t) > 0])
    if not keep.all():
        raise RuntimeError("logger produced repeated sample times")
    return from_poses(t, R, p, w[:, 3:], w[:, :3], boundaries=np.array(starts),
                      contact_onset=onset)
