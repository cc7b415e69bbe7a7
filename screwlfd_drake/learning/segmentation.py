"""Twist-direction segmentation of the contact phase (the paper, Method B).

Steps, each a function here:

1. smoothing in SE(3) by filtering incremental twists (`smoothing.py`);
2. direction-only features: per step the body twist log(T_i^-1 T_{i+1}) gives
   a unit rotation axis d_w and a unit translation direction d_v; a step
   slower than 1 deg/s or 1 mm/s (about the smoothed tremor of a hand at
   rest) is directionless in that part and set to zero (`direction_features`);
3. block-wise dominant directions: PCA (principal axis of the scatter of the
   unit samples) per block of B samples, the sign taken from the block's net
   motion; a block whose net motion is below 0.2 deg and 0.2 mm in a part
   is directionless in that part (`range_directions`; both in
   direction_features.py);
4. block scanning with look-ahead confirmation (`scan_blocks`): a block is a
   candidate boundary if its rotation or translation direction deviates from
   the current segment's (cosine below tau); it is a transition only if the
   next block is not consistent with the segment either;
5. in-block refinement: the split k* minimizing the direction-consistency
   cost (`refine_in_block`), searched over the transition block and, if it
   is directionless, the block right before it (the new motion's slow start
   may lie there);
6. global geometric refinement: adjacent segments whose directions agree in
   both parts are merged, with the hysteresis deciding when a part counts
   (`merge_similar`);
7. dwell cleanup: segments below both 5 mm and 10 deg are merged into a
   neighbour (`cleanup_dwells`), after which step 6 is repeated;
8. boundaries at the motion onset (`place_at_onsets`): each boundary, once
   decided by direction, moves to where the new motion starts (a smooth
   onset shows its direction only some 100 ms after the hand moves).

Rules the paper leaves implicit, ours: a part a block shows none of counts
against the segment only if the segment's ratio of rotation to translation
says it should be visible in that block (a slow block cannot show a small
part); a segment younger than the hysteresis minimum (2 mm and 5 deg of net
motion) only grows, so its own slow start cannot split it; a direction
measured while barely moving counts for little (`step_costs`).

Index conventions: N poses give N-1 steps; step i moves pose i to pose i+1.
A boundary at step k starts a new segment at pose k; segments are pose index
ranges (start, end), end exclusive, partitioning 0..N.
"""

from dataclasses import dataclass, field

import numpy as np

from screwlfd_drake import geometry
from screwlfd_drake.learning.config import LearningConfig, SegmentationConfig
from screwlfd_drake.learning.direction_features import (CLEAR_MOTION, direction_features,
                                                       motion_onset, range_directions)
from screwlfd_drake.learning.smoothing import smooth_se3
from screwlfd_drake.demonstrations.editing import contact_phase
from screwlfd_drake.learning.smoothing import smooth_pieces


def _part_similarity(block_dir, seg_dir, expected, visible):
    """Cosine of a block part to the segment's part.

    A part zero in both agrees (1); a part the block has and the segment has
    not disagrees (0). A part the segment has but the block shows none of
    disagrees only if the segment's own ratio of rotation to translation
    predicts `expected` motion in the block above `visible` (twice the
    small-motion threshold): a slow block cannot show a small part.
    """
    if not block_dir.any():
        if not seg_dir.any():
            return 1.0
        return 0.0 if expected > visible else 1.0
    if not seg_dir.any():
        return 0.0
    return float(block_dir @ seg_dir)


def consistent(block, seg, cfg):
    """Both parts of the block agree with the segment (cosines above tau)."""
    sim_w, sim_v = block_similarity(block, seg, cfg)
    return sim_w > cfg.cos_threshold_rotation and sim_v > cfg.cos_threshold_translation


def block_similarity(block, seg, cfg):
    """(rotation, translation) similarity of a block's Directions to a segment's."""
    small_w = np.deg2rad(cfg.small_motion_rotation_deg)
    small_v = cfg.small_motion_translation_m
    exp_w = seg.rotation / seg.translation * block.translation if seg.translation > 0 else np.inf
    exp_v = seg.translation / seg.rotation * block.rotation if seg.rotation > 0 else np.inf
    return (_part_similarity(block.w, seg.w, exp_w, 2 * small_w),
            _part_similarity(block.v, seg.v, exp_v, 2 * small_v))


def step_costs(F, a, b, target, cfg):
    """Per-step cost l(f_i; target) for steps a..b-1.

    A direction measured while barely moving counts for little: the cost
    blends from the directionless one (1 per part, the same under any
    target) at the negligible-motion threshold to the full 1 - d.t at
    CLEAR_MOTION times it, so a tremor burst in a dwell cannot pull a split.
    """
    full = (cfg.refinement_weight_rotation * (1.0 - F.dw[a:b] @ target.w)
            + cfg.refinement_weight_translation * (1.0 - F.dv[a:b] @ target.v))
    if F.speed is None:
        return full
    trust = np.clip((F.speed[a:b] - 1.0) / (CLEAR_MOTION - 1.0), 0.0, 1.0)
    neutral = cfg.refinement_weight_rotation + cfg.refinement_weight_translation
    return neutral + trust * (full - neutral)


def refine_in_block(F, a, b, before, after, cfg):
    """k* in 0..b-a-1 minimizing sum_{i<k} l(f_i; before) + sum_{i>=k} l(f_i; after).

    Ties (directionless samples cost the same under both; splits within
    half of one clearly moving step's cost count as ties) go to the latest
    k, so a dwell ahead of the new motion stays with the old segment.
    """
    lb = step_costs(F, a, b, before, cfg)
    la = step_costs(F, a, b, after, cfg)
    L = b - a
    # cost(k) = sum(lb[:k]) + sum(la[k:]), k = 0..L-1
    cb = np.concatenate([[0.0], np.cumsum(lb)])[:L]
    ca = np.cumsum(la[::-1])[::-1]
    cost = cb + ca
    m = cost.min()
    return int(np.flatnonzero(cost <= m + 0.5)[-1])


def block_bounds(num_steps, B):
    """[(a, b), ...]: blocks of B steps; a tail shorter than B/2 joins the last block."""
    if num_steps <= B:
        return [(0, num_steps)]
    starts = list(range(0, num_steps, B))
    bounds = [(s, min(s + B, num_steps)) for s in starts]
    if len(bounds) > 1 and bounds[-1][1] - bounds[-1][0] < B / 2:
        a, _ = bounds[-2]
        bounds = bounds[:-2] + [(a, num_steps)]
    return bounds


def scan_blocks(F, cfg):
    """Boundary steps from block scanning, look-ahead confirmation and refinement."""
    B = cfg.block_length_samples
    small_w = np.deg2rad(cfg.small_motion_rotation_deg)
    small_v = cfg.small_motion_translation_m
    young_w = np.deg2rad(cfg.hysteresis_rotation_deg[0])
    young_v = cfg.hysteresis_translation_m[0]
    blocks = block_bounds(F.num_steps, B)
    dirs = [range_directions(F, a, b, small_w, small_v) for a, b in blocks]
    boundaries = []
    seg_start = 0
    for j, (a, b) in enumerate(blocks):
        if dirs[j].directionless or a <= seg_start:
            continue
        seg = range_directions(F, seg_start, a, small_w, small_v)
        if seg.rotation < young_w and seg.translation < young_v:
            continue  # a young segment only grows
        if consistent(dirs[j], seg, cfg):
            continue
        nxt = next((i for i in range(j + 1, len(blocks)) if not dirs[i].directionless), None)
        if nxt is not None and consistent(dirs[nxt], seg, cfg):
            continue  # a short fluctuation: absorbed
        after = dirs[nxt] if nxt is not None else dirs[j]
        # A directionless block just before (the slow start of the new motion,
        # or a dwell) is searched too: the new motion may begin there.
        i = j
        if i > 0 and dirs[i - 1].directionless and blocks[i - 1][0] >= seg_start:
            i -= 1
        a0 = max(blocks[i][0], seg_start + 1)
        k = refine_in_block(F, a0, b, seg, after, cfg)
        if a0 + k > seg_start:
            boundaries.append(a0 + k)
            seg_start = a0 + k
    return boundaries


def _present(magnitude, lo, hi):
    """Hysteresis state of a part: 2 present, 1 uncertain, 0 absent."""
    return 2 if magnitude >= hi else (1 if magnitude >= lo else 0)


def segment_similarity(A, B, cfg):
    """(rotation, translation) similarity of two segments' Directions with hysteresis.

    A part counts when its net motion is above the hysteresis maximum, does
    not when below the minimum; in between it is compared by direction only
    against a part that counts.
    """
    lo_w, hi_w = np.deg2rad(cfg.hysteresis_rotation_deg[0]), np.deg2rad(cfg.hysteresis_rotation_deg[1])
    lo_v, hi_v = cfg.hysteresis_translation_m

    def part(da, db, ma, mb, lo, hi):
        sa, sb = _present(ma, lo, hi), _present(mb, lo, hi)
        if sa < 2 and sb < 2:
            return 1.0
        if min(sa, sb) == 0:
            return 0.0
        if not da.any() or not db.any():
            return 0.0
        return float(da @ db)

    return (part(A.w, B.w, A.rotation, B.rotation, lo_w, hi_w),
            part(A.v, B.v, A.translation, B.translation, lo_v, hi_v))


def _seg_dirs(F, seg, cfg):
    return range_directions(F, seg[0], seg[1], np.deg2rad(cfg.small_motion_rotation_deg),
                            cfg.small_motion_translation_m)


def merge_similar(F, segments, cfg):
    """Global refinement: merge the most similar adjacent pair while both parts agree."""
    segs = list(segments)
    while len(segs) > 1:
        dirs = [_seg_dirs(F, s, cfg) for s in segs]
        best, best_score = None, -np.inf
        for i in range(len(segs) - 1):
            sw, sv = segment_similarity(dirs[i], dirs[i + 1], cfg)
            if sw > cfg.cos_threshold_rotation and sv > cfg.cos_threshold_translation:
                if min(sw, sv) > best_score:
                    best, best_score = i, min(sw, sv)
        if best is None:
            break
        segs[best:best + 2] = [(segs[best][0], segs[best + 1][1])]
    return segs


def _turns_away(d, before):
    """Is d a motion of another kind than `before`: a part (rotation or
    translation) that one shows and the other does not, e.g. a key's turn
    begun after its straight insertion?

    Only a new kind counts: a change of direction within the same kind (the
    battery's press-down begun in the last part of its turn) is left to the
    paper's rules, which merge it.
    """
    if d.directionless:
        return False
    return bool(d.w.any() != before.w.any() or d.v.any() != before.v.any())


def cleanup_dwells(F, segments, cfg, cut_end=False):
    """Merge segments below both dwell thresholds into a neighbour, smallest first.

    The neighbour is the one whose directions agree more; with no evidence
    either way the dwell joins the segment before it (so the boundary stays
    where the next motion starts). With `cut_end` (the recording ends in
    contact), the last segment is no dwell while it is still clearly moving
    at the end (`moving_at_end`), at least a block long, and a motion of
    another kind than the segment before it (`_turns_away`): that is the
    begun motion of an unfinished demonstration, which the skill must
    extrapolate, and merged it would bend the fit of the motion before it.
    """
    segs = list(segments)
    min_w = np.deg2rad(cfg.dwell_rotation_deg)
    min_v = cfg.dwell_translation_m
    # A begun motion shorter than a block showed no direction the scan confirmed.
    begun = (cut_end and cfg.keep_begun_end and bool(segs) and moving_at_end(F, segs[-1])
             and segs[-1][1] - segs[-1][0] >= cfg.block_length_samples)
    while len(segs) > 1:
        dirs = [_seg_dirs(F, s, cfg) for s in segs]
        keep = begun and _turns_away(dirs[-1], dirs[-2])
        small = [i for i, d in enumerate(dirs) if d.rotation < min_w and d.translation < min_v
                 and not (keep and i == len(segs) - 1)]
        if not small:
            break
        i = min(small, key=lambda k: max(dirs[k].rotation / min_w, dirs[k].translation / min_v))
        if i == 0:
            j = 1
        elif i == len(segs) - 1:
            j = i - 1
        else:
            prev = sum(segment_similarity(dirs[i], dirs[i - 1], cfg))
            nxt = sum(segment_similarity(dirs[i], dirs[i + 1], cfg))
            j = i + 1 if nxt > prev and not dirs[i].directionless else i - 1
        a, b = min(i, j), max(i, j)
        segs[a:b + 1] = [(segs[a][0], segs[b][1])]
    return segs


# The recording's last 20 ms decide whether it ends mid-motion: longer than a
# tremor burst above the threshold after smoothing.
END_WINDOW_STEPS = 20


def moving_at_end(F, seg):
    """True if every one of the segment's last 20 steps is a clear motion.

    A complete demonstration's contact phase ends with the hand still (the
    task done, the hand about to open); one cut short ends mid-motion.
    """
    a, b = seg
    if b - a < END_WINDOW_STEPS or b != F.num_steps:
        return False
    return bool(np.all(F.speed[b - END_WINDOW_STEPS:b] > CLEAR_MOTION))


def segment_features(F, cfg, rate_hz=1000.0, cut_end=False):
    """All scanning and refinement steps on precomputed features; step ranges."""
    cuts = scan_blocks(F, cfg)
    M = F.num_steps
    bounds = [0] + cuts + [M]
    segs = [(bounds[i], bounds[i + 1]) for i in range(len(bounds) - 1)]
    segs = merge_similar(F, segs, cfg)
    while True:
        before = len(segs)
        segs = merge_similar(F, cleanup_dwells(F, segs, cfg, cut_end), cfg)
        if len(segs) == before:
            break
    # 20 ms of motion marks an onset: longer than a tremor burst above the
    # threshold after smoothing, well below the 0.2 s boundary tolerance.
    return place_at_onsets(F, segs, cfg, max(1, int(round(0.02 * rate_hz))))


def place_at_onsets(F, segments, cfg, min_moving):
    """Step 8: each boundary moved to the onset of the motion after it.

    Within a block either side of the boundary of segments A and B: k_dir,
    where B's directions take over (`refine_in_block`), then the onset at the
    speed minimum from a block before k_dir to half a block after it
    (`motion_onset`: the motion starts before its direction shows; a turning
    path shows it before the slowdown).
    """
    L = cfg.block_length_samples
    segs = [list(s) for s in segments]
    for i in range(1, len(segs)):
        a, b, e = segs[i - 1][0], segs[i][0], segs[i][1]
        lo, hi = max(a + 1, b - L), min(e - 1, b + L)
        if hi - lo < 2:
            continue
        k_dir = lo + refine_in_block(F, lo, hi, _seg_dirs(F, (a, b), cfg),
                                     _seg_dirs(F, (b, e), cfg), cfg)
        v_lo, v_hi = max(lo, k_dir - L), min(hi, k_dir + L // 2)
        k = motion_onset(F, v_lo, v_hi, min_moving)
        if a < k < e:
            segs[i - 1][1] = segs[i][0] = k
    return [tuple(s) for s in segs]


def _configs(config):
    if config is None:
        config = LearningConfig()
    if isinstance(config, SegmentationConfig):
        return config, LearningConfig().smoothing
    return config.segmentation, config.smoothing


def segment(R, p, config=None, rate_hz=1000.0, smoothed=False, cut_end=False):
    """Twist-direction segmentation of a pose sequence (R (N,3,3), p (N,3)).

    Returns [(start, end), ...] pose index ranges (end exclusive) that
    partition 0..N. `config` is a LearningConfig (smoothing + segmentation)
    or a SegmentationConfig; pass smoothed=True if (R, p) already are, and
    cut_end=True if the recording ended in contact there (`cleanup_dwells`).
    """

    seg_cfg, smooth_cfg = _configs(config)
    R = np.asarray(R, dtype=float)
    p = np.asarray(p, dtype=float)
    n = len(p)
    if n < 2:
        return [(0, n)]
    if smoothed:
        xi = geometry.relative_twists(R, p)
    else:
        _, _, xi = smooth_se3(R, p, rate_hz, smooth_cfg)
    steps = segment_features(direction_features(xi, seg_cfg, rate_hz), seg_cfg, rate_hz, cut_end)
    return steps_to_pose_segments(steps, n)


def cleanup_pose_segments(R, p, segments, config=None, rate_hz=1000.0):
    """Dwell cleanup (step 7 alone) of pose segments found by any method.

    For the baselines, which the paper applies "with dwell clean-up" too:
    (R, p) are the smoothed poses the segments partition, `segments` pose
    ranges (start, end) over 0..N. Returns pose ranges over 0..N.
    """
    seg_cfg, _ = _configs(config)
    n = len(p)
    starts = sorted({int(a) for a, _ in segments if 0 < int(a) < n - 1} | {0})
    if n < 2:
        return [(0, n)]
    steps = [(a, b) for a, b in zip(starts, starts[1:] + [n - 1])]
    F = direction_features(geometry.relative_twists(R, p), seg_cfg, rate_hz)
    return steps_to_pose_segments(cleanup_dwells(F, steps, seg_cfg), n)


def steps_to_pose_segments(steps, n):
    """Step ranges over N-1 steps -> pose ranges partitioning 0..N."""
    starts = [a for a, _ in steps]
    return [(starts[i], starts[i + 1] if i + 1 < len(starts) else n) for i in range(len(starts))]


@dataclass
class Segmentation:
    """Segments of one demonstration, in its own sample indices.

    segments: [(start, end)] over the contact phase (end exclusive);
    contact: (onset, end) of the contact phase; grasp_intervals: the
    grasped intervals within the contact phase that were segmented
    separately (one interval without regrasps).
    """

    segments: list
    contact: tuple
    grasp_intervals: list = field(default_factory=list)

    @property
    def boundaries(self):
        """Start sample of every segment."""
        return [a for a, _ in self.segments]


def contact_grasp_intervals(demo, onset, end):
    """Grasped intervals within the contact phase [onset, end)."""
    out = []
    for a, b in demo.grasp_intervals():
        a, b = max(a, onset), min(b, end)
        if b - a >= 2:
            out.append((a, b))
    return out or [(onset, end)]


def segment_demonstration(demo, config=None, smoothed_poses=None, segmenter=None):
    """Segment a demonstration's contact phase; indices over the whole demonstration.

    Each grasped interval of the contact phase is segmented on its own (the
    paper segments each grasped rotation before stitching); after a regrasp
    the first segment starts where the hand moves again, and the samples
    while the gripper is open (and the still ones just after it closes)
    belong to no segment. smoothed_poses:
    (R, p) of the whole demonstration if already smoothed. segmenter: a
    function like `segment` (R, p, config, rate_hz=, smoothed=True) -> pose
    ranges, applied to each grasped interval instead of ours (the baselines).
    """

    config = config or LearningConfig()
    if isinstance(config, SegmentationConfig):
        config = LearningConfig(segmentation=config)
    onset, end = contact_phase(demo, config.contact_force_threshold_n)
    intervals = contact_grasp_intervals(demo, onset, end)
    if smoothed_poses is None:
        R, p = demo.poses()
        cuts = [onset, end] + [c for iv in intervals for c in iv]
        smoothed_poses = smooth_pieces(R, p, demo.sample_rate_hz, cuts, config.smoothing)
    Rs, ps = smoothed_poses
    segments = []
    for k, (a, b) in enumerate(intervals):
        kwargs = {} if segmenter else {"cut_end": b >= demo.num_samples}
        segs = (segmenter or segment)(Rs[a:b], ps[a:b], config, rate_hz=demo.sample_rate_hz,
                                      smoothed=True, **kwargs)
        segs = [(a + s, a + e) for s, e in segs]
        if k > 0:
            # A regrasp: the hand closes, then the motion resumes. The segment
            # starts where it moves again, not where the gripper closed.
            m = a + motion_start(Rs[a:b], ps[a:b], config.segmentation)
            if m < segs[0][1]:
                segs[0] = (m, segs[0][1])
        segments += segs
    return Segmentation(segments=segments, contact=(onset, end), grasp_intervals=intervals)


def motion_start(R, p, cfg):
    """First pose more than the small-motion thresholds (0.2 mm, 0.2 deg) from the first."""
    R0t = R[0].T
    rot = np.linalg.norm(geometry.log_so3(R0t[None] @ R), axis=1)
    trans = np.linalg.norm(p - p[0], axis=1)
    moved = (rot >= np.deg2rad(cfg.small_motion_rotation_deg)) | (trans >= cfg.small_motion_translation_m)
    return int(np.argmax(moved)) if moved.any() else 0
