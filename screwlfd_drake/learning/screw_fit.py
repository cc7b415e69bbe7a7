"""Screw primitive fitting per segment (the paper, Method C).

A segment T_0..T_{N-1} is modelled as T_0^-1 T_i ~ exp(xi theta_i) with
xi = (s, -s x q + h s). Steps:

1. resampling to near-uniform progress in SE(3): cumulative |omega| + |v|/L
   of the smoothed increments (for a constant screw any such mix gives the
   same normalized progress), sampled at `resample_points` equal steps;
2. the reduced-parameter problem: theta_i = scale * theta*_i with theta*_i
   the normalized progress (monotone, 0..1), variables (s, q, h, scale) with
   |s| = 1 and s.q = 0, cost the Huber loss of the weighted se(3) residuals
   r_i = log(exp(xi theta_i)^-1 T_i^rel): the smooth pseudo-Huber
   delta^2 (sqrt(1 + (e/delta)^2) - 1) of e = |[w_R r_w; w_T r_v]|.
   Solved (`fit_reduced`) on the 6 free coordinates V = scale * xi (s, scale
   = |V_w|, h = s.V_v / scale, q = s x V_v / scale): V_0 the mean twist (sum
   of the per-step twists over the progress), then Gauss-Newton steps on
   the pseudo-Huber cost (per sample the weight 1 / sqrt(1 + (e_i/delta)^2)
   of IRLS plus the loss's own curvature) with a finite-difference Jacobian,
   Levenberg-damped when a step does not lower the cost. The reference is
   a Drake `MathematicalProgram` over (s, q, h, scale) with the two
   constraints (`screw_fit_drake.fit_reduced_drake`, variant 'reduced_drake');
3. the full variant (for the benchmark): one theta_i per sample instead of
   the scale, by the same `MathematicalProgram` (`screw_fit_drake.fit_full`);
4. a segment with negligible accumulated rotation is a pure translation:
   the direction by PCA of the positions in the start frame, progress the
   displacement along it.

A primitive is expressed in the frame of the segment's start pose. The
residuals are taken relative to the pose halfway through the segment (a
constant screw has the same coordinates in every frame along its motion, and
that pose is better averaged by the smoothing than the first one).
"""

import time
from dataclasses import dataclass
from typing import Optional

import numpy as np

from screwlfd_drake import geometry
from screwlfd_drake.learning.config import ScrewFitConfig
from screwlfd_drake.learning.evidence import Evidence, screw_evidence, translation_evidence

# Length that converts translation to the same footing as rotation when
# measuring progress (1 rad ~ 0.1 m); it only matters for noise.
PROGRESS_LENGTH_M = 0.1


@dataclass
class Primitive:
    """A screw primitive {kind, s, q, h, theta_end, duration_s} in its start frame.

    kind 'screw': unit axis s, q the axis point nearest the start-frame
    origin, pitch h (m/rad), theta_end the demonstrated rotation (rad);
    kind 'translation': unit direction s, q = 0, h = inf, theta_end the
    demonstrated distance (m). duration_s is the demonstrated duration of the
    motion, so theta_end / duration_s is its nominal progress speed.
    evidence: the motion it was fitted on and its direction's uncertainty
    (learning/evidence.py); None (unknown: a hand-made primitive, an older
    skill file) counts as certain.
    """

    kind: str
    s: np.ndarray
    q: np.ndarray
    h: float
    theta_end: float
    duration_s: float
    evidence: Optional[Evidence] = None

    def screw(self):
        return geometry.Screw(self.kind, np.asarray(self.s, float), np.asarray(self.q, float),
                              float(self.h))

    def twist(self):
        """Unit twist [w, v] (|w| = 1, or |v| = 1 for a translation), start frame."""
        return self.screw().twist()

    def displacement(self, theta=None):
        """(R, p) of exp(xi theta) (default theta_end), in the start frame."""
        th = self.theta_end if theta is None else theta
        return geometry.exp_se3_matrix(self.twist(), th)

    def reversed(self):
        """The reverse primitive: twist negated, expressed in its own start frame.

        A constant screw's twist is the same in every frame along its own
        motion, so in the forward end frame (the reverse start frame) it is
        just -xi: s -> -s with the same line and pitch.
        """
        return Primitive(self.kind, -np.asarray(self.s, float), np.asarray(self.q, float).copy(),
                         self.h, self.theta_end, self.duration_s, self.evidence)

    def to_dict(self):
        d = {"kind": self.kind, "s": [float(x) for x in self.s],
             "q": [float(x) for x in self.q],
             "h": float(self.h),
             "theta_end": float(self.theta_end), "duration_s": float(self.duration_s)}
        if self.evidence is not None:
            d["evidence"] = self.evidence.to_dict()
        return d

    @classmethod
    def from_dict(cls, d):
        evidence = d.get("evidence")
        return cls(str(d["kind"]), np.array(d["s"], float), np.array(d["q"], float), float(d["h"]),
                   float(d["theta_end"]), float(d["duration_s"]),
                   None if evidence is None else Evidence.from_dict(evidence))


@dataclass
class FitReport:
    """How a fit went: solver, time, cost, residual RMS (rad, m), variables."""

    solver: str
    success: bool
    seconds: float
    cost: float
    rms_rotation: float
    rms_translation: float
    num_variables: int
    num_samples: int


def relative_poses(R, p, ref=0):
    """T_ref^-1 T_i for a pose sequence."""
    R0t = R[ref].T
    return R0t @ R, (R0t @ (p - p[ref]).T).T


def progress(R, p):
    """Normalized SE(3) progress 0..1 per pose (cumulative |w| + |v|/L)."""
    xi = geometry.relative_twists(R, p)
    step = np.linalg.norm(xi[:, :3], axis=1) + np.linalg.norm(xi[:, 3:], axis=1) / PROGRESS_LENGTH_M
    a = np.concatenate([[0.0], np.cumsum(step)])
    return a / a[-1] if a[-1] > 0 else np.linspace(0.0, 1.0, len(a))


def uniform_progress_indices(prog, n):
    """Indices of about n samples at equal steps of progress (first and last kept)."""
    targets = np.linspace(0.0, 1.0, min(n, len(prog)))
    idx = np.clip(np.searchsorted(prog, targets), 0, len(prog) - 1)
    return np.unique(np.concatenate([[0], idx, [len(prog) - 1]]))


def _twists(x):
    """Unit twists from parameter rows x (..., >=7): s (3), q (3), h."""
    s, q, h = x[..., 0:3], x[..., 3:6], x[..., 6]
    return np.concatenate([s, -np.cross(s, q) + h[..., None] * s], axis=-1)


def residuals(xi, theta, R_rel, p_rel):
    """r_i = log(exp(xi theta_i)^-1 T_i^rel), batched: xi (..., 6) or (..., M, 6), theta (..., M)."""
    xi = np.asarray(xi)
    if xi.ndim == theta.ndim:  # one twist per row: broadcast over samples
        xi = np.broadcast_to(xi[..., None, :], theta.shape + (6,))
    Re, pe = geometry.exp_se3_matrix(xi, theta)
    Rt = np.swapaxes(Re, -1, -2)
    dR = Rt @ R_rel
    dp = (Rt @ (p_rel - pe)[..., None])[..., 0]
    return geometry.log_se3_matrix(dR, dp)


def _cross(a, b):
    """a x b for vectors stored as (3, ...) component arrays."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]])


def twist_residuals(V, theta, quat_rel, p_rel):
    """r_i = log(exp(V theta_i)^-1 T_i^rel) for K scaled twists V (K, 6): (K, M, 6).

    The same map as `residuals`, through quaternions and component arrays
    (no batched 3x3 products): quat_rel (M, 4) and p_rel (M, 3) are the
    samples' poses, theta (M,) their progress.
    """
    w = V[:, :3].T[:, :, None] * theta            # (3, K, M)
    v = V[:, 3:].T[:, :, None] * theta
    t2 = np.sum(w * w, axis=0)
    t = np.sqrt(t2)
    small = t < 1e-4
    ts = np.where(small, 1.0, t)
    half_sin = np.where(small, 0.5 - t2 / 48, np.sin(ts / 2) / ts)   # sin(t/2) / t
    b = np.where(small, 0.5 - t2 / 24, 2 * half_sin**2)              # (1 - cos t) / t^2
    c = np.where(small, 1 / 6 - t2 / 120, (ts - np.sin(ts)) / ts**3)
    wv = _cross(w, v)
    pe = v + b * wv + c * _cross(w, wv)           # translation of exp(V theta)
    ew, ex = np.cos(t / 2), half_sin * w          # its quaternion
    qw, qv = quat_rel[:, 0], quat_rel[:, 1:].T    # (M,), (3, M)
    # dq = conj(e) * q_rel
    dw = ew * qw + np.sum(ex * qv[:, None], axis=0)
    dv = ew * qv[:, None] - qw * ex - _cross(ex, np.broadcast_to(qv[:, None], ex.shape))
    # dp = R_e^T (p_rel - p_e): rotate by conj(e): x + 2 ew (-ex x x) + 2 (-ex) x (-ex x x)
    x = p_rel.T[:, None] - pe
    ux = _cross(ex, x)
    dp = x - 2 * ew * ux + 2 * _cross(ex, ux)
    sign = np.where(dw < 0, -1.0, 1.0)
    dw, dv = dw * sign, dv * sign
    sv = np.sqrt(np.sum(dv * dv, axis=0))
    angle = 2 * np.arctan2(sv, dw)
    tiny = sv < 1e-8
    rw = dv * np.where(tiny, 2.0 / np.maximum(dw, 1e-300) * (1 + sv**2 / 6),
                       angle / np.where(tiny, 1.0, sv))
    a2 = angle * angle
    la = angle < 1e-3
    an = np.where(la, 1.0, angle)
    cj = np.where(la, 1 / 12 + a2 / 720, (1 - (an / 2) / np.tan(an / 2)) / an**2)
    rwp = _cross(rw, dp)
    rv = dp - 0.5 * rwp + cj * _cross(rw, rwp)
    return np.concatenate([rw, rv], axis=0).transpose(1, 2, 0)


class _Loss:
    """Weighted (pseudo-)Huber loss of the residuals, with finite-difference gradients."""

    def __init__(self, cfg, M):
        self.wR, self.wT = cfg.weight_rotation, cfg.weight_translation
        self.delta = cfg.huber_delta
        self.huber = cfg.loss == "huber"
        self.norm = 1.0 / (M * self.delta**2)  # O(1) costs for the solver's tolerances

    def weigh(self, r):
        return np.concatenate([self.wR * r[..., :3], self.wT * r[..., 3:]], axis=-1)

    def value_and_dvalue_dr(self, r):
        """Total loss and d loss / d r (per sample, (M, 6))."""
        wr = self.weigh(r)
        e2 = np.sum(wr * wr, axis=-1)
        if self.huber:
            root = np.sqrt(1.0 + e2 / self.delta**2)
            val = self.delta**2 * np.sum(root - 1.0)
            coef = 1.0 / root
        else:
            val = 0.5 * np.sum(e2)
            coef = np.ones_like(e2)
        dval = coef[..., None] * self.weigh(wr)
        return self.norm * val, self.norm * dval


def _initial_screw(R_rel, p_rel):
    """(s, q, h, total rotation) from the sum of the per-step twists."""
    xi = geometry.relative_twists(R_rel, p_rel).sum(axis=0)
    screw, mag = geometry.twist_to_screw(xi)
    if screw.kind == "translation":  # cannot happen above the rotation threshold
        return np.array([0.0, 0.0, 1.0]), np.zeros(3), 0.0, 1e-3
    return screw.s, screw.q, screw.h, mag


def _screw_of_twist(V):
    """(s, q, h, scale) of a scaled twist V = scale * (s, -s x q + h s), scale = |V_w| > 0."""
    scale = float(np.linalg.norm(V[:3]))
    s = V[:3] / scale
    return np.concatenate([s, np.cross(s, V[3:]) / scale, [s @ V[3:] / scale, scale]])


def fit_reduced(R_rel, p_rel, theta_star, cfg, max_iterations=30, V0=None):
    """Reduced fit by Gauss-Newton on V = scale * xi; returns (x (s, q, h, scale), FitReport).

    V0: the starting twist (a warm start, e.g. the previous estimate); None:
    the mean twist of the samples.
    """
    t0 = time.perf_counter()
    th = np.asarray(theta_star, float)
    M = len(th)
    loss = _Loss(cfg, M)
    wts = np.array([cfg.weight_rotation] * 3 + [cfg.weight_translation] * 3)
    quat_rel = geometry.rotation_to_quaternion(R_rel)
    probe = np.vstack([np.zeros(6), 1e-7 * np.eye(6)])

    def evaluate(V):
        """Cost, weighted residuals u (M, 6) and W dr/dV (6, M, 6) at V: one batch of 7."""
        r = twist_residuals(V + probe, th, quat_rel, p_rel)
        return loss.value_and_dvalue_dr(r[0])[0], wts * r[0], wts * (r[1:] - r[0]) / 1e-7, r[0]

    if V0 is None:
        V = geometry.relative_twists(R_rel, p_rel).sum(axis=0) / (th[-1] - th[0])
    else:
        V = np.asarray(V0, float)
    cost, u, WJ, r = evaluate(V)
    damping, converged = 0.0, False
    for _ in range(max_iterations):
        Jf = WJ.reshape(6, -1)
        if loss.huber:
            # rho(|u|) has gradient c u and Hessian c I - (c^3 / delta^2) u u^T,
            # positive definite (its eigenvalues are c and c / (1 + |u|^2/delta^2)):
            # Gauss-Newton on it converges quadratically where IRLS alone is linear.
            c = 1.0 / np.sqrt(1.0 + np.sum(u * u, axis=1) / loss.delta**2)
            Wu = np.sum(WJ * u, axis=2)                     # (6, M)
            H = (Jf * np.repeat(c, 6)) @ Jf.T - (Wu * (c**3 / loss.delta**2)) @ Wu.T
        else:
            c = np.ones(M)
            H = Jf @ Jf.T
        g = Jf @ (c[:, None] * u).reshape(-1)
        while damping < 1e8:
            dV = -np.linalg.solve(H + damping * np.diag(np.diag(H)), g)
            trial = evaluate(V + dV)
            if trial[0] <= cost or trial[0] <= cost * (1 + 1e-12):
                break
            damping = max(1e-3, 10 * damping)
        else:  # no descent left along any damped step
            converged = True
            break
        if trial[0] > cost:  # no change beyond rounding: at the optimum
            converged = True
            break
        drop = cost - trial[0]
        V = V + dV
        cost, u, WJ, r = trial
        damping *= 0.1
        if np.abs(dV).max() < 1e-12 * (1.0 + np.abs(V).max()) or drop <= 1e-12 * cost:
            converged = True
            break
    report = _report("gauss-newton", converged, time.perf_counter() - t0, cost, r, 6, M)
    return _screw_of_twist(V), report


def _report(solver, success, seconds, cost, r, nvar, m):
    return FitReport(solver=solver, success=bool(success), seconds=seconds, cost=float(cost),
                     rms_rotation=float(np.sqrt(np.mean(np.sum(r[:, :3] ** 2, 1)))),
                     rms_translation=float(np.sqrt(np.mean(np.sum(r[:, 3:] ** 2, 1)))),
                     num_variables=nvar, num_samples=m)


def _x0_reduced(R_rel, p_rel):
    s, q, h, scale = _initial_screw(R_rel, p_rel)
    return np.concatenate([s, q, [h, scale]])


def motion_duration(t, prog, lo=0.01, hi=0.99):
    """Seconds over which the progress goes from lo to hi (dwells excluded)."""
    i0 = int(np.searchsorted(prog, lo))
    i1 = int(np.searchsorted(prog, hi))
    i1 = min(max(i1, i0 + 1), len(t) - 1)
    return float(t[i1] - t[min(i0, i1 - 1)])


def fit_translation(R_rel, p_rel):
    """(direction, distance) by PCA of the positions in the start frame."""
    c = p_rel - p_rel.mean(axis=0)
    _, _, vt = np.linalg.svd(c, full_matrices=False)
    d = vt[0]
    if d @ (p_rel[-1] - p_rel[0]) < 0:
        d = -d
    return d, float(d @ (p_rel[-1] - p_rel[0]))


def accumulated_rotation(R_rel, p_rel):
    """|sum of the per-step rotation vectors| (rad): net rotation, also beyond pi."""
    xi = geometry.relative_twists(R_rel, p_rel)
    return float(np.linalg.norm(xi[:, :3].sum(axis=0)))


def _is_translation(rotation, translation, cfg):
    """A segment is a pure translation if it turns less than 5 deg and its
    translation is the better resolved part (each over its resolution, 0.5 mm
    and 0.5 deg): a key barely begun to turn in place is a rotation."""
    if rotation >= np.deg2rad(cfg.pure_translation_rotation_deg):
        return False
    return (not cfg.translation_by_resolution
            or translation / cfg.direction_resolution_m >= rotation / cfg.direction_resolution_rad)


END_SPEED_WINDOW_S = 0.1


def end_speed_duration(primitive, t, R, p):
    """The duration at which the primitive runs at the speed of its last 0.1 s
    (never longer than its own): for a motion the recording cut short.

    The speed is the primitive's own coordinate: the rotation (a screw) or
    the translation along s (a translation) over the window.
    """
    t, R, p = np.asarray(t, float), np.asarray(R, float), np.asarray(p, float)
    k = int(np.searchsorted(t, t[-1] - END_SPEED_WINDOW_S))
    if k >= len(t) - 1 or primitive.theta_end <= 0:
        return primitive.duration_s
    if primitive.kind == "translation":
        # s is in the segment's start frame; p is in W.
        s_W = R[0] @ np.asarray(primitive.s, float)
        advance = float(s_W @ (p[-1] - p[k]))
    else:
        advance = accumulated_rotation(R[k:], p[k:])
    if advance <= 0:
        return primitive.duration_s
    return float(min(primitive.duration_s, primitive.theta_end * (t[-1] - t[k]) / advance))


def fit_segment(t, R, p, config=None, variant="reduced", solver=None):
    """Fit one segment's poses (R (N,3,3), p (N,3)) at times t: (Primitive, FitReport or None).

    variant 'reduced' (the paper's, by Gauss-Newton); the MathematicalProgram
    variants ('reduced_drake', the reference, and 'full', one theta per
    sample) come with their `solver` from screw_fit_drake.fit_segment_variant.
    """
    cfg = config or ScrewFitConfig()
    R = np.asarray(R, float)
    p = np.asarray(p, float)
    t = np.asarray(t, float)
    prog = progress(R, p)
    duration = motion_duration(t, prog)
    # The fit's reference frame is the pose halfway through the motion: a
    # constant screw has the same coordinates in every frame along its own
    # motion, so they are the start frame's too, and a pose in the middle of
    # the smoothed trajectory is better averaged than the segment's first.
    ref = min(int(np.searchsorted(prog, 0.5)), len(p) - 1)
    R_rel, p_rel = relative_poses(R, p, ref)
    rotation = accumulated_rotation(R, p)
    if _is_translation(rotation, float(np.linalg.norm(p[-1] - p[0])), cfg):
        d, dist = fit_translation(R_rel, p_rel)
        evidence = translation_evidence(p_rel, d, rotation, cfg.direction_resolution_m)
        return Primitive("translation", d, np.zeros(3), float("inf"), dist, duration, evidence), None
    idx = uniform_progress_indices(prog, cfg.resample_points)
    Rr, pr, th = R_rel[idx], p_rel[idx], prog[idx] - prog[ref]
    if solver is None and variant != "reduced":
        raise ValueError(f"variant {variant!r} needs its solver (screw_fit_drake.fit_segment_variant)")
    xs, report = (solver or fit_reduced)(Rr, pr, th, cfg)
    s, q, h = xs[0:3], xs[3:6], float(xs[6])
    theta_end = float(xs[-1] - xs[7] if variant == "full" else xs[7])
    s = s / np.linalg.norm(s)
    if theta_end < 0:
        s, theta_end = -s, -theta_end
    q = q - (q @ s) * s
    evidence = screw_evidence(theta_end, report.rms_rotation, rotation, float(np.linalg.norm(p[-1] - p[0])),
                              cfg.direction_resolution_rad)
    return Primitive("screw", s, q, h, theta_end, duration, evidence), report
