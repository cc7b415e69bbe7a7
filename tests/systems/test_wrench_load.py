import numpy as np
import pytest

from screwlfd_drake.controller.config import LoadWeights
from screwlfd_drake.wrench import axis_decomposition, lateral_torque_norm, scalar_load
from tests.systems.helpers import wrench


def test_decomposition_of_a_known_wrench():
    # Axis along z through q = (0.1, 0, 0); force (1, 2, -3), torque (0.5, 0, 0.2).
    w = wrench((0.5, 0.0, 0.2), (1.0, 2.0, -3.0))
    f_par, t_par, f_perp, t_perp = axis_decomposition(w, (0, 0, 1), (0.1, 0, 0))
    # Moment about q: tau - q x F = (0.5, 0, 0.2) - (0, 0.3, 0.2) = (0.5, -0.3, 0).
    assert f_par == pytest.approx(-3.0)
    assert t_par == pytest.approx(0.0)
    assert f_perp == pytest.approx(np.sqrt(5.0))
    assert t_perp == pytest.approx(np.sqrt(0.34))


def test_load_is_positive_when_the_environment_resists_motion_along_s():
    weights = LoadWeights(kF_par=1.0, kT_par=5.0, kF_perp=0.0, kT_perp=0.0)
    s, q = (0.0, 0.0, 1.0), (0.0, 0.0, 0.0)
    assert scalar_load(wrench(force=(0, 0, -2.0)), s, q, weights) == pytest.approx(2.0)
    assert scalar_load(wrench(force=(0, 0, 2.0)), s, q, weights) == pytest.approx(-2.0)
    # A torque opposing rotation about +s.
    assert scalar_load(wrench(torque=(0, 0, -0.1)), s, q, weights) == pytest.approx(0.5)


def test_perpendicular_parts_always_add_to_the_load():
    weights = LoadWeights(kF_par=0.0, kT_par=0.0, kF_perp=0.1, kT_perp=2.0)
    w = wrench((0.0, -0.3, 0.0), (-4.0, 0.0, 0.0))
    assert scalar_load(w, (0, 0, 1), (0, 0, 0), weights) == pytest.approx(0.1 * 4.0 + 2.0 * 0.3)


def test_lateral_torque_ignores_tz():
    assert lateral_torque_norm(wrench((3.0, 4.0, 100.0))) == pytest.approx(5.0)


def test_contact_load_lets_no_term_cancel_another():
    # The lock's plug turning back on its spring: an aiding axial torque
    # (L's axial term negative) and the dither's lateral contact (positive).
    from screwlfd_drake.wrench import contact_load
    weights = LoadWeights(kF_par=1.0, kT_par=30.0, kF_perp=0.1, kT_perp=0.1)
    w = wrench((0.0, 0.0, 0.009), (2.7, 0.0, 0.0))
    s, q = (0.0, 0.0, 1.0), (0.0, 0.0, 0.0)
    assert abs(scalar_load(w, s, q, weights)) < 0.01          # cancels: reads "free"
    assert contact_load(w, s, q, weights) == pytest.approx(30 * 0.009 + 0.1 * 2.7)
    assert contact_load(wrench(), s, q, weights) == 0.0


@pytest.mark.parametrize("s, q", [((0, 0, 1.0), (0, 0, 0.0)), ((0, 0.6, 0.8), (0.05, 0.02, 0.0))])
def test_noise_load_is_the_mean_contact_load_of_gaussian_noise(s, q):
    from screwlfd_drake.wrench import contact_load, noise_load
    weights = LoadWeights(kF_par=1.5, kT_par=10.0, kF_perp=1.0, kT_perp=1.0)
    sigma = np.array([0.001, 0.002, 0.001, 0.03, 0.03, 0.04])
    x = np.random.default_rng(4).standard_normal((40000, 6)) * sigma
    mean = np.mean([contact_load(w.tolist(), s, q, weights) for w in x])
    assert noise_load(sigma, s, q, weights) == pytest.approx(mean, rel=0.02)
