import numpy as np
import pytest

from screwlfd_drake import geometry as g
from screwlfd_drake.learning.config import ScrewFitConfig
from screwlfd_drake.learning.screw_fit_drake import fit_segment_variant
from screwlfd_drake.learning.screw_fit import (Primitive, fit_segment, progress,
                                               uniform_progress_indices)


def screw_motion(s, q, h, theta_end, n=1500, R0=None, p0=None, noise=0.0, seed=0):
    """Poses of a constant screw motion from (R0, p0), min-jerk progress."""
    s = np.asarray(s, float) / np.linalg.norm(s)
    q = np.asarray(q, float)
    q = q - (q @ s) * s
    u = np.linspace(0, 1, n)
    theta = theta_end * (10 * u**3 - 15 * u**4 + 6 * u**5)
    xi = g.Screw("screw", s, q, h).twist()
    dR, dp = g.exp_se3_matrix(np.broadcast_to(xi, (n, 6)), theta)
    R0 = np.eye(3) if R0 is None else R0
    p0 = np.zeros(3) if p0 is None else p0
    R, p = g.compose(R0, p0, dR, dp)
    if noise:
        rng = np.random.default_rng(seed)
        R = R @ g.exp_so3(noise * rng.standard_normal((n, 3)))
        p = p + noise * 0.1 * rng.standard_normal((n, 3))
    return np.arange(n) / 1000.0, R, p


def test_progress_is_monotone_and_resampling_uniform():
    t, R, p = screw_motion([0, 0, 1], [0.01, 0, 0], 0.002, 1.0)
    prog = progress(R, p)
    assert prog[0] == 0 and prog[-1] == 1 and (np.diff(prog) >= 0).all()
    idx = uniform_progress_indices(prog, 50)
    assert idx[0] == 0 and idx[-1] == len(p) - 1
    assert np.ptp(np.diff(prog[idx])) < 0.01  # near-uniform steps, not near-uniform time


@pytest.mark.parametrize("variant", ["reduced", "reduced_drake", "full"])
def test_noise_free_screw_is_recovered(variant):
    rng = np.random.default_rng(3)
    R0 = g.exp_so3(rng.standard_normal(3))
    s, q, h, th = np.array([0.3, -0.5, 0.8]), np.array([0.02, 0.01, -0.005]), -0.004, 1.3
    t, R, p = screw_motion(s, q, h, th, R0=R0, p0=np.array([0.4, 0.1, 0.3]))
    prim, report = fit_segment_variant(t, R, p, variant=variant)
    s = s / np.linalg.norm(s)
    q = q - (q @ s) * s
    assert prim.kind == "screw" and report.success
    np.testing.assert_allclose(prim.s, s, atol=1e-6)
    np.testing.assert_allclose(prim.q, q, atol=1e-6)
    np.testing.assert_allclose(prim.h, h, atol=1e-6)
    np.testing.assert_allclose(prim.theta_end, th, atol=1e-6)
    assert report.rms_rotation < 1e-6 and report.rms_translation < 1e-6
    assert report.num_variables == {"reduced": 6, "reduced_drake": 8,
                                    "full": 7 + report.num_samples}[variant]


def test_noisy_screw_within_tolerances_and_huber_resists_outliers():
    s, q, h, th = np.array([0.0, 1.0, 0.0]), np.array([0.015, 0.0, 0.0]), 0.003, 0.9
    t, R, p = screw_motion(s, q, h, th, noise=np.deg2rad(0.05))
    # A few gross outliers (a glitch in the pose stream).
    p[500:505] += 0.01
    prim, _ = fit_segment(t, R, p, ScrewFitConfig(resample_points=1500))
    assert np.degrees(np.arccos(prim.s @ s)) < 0.5
    assert np.linalg.norm(prim.q - q) < 5e-4
    assert abs(prim.h - h) < 2e-4


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("loss", ["huber", "l2"])
def test_gauss_newton_reaches_the_mathematical_program_optimum(seed, loss):
    # The fast reduced fit and the Drake reference solve the same problem:
    # random screws, tremor-like noise and a glitch, default resampling.
    rng = np.random.default_rng(seed)
    s = rng.standard_normal(3)
    q = 0.03 * rng.standard_normal(3)
    h = rng.uniform(-0.01, 0.01)
    th = rng.uniform(0.4, 2.5)
    R0 = g.exp_so3(rng.standard_normal(3))
    t, R, p = screw_motion(s, q, h, th, R0=R0, p0=rng.uniform(-0.5, 0.5, 3),
                           noise=np.deg2rad(rng.uniform(0.01, 0.1)), seed=seed)
    p[700:705] += 0.005
    cfg = ScrewFitConfig(loss=loss)
    fast, rep_fast = fit_segment_variant(t, R, p, cfg, variant="reduced")
    ref, rep_ref = fit_segment_variant(t, R, p, cfg, variant="reduced_drake")
    assert rep_fast.success and rep_ref.success
    assert rep_fast.cost <= rep_ref.cost * (1 + 1e-9)
    np.testing.assert_allclose(fast.s, ref.s, atol=1e-6)
    np.testing.assert_allclose(fast.q, ref.q, atol=1e-6)   # m
    np.testing.assert_allclose(fast.h, ref.h, atol=1e-7)   # m/rad
    np.testing.assert_allclose(fast.theta_end, ref.theta_end, atol=1e-6)


def test_residuals_through_quaternions_match_the_matrix_form():
    from screwlfd_drake.learning.screw_fit import residuals, twist_residuals

    rng = np.random.default_rng(0)
    for scale in (1.0, 1e-5, 3.0):
        V = rng.standard_normal((7, 6)) * np.array([scale] * 3 + [0.05] * 3)
        th = np.linspace(-1.0, 1.0, 50)
        R_rel = g.exp_so3(rng.standard_normal((50, 3)))
        p_rel = 0.05 * rng.standard_normal((50, 3))
        ref = residuals(V, np.broadcast_to(th, (7, 50)), R_rel[None], p_rel[None])
        fast = twist_residuals(V, th, g.rotation_to_quaternion(R_rel), p_rel)
        np.testing.assert_allclose(fast, ref, atol=1e-13)


def test_rotation_beyond_pi_is_fitted():
    # A stitched screw-driving motion turns more than half a revolution.
    t, R, p = screw_motion([0, 0, 1], [0, 0, 0], -0.0008 / (2 * np.pi) * 2 * np.pi, 1.5 * np.pi)
    prim, report = fit_segment(t, R, p)
    np.testing.assert_allclose(prim.theta_end, 1.5 * np.pi, atol=1e-5)
    np.testing.assert_allclose(prim.s, [0, 0, 1], atol=1e-6)


def test_pure_translation_by_pca():
    n = 1000
    d = np.array([0.6, 0.0, -0.8])
    u = np.linspace(0, 1, n)
    p = 0.03 * (10 * u**3 - 15 * u**4 + 6 * u**5)[:, None] * d
    R0 = g.exp_so3(np.array([0.0, 0.5, 0.0]))
    R = np.repeat(R0[None], n, axis=0)
    pW = (R0 @ p.T).T + np.array([0.5, 0.0, 0.2])
    prim, report = fit_segment(np.arange(n) / 1000.0, R, pW)
    assert report is None and prim.kind == "translation" and np.isinf(prim.h)
    np.testing.assert_allclose(prim.s, d, atol=1e-9)
    np.testing.assert_allclose(prim.theta_end, 0.03, atol=1e-9)


def test_duration_excludes_dwells():
    t, R, p = screw_motion([1, 0, 0], [0, 0.01, 0], 0.0, 1.0, n=1000)
    R = np.concatenate([np.repeat(R[:1], 500, 0), R, np.repeat(R[-1:], 700, 0)])
    p = np.concatenate([np.repeat(p[:1], 500, 0), p, np.repeat(p[-1:], 700, 0)])
    prim, _ = fit_segment(np.arange(len(p)) / 1000.0, R, p)
    assert 0.7 < prim.duration_s < 1.0  # 1% to 99% of the progress of a 1 s min-jerk


def test_reverse_primitive_undoes_the_forward_one():
    prim = Primitive("screw", np.array([0.0, 0.6, 0.8]), np.array([0.01, 0.0, 0.0]), 0.002, 0.7, 1.0)
    R1, p1 = prim.displacement()
    rev = prim.reversed()
    R2, p2 = rev.displacement()
    R, p = g.compose(R1, p1, R2, p2)
    np.testing.assert_allclose(R, np.eye(3), atol=1e-12)
    np.testing.assert_allclose(p, np.zeros(3), atol=1e-12)
    np.testing.assert_allclose(rev.twist(), -prim.twist())
    t = Primitive("translation", np.array([1.0, 0, 0]), np.zeros(3), float("inf"), 0.02, 1.0)
    np.testing.assert_allclose(t.reversed().twist(), -t.twist())


def test_primitive_dict_round_trip():
    prim = Primitive("translation", np.array([0.0, 0.0, 1.0]), np.zeros(3), float("inf"),
                     0.1 + 0.2, 1.5)
    back = Primitive.from_dict(prim.to_dict())
    assert back.theta_end == prim.theta_end and np.isinf(back.h)
    np.testing.assert_array_equal(back.s, prim.s)


def test_a_small_turn_in_place_is_a_rotation_and_a_small_wobble_a_translation():
    # 2.5 deg about an axis 0.5 mm from E: a key barely begun to turn.
    t, R, p = screw_motion([0, 0, 1], [0.0005, 0, 0], 0.0, np.deg2rad(2.5), n=400)
    prim, _ = fit_segment(t, R, p)
    assert prim.kind == "screw"
    np.testing.assert_allclose(prim.theta_end, np.deg2rad(2.5), rtol=1e-3)
    off = ScrewFitConfig(translation_by_resolution=False)
    assert fit_segment(t, R, p, off)[0].kind == "translation"
    # 20 mm of insertion with 2 deg of wobble stays a translation.
    n = 1000
    u = np.linspace(0, 1, n)
    pW = 0.02 * u[:, None] * np.array([0, 0, 1.0])
    R = g.exp_so3(np.deg2rad(2.0) * u[:, None] * np.array([1.0, 0, 0]))
    assert fit_segment(np.arange(n) / 1000.0, R, pW)[0].kind == "translation"


def test_a_cut_motion_runs_at_its_end_speed():
    from screwlfd_drake.learning.screw_fit import end_speed_duration
    # The first 0.3 s of a 1 s min-jerk turn: accelerating when it was cut.
    t, R, p = screw_motion([0, 0, 1], [0, 0, 0], 0.0, np.pi / 2, n=1000)
    prim, _ = fit_segment(t[:300], R[:300], p[:300])
    d = end_speed_duration(prim, t[:300], R[:300], p[:300])
    speed_end = np.pi / 2 * (30 * 0.25**2 - 60 * 0.25**3 + 30 * 0.25**4)  # at 0.25 s
    assert prim.theta_end / d == pytest.approx(speed_end, rel=0.15)
    assert d < prim.duration_s
