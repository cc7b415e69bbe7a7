"""The screw demonstration: regrasps, tightens, and stitches into the thread's pitch."""

import numpy as np
import pytest

from screwlfd_drake import geometry
from screwlfd_drake.demonstrations.editing import stitch_regrasps
from screwlfd_drake.teacher.screw import SNUG_DEG, TURN_DEG, demonstrate_screw, plan


def _stitched_turns_and_pitch(demo):
    stitched = stitch_regrasps(demo).demo
    R, p = stitched.poses()
    twists = geometry.relative_twists(R, p)
    w, v = twists[:, :3].sum(axis=0), twists[:, 3:].sum(axis=0)
    turns = np.linalg.norm(w) / (2 * np.pi)
    return turns, abs(np.dot(v, w / np.linalg.norm(w))) / turns


def test_plan_turns_the_threads_in_grasps_under_a_quarter_turn_and_back():
    phases = plan(np.random.default_rng(3), threads=2.0)
    turns = [p for p in phases if p.kind == "turn"]
    backs = [p for p in phases if p.kind == "back"]
    assert len(turns) == len(backs) + 1
    steps = np.rad2deg([p.turn1 - p.turn0 for p in turns])
    assert np.all(steps <= TURN_DEG + 2.0 + 5.0) and np.all(steps > 0)
    assert np.sum(steps) == pytest.approx(720.0 + SNUG_DEG)
    np.testing.assert_allclose([np.rad2deg(p.grasp1 - p.grasp0) for p in backs], TURN_DEG)
    # The hand is open exactly while it lifts, turns back and comes down.
    for p in phases:
        assert p.closed == (p.kind not in ("release", "lift", "back", "lower", "settle")) or \
            (p.kind == "hold" and not p.closed and p is phases[-1])
    assert [p.t0 for p in phases[1:]] == [p.t1 for p in phases[:-1]]


def test_one_grasp_to_the_stop(tmp_path, meshcat_allowed):
    html = tmp_path / "screw.html"
    demo, rec = demonstrate_screw(seed=1, threads=0.2, html=html)
    assert html.stat().st_size > 10000 and "meshcat" in html.read_text()[:20000].lower()
    assert rec.station.task.forward_success(rec.station.plant, rec.plant_context)
    assert len(demo.grasp_intervals()) == 1 and len(demo.boundaries) == 1
    assert demo.force_norm().max() < 25.0
    # The snug into the stop bends the screw its thread holds: 2.43 N m with
    # a hand stiff in tilt, 1.64 giving way beyond 1.5 (the limit is 3).
    assert np.linalg.norm(demo.torque_E[:, :2], axis=1).max() < 2.0
    assert demo.gripper_closed[0] == 1 and demo.gripper_closed[-1] == 0


@pytest.mark.slow
def test_screw_demonstration_tightens_and_stitches_to_the_pitch():
    demo, rec = demonstrate_screw(seed=0)
    task = rec.station.task
    assert task.forward_success(rec.station.plant, rec.plant_context)
    intervals = demo.grasp_intervals()
    assert len(intervals) >= 8                       # 2 turns at about 90 degrees a grasp
    assert len(demo.boundaries) == len(intervals)
    turns, pitch = _stitched_turns_and_pitch(demo)
    assert turns == pytest.approx(2.0, abs=0.05)
    assert pitch == pytest.approx(task.fixture.pitch, rel=0.05)
    assert task.within_wrench_limits(np.hstack([demo.torque_E, demo.force_E]))


@pytest.mark.parametrize("seed", range(5))
def test_bundled_screw_demonstrations_stitch_to_the_pitch(seed):
    from screwlfd_drake.demonstrations.demonstration import load_demonstration
    from screwlfd_drake.paths import DATA_DIR
    demo = load_demonstration(DATA_DIR / f"screw_{seed}.npz")
    intervals = demo.grasp_intervals()
    assert len(intervals) == len(demo.boundaries) >= 8
    assert all(a <= b < e for (a, e), b in zip(intervals, demo.boundaries))
    turns, pitch = _stitched_turns_and_pitch(demo)
    assert turns == pytest.approx(2.0, abs=0.05)
    assert pitch == pytest.approx(0.00125, rel=0.05)
    assert demo.force_norm().max() < 25.0
