"""Each step of the twist-direction segmentation, then the whole method."""

import numpy as np

from screwlfd_drake.demonstrations.demonstration import validate
from screwlfd_drake.learning import direction_features as df
from screwlfd_drake.learning import segmentation as sg
from screwlfd_drake.learning.config import SegmentationConfig
from screwlfd_drake.learning.smoothing import integrate_twists
from screwlfd_drake.learning.synthetic import Motion, make_demonstration, random_demonstration

CFG = SegmentationConfig()
RATE = 1000.0
ROT = np.array([0.0, 0.0, 1.0, 0.0, 0.0, 0.0])            # pure rotation about z
TRANS = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0])          # translation along x
SCREW = np.array([1.0, 0.0, 0.0, 0.0, 0.02, 0.005])        # a screw about x


def steps(*pieces):
    """Per-step twists from (twist, speed per second, n steps) pieces."""
    return np.concatenate([np.broadcast_to(np.asarray(xi) * v / RATE, (n, 6)) for xi, v, n in pieces])


def poses(xi):
    return integrate_twists(np.eye(3), np.zeros(3), xi)


def features(xi):
    return df.direction_features(xi, CFG, RATE)


# 1. direction-only features --------------------------------------------------

def test_features_are_unit_directions_and_slow_parts_are_zero():
    xi = steps((SCREW, 0.5, 10), (ROT, 0.5, 10), (TRANS, 0.0005, 10))  # last: 0.5 mm/s
    F = features(xi)
    np.testing.assert_allclose(F.dw[:10], np.broadcast_to([1, 0, 0], (10, 3)))
    v = SCREW[3:] / np.linalg.norm(SCREW[3:])
    np.testing.assert_allclose(F.dv[:10], np.broadcast_to(v, (10, 3)))
    np.testing.assert_allclose(F.dw[10:20], np.broadcast_to([0, 0, 1], (10, 3)))
    assert not F.dv[10:20].any()                   # pure rotation: no translation direction
    assert not F.dw[20:].any() and not F.dv[20:].any()  # below 1 mm/s: directionless


# 2. block-wise dominant directions --------------------------------------------

def test_block_pca_sign_follows_the_net_motion():
    # Back and forth along x, more forth than back: the axis is x, signed +x.
    xi = steps((TRANS, 0.02, 200), (-TRANS, 0.02, 100))
    F = features(xi)
    d = df.range_directions(F, 0, 300, np.deg2rad(0.2), 2e-4)
    np.testing.assert_allclose(d.v, [1, 0, 0], atol=1e-12)
    assert not d.w.any()
    d = df.range_directions(F, 100, 300, np.deg2rad(0.2), 2e-4)  # net zero: directionless
    assert d.directionless


def test_block_bounds_join_a_short_tail():
    assert sg.block_bounds(1000, 300) == [(0, 300), (300, 600), (600, 1000)]
    assert sg.block_bounds(1200, 300) == [(0, 300), (300, 600), (600, 900), (900, 1200)]
    assert sg.block_bounds(200, 300) == [(0, 200)]
    assert sg.block_bounds(1050, 300)[-1] == (900, 1050)


# 3-4. scanning with look-ahead, in-block refinement ------------------------------

def test_scanning_finds_a_change_and_refines_it_to_the_sample():
    xi = steps((ROT, 0.5, 1000), (TRANS, 0.02, 1000))
    assert sg.scan_blocks(features(xi), CFG) == [1000]


def test_a_one_block_fluctuation_is_absorbed_by_the_look_ahead():
    # 150 steps of a different direction inside a long translation: not a segment.
    xi = steps((TRANS, 0.02, 1000), (ROT, 0.5, 150), (TRANS, 0.02, 1000))
    F = features(xi)
    assert sg.scan_blocks(F, CFG) == []
    # Two blocks of it are a transition.
    xi = steps((TRANS, 0.02, 1000), (ROT, 0.5, 700), (TRANS, 0.02, 1000))
    assert sg.scan_blocks(features(xi), CFG) == [1000, 1700]


def test_refinement_cost_argmin_and_ties_go_late():
    xi = steps((ROT, 0.5, 100), (TRANS, 0.02, 200))
    F = features(xi)
    before = df.range_directions(F, 0, 100, 1e-6, 1e-6)
    after = df.range_directions(F, 100, 300, 1e-6, 1e-6)
    assert sg.refine_in_block(F, 0, 300, before, after, CFG) == 100
    # A dwell (directionless) between the two: the boundary is where the new motion starts.
    xi = steps((ROT, 0.5, 50), (TRANS, 0.0, 150), (TRANS, 0.02, 100))
    F = features(xi)
    assert sg.refine_in_block(F, 0, 300, before, after, CFG) == 200


def test_a_young_segment_only_grows():
    # A screw starting slowly: at first only its rotation is fast enough to
    # have a direction (1.7 deg/s, translation 0.6 mm/s), then both are.
    # The slow start must not split the motion.
    xi = steps((SCREW, 0.03, 600), (SCREW, 0.5, 1000))
    F = features(xi)
    assert F.dw[:600].any(axis=1).all() and not F.dv[:600].any()
    assert sg.scan_blocks(F, CFG) == []


# 5. global geometric refinement with hysteresis ---------------------------------

def dirs(w, v, rot, trans):
    return df.Directions(np.asarray(w, float), np.asarray(v, float), rot, trans)


def test_segment_similarity_hysteresis():
    x, y, z = np.eye(3)
    rot = np.deg2rad
    # Both rotations above the maximum (10 deg): compared by direction.
    assert sg.segment_similarity(dirs(z, 0 * x, rot(30), 0), dirs(z, 0 * x, rot(20), 0), CFG) == (1.0, 1.0)
    assert sg.segment_similarity(dirs(z, 0 * x, rot(30), 0), dirs(x, 0 * x, rot(20), 0), CFG)[0] == 0.0
    # One counts (30 deg), the other is absent (< 5 deg): different.
    assert sg.segment_similarity(dirs(z, x, rot(30), 0.01), dirs(0 * x, x, rot(1), 0.01), CFG)[0] == 0.0
    # Neither counts (both below 10 deg): no evidence, same.
    assert sg.segment_similarity(dirs(z, x, rot(7), 0.01), dirs(x, x, rot(6), 0.01), CFG)[0] == 1.0
    # One counts, the other uncertain (between 5 and 10 deg): by direction.
    assert sg.segment_similarity(dirs(z, x, rot(30), 0.01), dirs(z, x, rot(7), 0.01), CFG)[0] == 1.0


def test_merge_joins_adjacent_segments_with_the_same_directions():
    xi = steps((ROT, 0.5, 900), (ROT, 0.3, 900), (TRANS, 0.02, 900))
    F = features(xi)
    merged = sg.merge_similar(F, [(0, 900), (900, 1800), (1800, 2700)], CFG)
    assert merged == [(0, 1800), (1800, 2700)]


# 6. dwell cleanup ---------------------------------------------------------------

def test_dwell_segments_are_merged_into_the_one_before():
    xi = steps((ROT, 0.5, 900), (TRANS, 0.0, 400), (TRANS, 0.02, 900))
    F = features(xi)
    cleaned = sg.cleanup_dwells(F, [(0, 900), (900, 1300), (1300, 2200)], CFG)
    assert cleaned == [(0, 1300), (1300, 2200)]
    # A small first segment joins the next one.
    cleaned = sg.cleanup_dwells(F, [(0, 10), (10, 1300), (1300, 2200)], CFG)
    assert cleaned == [(0, 1300), (1300, 2200)]


# The whole method ----------------------------------------------------------------

def test_segment_noise_free_sequence_exactly():
    xi = steps((SCREW, 0.6, 1200), (TRANS, 0.0, 500), (ROT, 0.6, 1200), (TRANS, 0.0, 400),
               (TRANS, 0.015, 1500))
    R, p = poses(xi)
    segs = sg.segment(R, p, CFG, smoothed=True)
    assert segs == [(0, 1700), (1700, 3300), (3300, len(p))]


def test_segment_smooths_raw_poses_itself():
    demo, truth = random_demonstration(5)
    onset = truth.contact_onset
    R, p = demo.poses()
    segs = sg.segment(R[onset:truth.contact_end], p[onset:truth.contact_end])
    starts = np.array([a for a, _ in segs]) + onset
    assert len(segs) == len(truth.motions)
    assert np.all(np.abs(starts[1:] - truth.boundaries[1:]) < 200)


def test_segment_demonstration_uses_whole_demo_indices_and_each_grasp():
    # Two grasps, each one motion; the hand is re-oriented (open) in between.
    motions = [Motion("screw", np.array([0.0, 0.0, 1.0]), np.zeros(3), -0.0002, np.pi / 2, 1.5),
               Motion("screw", np.array([0.0, 0.0, 1.0]), np.zeros(3), -0.0002, np.pi / 2, 1.5)]
    demo, truth = make_demonstration(motions, seed=2, dwell_s=(0.8, 0.8))
    g = np.ones(demo.num_samples)
    mid = (truth.motion_ends[0] + truth.boundaries[1]) // 2
    g[mid - 200:mid + 200] = 0
    demo.gripper_closed = g
    demo = validate(demo)
    seg = sg.segment_demonstration(demo)
    assert seg.grasp_intervals == [(truth.contact_onset, mid - 200), (mid + 200, truth.contact_end)]
    assert seg.segments[0][0] == truth.contact_onset
    assert seg.segments[-1][1] == truth.contact_end
    # Each grasp is segmented on its own: one segment per grasp here; after
    # the regrasp the segment starts where the hand moves again.
    assert len(seg.segments) == 2
    assert seg.segments[0] == (truth.contact_onset, mid - 200)
    (a, b) = seg.segments[1]
    assert b == truth.contact_end and mid + 200 < a and abs(a - truth.boundaries[1]) < 200


# 8. boundaries at the motion onset ----------------------------------------------

def smooth_onset(xi, peak, n, exponent=2.0):
    """Per-step twists of a motion from rest: speed peak * (4 u (1 - u))^exponent."""
    u = (np.arange(n) + 0.5) / n
    return np.asarray(xi)[None] * (peak / RATE * (4 * u * (1 - u)) ** exponent)[:, None]


def test_motion_onset_is_the_end_of_the_still_interval_or_the_speed_minimum():
    def F_of(speed):
        return df.Features(*[None] * 9, speed=np.asarray(speed, float))

    still = [0.5, 0.2, 1.2, 0.3, 0.4, 0.6]          # a tremor burst above 1 inside the dwell
    rise = [1.5, 2.0, 2.5, 4.0, 8.0]
    F = F_of([9.0, 5.0, 2.0] + still + rise)
    assert df.motion_onset(F, 0, len(F.speed), 2) == 3 + len(still)
    # No still step: a slowdown between two motions, the boundary at its minimum.
    F = F_of([9.0, 5.0, 2.5, 1.8, 2.2, 4.0, 8.0])
    assert df.motion_onset(F, 0, 7, 2) == 3


def test_boundary_at_the_end_of_the_dwell_before_a_smooth_onset():
    # A translation, a 0.2 s dwell, then a rotation starting smoothly from
    # rest (min-jerk-like speed): the boundary is where the dwell ends, the
    # first step above the negligible-motion threshold (60 ms in).
    xi = np.concatenate([smooth_onset(TRANS, 0.03, 1200), np.zeros((200, 6)),
                         smooth_onset(ROT, np.deg2rad(40), 1500)])
    F = features(xi)
    segs = sg.segment_features(F, CFG, RATE)
    dwell_end = 1400 + int(np.argmax(F.speed[1400:] > 1.0))
    assert len(segs) == 2 and abs(segs[1][0] - dwell_end) <= 2, (segs, dwell_end)


def test_boundary_at_the_speed_minimum_without_a_dwell():
    # A translation slowing to rest and a screw starting at once: the new
    # direction takes over 150 ms after the junction; the boundary is at the
    # slowdown (within its still steps' end, 38 ms).
    xi = np.concatenate([smooth_onset(TRANS, 0.03, 1350),
                         smooth_onset([0, 1.0, 0, 0.3, 0, 0], np.deg2rad(20), 1500)])
    segs = sg.segment_features(features(xi), CFG, RATE)
    assert len(segs) == 2 and abs(segs[1][0] - 1350) < 50, segs


def test_a_tremor_burst_in_a_dwell_does_not_pull_the_boundary():
    rng = np.random.default_rng(0)
    dwell = np.zeros((600, 6))
    dwell[100:108, 3:] = 1.5e-3 / RATE * rng.standard_normal((8, 3))   # 1.5 mm/s for 8 ms
    xi = np.concatenate([smooth_onset(TRANS, 0.03, 1200), dwell,
                         smooth_onset(ROT, np.deg2rad(40), 1500)])
    segs = sg.segment_features(features(xi), CFG, RATE)
    assert len(segs) == 2 and 1800 <= segs[1][0] < 1870, segs


def test_a_cut_motion_still_moving_at_the_end_is_no_dwell():
    # An insertion, then a turn the recording cut 3 deg after it began.
    xi = steps((TRANS, 0.02, 1200), (TRANS, 0.0, 300), (ROT, np.deg2rad(10), 300))
    F = features(xi)
    segs = [(0, 1500), (1500, 1800)]
    assert sg.moving_at_end(F, segs[-1])
    assert sg.cleanup_dwells(F, segs, CFG, cut_end=True) == segs
    # A recording that goes on past the contact phase was not cut there.
    assert sg.cleanup_dwells(F, segs, CFG) == [(0, 1800)]
    # The same 3 deg turn that came to rest before the end is a dwell.
    xi = steps((TRANS, 0.02, 1200), (TRANS, 0.0, 300), (ROT, np.deg2rad(10), 300), (ROT, 0.0, 200))
    F = features(xi)
    assert not sg.moving_at_end(F, (1500, 2000))
    assert sg.cleanup_dwells(F, [(0, 1500), (1500, 2000)], CFG, cut_end=True) == [(0, 2000)]
    # And the rule can be switched off.
    off = SegmentationConfig(keep_begun_end=False)
    F = features(steps((TRANS, 0.02, 1200), (TRANS, 0.0, 300), (ROT, np.deg2rad(10), 300)))
    assert sg.cleanup_dwells(F, segs, off, cut_end=True) == [(0, 1800)]
