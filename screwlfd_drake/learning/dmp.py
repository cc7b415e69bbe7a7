"""Cartesian DMP: position plus unit quaternion (Ude et al. 2014), one phase.

Transformation systems, with temporal scaling tau (the demonstrated
duration unless told otherwise):

  tau x'   = -alpha_x x                                   (shared phase)
  tau z'   = alpha_z (beta_z (g - p) - z) + f_p(x),    tau p' = z
  tau eta' = alpha_z (beta_z log(g_q * q^-1) - eta) + f_o(x),
  q(t + dt) = Exp(dt / tau * eta) * q(t)                  (world-frame rotation)

log is the rotation vector (twice the quaternion log); forcing terms
f(x) = x sum_i psi_i(x) w_i / sum_i psi_i(x) = Phi(x) W with Gaussian bases
equally spaced in time. beta_z = alpha_z / 4 (critical damping).

Weights by regularized global least squares on the trajectory itself: the
integration below (step dt = the demonstration's sample period) is linear
in the forcing, so e_k = p_k - g obeys, with kappa = dt / tau, a = alpha_z,
b = beta_z, the recurrence
  e_{k+1} = (2 - a kappa - a b kappa^2) e_k - (1 - a kappa) e_{k-1} + kappa^2 f_k
and the rollout is e = e_free + L Phi W (L the recurrence as a filter).
W minimizes |e_free + L Phi W - e_demo|^2 over [0, T] plus `AFTER_T_WEIGHT`
times |e|^2 over [T, 2T] (the goal held: the weights the demonstration
leaves free must not make the DMP wander after T) plus a relative ridge.
The orientation uses the same filter on e = -log(g q^-1), linearized about
the demonstration itself: e ~ e_demo + L (Phi W - f*), with f* the forcing
under which the quaternion integration passes exactly through the
demonstrated q_k (eta_{k+1} = log(q_{k+1} q_k^-1) / kappa), so only the
small fitting error, not the whole motion, goes through the linearization.

For a LeafSystem the DMP is pure: `initial_state` makes a flat state vector
[x, p (3), quat (4), z (3), eta (3)] (14), `step(state, dt, ...)` returns the
next one (semi-implicit Euler, exact phase decay), `pose(state)` is the
desired RigidTransform. Nothing is stored in the object while running.
"""

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from screwlfd_drake import geometry
from screwlfd_drake.learning.config import DmpConfig

STATE_SIZE = 14
# Weight of the goal-holding rows after T against the demonstration's rows:
# a hundredth, so that they decide only what the demonstration leaves free.
AFTER_T_WEIGHT = 0.01
# Relative ridge (lambda / mean diagonal of the normal matrix): numerical only.
RIDGE = 1e-9
_X, _P, _Q, _Z, _ETA = 0, slice(1, 4), slice(4, 8), slice(8, 11), slice(11, 14)


def _basis(n, alpha_x):
    """Centers and widths of n Gaussian bases equally spaced in time."""
    c = np.exp(-alpha_x * np.linspace(0.0, 1.0, n))
    d = np.diff(c)
    d = np.concatenate([d, d[-1:]]) if n > 1 else np.array([0.1])
    h = 1.0 / (0.65 * d) ** 2
    return c, h


def _features(x, centers, widths):
    """x * psi_i(x) / sum psi (..., n)."""
    x = np.asarray(x, float)
    psi = np.exp(-widths * (x[..., None] - centers) ** 2)
    return psi, x[..., None] * psi / np.maximum(psi.sum(axis=-1, keepdims=True), 1e-300)


def _angular_velocity(quat, t):
    """World-frame angular velocity (N, 3) of a quaternion sequence, central differences."""
    q = geometry.quaternion_sign_continuity(quat)
    n = len(q)
    w = np.zeros((n, 3))
    if n < 2:
        return w
    # q_{k+1} = Exp(w dt) q_k  ->  w = log(q_{k+1} q_k^-1) / dt
    d = geometry.quaternion_to_rotvec(
        geometry.quaternion_multiply(q[1:], geometry.quaternion_conjugate(q[:-1])))
    dt = np.diff(t)
    fwd = d / dt[:, None]
    w[1:-1] = 0.5 * (fwd[1:] + fwd[:-1])
    w[0], w[-1] = fwd[0], fwd[-1]
    return w


def _orientation_error(goal_quat, quat):
    """log(g * q^-1) as a rotation vector (..., 3)."""
    return geometry.quaternion_to_rotvec(
        geometry.quaternion_multiply(goal_quat, geometry.quaternion_conjugate(quat)))


def _linear_rollout(n, kappa, az, bz, e0, z0, F):
    """(free (n, m), forced (n, k)): e_k of the integration from (e0, z0) unforced,
    and from rest forced by each column of F (n, k).

    The recurrence of the module docstring, e_{k+1} = c1 e_k - c2 e_{k-1} +
    kappa^2 f_k: its two homogeneous solutions (e_0, e_{-1}) = (1, 0) and
    (0, 1) by a scalar loop, the forced response as their convolution with
    F (by FFT), e_{-1} = e_0 - kappa z_0 giving the start velocity.
    """
    c2 = 1.0 - kappa * az
    c1 = 1.0 + c2 - kappa**2 * az * bz
    A, B = np.empty(n), np.empty(n)
    a0, a1, b0, b1 = 0.0, 1.0, 1.0, 0.0   # (y_{k-1}, y_k) of each solution
    for k in range(n):
        A[k], B[k] = a1, b1
        a0, a1 = a1, c1 * a1 - c2 * a0
        b0, b1 = b1, c1 * b1 - c2 * b0
    free = np.outer(A, e0) + np.outer(B, e0 - kappa * z0)
    m = 1 << int(2 * n - 1).bit_length()
    h = np.zeros(n)
    h[1:] = kappa**2 * A[:-1]          # response to a unit f_0
    # Along contiguous rows: pocketfft is several times slower across a stride.
    FT = np.ascontiguousarray(np.asarray(F, float).T)
    forced = np.fft.irfft(np.fft.rfft(h, m) * np.fft.rfft(FT, m, axis=1), m, axis=1)[:, :n]
    return free, forced.T


def _exact_orientation_forcing(kappa, az, quat, tu, t, goal_quat, eta0, n_rows):
    """f*_k (n_rows, 3) under which the orientation integration from eta0 passes
    through the demonstrated q_k (on the grid tu), then stays at the goal.

    eta_{k+1} = log(q_{k+1} q_k^-1) / kappa exactly; f_k from the eta update.
    """
    bz = az / 4.0
    if len(tu) != len(t) or np.abs(tu - t).max() > 1e-9 * max(1.0, t[-1]):
        idx = np.clip(np.searchsorted(t, tu, side="right") - 1, 0, len(t) - 2)
        u = np.clip((tu - t[idx]) / (t[idx + 1] - t[idx]), 0.0, 1.0)
        quat = geometry.quaternion_sign_continuity(
            geometry.quaternion_slerp(quat[idx], quat[idx + 1], u))
    n = len(tu)
    q = np.concatenate([quat, np.broadcast_to(goal_quat, (n_rows + 1 - n, 4))])
    r = _orientation_error(goal_quat, q)
    eta = np.empty((n_rows + 1, 3))
    eta[0] = eta0
    eta[1:] = geometry.quaternion_to_rotvec(
        geometry.quaternion_multiply(q[1:], geometry.quaternion_conjugate(q[:-1]))) / kappa
    return (eta[1:] - eta[:-1]) / kappa - az * (bz * r[:-1] - eta[:-1])


# Scalar quaternion helpers for `step` (one quaternion at a time in a 1 kHz
# LeafSystem: plain floats are several times faster than small numpy calls).


def _qmul(a, b):
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return (aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw)


def _exp_quat(wx, wy, wz):
    t = math.sqrt(wx * wx + wy * wy + wz * wz)
    k = 0.5 - t * t / 48 if t < 1e-4 else math.sin(t / 2) / t
    return (math.cos(t / 2), wx * k, wy * k, wz * k)


def _log_quat(q):
    w, x, y, z = q
    if w < 0:
        w, x, y, z = -w, -x, -y, -z
    sv = math.sqrt(x * x + y * y + z * z)
    if sv < 1e-8:
        k = 2.0 / max(w, 1e-300) * (1 + sv * sv / 6)
    else:
        k = 2 * math.atan2(sv, w) / sv
    return (x * k, y * k, z * k)


@dataclass
class CartesianDmp:
    """A learned Cartesian DMP; see the module docstring for the equations."""

    duration: float           # demonstrated duration, the default tau (s)
    p0: np.ndarray            # demonstrated start and goal
    quat0: np.ndarray
    goal_p: np.ndarray
    goal_quat: np.ndarray
    v0: np.ndarray            # demonstrated start velocity (linear, angular), world frame
    w0: np.ndarray
    weights_p: np.ndarray     # (n_basis, 3)
    weights_o: np.ndarray     # (n_basis, 3)
    alpha_z: float = 25.0
    alpha_x: float = 4.605170185988091

    @property
    def beta_z(self):
        return self.alpha_z / 4.0

    @property
    def n_basis(self):
        return len(self.weights_p)

    # ---------------------------------------------------------- learning

    @classmethod
    def learn(cls, t, p, quat, config=None):
        """Learn from a demonstration sampled at times t (N,), p (N, 3), quat (N, 4)."""
        cfg = config or DmpConfig()
        t = np.asarray(t, float) - float(t[0])
        p = np.asarray(p, float)
        quat = geometry.quaternion_sign_continuity(np.asarray(quat, float))
        tau = float(t[-1])
        if not tau > 0:
            raise ValueError("a DMP needs a demonstration longer than one sample")
        az, ax = cfg.alpha_z, cfg.alpha_x
        n = len(t)
        v = np.gradient(p, t, axis=0)
        w = _angular_velocity(quat, t)
        g, gq = p[-1], quat[-1]
        # The demonstration on the uniform grid the fit integrates on, and the
        # same time again after T with the goal as target.
        kappa = 1.0 / (n - 1)
        tu = np.linspace(0.0, tau, n)
        target = np.zeros((2 * n - 1, 6))
        e_o = -_orientation_error(gq, quat)
        for j in range(3):
            target[:n, j] = np.interp(tu, t, p[:, j] - g[j])
            target[:n, 3 + j] = np.interp(tu, t, e_o[:, j])
        c, h = _basis(cfg.n_basis, ax)
        _, Phi = _features(np.exp(-ax * kappa * np.arange(2 * n - 1)), c, h)
        # Far from its centre a basis underflows to subnormal numbers, which
        # make the products and FFTs below some 100 times slower: zero them.
        Phi[Phi < 1e-200] = 0.0
        e0 = np.concatenate([target[0, :3], target[0, 3:]])
        z0 = tau * np.concatenate([v[0], w[0]])
        free, forced = _linear_rollout(len(Phi), kappa, az, az / 4.0, e0, z0, Phi)
        rows = np.ones(len(Phi))
        rows[n:] = math.sqrt(AFTER_T_WEIGHT)
        G = forced * rows[:, None]
        A = G.T @ G
        A[np.diag_indices_from(A)] += RIDGE * np.trace(A) / len(A)
        # Orientation: the rollout linearized about the target itself,
        # e ~ e* + L (Phi W - f*), f* the forcing that makes the quaternion
        # integration follow e* exactly (from rest at the goal after T).
        target[:, 3:] = _exact_orientation_forcing(kappa, az, quat, tu, t, gq, z0[3:], len(Phi))
        target[:, 3:] = free[:, 3:] + _linear_rollout(len(Phi), kappa, az, az / 4.0, np.zeros(3),
                                                      np.zeros(3), target[:, 3:])[1]
        W = np.linalg.solve(A, G.T @ ((target - free) * rows[:, None]))
        wp, wo = W[:, :3], W[:, 3:]
        return cls(duration=tau, p0=p[0].copy(), quat0=quat[0].copy(), goal_p=g.copy(),
                   goal_quat=gq.copy(), v0=v[0].copy(), w0=w[0].copy(), weights_p=wp,
                   weights_o=wo, alpha_z=az, alpha_x=ax)

    # ---------------------------------------------------------- running

    @cached_property
    def _centers_widths(self):
        return _basis(self.n_basis, self.alpha_x)

    @cached_property
    def _weights(self):
        return np.hstack([self.weights_p, self.weights_o])

    def forcing(self, x):
        """(f_p, f_o) at phase x (scalar or array)."""
        c, h = self._centers_widths
        psi = np.exp(-h * (np.asarray(x, float)[..., None] - c) ** 2)
        f = (x * (psi @ self._weights).T).T / np.maximum(psi.sum(axis=-1), 1e-300)[..., None]
        return f[..., :3], f[..., 3:]

    def initial_state(self, p0=None, quat0=None, v0=None, w0=None):
        """State vector at phase 1; defaults: the demonstrated start pose and velocity."""
        s = np.zeros(STATE_SIZE)
        s[_X] = 1.0
        s[_P] = self.p0 if p0 is None else p0
        q = np.asarray(self.quat0 if quat0 is None else quat0, float)
        s[_Q] = q / np.linalg.norm(q)
        s[_Z] = self.duration * np.asarray(self.v0 if v0 is None else v0, float)
        s[_ETA] = self.duration * np.asarray(self.w0 if w0 is None else w0, float)
        return s

    @cached_property
    def _step_constants(self):
        c, h = self._centers_widths
        g = tuple(float(v) for v in self.goal_p)
        gq = tuple(float(v) for v in self.goal_quat)
        return c, -h, self._weights, g, gq

    def step(self, state, dt, goal_p=None, goal_quat=None, tau=None):
        """The state dt seconds later (a new array; `state` is not changed).

        Plain floats except the forcing (six small array operations over the
        bases): a 1 kHz LeafSystem calls this every tick.
        """
        c, neg_h, W, g, gq = self._step_constants
        tau = self.duration if tau is None else float(tau)
        if goal_p is not None:
            g = tuple(float(v) for v in goal_p)
        if goal_quat is not None:
            gq = tuple(float(v) for v in goal_quat)
        x, px, py, pz, qw, qx, qy, qz, zx, zy, zz, ex, ey, ez = (
            state.tolist() if isinstance(state, np.ndarray) else [float(v) for v in state])
        d = x - c
        psi = np.exp(neg_h * (d * d))
        fpx, fpy, fpz, fox, foy, foz = ((psi @ W) * (x / max(float(psi.sum()), 1e-300))).tolist()
        az = self.alpha_z
        abz = az * az / 4.0
        k = dt / tau
        zx += k * (abz * (g[0] - px) - az * zx + fpx)
        zy += k * (abz * (g[1] - py) - az * zy + fpy)
        zz += k * (abz * (g[2] - pz) - az * zz + fpz)
        q = (qw, qx, qy, qz)
        rx, ry, rz = _log_quat(_qmul(gq, (qw, -qx, -qy, -qz)))
        ex += k * (abz * rx - az * ex + fox)
        ey += k * (abz * ry - az * ey + foy)
        ez += k * (abz * rz - az * ez + foz)
        nw, nx, ny, nz = _qmul(_exp_quat(k * ex, k * ey, k * ez), q)
        if nw * qw + nx * qx + ny * qy + nz * qz < 0:
            nw, nx, ny, nz = -nw, -nx, -ny, -nz
        inv = 1.0 / math.sqrt(nw * nw + nx * nx + ny * ny + nz * nz)
        return np.array([x * math.exp(-self.alpha_x * k), px + k * zx, py + k * zy, pz + k * zz,
                         nw * inv, nx * inv, ny * inv, nz * inv, zx, zy, zz, ex, ey, ez])

    @staticmethod
    def position(state):
        return np.asarray(state[_P])

    @staticmethod
    def quaternion(state):
        return np.asarray(state[_Q])

    @staticmethod
    def phase(state):
        return float(state[_X])

    def velocity(self, state, tau=None):
        """(linear, angular) velocity in the world frame."""
        tau = self.duration if tau is None else float(tau)
        return state[_Z] / tau, state[_ETA] / tau

    @staticmethod
    def pose(state):
        """The desired pose X_WE as a RigidTransform."""
        return geometry.to_rigid_transform(geometry.quaternion_to_rotation(state[_Q]), state[_P])

    def rollout(self, dt=0.001, duration=None, p0=None, quat0=None, goal_p=None,
                goal_quat=None, tau=None):
        """(t, p (M,3), quat (M,4)) of an integration over `duration` (default tau)."""
        tau = self.duration if tau is None else float(tau)
        T = tau if duration is None else float(duration)
        n = int(round(T / dt)) + 1
        s = self.initial_state(p0, quat0)
        P = np.empty((n, 3))
        Q = np.empty((n, 4))
        for i in range(n):
            P[i], Q[i] = s[_P], s[_Q]
            s = self.step(s, dt, goal_p, goal_quat, tau)
        return np.arange(n) * dt, P, Q

    # ---------------------------------------------------------- io

    def to_dict(self):
        def vec(a):
            return [float(x) for x in np.asarray(a).reshape(-1)]

        return {"duration_s": float(self.duration), "alpha_z": float(self.alpha_z),
                "alpha_x": float(self.alpha_x), "n_basis": int(self.n_basis),
                "start": {"p": vec(self.p0), "quat_wxyz": vec(self.quat0),
                          "v": vec(self.v0), "w": vec(self.w0)},
                "goal": {"p": vec(self.goal_p), "quat_wxyz": vec(self.goal_quat)},
                "weights_position": [vec(r) for r in self.weights_p],
                "weights_orientation": [vec(r) for r in self.weights_o]}

    @classmethod
    def from_dict(cls, d):
        return cls(duration=float(d["duration_s"]), p0=np.array(d["start"]["p"], float),
                   quat0=np.array(d["start"]["quat_wxyz"], float),
                   goal_p=np.array(d["goal"]["p"], float),
                   goal_quat=np.array(d["goal"]["quat_wxyz"], float),
                   v0=np.array(d["start"]["v"], float), w0=np.array(d["start"]["w"], float),
                   weights_p=np.array(d["weights_position"], float).reshape(-1, 3),
                   weights_o=np.array(d["weights_orientation"], float).reshape(-1, 3),
                   alpha_z=float(d["alpha_z"]), alpha_x=float(d["alpha_x"]))
