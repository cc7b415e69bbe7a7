"""learning.injection: the pitch error and tilt of the adaptation experiments."""

import math

import numpy as np
import pytest

from screwlfd_drake.learning.config import InjectionConfig
from screwlfd_drake.learning.injection import inject
from screwlfd_drake.learning.screw_fit import Primitive
from screwlfd_drake.trial.scenario import load_experiment

SCREW = Primitive("screw", np.array([0.0, 0.0, 1.0]), np.array([0.001, 0.0, 0.0]), 2e-4, 12.0, 30.0)
SLIDE = Primitive("translation", np.array([0.0, 0.0, 1.0]), np.zeros(3), math.inf, 0.02, 3.0)


def test_zero_injects_nothing():
    primitives = [SCREW, SLIDE]
    assert inject(primitives, InjectionConfig()) is primitives


@pytest.mark.parametrize("error", [0.03, 0.06, 0.10])
def test_pitch_error_scales_screw_pitches_only(error):
    screw, slide = inject([SCREW, SLIDE], InjectionConfig(pitch_error_fraction=error))
    assert screw.h == pytest.approx(SCREW.h * (1 + error), rel=1e-12)
    assert slide.h == math.inf and np.array_equal(slide.s, SLIDE.s)


@pytest.mark.parametrize("tilt", [2.0, 4.0])
def test_tilt_turns_every_direction_by_the_angle(tilt):
    for p in inject([SCREW, SLIDE], InjectionConfig(tilt_deg=tilt)):
        assert math.degrees(math.acos(p.s @ np.array([0.0, 0.0, 1.0]))) == pytest.approx(tilt)
        assert np.linalg.norm(p.s) == pytest.approx(1.0)
        assert abs(p.q @ p.s) < 1e-15


def test_an_experiment_yaml_sets_injection_and_adaptation(tmp_path):
    path = tmp_path / "e.yaml"
    path.write_text("task: screw\ndirection: reverse\n"
                    "learning: {injection: {pitch_error_fraction: 0.06}}\n"
                    "controller: {adaptation: {enabled: true, rate_hz: 50}}\n")
    e = load_experiment(path)
    assert e.learning.injection.pitch_error_fraction == 0.06
    assert e.controller.adaptation.enabled and e.controller.adaptation.rate_hz == 50


def test_a_bad_adaptation_rate_is_one_line(tmp_path):
    from screwlfd_drake.errors import UserError
    path = tmp_path / "e.yaml"
    path.write_text("task: screw\ncontroller: {adaptation: {rate_hz: 0}}\n")
    with pytest.raises(UserError, match="controller.adaptation.rate_hz"):
        load_experiment(path)
