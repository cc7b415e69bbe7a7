"""Re-fitting a primitive to a window of measured poses (the online adaptation's math).

The same fit as offline (screw_fit.fit_segment's reduced Gauss-Newton on the
pseudo-Huber cost), on a window of poses given in one frame F, warm-started
from a previous screw in F:

- screw: progress is the normalized SE(3) progress, the residuals are taken
  relative to the window's middle pose, `fit_points` samples at equal steps
  of progress; the result (s, q, h) is in F, s pointing the way the window
  advanced;
- translation: the direction by PCA of the positions, its residual the RMS
  distance of the positions from the fitted line.

Plain numpy; `blend_step` moves a screw toward another at bounded rates.
"""

from typing import NamedTuple

import numpy as np

from screwlfd_drake import geometry
from screwlfd_drake.learning.screw_fit import (
    PROGRESS_LENGTH_M, fit_reduced, fit_translation, uniform_progress_indices)


class WindowFit(NamedTuple):
    """A window's fit: axis s, point q, pitch h in F; the
    motion it saw (rad for a screw, m for a translation) and the RMS residuals."""

    s: np.ndarray
    q: np.ndarray
    h: float
    motion: float
    rms_rotation: float
    rms_translation: float


def window_rotation(R, p):
    """|sum of the per-step rotation vectors| (rad) of a window, and its step twists."""
    xi = geometry.relative_twists(R, p)
    return float(np.linalg.norm(xi[:, :3].sum(axis=0))), xi


def fit_window_screw(R, p, cfg, fit_points, warm=None, steps=None):
    """WindowFit of a screw to poses (R (N, 3, 3), p (N, 3)) in F; q the axis
    point nearest the last position.

    warm: (s, q, h) in F to start from (None: the mean twist, as offline);
    steps: `window_rotation`'s result when the caller has it.
    """
    rotation, xi = steps if steps is not None else window_rotation(R, p)
    # screw_fit.progress from the same step twists (cumulative |w| + |v| / L).
    step = np.linalg.norm(xi[:, :3], axis=1) + np.linalg.norm(xi[:, 3:], axis=1) / PROGRESS_LENGTH_M
    prog = np.concatenate([[0.0], np.cumsum(step)])
    prog = prog / prog[-1] if prog[-1] > 0 else np.linspace(0.0, 1.0, len(prog))
    ref = min(int(np.searchsorted(prog, 0.5)), len(p) - 1)
    idx = uniform_progress_indices(prog, fit_points)
    Rt = R[ref].T
    R_rel, p_rel = Rt @ R[idx], (Rt @ (p[idx] - p[ref]).T).T
    th = prog[idx] - prog[ref]
    V0 = None
    if warm is not None:
        # The warm screw in the reference pose's frame, scaled to the window's
        # rotation per unit progress (the cold start's scale).
        s = Rt @ np.asarray(warm[0], float)
        q = Rt @ (np.asarray(warm[1], float) - p[ref])
        scale = rotation / max(th[-1] - th[0], 1e-12)
        V0 = scale * np.concatenate([s, -np.cross(s, q) + float(warm[2]) * s])
    x, report = fit_reduced(R_rel, p_rel, th, cfg, V0=V0)
    s, q, h = x[0:3] / np.linalg.norm(x[0:3]), x[3:6], float(x[6])
    s_F, q_F = R[ref] @ s, p[ref] + R[ref] @ q
    q_F = q_F + ((p[-1] - q_F) @ s_F) * s_F
    return WindowFit(s_F, q_F, h, rotation, report.rms_rotation, report.rms_translation)


def fit_window_translation(p):
    """WindowFit of a translation to positions p (N, 3) in F (q = 0, h = 0)."""
    p = np.asarray(p, float)
    d, travel = fit_translation(np.broadcast_to(np.eye(3), (len(p), 3, 3)), p - p[0])
    c = p - p.mean(axis=0)
    perp = c - np.outer(c @ d, d)
    rms = float(np.sqrt(np.mean(np.sum(perp * perp, axis=1))))
    return WindowFit(d, np.zeros(3), 0.0, abs(travel), 0.0, rms)


def _turn_toward(a, b, max_angle):
    """Unit a turned toward unit b by at most max_angle (on the great circle)."""
    angle = float(np.arccos(np.clip(a @ b, -1.0, 1.0)))
    if angle <= max_angle:
        return b.copy()
    axis = np.cross(a, b)
    n = np.linalg.norm(axis)
    if n < 1e-12:  # opposite: no defined great circle; stay
        return a.copy()
    return geometry.exp_so3(axis / n * max_angle) @ a


def blend_step(current, target, dt, axis_rate, point_rate, pitch_rate):
    """(s, q, h) of `current` moved toward `target` over dt at the bounded rates.

    s turns by at most axis_rate dt; q moves perpendicular to the new s by
    at most point_rate dt toward target's line; h changes by at most
    pitch_rate dt. Give q of both near the tool: s turns about current's q.
    """
    s = _turn_toward(np.asarray(current[0], float), np.asarray(target[0], float), axis_rate * dt)
    d = np.asarray(target[1], float) - np.asarray(current[1], float)
    d = d - (d @ s) * s
    n = np.linalg.norm(d)
    q = np.asarray(current[1], float) + (d if n <= point_rate * dt else d * (point_rate * dt / n))
    dh = float(np.clip(target[2] - current[2], -pitch_rate * dt, pitch_rate * dt))
    return s, q, float(current[2]) + dh
