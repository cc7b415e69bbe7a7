"""The Drake reference solvers of the screw fit (screw_fit.py, steps 2-3).

`fit_reduced_drake`: the reduced problem over (s, q, h, scale) with |s| = 1
and s.q = 0 as a `MathematicalProgram`, the reference the Gauss-Newton
`screw_fit.fit_reduced` is checked against; `fit_full`: one theta_i per
sample instead of the scale (the paper's comparison). Solved by SNOPT (or
IPOPT/NLopt), the cost's gradient from batched finite differences of the
vectorized residuals (one numpy pass, no per-sample Python).
"""

import time

import numpy as np
from pydrake.autodiffutils import AutoDiffXd, ExtractGradient, ExtractValue
from pydrake.solvers import (IpoptSolver, MathematicalProgram, NloptSolver, SnoptSolver,
                             SolverOptions)

from screwlfd_drake.learning.screw_fit import (_Loss, _report, _twists, _x0_reduced, fit_segment,
                                              residuals)

_FD_STEP = 1e-7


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


def fit_reduced_drake(R_rel, p_rel, theta_star, cfg):
    """Reduced fit over (s, q, h, scale) by MathematicalProgram; returns (x, FitReport)."""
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
    return xs, _report(name, result.is_success(), sec, result.get_optimal_cost(), r, nvar,
                       len(p_rel))


def fit_segment_variant(t, R, p, config=None, variant="reduced"):
    """screw_fit.fit_segment by any variant: 'reduced' (Gauss-Newton),
    'reduced_drake' (the MathematicalProgram reference) or 'full'."""
    solvers = {"reduced": None, "reduced_drake": fit_reduced_drake, "full": fit_full}
    if variant not in solvers:
        raise ValueError(f"unknown variant {variant!r} ({', '.join(solvers)})")
    return fit_segment(t, R, p, config, variant, solvers[variant])
