"""Screw primitive fitting per segment (the paper, Method C).

A segment T_0..T_{N-1} is modelled as T_0^-1 T_i ~ exp(xi theta_i) with
xi = (s, -s x q + h s). Steps:

1. resampling to near-uniform progress in SE(3): cumulative |omega| + |v|/L
   of the smoothed increments (for a constant screw any such mix gives the
   same normalized progress), sampled at `resample_points` equal steps;
2. the reduced-parameter problem: theta_i = scale * theta*_i with theta*_i
   the normalized progress (monotone, 0..1), decision variables (s, q, h,
   scale), constraints |s| = 1 and s.q = 0, cost the Huber loss of the
   weighted se(3) residuals r_i = log(exp(xi theta_i)^-1 T_i^rel), as a Drake
   `MathematicalProgram` solved by SNOPT (or IPOPT/NLopt); the Huber loss is
   the smooth pseudo-Huber delta^2 (sqrt(1 + (e/delta)^2) - 1) of
   e = |[w_R r_w; w_T r_v]|, and its gradient comes from batched finite
   differences of the vectorized residuals (one numpy pass, no per-sample
   Python);
3. the full variant (for the benchmark): one theta_i per sample instead of
   the scale;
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

import numpy as np
from pydrake.autodiffutils import AutoDiffXd, ExtractGradient, ExtractValue
from pydrake.solvers import (IpoptSolver, MathematicalProgram, NloptSolver, SnoptSolver,
                             SolverOptions)

from screwlfd_drake import geometry
from screwlfd_drake.learning.config import ScrewFitConfig

# Length that converts translation to the same footing as rotation when
# measuring progress (1 rad ~ 0.1 m); it only matters for noise.
_PROGRESS_LENGTH_M = 0.1
_FD_STEP = 1e-7


@dataclass
class Primitive:
    """A screw primitive {kind, s, q, h, theta_end, duration_s} in its start frame.

    kind 'screw': unit axis s, q the axis point nearest the start-frame
    origin, pitch h (m/rad), theta_end the demonstrated rotation (rad);
    kind 'translation': unit direction s, q = 0, h = inf, theta_end the
    demonstrated distance (m). duration_s is the demonstrated duration of the
    motion, so theta_end / duration_s is its nominal progress speed.
    """

    kind: str
    s: np.ndarray
    q: np.ndarray
    h: float
    theta_end: float
    duration_s: float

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
                         self.h, self.theta_end, self.duration_s)

    def to_dict(self):
        return {"kind": self.kind, "s": [float(x) for x in self.s],
                "q": [float(x) for x in self.q],
                "h": float(self.h),
                "theta_end": float(self.theta_end), "duration_s": float(self.duration_s)}

    @classmethod
    def from_dict(cls, d):
        return cls(str(d["kind"]), np.array(d["s"], float), np.array(d["q"], float), float(d["h"]),
                   float(d["theta_end"]), float(d["duration_s"]))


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
    step = np.linalg.norm(xi[:, :3], axis=1) + np.linalg.norm(xi[:, 3:], axis=1) / _PROGRESS_LENGTH_M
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


def _autodiff_cost(fun_and_grad):
    """A Drake cost callable from a numpy (value, gradient) function."""

    def cost(x):
        if x.dtype == object:
            xv = ExtractValue(x).reshape(-1)
            f, g = fun_and_grad(xv)
            return AutoDiffXd(f, g @ ExtractGradient(x))
        return fun_and_grad(np.asarray(x, float))[0]

    return cost


def _solver(name):
    solvers = {"snopt": SnoptSolver, "ipopt": IpoptSolver, "nlopt": NloptSolver}
    if name not in solvers:
        raise ValueError(f"unknown solver {name!r} (snopt, ipopt or nlopt)")
    s = solvers[name]()
    if not s.available():
        for alt in solvers.values():
            if alt().available():
                return alt()
    return s


def _solve(prog, x, x0, cfg):
    solver = _solver(cfg.solver)
    opts = SolverOptions()
    if isinstance(solver, SnoptSolver):
        opts.SetOption(solver.solver_id(), "Major optimality tolerance", 1e-6)
        opts.SetOption(solver.solver_id(), "Major feasibility tolerance", 1e-10)
        opts.SetOption(solver.solver_id(), "Major iterations limit", 500)
    elif isinstance(solver, IpoptSolver):
        opts.SetOption(solver.solver_id(), "tol", 1e-10)
        opts.SetOption(solver.solver_id(), "print_level", 0)
    result = solver.Solve(prog, x0, opts)
    return result, solver.solver_id().name()


def _screw_constraints(prog, x):
    s, q = x[0:3], x[3:6]
    prog.AddConstraint(lambda z: np.array([z[:3] @ z[:3]]), [1.0], [1.0], s)
    prog.AddConstraint(lambda z: np.array([z[:3] @ z[3:6]]), [0.0], [0.0], np.concatenate([s, q]))


def _initial_screw(R_rel, p_rel):
    """(s, q, h, total rotation) from the sum of the per-step twists."""
    xi = geometry.relative_twists(R_rel, p_rel).sum(axis=0)
    screw, mag = geometry.twist_to_screw(xi)
    if screw.kind == "translation":  # cannot happen above the rotation threshold
        return np.array([0.0, 0.0, 1.0]), np.zeros(3), 0.0, 1e-3
    return screw.s, screw.q, screw.h, mag


def fit_reduced(R_rel, p_rel, theta_star, cfg):
    """Reduced fit over (s, q, h, scale); returns (x, FitReport)."""
    loss = _Loss(cfg, len(theta_star))
    theta_star = np.asarray(theta_star, float)

    def fun_and_grad(x):
        X = np.repeat(x[None], 9, axis=0)
        X[1:, :] += _FD_STEP * np.eye(8)
        r = residuals(_twists(X), X[:, 7:8] * theta_star[None], R_rel[None], p_rel[None])
        f, dfr = loss.value_and_dvalue_dr(r[0])
        dr = (r[1:] - r[0]) / _FD_STEP
        return f, np.einsum("mj,kmj->k", dfr, dr)

    return _run(R_rel, p_rel, fun_and_grad, 8, _x0_reduced(R_rel, p_rel),
                lambda x: x[7] * theta_star, cfg)


def _x0_reduced(R_rel, p_rel):
    s, q, h, scale = _initial_screw(R_rel, p_rel)
    return np.concatenate([s, q, [h, scale]])


def fit_full(R_rel, p_rel, theta_star, cfg):
    """Full fit over (s, q, h, theta_1..theta_M); returns (x, FitReport)."""
    M = len(theta_star)
    loss = _Loss(cfg, M)
    theta_star = np.asarray(theta_star, float)

    def fun_and_grad(x):
        base = x[:7]
        th = x[7:]
        X = np.repeat(base[None], 8, axis=0)
        X[1:, :] += _FD_STEP * np.eye(7)
        TH = np.repeat(th[None], 9, axis=0)
        TH[8] += _FD_STEP  # residual i depends on theta_i only: one pass for all
        XI = np.concatenate([_twists(X), _twists(base[None])], axis=0)
        r = residuals(XI, TH, R_rel[None], p_rel[None])
        f, dfr = loss.value_and_dvalue_dr(r[0])
        dr = (r[1:8] - r[0]) / _FD_STEP
        g_base = np.einsum("mj,kmj->k", dfr, dr)
        g_th = np.einsum("mj,mj->m", dfr, (r[8] - r[0]) / _FD_STEP)
        return f, np.concatenate([g_base, g_th])

    x0r = _x0_reduced(R_rel, p_rel)
    x0 = np.concatenate([x0r[:7], x0r[7] * theta_star])
    return _run(R_rel, p_rel, fun_and_grad, 7 + M, x0, lambda x: x[7:], cfg)


def _run(R_rel, p_rel, fun_and_grad, nvar, x0, theta_of, cfg):
    prog = MathematicalProgram()
    x = prog.NewContinuousVariables(nvar, "x")
    _screw_constraints(prog, x)
    prog.AddCost(_autodiff_cost(fun_and_grad), x)
    t0 = time.perf_counter()
    result, name = _solve(prog, x, x0, cfg)
    sec = time.perf_counter() - t0
    xs = result.GetSolution(x)
    r = residuals(_twists(xs[None])[0], theta_of(xs), R_rel, p_rel)
    report = FitReport(solver=name, success=bool(result.is_success()), seconds=sec,
                       cost=float(result.get_optimal_cost()),
                       rms_rotation=float(np.sqrt(np.mean(np.sum(r[:, :3] ** 2, 1)))),
                       rms_translation=float(np.sqrt(np.mean(np.sum(r[:, 3:] ** 2, 1)))),
                       num_variables=nvar, num_samples=len(p_rel))
    return xs, report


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


def fit_segment(t, R, p, config=None, variant="reduced"):
    """Fit one segment's poses (R (N,3,3), p (N,3)) at times t: (Primitive, FitReport or None).

    variant 'reduced' (the paper's) or 'full' (one theta per sample).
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
    if accumulated_rotation(R, p) < np.deg2rad(cfg.pure_translation_rotation_deg):
        d, dist = fit_translation(R_rel, p_rel)
        return Primitive("translation", d, np.zeros(3), float("inf"), dist, duration), None
    idx = uniform_progress_indices(prog, cfg.resample_points)
    Rr, pr, th = R_rel[idx], p_rel[idx], prog[idx] - prog[ref]
    fit = fit_reduced if variant == "reduced" else fit_full
    xs, report = fit(Rr, pr, th, cfg)
    s, q, h = xs[0:3], xs[3:6], float(xs[6])
    theta_end = float(xs[7] if variant == "reduced" else xs[-1] - xs[7])
    s = s / np.linalg.norm(s)
    if theta_end < 0:
        s, theta_end = -s, -theta_end
    q = q - (q @ s) * s
    return Primitive("screw", s, q, h, theta_end, duration), report
