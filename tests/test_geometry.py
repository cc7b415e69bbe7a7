"""Property tests of the SE(3) maps: exp(log(X)) = X near 0 and pi, twist <-> screw."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from pydrake.math import RigidTransform, RotationMatrix

from screwlfd_drake import geometry as g

finite = st.floats(-1.0, 1.0, allow_nan=False)
vec3 = st.tuples(finite, finite, finite).map(np.array)


def unit(v):
    n = np.linalg.norm(v)
    return v / n if n > 1e-6 else np.array([0.0, 0.0, 1.0])


# Rotation angles clustered where the closed forms are delicate: 0 and pi.
near_zero = st.floats(0.0, 1e-3)
near_pi = st.floats(0.0, 1e-3).map(lambda e: np.pi - e)
anywhere = st.floats(0.0, np.pi)
angles = st.one_of(near_zero, near_pi, anywhere, st.just(0.0), st.just(np.pi))


def assert_pose_close(R1, p1, R2, p2, tol=1e-9):
    np.testing.assert_allclose(R1, R2, atol=tol)
    np.testing.assert_allclose(p1, p2, atol=tol)


@settings(max_examples=200, deadline=None)
@given(axis=vec3, angle=angles, p=vec3)
def test_exp_of_log_is_identity(axis, angle, p):
    R = g.exp_so3(unit(axis) * angle)
    xi = g.log_se3_matrix(R, p)
    R2, p2 = g.exp_se3_matrix(xi)
    assert_pose_close(R, p, R2, p2)
    assert np.linalg.norm(xi[:3]) <= np.pi + 1e-12


@settings(max_examples=200, deadline=None)
@given(axis=vec3, angle=st.one_of(near_zero, anywhere.filter(lambda a: a < np.pi - 1e-3)), v=vec3)
def test_log_of_exp_is_identity_below_pi(axis, angle, v):
    xi = np.concatenate([unit(axis) * angle, v])
    R, p = g.exp_se3_matrix(xi)
    np.testing.assert_allclose(g.log_se3_matrix(R, p), xi, atol=1e-8)


@settings(max_examples=200, deadline=None)
@given(axis=vec3, angle=angles)
def test_rotation_quaternion_rotvec_round_trips(axis, angle):
    w = unit(axis) * angle
    R = g.exp_so3(w)
    q = g.rotation_to_quaternion(R)
    np.testing.assert_allclose(np.linalg.norm(q), 1.0, atol=1e-12)
    np.testing.assert_allclose(g.quaternion_to_rotation(q), R, atol=1e-12)
    np.testing.assert_allclose(g.quaternion_to_rotation(g.rotvec_to_quaternion(w)), R, atol=1e-12)
    w2 = g.log_so3(R)
    np.testing.assert_allclose(g.exp_so3(w2), R, atol=1e-9)


@settings(max_examples=200, deadline=None)
@given(s=vec3, q=vec3, h=st.floats(-0.05, 0.05), mag=st.floats(1e-3, 5.0))
def test_twist_screw_twist(s, q, h, mag):
    s = unit(s)
    q = q - (q @ s) * s
    xi = g.Screw("screw", s, q, h).twist() * mag
    screw, m = g.twist_to_screw(xi)
    assert screw.kind == "screw"
    np.testing.assert_allclose(m, mag, rtol=1e-12)
    np.testing.assert_allclose(screw.s, s, atol=1e-12)
    np.testing.assert_allclose(screw.q, q, atol=1e-9)
    np.testing.assert_allclose(screw.h, h, atol=1e-9)
    np.testing.assert_allclose(g.screw_to_twist(screw, m), xi, atol=1e-9)


@given(d=vec3, mag=st.floats(1e-3, 2.0))
def test_pure_translation_is_its_own_kind(d, mag):
    d = unit(d)
    screw, m = g.twist_to_screw(np.concatenate([np.zeros(3), d * mag]))
    assert screw.kind == "translation" and np.isinf(screw.h)
    np.testing.assert_allclose(screw.s, d, atol=1e-12)
    np.testing.assert_allclose(m, mag)
    R, p = g.exp_se3_matrix(screw.twist(), m)
    np.testing.assert_allclose(R, np.eye(3), atol=1e-15)
    np.testing.assert_allclose(p, d * mag, atol=1e-12)


def test_zero_twist_has_no_screw():
    import pytest

    with pytest.raises(ValueError):
        g.twist_to_screw(np.zeros(6))


@settings(max_examples=100, deadline=None)
@given(s=vec3, q=vec3, h=st.floats(-0.05, 0.05), theta=st.floats(-3.0, 3.0))
def test_screw_motion_rotates_about_the_axis_and_advances_h_theta(s, q, h, theta):
    s = unit(s)
    q = q - (q @ s) * s
    R, p = g.exp_se3_matrix(g.Screw("screw", s, q, h).twist(), theta)
    # Points on the axis move along the axis by h theta.
    np.testing.assert_allclose(R @ q + p, q + h * theta * s, atol=1e-9)
    np.testing.assert_allclose(R @ s, s, atol=1e-12)


@settings(max_examples=100, deadline=None)
@given(axis=vec3, angle=anywhere, t=vec3, s=vec3, q=vec3, h=st.floats(-0.05, 0.05),
       theta=st.floats(-2.0, 2.0))
def test_transform_screw_matches_conjugated_motion(axis, angle, t, s, q, h, theta):
    X_AB = RigidTransform(RotationMatrix(g.exp_so3(unit(axis) * angle)), t)
    s = unit(s)
    q = q - (q @ s) * s
    screw_B = g.Screw("screw", s, q, h)
    screw_A = g.transform_screw(X_AB, screw_B)
    motion_B = g.exp_se3(screw_B.twist(), theta)
    lhs = X_AB @ motion_B @ X_AB.inverse()
    rhs = g.exp_se3(screw_A.twist(), theta)
    np.testing.assert_allclose(lhs.GetAsMatrix4(), rhs.GetAsMatrix4(), atol=1e-9)
    assert abs(screw_A.q @ screw_A.s) < 1e-9


def test_rigid_transform_wrappers_match_batched():
    rng = np.random.default_rng(0)
    xi = rng.standard_normal(6)
    X = g.exp_se3(xi, 0.7)
    R, p = g.exp_se3_matrix(xi, 0.7)
    np.testing.assert_allclose(X.rotation().matrix(), R, atol=1e-14)
    np.testing.assert_allclose(g.log_se3(X), g.log_se3_matrix(R, p), atol=1e-14)
    Rs, ps = g.poses_to_arrays([X, X.inverse()])
    np.testing.assert_allclose(ps[0], p)


def test_relative_twists_of_a_constant_screw_are_constant():
    xi = np.array([0.3, -0.2, 0.9, 0.01, 0.02, -0.03])
    theta = np.linspace(0, 2.5, 50) ** 1.5  # non-uniform progress
    R, p = g.exp_se3_matrix(np.broadcast_to(xi, (50, 6)), theta)
    steps = g.relative_twists(R, p)
    np.testing.assert_allclose(steps / np.diff(theta)[:, None], np.broadcast_to(xi, (49, 6)),
                               atol=1e-9)


def test_quaternion_helpers():
    rng = np.random.default_rng(1)
    q = g.rotvec_to_quaternion(rng.standard_normal((20, 3)))
    R = g.quaternion_to_rotation(q)
    qq = g.quaternion_multiply(q[:-1], q[1:])
    np.testing.assert_allclose(g.quaternion_to_rotation(qq), R[:-1] @ R[1:], atol=1e-12)
    flipped = q * np.where(np.arange(20) % 3 == 0, -1.0, 1.0)[:, None]
    c = g.quaternion_sign_continuity(flipped)
    assert (np.sum(c[1:] * c[:-1], axis=1) >= 0).all()
    np.testing.assert_allclose(g.quaternion_to_rotation(c), R, atol=1e-12)
    # slerp: endpoints, midpoint angle, and the shorter arc.
    a, b = q[0], q[1]
    np.testing.assert_allclose(g.quaternion_slerp(a, b, 0.0), a, atol=1e-12)
    np.testing.assert_allclose(abs(g.quaternion_slerp(a, b, 1.0) @ b), 1.0, atol=1e-12)
    m = g.quaternion_slerp(a, -b, 0.5)
    ang_am = np.linalg.norm(g.quaternion_to_rotvec(g.quaternion_multiply(g.quaternion_conjugate(a), m)))
    ang_ab = np.linalg.norm(g.quaternion_to_rotvec(g.quaternion_multiply(g.quaternion_conjugate(a), b)))
    np.testing.assert_allclose(ang_am, ang_ab / 2, atol=1e-9)


def _series_coeffs(t):
    """(a, b, c) of the SE(3) exp by their Taylor series: exact to double for t < 1e-2."""
    from math import factorial

    def sum_from(k0):
        return sum((-1) ** k * t ** (2 * k) / factorial(2 * k + k0) for k in range(8))

    return sum_from(1), sum_from(2), sum_from(3)


def test_se3_exp_is_accurate_just_above_the_series_switch():
    # (1 - cos t) / t^2 loses about eps / t^2 relative just above t = 1e-4;
    # the translation then erred by ~1e-12 m per metre of twist.
    rng = np.random.default_rng(0)
    worst = 0.0
    for t in np.geomspace(1.0001e-4, 1e-2, 200):
        s = rng.standard_normal(3)
        w = t * s / np.linalg.norm(s)
        v = rng.standard_normal(3)
        R, p = g.exp_se3_matrix(np.concatenate([w, v]), 1.0)
        a, b, c = _series_coeffs(t)
        W = g.hat(w)
        assert np.abs(R - (np.eye(3) + a * W + b * W @ W)).max() < 1e-15
        worst = max(worst, np.abs(p - (np.eye(3) + b * W + c * W @ W) @ v).max() / np.linalg.norm(v))
    assert worst < 1e-14
