"""AWE: Automatic Waypoint Extraction (Shi et al. 2023).

From the published description: the fewest waypoints such that linear
interpolation between consecutive waypoints reconstructs the trajectory
within an error budget, found by dynamic programming over the trajectory's
frames: W(i) = 1 + min W(j) over the j < i whose span j..i reconstructs, the
first and last frame being waypoints. Every waypoint but the last starts a
segment.

Reconstruction error of a pose in the span j..i, as AWE's geometric
variant measures it (projection onto the interpolation, not time): the
pose is a point z = [(p - p_j) / tolerance_translation_m,
log(R_j^T R) / tolerance_rotation_deg] in which the interpolation from
pose j to pose i (position lerp and slerp, one parameter) is the straight
chord from 0 to z_i; the error is the distance to that chord, and a span
reconstructs when every pose's error is at most 1 (the budget is on the
worst pose).

Runs on 50 Hz frames of the smoothed grasped interval, followed by our dwell
cleanup (`segmentation_pipeline`).
"""

from dataclasses import dataclass

import numpy as np

from screwlfd_drake import geometry
from screwlfd_drake.baselines.segmentation_pipeline import demonstration_segmenter, run_on_frames


@dataclass
class AweConfig:
    # Chosen once on the synthetic generator (30 seeds), never on the
    # evaluation demos (evaluation.segmentation.choose_hyperparameters): the best
    # mean F1@0.5 s (0.46 at 0.5 mm / 0.5 deg; 0.25: 0.41, 1: 0.38).
    tolerance_translation_m: float = 0.0005
    tolerance_rotation_deg: float = 0.5


def pair_coordinates(q, p, params):
    """Z[j, k] = [(p_k - p_j) / tol_p, log(R_j^T R_k) / tol_r] for all frames j, k: (n, n, 6).

    In these coordinates the linear interpolation (lerp and slerp with one
    parameter u) from pose j to pose i is exactly the chord from 0 to Z[j, i].
    """
    qc = geometry.quaternion_conjugate(q)[:, None, :]
    rot = geometry.quaternion_to_rotvec(geometry.quaternion_multiply(qc, q[None, :, :]))
    return np.concatenate([(p[None, :, :] - p[:, None, :]) / params.tolerance_translation_m,
                           rot / np.deg2rad(params.tolerance_rotation_deg)], axis=-1)


def span_errors(Z, i, starts):
    """e[m]: worst reconstruction error (distance to the chord) inside span starts[m]..i."""
    j = np.asarray(starts)
    a = int(j.min())
    z = Z[j, a:i + 1]                       # (J, K, 6): every frame any span holds, and the end
    chord = z[:, -1, :]
    cc = np.einsum("jc,jc->j", chord, chord)
    u = np.clip(np.einsum("jkc,jc->jk", z, chord) / np.where(cc > 0, cc, 1.0)[:, None], 0.0, 1.0)
    e = np.linalg.norm(z - u[..., None] * chord[:, None, :], axis=-1)
    k = np.arange(a, i + 1)
    inside = (k[None, :] > j[:, None]) & (k[None, :] < i)
    return np.where(inside, e, 0.0).max(axis=1)


def waypoints(q, p, params=None):
    """Frame indices of the fewest waypoints whose linear interpolation fits (first and last in).

    The DP needs, for each i, the feasible start with the fewest waypoints
    before it; starts are tried by waypoint count, fewest first, so only
    the first count level with a feasible span is evaluated (exact).
    """
    params = params or AweConfig()
    n = len(p)
    Z = pair_coordinates(q, p, params)
    count = np.zeros(n, dtype=int)
    prev = np.zeros(n, dtype=int)
    for i in range(1, n):
        for level in np.unique(count[:i]):
            js = np.flatnonzero(count[:i] == level)
            ok = span_errors(Z, i, js) <= 1.0
            ok |= js == i - 1  # nothing in between: always reconstructs
            if ok.any():
                prev[i] = int(js[np.argmax(ok)])  # ties: the earliest start
                count[i] = level + 1
                break
    out = [n - 1]
    while out[-1] != 0:
        out.append(int(prev[out[-1]]))
    return out[::-1]


def segment(R, p, config=None, rate_hz=1000.0, smoothed=False, params=None):
    """AWE segments of a pose sequence: pose ranges (start, end) partitioning 0..N."""
    params = params or AweConfig()

    def frames(Rs, ps, idx, hz):
        q = geometry.rotation_to_quaternion(Rs[idx])
        return waypoints(q, ps[idx], params)[:-1]

    return run_on_frames(frames, R, p, config, rate_hz, smoothed)


segment_demonstration = demonstration_segmenter(segment)
segment_demonstration.__doc__ = (
    "AWE segmentation of a demonstration's contact phase (a Segmentation).")
