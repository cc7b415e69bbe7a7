"""A primitive's evidence: the motion it was fitted on and its direction uncertainty."""

import math

import numpy as np
import pytest
import yaml

from screwlfd_drake import geometry
from screwlfd_drake.learning.config import ScrewFitConfig
from screwlfd_drake.learning.evidence import Evidence, direction_uncertainty_rad, tilt_over
from screwlfd_drake.learning.screw_fit import Primitive, fit_segment
from screwlfd_drake.learning.skill import Skill, dumps_skill, learn, load_skill, save_skill
from screwlfd_drake.learning.synthetic import random_demonstration

CFG = ScrewFitConfig()


def line(length_m, n=2000, wobble_m=0.0, seed=0):
    """A straight translation along (0, 0, 1) with a sideways wobble of RMS ~wobble_m."""
    t = np.linspace(0.0, 2.0, n)
    s = 0.5 - 0.5 * np.cos(np.pi * t / t[-1])
    p = np.outer(s * length_m, [0.0, 0.0, 1.0])
    p[:, 0] += wobble_m * math.sqrt(2) * np.sin(2 * np.pi * 3 * t / t[-1])
    return t, np.repeat(np.eye(3)[None], n, axis=0), p


def turn(angle_rad, n=2000):
    t = np.linspace(0.0, 2.0, n)
    a = angle_rad * (0.5 - 0.5 * np.cos(np.pi * t / t[-1]))
    R = np.array([geometry.exp_so3(np.array([0.0, 0.0, x])) for x in a])
    return t, R, np.zeros((n, 3))


def test_a_short_translation_is_uncertain_and_a_long_one_is_not():
    short = fit_segment(*line(0.002), CFG)[0]
    long = fit_segment(*line(0.025), CFG)[0]
    assert short.kind == long.kind == "translation"
    assert short.evidence.translation_m == pytest.approx(0.002, rel=1e-3)
    assert long.evidence.translation_m == pytest.approx(0.025, rel=1e-3)
    assert short.evidence.rotation_rad == pytest.approx(0.0, abs=1e-12)
    # A clean motion: the floor alone, atan(2 e0 / extent).
    assert short.evidence.direction_uncertainty_rad == pytest.approx(
        math.atan(2 * CFG.direction_resolution_m / 0.002), rel=1e-3)
    assert math.degrees(short.evidence.direction_uncertainty_rad) > 20.0
    assert math.degrees(long.evidence.direction_uncertainty_rad) < 3.0


def test_the_sideways_residual_adds_to_the_floor():
    p = fit_segment(*line(0.010, wobble_m=0.001), CFG)[0]
    r = p.evidence.direction_uncertainty_rad
    floor_only = math.atan(2 * CFG.direction_resolution_m / 0.010)
    assert r > floor_only
    assert r == pytest.approx(tilt_over(0.010, 0.001, CFG.direction_resolution_m), rel=0.05)


def test_a_screw_is_uncertain_over_a_few_degrees_and_certain_over_a_turn():
    small = fit_segment(*turn(math.radians(8.0)), CFG)[0]
    big = fit_segment(*turn(math.radians(90.0)), CFG)[0]
    assert small.kind == big.kind == "screw"
    assert small.evidence.rotation_rad == pytest.approx(math.radians(8.0), rel=1e-3)
    assert math.degrees(small.evidence.direction_uncertainty_rad) > 6.0
    assert math.degrees(big.evidence.direction_uncertainty_rad) < 1.0


def test_no_extent_is_a_right_angle():
    assert tilt_over(0.0, 0.0, 0.0005) == pytest.approx(math.pi / 2)


def test_evidence_is_written_read_back_and_kept_by_the_reverse(tmp_path):
    demo, _ = random_demonstration(0)
    skill = learn(demo)
    assert all(p.evidence is not None for p in skill.primitives)
    path = tmp_path / "skill.yaml"
    save_skill(skill, path)
    back = load_skill(path)
    assert dumps_skill(back) == path.read_text()
    for a, b in zip(skill.primitives, back.primitives):
        assert a.evidence == b.evidence
    assert "direction_uncertainty_rad:" in path.read_text()
    for r, f in zip(skill.reverse_primitives(), reversed(skill.primitives)):
        assert r.evidence == f.evidence


def test_an_old_skill_file_without_evidence_loads_as_certain(tmp_path):
    demo, _ = random_demonstration(0)
    d = learn(demo).to_dict()
    for pd in d["primitives"]:
        del pd["evidence"]
    path = tmp_path / "old.yaml"
    path.write_text(yaml.safe_dump(d))
    skill = load_skill(path)
    assert all(p.evidence is None for p in skill.primitives)
    assert all(direction_uncertainty_rad(p) == 0.0 for p in skill.primitives)
    assert "evidence" not in dumps_skill(skill)  # unknown stays unknown when saved again
    assert isinstance(skill, Skill)


def test_a_hand_made_primitive_counts_as_certain():
    p = Primitive("translation", (0, 0, 1), (0, 0, 0), math.inf, 0.001, 1.0)
    assert direction_uncertainty_rad(p) == 0.0
    e = Evidence(0.0, 0.001, 0.7)
    assert direction_uncertainty_rad(Primitive("translation", (0, 0, 1), (0, 0, 0), math.inf,
                                               0.001, 1.0, e)) == 0.7
