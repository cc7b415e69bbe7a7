"""ScrewTask: grasp candidates around the axis (and the station's 1 deg ring), start poses, randomized threads."""

import numpy as np
import pytest

from screwlfd_drake.errors import UserError
from screwlfd_drake.teacher.recorder import set_start_state
from screwlfd_drake.station.config import StationConfig, check_station_config
from screwlfd_drake.station.grasp import ring_grasp_poses
from screwlfd_drake.station.sim_station import build_sim_station
from screwlfd_drake.tasks.screw import GRASP_STEP_DEG, ScrewTask


def test_grasp_candidates_go_round_the_axis():
    poses = ScrewTask().grasp_poses()
    assert len(poses) == round(360 / GRASP_STEP_DEG)
    for k in (1, 5):
        relative = poses[0].inverse() @ poses[k]
        angle = relative.rotation().ToAngleAxis().angle()
        assert angle == pytest.approx(np.deg2rad(GRASP_STEP_DEG * k))
        np.testing.assert_allclose(relative.translation(), 0.0, atol=1e-12)


def test_randomize_draws_threads_in_the_evaluation_range():
    task = ScrewTask()
    draws = [task.randomize(np.random.default_rng(s)) and task.threads_remaining for s in range(20)]
    assert min(draws) >= 1.0 and max(draws) <= 3.0 and np.std(draws) > 0.2


@pytest.mark.parametrize("threads", [1.0, 1.37, 2.0, 2.5, 2.93])
def test_station_starts_grasping_the_head(threads):
    task = ScrewTask(threads_remaining=threads)
    station = build_sim_station(task)
    context = station.diagram.CreateDefaultContext()
    set_start_state(station, context)
    plant, pc = station.plant, station.plant_context(context)
    assert task.fixture.threads_remaining(plant, pc) == pytest.approx(threads)
    (active,) = station.grasp.active(pc)
    X_EH = plant.CalcRelativeTransform(pc, station.panda.frame_E, task.fixture.screw.body_frame())
    np.testing.assert_allclose((active.X_EH.inverse() @ X_EH).GetAsMatrix4(), np.eye(4), atol=2e-5)
    X_OE = station.X_WO.inverse() @ station.X_WE0
    yaw = np.arctan2(X_OE.rotation().matrix()[1, 0], X_OE.rotation().matrix()[0, 0])
    assert abs(yaw) <= np.deg2rad(GRASP_STEP_DEG / 2) + 1e-9
    assert not task.forward_success(plant, pc)
    task.fixture.set_threads_remaining(plant, pc, 0.0)
    assert task.forward_success(plant, pc) and not task.reverse_success(plant, pc)


def test_reverse_trial_starts_tight_in_the_hand():
    task = ScrewTask(threads_remaining=2.0)
    station = build_sim_station(task, reverse=True)
    context = station.diagram.CreateDefaultContext()
    set_start_state(station, context)
    plant, pc = station.plant, station.plant_context(context)
    assert task.fixture.threads_remaining(plant, pc) == pytest.approx(0.0)
    assert len(station.grasp.active(pc)) == 1
    assert task.forward_success(plant, pc) and not task.reverse_success(plant, pc)


def test_a_ring_of_grasp_poses_fills_in_to_the_step_and_keeps_its_own():
    poses = ScrewTask().grasp_poses()
    ring = ring_grasp_poses(poses, 1.0)
    assert len(ring) == 360
    for k, X in enumerate(poses):
        np.testing.assert_allclose(ring[15 * k].GetAsMatrix4(), X.GetAsMatrix4(), atol=1e-12)
    step = (ring[0].inverse() @ ring[1]).rotation().ToAngleAxis().angle()
    assert step == pytest.approx(np.deg2rad(1.0))
    assert ring_grasp_poses(poses, 0.0) == poses
    assert ring_grasp_poses(poses[:1], 1.0) == poses[:1]
    assert len(ring_grasp_poses(poses[:5], 1.0)) == 5     # not a ring: as it is
    with pytest.raises(UserError, match="grasp_step_deg: .* cannot be filled in every 7 deg"):
        ring_grasp_poses(poses, 7.0)


def test_with_one_degree_welds_a_close_finds_one_within_half_a_degree():
    # The regrasp that failed (decisions S8) closed 3.84 deg off the 15 deg ring.
    for step, worst in ((0.0, 3.84), (1.0, 0.5)):
        task = ScrewTask(threads_remaining=2.0)
        station = build_sim_station(task, config=StationConfig(grasp_step_deg=step))
        assert len(station.grasp.candidates) == (24 if step == 0 else 360)
        context = station.diagram.CreateDefaultContext()
        set_start_state(station, context)
        plant, pc = station.plant, station.plant_context(context)
        task.fixture.set_threads_remaining(plant, pc, 2.0 - 3.84 / 360)   # turned 3.84 deg in
        nearest = station.grasp.nearest(pc)
        X_EH = plant.CalcRelativeTransform(pc, station.panda.frame_E, task.fixture.screw.body_frame())
        off = np.rad2deg((nearest.X_EH.inverse() @ X_EH).rotation().ToAngleAxis().angle())
        assert off == pytest.approx(worst, abs=0.02) if step == 0 else off <= worst + 1e-6


def test_a_bad_grasp_step_is_named():
    with pytest.raises(UserError, match="station.grasp_step_deg: must be 0"):
        check_station_config(StationConfig(grasp_step_deg=0.05))
