import numpy as np

from screwlfd_drake import geometry as g
from screwlfd_drake.learning.config import SmoothingConfig
from screwlfd_drake.learning.smoothing import (cumulative_product, filter_increments,
                                               integrate_twists, smooth_se3)
from screwlfd_drake.learning.synthetic import random_demonstration


def test_cumulative_product_matches_sequential():
    rng = np.random.default_rng(0)
    M = np.tile(np.eye(4), (37, 1, 1))
    M[:, :3, :3] = g.exp_so3(0.3 * rng.standard_normal((37, 3)))
    M[:, :3, 3] = rng.standard_normal((37, 3))
    C = cumulative_product(M)
    acc = np.eye(4)
    for i in range(37):
        acc = acc @ M[i]
        np.testing.assert_allclose(C[i], acc, atol=1e-12)


def test_integrating_the_increments_gives_back_the_trajectory():
    xi = np.array([0.2, 0.1, -0.4, 0.01, 0.0, 0.02])
    R, p = g.exp_se3_matrix(np.broadcast_to(xi, (100, 6)), np.linspace(0, 1, 100))
    Ri, pi = integrate_twists(R[0], p[0], g.relative_twists(R, p))
    np.testing.assert_allclose(Ri, R, atol=1e-12)
    np.testing.assert_allclose(pi, p, atol=1e-12)


def test_a_constant_screw_stays_on_its_screw():
    # Noise-free constant screw with a min-jerk speed profile: smoothing may
    # change the timing along the screw but not the screw.
    xi = np.array([0.0, 0.6, 0.8, 0.003, -0.01, 0.002])
    u = np.linspace(0, 1, 2000)
    theta = 10 * u**3 - 15 * u**4 + 6 * u**5
    R, p = g.exp_se3_matrix(np.broadcast_to(xi, (2000, 6)), theta)
    Rs, ps, inc = smooth_se3(R, p, 1000.0)
    moving = np.linalg.norm(inc, axis=1) > 1e-9
    dirs = inc[moving] / np.linalg.norm(inc[moving], axis=1, keepdims=True)
    np.testing.assert_allclose(dirs, np.broadcast_to(xi / np.linalg.norm(xi), dirs.shape),
                               atol=1e-9)
    np.testing.assert_allclose(ps[-1], p[-1], atol=1e-7)


def test_smoothing_removes_tremor_without_moving_the_trajectory():
    demo, truth = random_demonstration(3)
    clean, _ = random_demonstration(3, tremor_m=0.0, tremor_deg=0.0)
    R, p = demo.poses()
    Rc, pc = clean.poses()
    Rs, ps, inc = smooth_se3(R, p, 1000.0)
    # In a dwell (between motions) the tremor's speed drops five-fold, to
    # about 1 mm/s at most.
    e, b = truth.motion_ends[0] + 150, truth.boundaries[1] - 150
    raw_speed = np.linalg.norm(np.diff(p[e:b], axis=0), axis=1) * 1000
    smooth_speed = np.linalg.norm(inc[e:b, 3:], axis=1) * 1000
    assert np.mean(smooth_speed) < 0.2 * np.mean(raw_speed)
    assert np.percentile(smooth_speed, 99) < 1.5e-3
    # Close to the noise-free trajectory on average (tremor is 0.1 mm RMS).
    assert np.mean(np.linalg.norm(ps - pc, axis=1)) < 1e-4


def test_zero_sigma_is_no_smoothing():
    x = np.random.default_rng(0).standard_normal((50, 6))
    np.testing.assert_array_equal(filter_increments(x, 1000.0, 0.0), x)
    y = filter_increments(x, 1000.0, SmoothingConfig().sigma_s)
    np.testing.assert_allclose(y.sum(axis=0), x.sum(axis=0), rtol=0.05, atol=0.5)
