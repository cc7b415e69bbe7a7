"""What the three segmentation baselines (HGS, KTS, AWE) share with ours.

Each baseline is applied exactly like our method: to the smoothed contact
phase, to each grasped interval on its own (`segment_demonstration` with a
`segmenter`), and followed by our dwell cleanup (the paper: "for fair
comparison, all methods are applied with dwell clean-up").

The baselines' searches are quadratic (HGS, AWE) or cubic (AWE's checks) in
the number of poses, so they run on frames: every 20th pose of the 1 kHz
trajectory (50 Hz). A boundary found on frames is placed at the frame's
pose; 20 ms is a tenth of the tightest F1 tolerance (0.2 s).
"""

import numpy as np
from screwlfd_drake.learning.config import LearningConfig
from screwlfd_drake.learning.segmentation import cleanup_pose_segments
from screwlfd_drake.learning.smoothing import smooth_se3
from screwlfd_drake.learning.segmentation import segment_demonstration as ours

FRAME_RATE_HZ = 50.0


def frame_indices(n, rate_hz, frame_hz=FRAME_RATE_HZ):
    """Pose indices of the frames: every rate/frame_hz-th pose, and the last one."""
    stride = max(1, int(round(rate_hz / frame_hz)))
    idx = np.arange(0, n, stride)
    if idx[-1] != n - 1:
        idx = np.append(idx, n - 1)
    return idx


def frames_to_pose_segments(frame_starts, idx, n):
    """Pose ranges over 0..n from the frames where segments start."""
    starts = sorted({int(idx[f]) for f in frame_starts if 0 < f < len(idx)} | {0})
    return list(zip(starts, starts[1:] + [n]))


def run_on_frames(segment_frames, R, p, config, rate_hz, smoothed):
    """Pose ranges of one grasped interval: smoothing, `segment_frames`, dwell cleanup.

    segment_frames(R, p, idx, rate_hz) gets the smoothed poses at full rate
    and the frames' pose indices idx, and returns the frame numbers (into
    idx) where segments start (0 included or not).
    """

    R = np.asarray(R, dtype=float)
    p = np.asarray(p, dtype=float)
    n = len(p)
    if n < 2:
        return [(0, n)]
    if not smoothed:
        smoothing = config.smoothing if isinstance(config, LearningConfig) else None
        R, p, _ = smooth_se3(R, p, rate_hz, smoothing)
    idx = frame_indices(n, rate_hz)
    starts = segment_frames(R, p, idx, rate_hz) if len(idx) >= 3 else [0]
    return cleanup_pose_segments(R, p, frames_to_pose_segments(starts, idx, n), config, rate_hz)


def demonstration_segmenter(segment):
    """A segment_demonstration(demo, config=None, params=None) for a baseline's `segment`."""
    from functools import partial


    def segment_demonstration(demo, config=None, params=None):
        return ours(demo, config, segmenter=partial(segment, params=params))

    return segment_demonstration
