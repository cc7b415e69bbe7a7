"""The forward controller's use of its first primitive's evidence (controller/evidence.py)."""

import math

import numpy as np
import pytest
from pydrake.math import RigidTransform

from screwlfd_drake.controller import evidence
from screwlfd_drake.controller.config import (
    EvidenceConfig, GuardedApproachConfig, controller_config_for_task)
from screwlfd_drake.controller.diagram import build_controller, insertion_direction_W
from screwlfd_drake.learning.evidence import Evidence
from screwlfd_drake.learning.screw_fit import Primitive
from screwlfd_drake.systems.modes import EarlyStallFallback, EndReason, SkillMode
from tests.systems.test_controller import LineDmp, Run
from tests.systems.toy_world import TOOL_DOWN, HoleWorld

CONFIG = EvidenceConfig()
WEAK = Evidence(0.0, 0.002, math.radians(25.0))    # a 2 mm motion
SURE = Evidence(0.0, 0.025, math.radians(2.0))     # a 25 mm one
TILT = math.radians(24.0)
TILTED_S = (math.sin(TILT), 0.0, math.cos(TILT))


def translation(s, evidence_=None, theta_end=0.002, duration=1.0):
    return Primitive("translation", np.array(s, float), np.zeros(3), math.inf, theta_end, duration,
                     evidence_)


def screw(s, evidence_=None):
    return Primitive("screw", np.array(s, float), np.zeros(3), 0.0, 1.5, 3.0, evidence_)


class _ContactSkill:
    """The fields insertion_direction_W reads, of a skill held with E's z down."""

    def __init__(self, first):
        self.primitives = [first]

    def X_WE_contact(self):
        return RigidTransform(TOOL_DOWN, [0.5, 0.0, 0.1])


def test_an_uncertain_first_primitive_gives_the_tool_axis_as_insertion_direction():
    z_W = TOOL_DOWN.matrix()[:, 2]
    bound = CONFIG.max_insertion_uncertainty_rad
    sure = insertion_direction_W(_ContactSkill(translation(TILTED_S, SURE)), max_uncertainty_rad=bound)
    np.testing.assert_allclose(sure, TOOL_DOWN.matrix() @ np.array(TILTED_S), atol=1e-12)
    weak = insertion_direction_W(_ContactSkill(translation(TILTED_S, WEAK)), max_uncertainty_rad=bound)
    np.testing.assert_allclose(weak, z_W, atol=1e-12)
    # Also for a slide the certain rule would leave alone (None): an insertion along the axis.
    slide = translation((1.0, 0.0, 0.0), WEAK)
    assert insertion_direction_W(_ContactSkill(slide)) is None
    np.testing.assert_allclose(insertion_direction_W(_ContactSkill(slide), max_uncertainty_rad=bound),
                               z_W, atol=1e-12)
    # No evidence: certain.
    np.testing.assert_allclose(
        insertion_direction_W(_ContactSkill(translation(TILTED_S)), max_uncertainty_rad=bound),
        TOOL_DOWN.matrix() @ np.array(TILTED_S), atol=1e-12)


def test_an_uncertain_first_translation_runs_along_the_tool_axis():
    weak = translation(TILTED_S, WEAK, theta_end=0.003, duration=1.5)
    second = translation((0.0, 0.0, 1.0), SURE)
    out, replaced = evidence.run_first_along_tool_axis([weak, second], CONFIG)
    assert replaced and out[1] is second
    np.testing.assert_array_equal(out[0].s, [0.0, 0.0, 1.0])
    assert (out[0].kind, out[0].theta_end, out[0].duration_s) == ("translation", 0.003, 1.5)
    for first in (translation(TILTED_S, SURE), translation(TILTED_S), screw(TILTED_S, WEAK)):
        out, replaced = evidence.run_first_along_tool_axis([first], CONFIG)
        assert not replaced and out[0] is first
    off = EvidenceConfig(max_first_translation_uncertainty_rad=math.inf)
    assert not evidence.run_first_along_tool_axis([weak], off)[1]


@pytest.mark.parametrize("first, n, expected", [
    (translation((0.0, 0.0, 1.0), SURE), 1, EarlyStallFallback.SPIRAL),
    (translation(TILTED_S), 2, EarlyStallFallback.SPIRAL),          # no evidence: certain
    (translation((1.0, 0.0, 0.0), SURE), 2, EarlyStallFallback.APPROACH),  # a slide, blocked
    (translation(TILTED_S, WEAK), 2, EarlyStallFallback.NEXT),
    (translation(TILTED_S, WEAK), 1, EarlyStallFallback.APPROACH),
    (screw((0.0, 0.0, 1.0), WEAK), 1, EarlyStallFallback.APPROACH),
])
def test_the_early_stall_fallback_follows_the_evidence(first, n, expected):
    primitives = [first] + [translation((0.0, 0.0, 1.0), SURE)] * (n - 1)
    assert evidence.early_stall_fallback(primitives, CONFIG) == expected


def test_the_approach_primitive_is_a_translation_along_the_tool_axis():
    a = evidence.approach_primitive(translation(TILTED_S, WEAK, 0.004, 2.0), GuardedApproachConfig())
    np.testing.assert_array_equal(a.s, [0.0, 0.0, 1.0])
    assert (a.kind, a.theta_end, a.duration_s) == ("translation", 0.004, 2.0)
    approach = GuardedApproachConfig()
    b = evidence.approach_primitive(screw((0.0, 0.0, 1.0), WEAK), approach)
    assert b.kind == "translation"
    assert b.theta_end / b.duration_s == pytest.approx(approach.speed_m_s)


def test_the_approach_fallback_adds_primitive_n_and_no_spiral():
    config = controller_config_for_task("peg")
    config.supervisor.early_stall_fraction = 0.2
    slide = translation((1.0, 0.0, 0.0), SURE, theta_end=0.02)
    c = build_controller("forward", [slide], LineDmp((0, 0, -0.02), 3.0), config)
    names = [system.get_name() for system in c.GetSystems()]
    assert "spiral_search" not in names
    assert len(c.GetSubsystemByName("primitive_generator")._axes) == 2
    # Early stall off: the diagram of before (no extra primitive).
    config.supervisor.early_stall_fraction = 0.0
    c = build_controller("forward", [slide], LineDmp((0, 0, -0.02), 3.0), config)
    assert len(c.GetSubsystemByName("primitive_generator")._axes) == 1


def _tilted_run(config):
    """A 4 mm first translation fitted 24 deg off the tool's axis, the tool
    already 2 mm into a 0.5 mm-clearance hole, then a 6 mm one along the axis."""
    first = translation(TILTED_S, Evidence(0.0, 0.004, math.atan(2 * 0.0005 / 0.004)), 0.004, 1.0)
    rest = translation((0.0, 0.0, 1.0), SURE, theta_end=0.006, duration=1.5)
    X0 = RigidTransform(TOOL_DOWN, [0.0, 0.0, -0.002])
    controller = build_controller("forward", [first, rest], None, config)
    return Run(controller, X0, HoleWorld(clearance=0.0005, depth=0.010), 12.0)


def test_closed_loop_an_uncertain_tilted_first_translation_runs_along_the_axis():
    on = _tilted_run(controller_config_for_task("peg"))
    off_config = controller_config_for_task("peg")
    off_config.evidence.max_first_translation_uncertainty_rad = math.inf
    off = _tilted_run(off_config)
    for run in (on, off):
        assert run.end_reason() == EndReason.COMPLETED
    # Along the axis the tool stays on the hole's axis; along the fitted
    # tilt it ends pressed into the wall (past the 0.5 mm clearance). The
    # toy's spring walls cannot jam, so both reach the floor.
    assert np.linalg.norm(on.measured()[:2]) < 1e-4
    assert np.linalg.norm(off.measured()[:2]) > 0.0005
    for run in (on, off):
        assert run.measured()[2] < -0.0105
    # The first primitive runs on to the floor; the second starts from the
    # measured pose there (the supervisor's handover): one ~1 mm step.
    on.assert_command_continuous(max_step_m=0.0015)


def test_closed_loop_a_blocked_certain_slide_falls_back_to_the_tool_axis():
    # A slide across the hole (certain, 10 mm), the tool 2 mm into a
    # 0.5 mm-clearance hole: the wall stops it at once.
    slide = translation((1.0, 0.0, 0.0), SURE, theta_end=0.010, duration=2.0)
    X0 = RigidTransform(TOOL_DOWN, [0.0, 0.0, -0.002])
    ends = {}
    for fraction in (0.0, 0.2):
        config = controller_config_for_task("peg")
        config.supervisor.early_stall_fraction = fraction
        run = Run(build_controller("forward", [slide], None, config), X0,
                  HoleWorld(clearance=0.0005, depth=0.010), 30.0)
        assert run.end_reason() == EndReason.COMPLETED
        assert SkillMode.SPIRAL_SEARCH not in run.modes
        ends[fraction] = run.measured()
    assert ends[0.0][2] > -0.0025        # without the rule: stalled where it was
    assert ends[0.2][2] < -0.0095        # the fallback went down the tool's axis to the floor


def test_the_guarded_approach_reaches_past_the_first_insertion():
    from screwlfd_drake.controller.config import GuardedApproachConfig
    from screwlfd_drake.controller.evidence import guarded_reach

    approach = GuardedApproachConfig(max_distance_m=0.02)
    insertion = Primitive("translation", np.array([0.0, 0.0, 2.0]), np.zeros(3), math.inf, 0.025, 3.0)
    assert guarded_reach(insertion, [0, 0, 1], approach) == pytest.approx(0.045)
    # Only the travel along the approach counts; a slide across it adds nothing.
    slide = Primitive("translation", np.array([1.0, 0.0, 0.0]), np.zeros(3), math.inf, 0.03, 3.0)
    assert guarded_reach(slide, [0, 0, 1], approach) == pytest.approx(0.02)
    turn = Primitive("screw", (0, 0, 1), (0, 0, 0), 0.0, math.pi / 2, 3.0)
    assert guarded_reach(turn, [0, 0, 1], approach) == 0.02
