import numpy as np
import pytest

from screwlfd_drake import geometry as g
from screwlfd_drake.learning.dmp import STATE_SIZE, CartesianDmp
from screwlfd_drake.learning.skill import learn
from screwlfd_drake.learning.synthetic import random_demonstration


def rms_errors(dmp_p, dmp_q, p, q):
    n = min(len(p), len(dmp_p))
    ep = np.sqrt(np.mean(np.sum((dmp_p[:n] - p[:n]) ** 2, axis=1)))
    rel = g.quaternion_multiply(dmp_q[:n], g.quaternion_conjugate(q[:n]))
    eo = np.sqrt(np.mean(np.linalg.norm(g.quaternion_to_rotvec(rel), axis=1) ** 2))
    return ep, np.degrees(eo)


@pytest.fixture(scope="module")
def free_space():
    """The smoothed free-space part of a synthetic demonstration (what learn() uses)."""
    demo, truth = random_demonstration(4)
    skill, trace = learn(demo, return_trace=True)
    on = trace.contact[0]
    q = g.quaternion_sign_continuity(g.rotation_to_quaternion(trace.R[:on + 1]))
    return demo.t[:on + 1], trace.p[:on + 1], q, skill


def test_dmp_reproduces_its_demonstration(free_space):
    t, p, q, skill = free_space
    dmp = CartesianDmp.learn(t, p, q)
    _, P, Q = dmp.rollout(dt=t[1] - t[0])
    ep, eo = rms_errors(P, Q, p, q)
    assert ep < 1e-3 and eo < 0.5, (ep, eo)
    # ... and so do the DMPs inside the learned skill, forward and reverse.
    _, P, Q = skill.forward_dmp.rollout()
    ep, eo = rms_errors(P, Q, p, q)
    assert ep < 1e-3 and eo < 0.5, (ep, eo)
    _, P, Q = skill.reverse_dmp.rollout()
    ep, eo = rms_errors(P, Q, p[::-1], q[::-1])
    assert ep < 1e-3 and eo < 0.5, (ep, eo)


def test_step_is_pure_and_state_is_flat(free_space):
    t, p, q, _ = free_space
    dmp = CartesianDmp.learn(t, p, q)
    s0 = dmp.initial_state(p[0], q[0])
    assert s0.shape == (STATE_SIZE,) and s0[0] == 1.0
    copy = s0.copy()
    s1 = dmp.step(s0, 0.001)
    np.testing.assert_array_equal(s0, copy)
    np.testing.assert_array_equal(dmp.step(s0, 0.001), s1)
    X = dmp.pose(s1)
    np.testing.assert_allclose(X.translation(), s1[1:4])
    assert abs(np.linalg.norm(dmp.quaternion(s1)) - 1) < 1e-12


def test_temporal_scaling_keeps_the_path(free_space):
    t, p, q, _ = free_space
    dmp = CartesianDmp.learn(t, p, q)
    _, P1, _ = dmp.rollout(dt=0.001)
    _, P2, _ = dmp.rollout(dt=0.001, tau=2 * dmp.duration)
    assert len(P2) == 2 * len(P1) - 1
    np.testing.assert_allclose(P2[::2][:len(P1)], P1, atol=2e-4)


def test_new_start_and_goal_are_reached(free_space):
    t, p, q, _ = free_space
    dmp = CartesianDmp.learn(t, p, q)
    goal_p = p[-1] + np.array([0.02, -0.01, 0.0])
    goal_q = g.quaternion_multiply(g.rotvec_to_quaternion(np.array([0.0, 0.0, 0.2])), q[-1])
    _, P, Q = dmp.rollout(duration=3 * dmp.duration, p0=p[0] + 0.01, goal_p=goal_p,
                          goal_quat=goal_q)
    np.testing.assert_allclose(P[0], p[0] + 0.01)
    np.testing.assert_allclose(P[-1], goal_p, atol=1e-4)
    assert abs(abs(Q[-1] @ goal_q) - 1) < 1e-6


def test_dict_round_trip_is_exact(free_space):
    t, p, q, _ = free_space
    dmp = CartesianDmp.learn(t, p, q)
    back = CartesianDmp.from_dict(dmp.to_dict())
    s = dmp.initial_state()
    for _ in range(10):
        s2 = back.step(s, 0.001)
        np.testing.assert_array_equal(dmp.step(s, 0.001), s2)
        s = s2


def test_the_linear_model_of_the_fit_is_the_integration(free_space):
    # The weights are fitted through e = e_free + L Phi W: it must be the
    # rollout itself (position part), to rounding.
    from screwlfd_drake.learning.dmp import _basis, _features, _linear_rollout

    t, p, q, _ = free_space
    dmp = CartesianDmp.learn(t, p, q)
    n = len(t)
    kappa = 1.0 / (n - 1)
    _, Phi = _features(np.exp(-dmp.alpha_x * kappa * np.arange(n)),
                       *_basis(dmp.n_basis, dmp.alpha_x))
    free, forced = _linear_rollout(n, kappa, dmp.alpha_z, dmp.beta_z, p[0] - p[-1],
                                   dmp.duration * dmp.v0, Phi)
    _, P, _ = dmp.rollout(dt=dmp.duration / (n - 1))
    np.testing.assert_allclose(free + forced @ dmp.weights_p + p[-1], P[:n], atol=1e-10)


def test_converges_to_the_goal_after_T_without_wandering():
    from screwlfd_drake.bench.learning import peg_free_space, smooth_synthetic

    for (t, p, q), wander_m in ((smooth_synthetic(), 1e-4), (peg_free_space(), 2e-3)):
        for n_basis in (30, 100):
            from screwlfd_drake.learning.config import DmpConfig

            dmp = CartesianDmp.learn(t, p, q, DmpConfig(n_basis=n_basis))
            _, P, Q = dmp.rollout(dt=float(t[1] - t[0]), duration=3 * dmp.duration)
            after = P[len(t):]
            # The peg's free-space part ends moving (4 mm/s at contact): a
            # little overshoot is its own; the weights must not add more.
            assert np.linalg.norm(after - p[-1], axis=1).max() < wander_m
            assert np.linalg.norm(P[-1] - p[-1]) < 1e-5
            assert abs(abs(Q[-1] @ q[-1]) - 1) < 1e-9


def test_as_accurate_as_movement_primitives_cartesian_dmp():
    pytest.importorskip("movement_primitives")
    from screwlfd_drake.bench.learning import _ours, _peer, smooth_synthetic

    traj = smooth_synthetic()
    ours, peer = _ours(*traj, 30, 1), _peer(*traj, 30, 1)
    assert ours[2] <= peer[2] and ours[3] <= peer[3], (ours, peer)  # mm, deg RMS
