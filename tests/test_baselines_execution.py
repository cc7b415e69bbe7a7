"""The paper's execution baselines, each part on its own (no plant)."""

import numpy as np
from pydrake.math import RollPitchYaw
from pydrake.systems.analysis import Simulator

from screwlfd_drake import geometry
from screwlfd_drake.baselines.dmp_supervisor import DmpBaselineSupervisor
from screwlfd_drake.baselines.twist_primitives import twist_primitive
from screwlfd_drake.systems.modes import AdmittanceMode, EndReason, SkillMode


def test_twist_primitive_of_a_quarter_turn_with_advance_is_that_screw():
    # A screw about z through (0.1, 0, 0), pitch 2 mm/rad, turned 90 degrees.
    screw = geometry.Screw("screw", np.array([0, 0, 1.0]), np.array([0.1, 0, 0]), 0.002)
    R1, p1 = geometry.exp_se3_matrix(screw.twist(), np.pi / 2)
    prim = twist_primitive(np.eye(3), np.zeros(3), R1, p1, 2.0)
    assert prim.kind == "screw"
    np.testing.assert_allclose(prim.s, [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(prim.q, [0.1, 0, 0], atol=1e-12)
    assert abs(prim.h - 0.002) < 1e-12 and abs(prim.theta_end - np.pi / 2) < 1e-12
    assert prim.duration_s == 2.0


def test_twist_primitive_misses_a_full_turn():
    """Why the baseline fails the screw task: a whole turn has the end points of none."""
    screw = geometry.Screw("screw", np.array([0, 0, 1.0]), np.zeros(3), 0.0002)
    R1, p1 = geometry.exp_se3_matrix(screw.twist(), 2 * np.pi)
    prim = twist_primitive(np.eye(3), np.zeros(3), R1, p1, 4.0)
    assert prim.kind == "translation"          # only the advance is left
    np.testing.assert_allclose(prim.s, [0, 0, 1], atol=1e-9)
    assert abs(prim.theta_end - 2 * np.pi * 0.0002) < 1e-12


def test_twist_primitive_in_a_rotated_start_frame():
    R0 = RollPitchYaw(0.3, -0.2, 1.0).ToRotationMatrix().matrix()
    p0 = np.array([0.4, 0.1, 0.2])
    xi = np.array([0.0, 0.0, 0.0, 0.0, 0.0, 0.01])          # 10 mm along the start z
    dR, dp = geometry.exp_se3_matrix(xi, 1.0)
    prim = twist_primitive(R0, p0, R0 @ dR, p0 + R0 @ dp, 1.0)
    assert prim.kind == "translation"
    np.testing.assert_allclose(prim.s, [0, 0, 1], atol=1e-12)
    assert abs(prim.theta_end - 0.01) < 1e-12


def _supervisor(with_admittance, dmp_done=0.0, abort=0.0, timeout=10.0):
    system = DmpBaselineSupervisor(with_admittance, timeout)
    simulator = Simulator(system)
    context = simulator.get_mutable_context()
    system.GetInputPort("dmp_done").FixValue(context, [dmp_done])
    system.GetInputPort("abort").FixValue(context, [abort])
    return system, simulator, context


def _out(system, context, name):
    return system.GetOutputPort(name).Eval(context)[0]


def test_dmp_supervisor_runs_then_completes_when_the_dmp_ends():
    system, simulator, context = _supervisor(with_admittance=False)
    simulator.AdvanceTo(0.05)
    assert _out(system, context, "mode") == SkillMode.FREE_SPACE
    assert _out(system, context, "dmp_enable") == 1.0
    assert _out(system, context, "admittance_mode") == AdmittanceMode.RESET   # DMP only
    system.GetInputPort("dmp_done").FixValue(context, [1.0])
    simulator.AdvanceTo(0.06)
    assert _out(system, context, "mode") == SkillMode.DONE
    assert _out(system, context, "end_reason") == EndReason.COMPLETED
    assert _out(system, context, "dmp_enable") == 0.0


def test_dmp_supervisor_holds_on_abort_and_times_out():
    system, simulator, context = _supervisor(with_admittance=True)
    simulator.AdvanceTo(0.01)
    assert _out(system, context, "admittance_mode") == AdmittanceMode.ACTIVE
    system.GetInputPort("abort").FixValue(context, [1.0])
    simulator.AdvanceTo(0.02)
    assert _out(system, context, "mode") == SkillMode.SAFE_HOLD
    assert _out(system, context, "end_reason") == EndReason.WRENCH_LIMIT
    assert _out(system, context, "admittance_mode") == AdmittanceMode.FROZEN
    # Once ended it stays ended, whatever comes next.
    system.GetInputPort("dmp_done").FixValue(context, [1.0])
    simulator.AdvanceTo(0.03)
    assert _out(system, context, "end_reason") == EndReason.WRENCH_LIMIT

    system, simulator, context = _supervisor(with_admittance=True, timeout=0.05)
    simulator.AdvanceTo(0.1)
    assert _out(system, context, "end_reason") == EndReason.TIMEOUT


def test_dmp_baseline_controller_follows_its_dmp_in_free_air():
    """Closed on a perfect robot (command = measurement), the DMP-only controller
    ends where its DMP ends."""
    from pydrake.systems.framework import DiagramBuilder
    from screwlfd_drake.baselines.dmp_controller import build_dmp_controller
    from screwlfd_drake.controller.config import controller_config_for_task
    from screwlfd_drake.learning.config import LearningConfig
    from screwlfd_drake.learning.dmp import CartesianDmp

    t = np.linspace(0.0, 1.0, 1001)
    s = 0.5 - 0.5 * np.cos(np.pi * t)
    p = np.stack([0.5 + 0.0 * s, 0.05 * s, 0.3 - 0.1 * s], axis=1)
    quat = np.tile([0.0, 1.0, 0.0, 0.0], (len(t), 1))
    dmp = CartesianDmp.learn(t, p, quat, LearningConfig().dmp)
    config = controller_config_for_task("peg")
    controller = build_dmp_controller(dmp, with_admittance=False, config=config)
    builder = DiagramBuilder()
    builder.AddSystem(controller)
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = simulator.get_mutable_context()
    cc = controller.GetMyMutableContextFromRoot(context)
    controller.GetInputPort("X_WE_measured").FixValue(
        cc, geometry.to_rigid_transform(geometry.quaternion_to_rotation(quat[0]), p[0]))
    controller.GetInputPort("wrench_E_measured").FixValue(cc, np.zeros(6))
    simulator.AdvanceTo(1.2)
    assert controller.GetOutputPort("end_reason").Eval(cc)[0] == EndReason.COMPLETED
    X = controller.GetOutputPort("X_WE_command").Eval(cc)
    np.testing.assert_allclose(X.translation(), p[-1], atol=1e-3)


def test_twist_primitive_with_a_sliver_of_rotation_is_a_translation():
    """A 25 mm insertion with 0.2 deg of hand wobble is a translation, not a
    screw of enormous pitch turned by 0.2 deg."""
    R1 = RollPitchYaw(0.0, np.deg2rad(0.2), 0.0).ToRotationMatrix().matrix()
    prim = twist_primitive(np.eye(3), np.zeros(3), R1, np.array([0, 0.001, 0.025]), 3.0)
    assert prim.kind == "translation"
    assert abs(prim.theta_end - np.hypot(0.001, 0.025)) < 1e-12
