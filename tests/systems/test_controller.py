"""The controller diagram in closed loop with plant-free test doubles."""

import math

import numpy as np
import pytest
from pydrake.common.eigen_geometry import Quaternion
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from screwlfd_drake.controller.diagram import build_controller, insertion_direction_W
from screwlfd_drake.controller.config import controller_config_for_task
from screwlfd_drake.systems.modes import EndReason, SkillMode
from screwlfd_drake.learning.screw_fit import Primitive
from tests.systems.toy_world import TOOL_DOWN, HoleWorld, KinematicRobot

# Insert 10 mm along the tool axis (E's z, world -z) in 2 s.
INSERT = Primitive("translation", (0.0, 0.0, 1.0), (0.0, 0.0, 0.0), math.inf, 0.010, 2.0)


class LineDmp:
    """Test double with the learning.dmp API: a straight line at constant world velocity."""

    def __init__(self, velocity_W, duration):
        self.velocity = np.asarray(velocity_W, float)
        self.duration = duration

    def initial_state(self, p0, quat0):
        return np.concatenate([p0, quat0, [0.0]])

    def step(self, state, dt, goal_p=None, goal_quat=None, tau=None):
        out = np.array(state)
        if out[7] < self.duration:
            out[:3] += self.velocity * dt
        out[7] += dt
        return out

    def pose(self, state):
        from pydrake.common.eigen_geometry import Quaternion
        return RigidTransform(RotationMatrix(Quaternion(state[3:7])), state[:3])


def closed_loop(controller, X_WE0, world):
    b = DiagramBuilder()
    c = b.AddSystem(controller)
    robot = b.AddSystem(KinematicRobot(X_WE0))
    w = b.AddSystem(world)
    b.Connect(c.GetOutputPort("X_WE_command"), robot.GetInputPort("X_WE_command"))
    b.Connect(robot.GetOutputPort("X_WE_measured"), c.GetInputPort("X_WE_measured"))
    b.Connect(robot.GetOutputPort("X_WE_measured"), w.GetInputPort("X_WE"))
    b.Connect(w.get_output_port(), c.GetInputPort("wrench_E_measured"))
    diagram = b.Build()
    simulator = Simulator(diagram)
    return diagram, simulator, c, robot


class Run:
    """A closed-loop run sampled every 10 ms until the skill ends or t_max."""

    def __init__(self, controller, X_WE0, world, t_max):
        _, self.simulator, c, robot = closed_loop(controller, X_WE0, world)
        context = self.simulator.get_mutable_context()
        self.controller, self.robot = c, robot
        self.cc = c.GetMyContextFromRoot(context)
        self.rc = robot.GetMyContextFromRoot(context)
        self.t, self.modes, self.commands, self.heights = [], [], [], []
        self.step_until(t_max)

    def step_until(self, t_max, stop_when_ended=True):
        t = self.simulator.get_context().get_time()
        while t < t_max - 1e-9:
            t = round(t + 0.01, 6)
            self.simulator.AdvanceTo(t)
            mode = SkillMode(int(self.out("mode")))
            self.t.append(t)
            self.modes.append(mode)
            # A copy: Eval returns the port's cached value, which the next step reuses.
            self.commands.append(RigidTransform(self.controller.GetOutputPort("X_WE_command").Eval(self.cc)))
            self.heights.append(self.measured()[2])
            if stop_when_ended and mode in (SkillMode.DONE, SkillMode.SAFE_HOLD, SkillMode.TIMEOUT):
                break

    def out(self, name):
        return self.controller.GetOutputPort(name).Eval(self.cc)[0]

    def end_reason(self):
        return EndReason(int(self.out("end_reason")))

    def measured(self):
        return self.robot.GetOutputPort("X_WE_measured").Eval(self.rc).translation()

    def assert_command_continuous(self, max_step_m=0.001, max_step_rad=0.05):
        """No jumps between 10 ms samples, across every mode switch."""
        for a, b in zip(self.commands, self.commands[1:]):
            step = a.inverse() @ b
            assert np.linalg.norm(step.translation()) < max_step_m
            assert abs(step.rotation().ToAngleAxis().angle()) < max_step_rad


def test_controller_ports():
    controller = build_controller("forward", [INSERT], LineDmp((0, 0, -0.02), 2.0))
    for name in ("X_WE_measured", "wrench_E_measured"):
        assert controller.HasInputPort(name)
    for name in ("X_WE_command", "hand.command", "mode", "end_reason"):
        assert controller.HasOutputPort(name)


def test_forward_free_space_contact_then_insertion_until_stall():
    config = controller_config_for_task("peg")
    X0 = RigidTransform(TOOL_DOWN, [0.0, 0.0, 0.030])
    controller = build_controller("forward", [INSERT], LineDmp((0, 0, -0.02), 3.0), config)
    run = Run(controller, X0, HoleWorld(depth=0.004), 15.0)
    assert SkillMode.FREE_SPACE in run.modes and SkillMode.PRIMITIVE in run.modes
    assert run.end_reason() == EndReason.COMPLETED
    # Contact at the hole's floor (4 mm down), then the primitive pressed on
    # until the load stopped progress: L = B theta_dot_0 = 10, i.e. 10 N here.
    assert run.out("load") == pytest.approx(10.0, rel=0.1)
    assert run.measured()[2] < -0.004
    run.assert_command_continuous()


def test_forward_blocked_approach_finds_the_offset_hole_by_spiral_search():
    config = controller_config_for_task("peg")
    X0 = RigidTransform(TOOL_DOWN, [0.0, 0.0, 0.010])
    controller = build_controller("forward", [INSERT], LineDmp((0, 0, -0.02), 3.0), config,
                                  needs_alignment=True, insertion_direction_W=(0, 0, -1))
    world = HoleWorld(centre=(0.0015, 0.0), clearance=0.0005, depth=0.010)
    run = Run(controller, X0, world, 40.0)
    assert SkillMode.SPIRAL_SEARCH in run.modes
    assert run.end_reason() == EndReason.COMPLETED
    p = run.measured()
    assert np.linalg.norm(p[:2] - [0.0015, 0.0]) <= 0.0005 + 1e-4
    assert p[2] < -0.009
    run.assert_command_continuous()


def test_forward_stall_on_the_rim_beside_the_hole_falls_back_to_the_spiral_search():
    # The demonstration looked unblocked (no alignment flag), but here the
    # DMP ends 3 mm beside the hole: the insertion stalls at once on the rim.
    config = controller_config_for_task("peg")
    config.supervisor.early_stall_fraction = 0.2
    X0 = RigidTransform(TOOL_DOWN, [0.003, 0.0, 0.010])
    controller = build_controller("forward", [INSERT], LineDmp((0, 0, -0.02), 3.0), config,
                                  insertion_direction_W=(0, 0, -1))
    world = HoleWorld(centre=(0.0, 0.0), clearance=0.001, depth=0.010)
    run = Run(controller, X0, world, 60.0)
    first_primitive = run.modes.index(SkillMode.PRIMITIVE)
    assert SkillMode.SPIRAL_SEARCH in run.modes[first_primitive:]
    assert run.end_reason() == EndReason.COMPLETED
    assert run.measured()[2] < -0.009
    run.assert_command_continuous()


def test_reverse_extracts_releases_only_out_of_the_hole_then_runs_the_reverse_dmp():
    config = controller_config_for_task("peg")
    X0 = RigidTransform(TOOL_DOWN, [0.0, 0.0, -0.008])
    controller = build_controller("reverse", [INSERT.reversed()],
                                  LineDmp((0, 0, 0.05), 0.5), config)
    run = Run(controller, X0, HoleWorld(depth=0.010), 10.0)
    assert run.end_reason() == EndReason.COMPLETED
    released_at = run.modes.index(SkillMode.REVERSE_DMP)
    assert run.t[released_at] > 1.0  # the probe at 1 s was still in the hole
    assert run.heights[released_at] > 0.0  # out of the hole's walls
    assert run.heights[-1] > run.heights[released_at] + 0.02  # the reverse DMP lifted off
    run.assert_command_continuous()


def test_wrench_limit_ends_in_a_safe_hold_of_the_last_command():
    config = controller_config_for_task("peg")
    config.limits.force_limit_N = 6.0
    X0 = RigidTransform(TOOL_DOWN, [0.0, 0.0, 0.010])
    controller = build_controller("forward", [INSERT], LineDmp((0, 0, -0.02), 3.0), config)
    run = Run(controller, X0, HoleWorld(depth=0.004), 15.0)
    assert run.modes[-1] == SkillMode.SAFE_HOLD
    assert run.end_reason() == EndReason.WRENCH_LIMIT
    assert run.out("limit_reason") == 1.0  # LimitReason.FORCE
    held = run.commands[-1]
    run.step_until(run.t[-1] + 1.0, stop_when_ended=False)
    assert set(run.modes[-100:]) == {SkillMode.SAFE_HOLD}
    for X in run.commands[-100:]:
        assert np.array_equal(X.GetAsMatrix4(), held.GetAsMatrix4())


def test_screw_regrasp_rewinds_and_continues_without_jumps():
    config = controller_config_for_task("screw")
    config.supervisor.timeout_s = 7.0
    # Half a turn about the tool axis in 2 s on the hole's floor: nothing
    # resists the turn, so it only ends by the timeout.
    screw = Primitive("screw", (0.0, 0.0, 1.0), (0.0, 0.0, 0.0), 0.0, math.pi, 2.0)
    X0 = RigidTransform(TOOL_DOWN, [0.0, 0.0, 0.010])
    controller = build_controller("forward", [screw], LineDmp((0, 0, -0.02), 3.0), config)
    run = Run(controller, X0, HoleWorld(depth=0.004), 8.0)
    assert run.end_reason() == EndReason.TIMEOUT
    for mode in (SkillMode.REGRASP_OPEN, SkillMode.REGRASP_ROTATE, SkillMode.REGRASP_CLOSE):
        assert mode in run.modes
    assert run.modes.index(SkillMode.REGRASP_OPEN) < run.modes.index(SkillMode.REGRASP_CLOSE)
    after = run.modes.index(SkillMode.REGRASP_CLOSE) + 60
    assert run.modes[after] == SkillMode.PRIMITIVE
    run.assert_command_continuous(max_step_rad=0.02)


@pytest.fixture(scope="module")
def learned_skill():
    """A skill learned from a synthetic demonstration: approach, contact, insert 10 mm."""
    from screwlfd_drake.learning.skill import learn
    from screwlfd_drake.learning.synthetic import Motion, make_demonstration
    insert = Motion("translation", np.array([0.0, 0.0, 1.0]), np.zeros(3), math.inf, 0.010, 1.5)
    demo, _ = make_demonstration([insert], seed=1, X_W_contact=(TOOL_DOWN.matrix(), np.zeros(3)))
    return learn(demo)


def test_learned_skill_forward_reaches_the_floor_below_the_demonstrated_contact(learned_skill):
    # The demonstration touched at z = 0 and then inserted; the DMP ends a
    # couple of mm off the hole, lands on the surface, and the spiral (its
    # pitch 1.57 mm a turn) has to find the hole, 1 mm in radius for the tip.
    from screwlfd_drake.controller.diagram import build_controller_for_skill
    skill = learned_skill
    controller = build_controller_for_skill(skill, "forward", controller_config_for_task("peg"))
    dmp = skill.forward_dmp
    X0 = RigidTransform(RotationMatrix(Quaternion(dmp.quat0)), dmp.p0)
    run = Run(controller, X0, HoleWorld(clearance=0.001, depth=0.008), 60.0)
    assert SkillMode.SPIRAL_SEARCH in run.modes
    assert run.end_reason() == EndReason.COMPLETED
    assert run.measured()[2] < -0.008
    run.assert_command_continuous(max_step_m=0.003)  # the DMP's peak speed is ~0.1 m/s


def test_learned_skill_reverse_extracts_and_returns_to_the_start(learned_skill):
    from screwlfd_drake.controller.diagram import build_controller_for_skill
    skill = learned_skill
    controller = build_controller_for_skill(skill, "reverse", controller_config_for_task("peg"))
    X0 = RigidTransform(TOOL_DOWN, [0.0, 0.0, -0.010])
    run = Run(controller, X0, HoleWorld(depth=0.010), 30.0)
    assert run.end_reason() == EndReason.COMPLETED
    # The reverse DMP ends where the forward demonstration started.
    assert np.linalg.norm(run.measured() - skill.forward_dmp.p0) < 0.005
    run.assert_command_continuous(max_step_m=0.003)


def test_tick_times_cover_every_tick():
    from screwlfd_drake.controller.diagram import controller_tick_times
    controller = build_controller("forward", [INSERT], LineDmp((0, 0, -0.02), 3.0))
    times = controller_tick_times(controller, RigidTransform(TOOL_DOWN, [0, 0, 0.1]), np.zeros(6),
                                  ticks=50, warmup_ticks=5)
    assert times.shape == (50,) and np.all(times > 0)


def test_without_the_early_stall_rule_a_stall_on_the_rim_ends_the_skill():
    config = controller_config_for_task("peg")
    X0 = RigidTransform(TOOL_DOWN, [0.003, 0.0, 0.010])
    controller = build_controller("forward", [INSERT], LineDmp((0, 0, -0.02), 3.0), config)
    run = Run(controller, X0, HoleWorld(clearance=0.001, depth=0.010), 30.0)
    assert SkillMode.SPIRAL_SEARCH not in run.modes
    assert run.end_reason() == EndReason.COMPLETED
    assert run.measured()[2] > -0.002  # still on the rim: the task checker says fail


class _ContactSkill:
    """The two fields insertion_direction_W reads, of a skill held with E's z down."""

    def __init__(self, s):
        self.primitives = [Primitive("translation", s, (0.0, 0.0, 0.0), math.inf, 0.01, 1.0)]

    def X_WE_contact(self):
        return RigidTransform(TOOL_DOWN, [0.5, 0.0, 0.1])


def test_insertion_direction_is_the_first_primitive_only_near_the_tool_axis():
    # 10 deg off the tool's axis: re-aligned onto it (world -z tilted towards +x).
    tilted = (np.sin(np.radians(10)), 0.0, np.cos(np.radians(10)))
    d = insertion_direction_W(_ContactSkill(tilted))
    np.testing.assert_allclose(d, TOOL_DOWN.matrix() @ np.array(tilted), atol=1e-12)
    # A slide across the tool's axis (the battery's) is no insertion: keep the tool.
    assert insertion_direction_W(_ContactSkill((1.0, 0.0, 0.0))) is None
    assert insertion_direction_W(_ContactSkill((0.0, 0.0, -1.0))) is None


def test_measured_progress_stall_is_read_in_reverse_only():
    """decisions E22: the progress admittance reads the measured progress in
    reverse (it has the input, and a Diagram must connect it); forward never."""
    config = controller_config_for_task("peg")
    assert config.progress.measured_window_stall

    def reads_measured(direction, primitives):
        controller = build_controller(direction, primitives, LineDmp((0, 0, -0.02), 2.0), config)
        return controller.GetSubsystemByName("progress_admittance").HasInputPort("theta_measured")

    assert reads_measured("reverse", [INSERT.reversed()])
    assert not reads_measured("forward", [INSERT])
