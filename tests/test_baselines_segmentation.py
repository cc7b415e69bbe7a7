"""The segmentation baselines HGS, KTS and AWE: their cores, then whole demonstrations."""

import numpy as np
import pytest

from screwlfd_drake import geometry
from screwlfd_drake.baselines import segmentation_awe as awe
from screwlfd_drake.baselines import segmentation_hgs as hgs
from screwlfd_drake.baselines import segmentation_kts as kts
from screwlfd_drake.baselines.segmentation_pipeline import frame_indices, frames_to_pose_segments
from screwlfd_drake.learning.synthetic import Motion, make_demonstration
from screwlfd_drake.evaluation.metrics import score_segmentation

BASELINES = {"hgs": hgs, "kts": kts, "awe": awe}


def arc(n, radius=0.03, angle_deg=90.0):
    """Poses of a rotation about an axis `radius` from the origin (z axis through (r, 0, 0))."""
    xi = np.array([0.0, 0.0, 1.0, 0.0, -radius, 0.0])  # w x q with q = (radius, 0, 0): v = -w x q
    u = np.linspace(0.0, np.deg2rad(angle_deg), n)
    return geometry.exp_se3_matrix(np.broadcast_to(xi, (n, 6)), u)


def line(n, start, end):
    return np.linspace(start, end, n)


# ------------------------------------------------------------------ cores


def test_kts_variance_matches_its_definition():
    rng = np.random.default_rng(0)
    X = rng.standard_normal((12, 3))
    V = kts.within_segment_variance(X)
    for a, b in [(0, 12), (3, 7), (5, 6), (2, 11)]:
        K = X[a:b] @ X[a:b].T
        assert V[a, b] == pytest.approx(np.trace(K) - K.sum() / (b - a))
    assert np.isinf(V[4, 4]) and np.isinf(V[6, 2])


def test_kts_finds_the_changes_of_a_piecewise_constant_signal():
    rng = np.random.default_rng(1)
    levels = np.array([[1.0, 0, 0], [0, 1.0, 0], [0, 0, 0], [1.0, 0, 0]])
    X = np.concatenate([np.broadcast_to(v, (n, 3)) for v, n in zip(levels, (40, 25, 30, 50))])
    X = X + 0.05 * rng.standard_normal(X.shape)
    assert kts.change_points(X, penalty=1.0, max_change_points=10) == [0, 40, 65, 95]
    # A penalty far above any gain keeps one segment.
    assert kts.change_points(X, penalty=1e4, max_change_points=10) == [0]


def reference_change_points(X, penalty, max_change_points):
    """KTS by dynamic programming over the full variance table (the definition)."""
    n = len(X)
    V = kts.within_segment_variance(X)
    D, back = V[0].copy(), []
    best_cost, best_m = D[n], 0
    for m in range(1, min(max_change_points, n - 1) + 1):
        total = D[:, None] + V
        arg = np.argmin(total, axis=0)
        D = total[arg, np.arange(n + 1)]
        back.append(arg)
        cost = D[n] + penalty * m * (np.log(n / m) + 1.0)
        if cost < best_cost:
            best_cost, best_m = cost, m
    starts, b = [], n
    for m in range(best_m, 0, -1):
        b = int(back[m - 1][b])
        starts.append(b)
    return [0] + starts[::-1]


@pytest.mark.parametrize("seed", range(6))
def test_kts_through_ruptures_matches_the_dynamic_programming_definition(seed):
    rng = np.random.default_rng(seed)
    k = int(rng.integers(1, 7))
    X = np.concatenate([np.broadcast_to(rng.uniform(-1, 1, 4), (int(rng.integers(3, 30)), 4))
                        for _ in range(k)])
    X = X + rng.uniform(0.02, 0.5) * rng.standard_normal(X.shape)
    for penalty in (0.1, 1.0, 3.0):
        for m_max in (3, 30):
            assert kts.change_points(X, penalty, m_max) == reference_change_points(X, penalty, m_max)


def test_kts_at_4000_frames_is_exact_and_small():
    import tracemalloc

    rng = np.random.default_rng(3)
    # 80 s of 50 Hz frames, five motions (a long grasped interval).
    X = np.concatenate([np.broadcast_to(rng.uniform(-1, 1, 6), (800, 6)) for _ in range(5)])
    X = X + 0.05 * rng.standard_normal(X.shape)
    kts.change_points(X[:50], 3.0, 30)  # import and warm-up
    tracemalloc.start()
    starts = kts.change_points(X, 3.0, 30)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert starts == list(range(0, 4000, 800))
    # The O(n^2)-memory search this guards against took 15 s and far more
    # memory; its speed is the bench's (`screwlfd bench`), not a test's.
    assert peak < 50e6


def test_awe_needs_a_waypoint_at_a_corner_only():
    p = np.concatenate([line(30, [0, 0, 0], [0.03, 0, 0]),
                        line(30, [0.03, 0, 0], [0.03, 0.02, 0])[1:]])
    q = np.tile([1.0, 0, 0, 0], (len(p), 1))
    assert awe.waypoints(q, p) == [0, 29, len(p) - 1]


def test_awe_linear_interpolation_couples_position_and_orientation():
    # Translate, then turn in place: each part alone lies on a straight path,
    # together they do not, so a waypoint is needed where the turn starts.
    # (Steps of 2 mm and 10 deg, above the 1 mm / 1 deg budget: the corner is sharp.)
    n = 10
    p = np.concatenate([line(n, [0, 0, 0], [0.02, 0, 0]), np.tile([0.02, 0, 0], (n - 1, 1))])
    angles = np.concatenate([np.zeros(n), np.linspace(0, np.pi / 2, n)[1:]])
    q = geometry.rotvec_to_quaternion(angles[:, None] * np.array([0, 0, 1.0]))
    assert awe.waypoints(q, p) == [0, n - 1, 2 * n - 2]


def test_hgs_keeps_an_arc_whole_where_awe_must_cut_it():
    R, p = arc(60)
    assert hgs.segment_frames(R, p) == [0]
    assert len(awe.waypoints(geometry.rotation_to_quaternion(R), p)) > 3


def test_hgs_splits_a_screw_followed_by_a_translation():
    R1, p1 = arc(40)
    p2 = p1[-1] + line(40, [0, 0, 0], [0, 0, 0.02])[1:]
    R = np.concatenate([R1, np.repeat(R1[-1:], 39, axis=0)])
    p = np.concatenate([p1, p2])
    starts = hgs.segment_frames(R, p)
    assert len(starts) == 2 and abs(starts[1] - 39) <= 2


def test_frames_map_back_to_a_pose_partition():
    idx = frame_indices(1005, 1000.0)
    assert idx[0] == 0 and idx[-1] == 1004 and np.all(np.diff(idx) <= 20)
    segs = frames_to_pose_segments([0, 10, 30], idx, 1005)
    assert segs == [(0, 200), (200, 600), (600, 1005)]


# ------------------------------------------------------------- whole demos


@pytest.fixture(scope="module")
def translation_then_rotation():
    motions = [Motion("translation", np.array([1.0, 0, 0]), np.zeros(3), float("inf"), 0.025, 1.5),
               Motion("screw", np.array([0, 0, 1.0]), np.zeros(3), 0.0, np.deg2rad(60), 1.5)]
    return make_demonstration(motions, seed=3, dwell_s=(0.3, 0.3))


@pytest.mark.parametrize("name", sorted(BASELINES))
def test_baseline_finds_the_boundary_of_translation_then_rotation(name, translation_then_rotation):
    demo, truth = translation_then_rotation
    seg = BASELINES[name].segment_demonstration(demo)
    onset, end = seg.contact
    # A valid partition of the contact phase.
    assert seg.segments[0][0] == onset and seg.segments[-1][1] == end
    assert all(a < b for a, b in seg.segments)
    assert all(seg.segments[i][1] == seg.segments[i + 1][0] for i in range(len(seg.segments) - 1))
    sc = score_segmentation(seg.segments, truth.boundaries, demo.t, seg.contact)
    assert len(seg.segments) == 2, seg.segments
    # Within the paper's widest tolerance: where exactly a method cuts between
    # the translation's slow end and the turn's slow start is its own principle
    # (AWE cuts where the translation left is within its error budget).
    assert sc.f1[0.8] == 1.0, (seg.segments, truth.boundaries)
    assert truth.boundaries[0] + 750 < seg.segments[1][0] < truth.boundaries[1] + 750


@pytest.mark.parametrize("name", sorted(BASELINES))
def test_baseline_segment_partitions_raw_poses(name, translation_then_rotation):
    demo, _ = translation_then_rotation
    R, p = demo.poses()
    segs = BASELINES[name].segment(R[:3000], p[:3000], rate_hz=demo.sample_rate_hz)
    assert segs[0][0] == 0 and segs[-1][1] == 3000
    assert all(segs[i][1] == segs[i + 1][0] for i in range(len(segs) - 1))


@pytest.mark.parametrize("name", sorted(BASELINES))
def test_baseline_is_registered_for_the_segment_command(name):
    from screwlfd_drake.baselines.methods import segmentation_method as method

    assert method(name) is BASELINES[name].segment_demonstration
