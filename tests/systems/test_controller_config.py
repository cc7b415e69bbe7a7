import math

import pytest

from screwlfd_drake.errors import UserError
from pydrake.common.yaml import yaml_load_typed

from screwlfd_drake.controller.config import ControllerConfig, controller_config_for_task


def test_defaults_are_the_published_parameters():
    c = ControllerConfig()
    assert c.timestep_s == 0.001
    assert c.contact.force_threshold_N == 2.5
    assert (c.spiral.rate_hz, c.spiral.max_radius_m, c.spiral.angular_rate_rad_s,
            c.spiral.radial_rate_m_s, c.spiral.termination_force_N,
            c.spiral.termination_stable_samples) == (2.0, 0.015, 0.5, 0.000125, 4.0, 5)
    assert c.admittance_6d.M_diag == [0.2, 0.2, 0.2, 0.05, 0.05, 0.05]
    assert c.admittance_6d.B_diag == [40, 40, 40, 3, 3, 3]
    assert c.admittance_6d.K_diag == [1000, 1000, 1000, 4, 4, 4]
    assert (c.admittance_6d.correction_limit_translation_m,
            c.admittance_6d.correction_limit_rotation_rad) == (0.004, 0.1)
    assert (c.progress.damping_speed_product, c.progress.mass_to_damping,
            c.progress.termination_speed_fraction, c.progress.termination_duration_s) == (10, 0.05, 0.1, 0.3)
    assert c.regrasp.trigger_rotation_rad == pytest.approx(math.pi / 2)


def test_yaml_overrides_nested_fields():
    c = yaml_load_typed(schema=ControllerConfig, data="""
admittance_6d: {K_diag: [500, 500, 500, 2, 2, 2]}
limits: {force_limit_N: 30}
regrasp: {enabled: true}
""")
    assert c.admittance_6d.K_diag == [500, 500, 500, 2, 2, 2]
    assert c.admittance_6d.B_diag == [40, 40, 40, 3, 3, 3]  # untouched defaults stay
    assert c.limits.force_limit_N == 30 and c.limits.torque_limit_Nm == 2.0
    assert c.regrasp.enabled


@pytest.mark.parametrize("task, translation, screw, limits", [
    ("peg", (1.0, 5.0, 0.1, 0.1), (1.0, 5.0, 0.1, 0.1), (25, 2, 10)),
    ("battery", (1.5, 10.0, 1.0, 1.0), (1.5, 10.0, 1.0, 1.0), (25, 3, 10)),
    ("lock", (0.5, 1.0, 0.1, 0.1), (1.0, 30.0, 0.1, 0.1), (25, 2, 0.6)),
    ("screw", (1.0, 30.0, 0.1, 0.1), (1.0, 30.0, 0.1, 0.1), (25, 3, 10)),
])
def test_task_presets_follow_the_task_wrench_table(task, translation, screw, limits):
    c = controller_config_for_task(task)
    w = c.load_translation
    assert (w.kF_par, w.kT_par, w.kF_perp, w.kT_perp) == translation
    w = c.load_screw
    assert (w.kF_par, w.kT_par, w.kF_perp, w.kT_perp) == screw
    assert (c.limits.force_limit_N, c.limits.torque_limit_Nm, c.limits.tz_limit_Nm) == limits
    assert c.regrasp.enabled == (task == "screw")


def test_unknown_task_is_refused():
    with pytest.raises(UserError, match="unknown task"):
        controller_config_for_task("cake")
