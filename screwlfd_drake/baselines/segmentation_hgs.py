"""HGS: Human-Guided Screw planning's segmentation (Mahalingam & Chakraborty 2022).

From the published description: a demonstration is split into constant-screw
motions by screw-reconstruction error. A segment grows from its start pose
T_a as long as the single screw motion from T_a to the current pose T_b
(ScLERP, T_a exp(xi u), xi = log(T_a^-1 T_b), u in [0, 1]) reconstructs
every pose in between; when it no longer does, the segment ends at the last
pose that still fitted and the next one starts there.

Reconstruction error of a pose: its distance to the screw path, each pose
projected onto the path by a search over u on a grid fine enough for an
eighth of the tolerance; the distance of two poses is the larger of
|dp| / tolerance_translation_m and angle / tolerance_rotation_deg, so a
segment fits when every error is at most 1.

Runs on 50 Hz frames of the smoothed grasped interval, followed by our dwell
cleanup (`segmentation_pipeline`).
"""

from dataclasses import dataclass

import numpy as np

from screwlfd_drake import geometry
from screwlfd_drake.baselines.segmentation_pipeline import demonstration_segmenter, run_on_frames


@dataclass
class HgsConfig:
    # Chosen once on the synthetic generator (seeds 0..29), never on the
    # evaluation demos: see segmentation_eval.choose_hyperparameters.
    tolerance_translation_m: float = 0.001
    tolerance_rotation_deg: float = 1.0


def _quat(R):
    return geometry.rotation_to_quaternion(R)


def screw_path_error(R, p, a, b, params):
    """Largest normalized distance of poses a..b to the screw from pose a to pose b."""
    tol_p = params.tolerance_translation_m
    tol_r = np.deg2rad(params.tolerance_rotation_deg)
    Rat = R[a].T
    R_rel = Rat @ R[a:b + 1]
    p_rel = (p[a:b + 1] - p[a]) @ R[a]  # R_a^T (p - p_a), row-wise
    xi = geometry.log_se3_matrix(R_rel[-1], p_rel[-1])
    # Grid over u: spacing a quarter of the tolerance along the demonstrated path.
    steps = np.maximum(np.linalg.norm(np.diff(p_rel, axis=0), axis=1) / tol_p,
                       np.linalg.norm(geometry.relative_twists(R_rel, p_rel)[:, :3], axis=1) / tol_r)
    k = int(np.clip(np.ceil(4.0 * steps.sum()) + 2, 8, 2000))
    u = np.linspace(0.0, 1.0, k)
    R_path, p_path = geometry.exp_se3_matrix(np.broadcast_to(xi, (k, 6)), u)
    dp = np.linalg.norm(p_rel[:, None, :] - p_path[None, :, :], axis=-1) / tol_p
    dots = np.abs(_quat(R_rel) @ _quat(R_path).T)
    dr = 2.0 * np.arccos(np.clip(dots, 0.0, 1.0)) / tol_r
    # Each pose is projected onto the path (nearest grid point); the worst one counts.
    return float(np.min(np.maximum(dp, dr), axis=1).max())


def segment_frames(R, p, params=None):
    """Indices of the poses (R, p) where constant-screw segments start (greedy growth)."""
    params = params or HgsConfig()
    n = len(p)
    starts = [0]
    a = 0
    b = a + 2
    while b < n:
        if screw_path_error(R, p, a, b, params) > 1.0:
            a = b - 1  # the last pose that still fitted starts the next segment
            starts.append(a)
            b = a + 2
        else:
            b += 1
    return starts


def segment(R, p, config=None, rate_hz=1000.0, smoothed=False, params=None):
    """HGS segments of a pose sequence: pose ranges (start, end) partitioning 0..N."""
    params = params or HgsConfig()
    return run_on_frames(lambda Rs, ps, idx, hz: segment_frames(Rs[idx], ps[idx], params),
                         R, p, config, rate_hz, smoothed)


segment_demonstration = demonstration_segmenter(segment)
segment_demonstration.__doc__ = "HGS segmentation of a demonstration's contact phase (a Segmentation)."
