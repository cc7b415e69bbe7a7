"""KTS: Kernel Temporal Segmentation (Potapov et al. 2014).

From the published description: given one descriptor x_t per frame and a
kernel K(x_s, x_t), choose the number m of change points and their places
minimizing

    L_{m,n} + C g(m, n),   g(m, n) = m (log(n / m) + 1),

where L_{m,n} is the sum over segments of the within-segment kernel variance
v(a, b) = sum_t K_tt - (1 / (b - a)) sum_{s,t} K_st (s, t in a..b-1), and C
the one penalty parameter. L_{m,n} is minimized for every m up to m_max by
dynamic programming; the penalty then picks m.

Ours, where the paper leaves it to the user: the descriptor of a 50 Hz frame
is the mean, over the frame's 20 steps, of the same direction-only twist
features (d_w, d_v) our method uses (unit rotation axis, unit translation
direction, zero where negligible), so the comparison isolates the change-point
principle; the kernel is the dot product of descriptors (linear), which
makes L_{m,n} the within-segment sum of squares; m_max is 30 per grasped
interval. Followed by our dwell cleanup (`segmentation_pipeline`).

The minimization of L_{m,n} for each m is ruptures' `KernelCPD` (linear
kernel, min_size 1: exact dynamic programming, O(n) memory); the penalty is
not a linear `pen`, so it is applied here over predict(n_bkps=m) for every
m, and m = 0 (no change) is costed apart as v(0, n). Since L >= 0, any
m > M costs at least C g(M + 1, n): the search runs M = 8, 16, .. m_max
and stops once the best cost so far is below that bound (exact, and cheap
when there are few changes, the dynamic programming being O(M n^2)).
"""

from dataclasses import dataclass

import numpy as np

from screwlfd_drake import geometry
from screwlfd_drake.baselines.segmentation_pipeline import demonstration_segmenter, run_on_frames
from screwlfd_drake.learning.config import SegmentationConfig
from screwlfd_drake.learning.direction_features import direction_features


@dataclass
class KtsConfig:
    # Chosen once on the synthetic generator (30 seeds), never on the
    # evaluation demos (evaluation.segmentation.choose_hyperparameters): the best
    # mean F1@0.5 s (0.98 at C = 3; 1: 0.96, 10: 0.63).
    penalty: float = 3.0            # C
    max_change_points: int = 30     # m_max per grasped interval


def within_segment_variance(X):
    """V[a, b] = v(a, b) for a linear kernel, frames a..b-1 (inf where b <= a).

    O(n^2) memory: the definition, for checking `change_points` on small n.
    """
    n = len(X)
    c = np.zeros((n + 1, X.shape[1]))
    np.cumsum(X, axis=0, out=c[1:])
    sq = np.concatenate([[0.0], np.cumsum(np.einsum("ij,ij->i", X, X))])
    length = np.arange(n + 1)[None, :] - np.arange(n + 1)[:, None]
    diff = c[None, :, :] - c[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        V = (sq[None, :] - sq[:, None]) - np.einsum("abk,abk->ab", diff, diff) / length
    return np.where(length > 0, np.maximum(V, 0.0), np.inf)


def kts_penalty(m, n):
    """g(m, n) = m (log(n / m) + 1), 0 for m = 0."""
    return m * (np.log(n / m) + 1.0) if m > 0 else 0.0


def change_points(X, penalty, max_change_points):
    """Frame indices where segments start (0 included): KTS on descriptors X (n, d)."""
    import ruptures

    X = np.ascontiguousarray(X, dtype=float)
    n = len(X)
    m_max = min(max_change_points, n - 1)
    centred = X - X.mean(axis=0)
    best_cost, best = float(np.sum(centred * centred)), []  # m = 0: v(0, n)
    if m_max < 1:
        return [0]
    algo = ruptures.KernelCPD(kernel="linear", min_size=1).fit(X)
    M, done = min(8, m_max), 0
    while True:
        algo.predict(n_bkps=M)  # one dynamic programming gives every m <= M
        for m in range(done + 1, M + 1):
            bkps = algo.predict(n_bkps=m)  # ends of segments, n last
            cost = algo.cost.sum_of_costs(bkps) + penalty * kts_penalty(m, n)
            if cost < best_cost:
                best_cost, best = cost, bkps[:-1]
        done = M
        if M == m_max or best_cost <= penalty * kts_penalty(M + 1, n):
            break
        M = min(2 * M, m_max)
    return [0] + [int(b) for b in best]


def frame_descriptors(R, p, idx, rate_hz, config=None):
    """(frames - 1, 6): mean direction features of the steps between frame poses idx."""

    seg_cfg = config if isinstance(config, SegmentationConfig) else (
        config.segmentation if config is not None else None)
    F = direction_features(geometry.relative_twists(R, p), seg_cfg, rate_hz)
    c = np.concatenate([np.zeros((1, 6)), np.cumsum(np.concatenate([F.dw, F.dv], axis=1), axis=0)])
    return (c[idx[1:]] - c[idx[:-1]]) / np.diff(idx)[:, None]


def segment(R, p, config=None, rate_hz=1000.0, smoothed=False, params=None):
    """KTS segments of a pose sequence: pose ranges (start, end) partitioning 0..N."""
    params = params or KtsConfig()

    def frames(Rs, ps, idx, hz):
        X = frame_descriptors(Rs, ps, idx, hz, config)
        return change_points(X, params.penalty, params.max_change_points)

    return run_on_frames(frames, R, p, config, rate_hz, smoothed)


segment_demonstration = demonstration_segmenter(segment)
segment_demonstration.__doc__ = (
    "KTS segmentation of a demonstration's contact phase (a Segmentation).")
