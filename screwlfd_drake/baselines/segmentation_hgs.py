"""HGS: Human-Guided Screw planning's segmentation (Mahalingam & Chakraborty 2022).

From the published description: a demonstration is split into constant-screw
motions by screw-reconstruction error. A segment grows from its start pose
T_a as long as the single screw motion from T_a to the current pose T_b
(ScLERP, T_a exp(xi u), xi = log(T_a^-1 T_b), u in [0, 1]) reconstructs
every pose in between; when it no longer does, the segment ends at the last
pose that still fitted and the next one starts there.

Reconstruction error of a pose: its distance to the screw path (projected
onto it through its twist coordinates, `screw_path_error`); the distance
of two poses is the larger of |dp| / tolerance_translation_m and
angle / tolerance_rotation_deg, so a segment fits when every error is at
most 1.

Runs on 50 Hz frames of the smoothed grasped interval, followed by our dwell
cleanup (`segmentation_pipeline`).
"""

from dataclasses import dataclass

import numpy as np

from screwlfd_drake import geometry
from screwlfd_drake.baselines.segmentation_pipeline import demonstration_segmenter, run_on_frames


@dataclass
class HgsConfig:
    # Chosen once on the synthetic generator (30 seeds), never on the
    # evaluation demos (evaluation.segmentation.choose_hyperparameters): the best
    # mean F1@0.5 s, ties by the lower VI. F1@0.5 is 1.00 from 0.05 to 2 mm
    # (deg), VI lowest at 0.05; 0.025 falls apart (F1 0.32): below the
    # smoothed tremor.
    tolerance_translation_m: float = 0.00005
    tolerance_rotation_deg: float = 0.05


def screw_path_error(R, p, a, b, params):
    """Largest normalized distance of poses a..b to the screw from pose a to pose b.

    Each pose is projected onto the path through its own twist coordinates:
    a pose on the screw T_a exp(xi u) has log(T_a^-1 T) = u xi exactly, so u
    is the projection of its log onto xi (rotation and translation weighed by
    their tolerances), clipped to [0, 1]; the error is the pose distance to
    the path point at that u (an upper bound on the distance to the path).
    """
    tol_p = params.tolerance_translation_m
    tol_r = np.deg2rad(params.tolerance_rotation_deg)
    R_rel = R[a].T @ R[a:b + 1]
    p_rel = (p[a:b + 1] - p[a]) @ R[a]  # R_a^T (p - p_a), row-wise
    logs = geometry.log_se3_matrix(R_rel, p_rel)
    xi = logs[-1]
    w = np.array([1 / tol_r] * 3 + [1 / tol_p] * 3) ** 2
    xx = float(xi @ (w * xi))
    u = np.clip(logs @ (w * xi) / xx, 0.0, 1.0) if xx > 0 else np.zeros(len(logs))
    R_path, p_path = geometry.exp_se3_matrix(np.broadcast_to(xi, (len(u), 6)), u)
    dp = np.linalg.norm(p_rel - p_path, axis=1) / tol_p
    dots = np.abs(np.einsum("ij,ij->i", geometry.rotation_to_quaternion(R_rel),
                            geometry.rotation_to_quaternion(R_path)))
    dr = 2.0 * np.arccos(np.clip(dots, 0.0, 1.0)) / tol_r
    return float(np.maximum(dp, dr).max())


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
segment_demonstration.__doc__ = (
    "HGS segmentation of a demonstration's contact phase (a Segmentation).")
