"""Position IK for the control plant: damped Newton steps on the pose error."""

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable

from screwlfd_drake.errors import UserError


def solve_ik(plant, frame_E, X_WE, q_guess, tol=1e-6, max_iters=200, restarts=10):
    """Joint positions placing frame_E at X_WE (within joint limits), from
    q_guess, else from seeded starts between q_guess and random configurations."""
    rng = np.random.default_rng(0)
    lo, hi = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    guess = np.asarray(q_guess, dtype=float)
    for k in range(restarts + 1):
        q = _newton(plant, frame_E, X_WE, guess, tol, max_iters)
        if q is not None:
            return q
        guess = 0.5 * (np.asarray(q_guess) + rng.uniform(lo, hi))
    raise UserError(f"pose unreachable for the Panda: {X_WE.translation().round(3).tolist()}")


def _newton(plant, frame_E, X_WE, q_guess, tol, max_iters):
    context = plant.CreateDefaultContext()
    q = np.array(q_guess, dtype=float)
    lo, hi = plant.GetPositionLowerLimits(), plant.GetPositionUpperLimits()
    world = plant.world_frame()
    for _ in range(max_iters):
        plant.SetPositions(context, q)
        X = plant.CalcRelativeTransform(context, world, frame_E)
        w = (X_WE.rotation() @ X.rotation().inverse()).ToAngleAxis()
        err = np.concatenate([w.axis() * w.angle(), X_WE.translation() - X.translation()])
        if np.linalg.norm(err) < tol:
            return q
        J = plant.CalcJacobianSpatialVelocity(context, JacobianWrtVariable.kQDot, frame_E,
                                              np.zeros(3), world, world)
        dq = J.T @ np.linalg.solve(J @ J.T + 1e-6 * np.eye(6), err)
        q = np.clip(q + dq, lo, hi)
    return None
