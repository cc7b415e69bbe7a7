"""Controller cost per 1 ms tick: every LeafSystem but the plant.

The forward controller of a skill learned from a bundled demonstration,
plus the Cartesian-to-joint stage (DiffIK), is driven by a playback of that
same demonstration's measured pose and wrench, so it passes through its real
modes (free space, contact, primitives) without a plant. Each tick is one
`AdvanceTo(t + 1 ms)`, timed from outside: this is what the same diagram
would cost per control cycle on hardware. The online screw adaptation
(controller.adaptation, issue 13) is timed off and on, one after the other
in the same run, on the peg's translations and on the screw's turns, and
its fit event alone with a full window (what it adds to the tick it lands on).
"""

import dataclasses
import time

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder, LeafSystem
from screwlfd_drake.controller.diagram import build_controller_for_skill
from screwlfd_drake.controller.config import AdaptationConfig, controller_config_for_task
from screwlfd_drake.station.cartesian_stage import make_pose_to_joint_stage
from screwlfd_drake.station.ik import solve_ik
from screwlfd_drake.station.panda import Q_HOME, make_control_plant
from screwlfd_drake.tasks import bundled_demonstration_path, make_task
from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.learning.screw_fit import Primitive
from screwlfd_drake.learning.skill import learn
from screwlfd_drake.systems.modes import SkillMode
from screwlfd_drake.systems.online_screw_adaptation import OnlineScrewAdaptation
from screwlfd_drake import geometry

TITLE = "Controller cost per 1 ms tick (all LeafSystems but the plant)"


class DemoPlayback(LeafSystem):
    """A demonstration's X_WE and wrench_E as ports, sample by sample.

    @system
    name: DemoPlayback
    output_ports:
    - X_WE      (abstract RigidTransform)
    - wrench_E  (6-vector [tx, ty, tz, fx, fy, fz])
    @endsystem
    """

    def __init__(self, demo):
        super().__init__()
        R = geometry.quaternion_to_rotation(demo.quat_WE)
        self._poses = [geometry.to_rigid_transform(R[i], demo.p_WE[i]) for i in range(len(R))]
        self._wrench = np.hstack([demo.torque_E, demo.force_E])
        self._t = demo.t - demo.t[0]
        self.DeclareAbstractOutputPort("X_WE", lambda: AbstractValue.Make(RigidTransform()),
                                       self._calc_pose)
        self.DeclareVectorOutputPort("wrench_E", 6, self._calc_wrench)

    def _index(self, context):
        return min(int(np.searchsorted(self._t, context.get_time())), len(self._t) - 1)

    def _calc_pose(self, context, output):
        output.set_value(self._poses[self._index(context)])

    def _calc_wrench(self, context, output):
        output.SetFromVector(self._wrench[self._index(context)])


def _tick_costs(demo, skill, task, seconds, adaptation=False):

    builder = DiagramBuilder()
    playback = builder.AddSystem(DemoPlayback(demo))
    config = controller_config_for_task(task)
    config.adaptation = dataclasses.replace(config.adaptation, enabled=adaptation)
    controller = builder.AddSystem(build_controller_for_skill(skill, "forward", config))
    plant, frame_E = make_control_plant()
    q0 = solve_ik(plant, frame_E, playback._poses[0], Q_HOME)
    stage, ik = make_pose_to_joint_stage(q0)
    builder.AddSystem(stage)
    builder.Connect(playback.GetOutputPort("X_WE"), controller.GetInputPort("X_WE_measured"))
    builder.Connect(playback.GetOutputPort("wrench_E"),
                    controller.GetInputPort("wrench_E_measured"))
    builder.Connect(controller.GetOutputPort("X_WE_command"), stage.GetInputPort("X_WE_command"))
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    ik.SetPositions(ik.GetMyMutableContextFromRoot(context), q0)
    simulator.Initialize()
    joint_port = stage.GetOutputPort("panda.position")
    stage_context = stage.GetMyContextFromRoot(context)
    mode_port = controller.GetOutputPort("mode")
    controller_context = controller.GetMyContextFromRoot(context)
    n = int(round(seconds / 1e-3))
    costs = np.empty(n)
    modes = np.empty(n, dtype=int)
    for k in range(n):
        start = time.perf_counter()
        simulator.AdvanceTo((k + 1) * 1e-3)
        joint_port.Eval(stage_context)   # the command a station would read
        costs[k] = time.perf_counter() - start
        modes[k] = int(mode_port.Eval(controller_context)[0])
    return costs, modes


def _demo_and_skill(task, quick):
    demo = load_demonstration(bundled_demonstration_path(task, 0))
    skill = learn(demo)
    length = demo.t[-1] - demo.t[0]
    return demo, skill, min(3.0 if quick else length, length)


def run(quick=False):

    task = "peg"
    demo, skill, seconds = _demo_and_skill(task, quick)
    costs, modes = _tick_costs(demo, skill, task, seconds)
    us = 1e6 * costs
    rows = [("demonstration played back", f"{task}_0, {seconds:.1f} s = {len(us)} ticks"),
            ("median per tick", f"{np.median(us):.0f} us"),
            ("99th percentile per tick", f"{np.percentile(us, 99):.0f} us"),
            ("max per tick", f"{us.max():.0f} us")]
    for mode in np.unique(modes):
        sel = us[modes == mode]
        rows.append((f"median in {SkillMode(mode).name} ({len(sel)} ticks)",
                     f"{np.median(sel):.0f} us"))
    rows += _adaptation_rows(quick)
    return rows


def _adaptation_rows(quick):
    """Median and p99 per primitive tick with the adaptation off and on, and
    their ratio: on the peg's translations and on the screw's turns; then
    the cost of one of its fit events with a full window."""
    return (_adaptation_rows_of("peg", quick) + _adaptation_rows_of("screw", quick)
            + _adaptation_event_rows(quick))


def _adaptation_event_rows(quick):
    """The adaptation's periodic update alone, fed a 0.36 rad/s screw at its
    rate: the cost of each event once its window is full. The playbacks above
    reach the fit in few ticks (a playback's primitive barely turns), so this
    is the figure that says what the event adds to the tick it lands on."""
    config = AdaptationConfig(enabled=True)
    s, h = np.array([0.0, 0.0, 1.0]), 1.25e-3 / (2 * np.pi)
    system = OnlineScrewAdaptation([Primitive("screw", s, np.zeros(3), h, 4 * np.pi, 35.0)],
                                   config)
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    fix = system.GetInputPort
    fix("mode").FixValue(context, [float(SkillMode.PRIMITIVE)])
    fix("primitive_index").FixValue(context, [0.0])
    fix("primitive_epoch").FixValue(context, [1.0])
    fix("axis_E").FixValue(context, np.array([0.0, 0.0, 1.0, -0.001, 0.0, 0.0]))
    simulator.Initialize()
    dt = 1.0 / config.rate_hz
    full = int(round(config.window_s * config.rate_hz))
    costs = []
    for k in range(full + (25 if quick else 250)):
        theta = 0.36 * dt * k
        R = geometry.exp_so3(s * theta)
        fix("X_WE_measured").FixValue(
            context, geometry.to_rigid_transform(R, R @ [0.001, 0.0, 0.0] + h * theta * s))
        start = time.thread_time()  # CPU time: one process's figure, whatever else runs
        simulator.AdvanceTo((k + 1) * dt)
        if k >= full:
            costs.append(time.thread_time() - start)
    us = 1e6 * np.array(costs)
    ticks = int(round(1e3 / config.rate_hz))
    return [(f"adaptation's fit event alone (window {full} poses, {config.fit_points} fit points, "
             f"one event per {ticks} ticks), CPU median / max",
             f"{np.median(us):.0f} / {us.max():.0f} us (spread over its ticks: "
             f"{np.median(us) / ticks:.0f} us per tick)")]


def _adaptation_rows_of(task, quick):
    demo, skill, seconds = _demo_and_skill(task, quick)
    if task == "peg" and quick:
        seconds = demo.t[-1] - demo.t[0]   # its first 3 s are free space: no primitive
    if make_task(task).starts_in_contact:   # as its trials run it (trial/skill_source.py)
        skill = dataclasses.replace(skill, forward_dmp=None, needs_alignment=False)
    off, on = (_primitive_ticks(demo, skill, task, seconds, a) for a in (False, True))
    if not len(off) or not len(on):
        return [(f"adaptation, {task}", "no primitive ticks played back")]
    return [(f"adaptation off / on, {task} primitives ({len(on)} ticks), median",
             f"{np.median(off):.0f} / {np.median(on):.0f} us (x{np.median(on) / np.median(off):.2f})"),
            (f"adaptation off / on, {task} primitives, p99",
             f"{np.percentile(off, 99):.0f} / {np.percentile(on, 99):.0f} us")]


def _primitive_ticks(demo, skill, task, seconds, adaptation):
    costs, modes = _tick_costs(demo, skill, task, seconds, adaptation)
    return 1e6 * costs[modes == int(SkillMode.PRIMITIVE)]
