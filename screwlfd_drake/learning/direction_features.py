"""Direction-only features of a twist sequence (the paper, Method B, steps 2-3).

Per step a unit rotation axis and a unit translation direction (zero where
the step is too slow to have one), with prefix sums so that the dominant
directions of any range of steps cost O(1): the principal axis of the
scatter of the unit samples, signed by the range's net motion.
"""

from dataclasses import dataclass

import numpy as np

from screwlfd_drake.learning.config import SegmentationConfig


@dataclass
class Features:
    """Per-step direction features and prefix sums for O(1) range queries.

    speed: per step max(|w| / eps_w, |v| / eps_v), the step's motion in units
    of the negligible-motion thresholds (a step is still below 1).
    """

    dw: np.ndarray   # (M, 3) unit rotation axes, zero where negligible
    dv: np.ndarray   # (M, 3) unit translation directions, zero where negligible
    cw: np.ndarray   # (M+1, 3) prefix sums of the rotation increments
    cv: np.ndarray   # (M+1, 3) prefix sums of the translation increments
    Sw: np.ndarray   # (M+1, 3, 3) prefix sums of dw dw^T
    Sv: np.ndarray   # (M+1, 3, 3) prefix sums of dv dv^T
    nw: np.ndarray   # (M+1,) prefix counts of steps with a rotation direction
    nv: np.ndarray   # (M+1,) ... with a translation direction
    nm: np.ndarray   # (M+1,) ... with either (moving steps)
    speed: np.ndarray = None  # (M,) motion over the thresholds

    @property
    def num_steps(self):
        return len(self.dw)


def _prefix(a):
    out = np.zeros((len(a) + 1,) + a.shape[1:])
    np.cumsum(a, axis=0, out=out[1:])
    return out


def _units(x, eps):
    n = np.linalg.norm(x, axis=-1, keepdims=True)
    return np.where(n > eps, x / np.where(n > 0, n, 1.0), 0.0)


def direction_features(xi, config=None, rate_hz=1000.0):
    """Features of per-step twists xi (M, 6); negligible parts set to zero."""
    cfg = config or SegmentationConfig()
    eps_w = np.deg2rad(cfg.feature_min_rotation_deg_s) / rate_hz
    eps_v = cfg.feature_min_translation_m_s / rate_hz
    w, v = xi[:, :3], xi[:, 3:]
    dw, dv = _units(w, eps_w), _units(v, eps_v)
    has_w, has_v = dw.any(axis=1), dv.any(axis=1)
    return Features(dw=dw, dv=dv, cw=_prefix(w), cv=_prefix(v),
                    Sw=_prefix(dw[:, :, None] * dw[:, None, :]),
                    Sv=_prefix(dv[:, :, None] * dv[:, None, :]),
                    nw=_prefix(has_w.astype(float)), nv=_prefix(has_v.astype(float)),
                    nm=_prefix((has_w | has_v).astype(float)),
                    speed=np.maximum(np.linalg.norm(w, axis=1) / eps_w,
                                     np.linalg.norm(v, axis=1) / eps_v))


@dataclass
class Directions:
    """Dominant directions of a range of steps (zero vector: directionless part)."""

    w: np.ndarray
    v: np.ndarray
    rotation: float      # net rotation, rad
    translation: float   # net translation, m

    @property
    def directionless(self):
        return not self.w.any() and not self.v.any()


def _principal(S, ref):
    """Principal axis of a scatter matrix, signed along ref (the net motion)."""
    if not np.any(S):
        n = np.linalg.norm(ref)
        return ref / n if n > 0 else np.zeros(3)
    _, vecs = np.linalg.eigh(S)
    e = vecs[:, -1]
    return -e if e @ ref < 0 else e


# A part is present in a range only if at least this fraction of its moving
# steps show it: a brief fluctuation absorbed into a long segment does not
# give the segment a direction it does not have.
MIN_PART_FRACTION = 1.0 / 3.0


def range_directions(F, a, b, min_rotation_rad, min_translation_m):
    """Directions of steps a..b-1.

    A part is zero (directionless) if its net motion is below its minimum,
    or if fewer than a third of the range's moving steps show it.
    """
    ref_w = F.cw[b] - F.cw[a]
    ref_v = F.cv[b] - F.cv[a]
    rot, trans = float(np.linalg.norm(ref_w)), float(np.linalg.norm(ref_v))
    moving = F.nm[b] - F.nm[a]
    frac_w = (F.nw[b] - F.nw[a]) / moving if moving > 0 else 1.0
    frac_v = (F.nv[b] - F.nv[a]) / moving if moving > 0 else 1.0
    w = (_principal(F.Sw[b] - F.Sw[a], ref_w)
         if rot >= min_rotation_rad and frac_w >= MIN_PART_FRACTION else np.zeros(3))
    v = (_principal(F.Sv[b] - F.Sv[a], ref_v)
         if trans >= min_translation_m and frac_v >= MIN_PART_FRACTION else np.zeros(3))
    return Directions(w, v, rot, trans)


# A step this many times above the negligible-motion thresholds is part of a
# motion, not tremor (the thresholds are about the smoothed tremor's 99th
# percentile).
CLEAR_MOTION = 3.0


def motion_onset(F, lo, hi, min_moving):
    """Where a motion starts in steps lo..hi-1, around the speed minimum there.

    With still steps at the minimum (a dwell): the end of that still
    interval, the step after the last still one before the first clearly
    moving step (3x the thresholds) that follows it; without one, the first
    run of `min_moving` moving steps. With no still step (no dwell, just a
    slowdown): the minimum itself.
    """
    if hi - lo < 2:
        return lo
    s = F.speed[lo:hi]
    k = int(np.argmin(s))
    if s[k] > 1.0:
        return lo + k
    clear = np.flatnonzero(s[k:] > CLEAR_MOTION)
    if len(clear):
        still = np.flatnonzero(s[k:k + clear[0]] <= 1.0)
        return lo + k + int(still[-1]) + 1
    run = np.convolve((s[k:] > 1.0).astype(float), np.ones(min_moving), "valid") >= min_moving
    first = np.flatnonzero(run)
    return lo + k + int(first[0]) if len(first) else lo + k
