"""Cartesian DMP: position plus unit quaternion (Ude et al. 2014), one phase.

Transformation systems, with temporal scaling tau (the demonstrated
duration unless told otherwise):

  tau x'   = -alpha_x x                                   (shared phase)
  tau z'   = alpha_z (beta_z (g - p) - z) + f_p(x),    tau p' = z
  tau eta' = alpha_z (beta_z log(g_q * q^-1) - eta) + f_o(x),
  q(t + dt) = Exp(dt / tau * eta) * q(t)                  (world-frame rotation)

log is the rotation vector (twice the quaternion log); forcing terms
f(x) = x sum_i psi_i(x) w_i / sum_i psi_i(x) with Gaussian bases equally spaced
in time, weights learned per basis by locally weighted least squares
(Schaal's LWR: w_i = sum x psi_i f / sum x^2 psi_i). beta_z = alpha_z / 4
(critical damping).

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
        bz = az / 4.0
        x = np.exp(-ax * t / tau)
        v = np.gradient(p, t, axis=0)
        a = np.gradient(v, t, axis=0)
        w = _angular_velocity(quat, t)
        wd = np.gradient(w, t, axis=0)
        g, gq = p[-1], quat[-1]
        f_p = tau**2 * a - az * (bz * (g - p) - tau * v)
        f_o = tau**2 * wd - az * (bz * _orientation_error(gq, quat) - tau * w)
        c, h = _basis(cfg.n_basis, ax)
        psi, _ = _features(x, c, h)
        # LWR per basis: w_i = sum x psi_i f / sum x^2 psi_i
        den = (psi * (x**2)[:, None]).sum(axis=0) + 1e-12
        wp = (psi * x[:, None]).T @ f_p / den[:, None]
        wo = (psi * x[:, None]).T @ f_o / den[:, None]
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

    def step(self, state, dt, goal_p=None, goal_quat=None, tau=None):
        """The state dt seconds later (a new array; `state` is not changed)."""
        tau = self.duration if tau is None else float(tau)
        g = self.goal_p if goal_p is None else np.asarray(goal_p, float)
        gw, gx, gy, gz = (self.goal_quat if goal_quat is None else goal_quat)
        x = float(state[_X])
        p, z, eta = state[_P], state[_Z], state[_ETA]
        q = (float(state[4]), float(state[5]), float(state[6]), float(state[7]))
        fp, fo = self.forcing(x)
        az, bz = self.alpha_z, self.beta_z
        k = dt / tau
        z_new = z + k * (az * (bz * (g - p) - z) + fp)
        e_o = np.array(_log_quat(_qmul((gw, gx, gy, gz), (q[0], -q[1], -q[2], -q[3]))))
        eta_new = eta + k * (az * (bz * e_o - eta) + fo)
        qn = _qmul(_exp_quat(*(k * eta_new)), q)
        if qn[0] * q[0] + qn[1] * q[1] + qn[2] * q[2] + qn[3] * q[3] < 0:
            qn = (-qn[0], -qn[1], -qn[2], -qn[3])
        n = math.sqrt(qn[0] ** 2 + qn[1] ** 2 + qn[2] ** 2 + qn[3] ** 2)
        out = np.empty(STATE_SIZE)
        out[_X] = x * math.exp(-self.alpha_x * k)
        out[_P] = p + k * z_new
        out[_Q] = (qn[0] / n, qn[1] / n, qn[2] / n, qn[3] / n)
        out[_Z] = z_new
        out[_ETA] = eta_new
        return out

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
