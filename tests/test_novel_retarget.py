"""Moving a skill onto a new target pose (learning/retarget.py) and the novel
variants' experiment wiring (trial/skill_source.py)."""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw

from screwlfd_drake import geometry
from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.learning.retarget import (moved_skill, primitive_screws_W,
                                              primitive_start_poses_W, retarget)
from screwlfd_drake.learning.skill import learn
from screwlfd_drake.paths import DATA_DIR
from screwlfd_drake.tasks import bundled_demonstration_path, demonstrated_task, make_task

X_MOVE = RigidTransform(RollPitchYaw(0.02, -0.03, 0.6), [-0.05, 0.12, 0.01])


@pytest.fixture(scope="module")
def skill():
    return learn(load_demonstration(DATA_DIR / "peg_0.npz"))


def _close(X, Y, tol=1e-9):
    return np.allclose(X.GetAsMatrix4(), Y.GetAsMatrix4(), atol=tol)


def test_contact_pose_and_dmp_goals_move_by_the_transform(skill):
    moved = moved_skill(skill, X_MOVE)
    assert _close(moved.X_WE_contact(), X_MOVE @ skill.X_WE_contact())
    for old, new in ((skill.forward_dmp, moved.forward_dmp), (skill.reverse_dmp, moved.reverse_dmp)):
        for p, q, p_new, q_new in ((old.goal_p, old.goal_quat, new.goal_p, new.goal_quat),
                                   (old.p0, old.quat0, new.p0, new.quat0)):
            X_old = geometry.to_rigid_transform(geometry.quaternion_to_rotation(q), p)
            X_new = geometry.to_rigid_transform(geometry.quaternion_to_rotation(q_new), p_new)
            assert _close(X_new, X_MOVE @ X_old)
    np.testing.assert_allclose(moved.approach_axis_E, skill.approach_axis_E)


def test_dmp_rollout_moves_by_the_transform(skill):
    """The whole moved rollout (forcing terms included) is the old one moved."""
    old, new = skill.forward_dmp, moved_skill(skill, X_MOVE).forward_dmp
    _, P, Q = old.rollout(dt=0.002)
    _, P2, Q2 = new.rollout(dt=0.002)
    R = X_MOVE.rotation().matrix()
    np.testing.assert_allclose(P2, (R @ P.T).T + X_MOVE.translation(), atol=1e-7)
    for q, q2 in zip(Q[::50], Q2[::50]):
        np.testing.assert_allclose(geometry.quaternion_to_rotation(q2),
                                   R @ geometry.quaternion_to_rotation(q), atol=1e-7)


def test_primitive_world_screws_move_by_the_transform(skill):
    moved = moved_skill(skill, X_MOVE)
    assert len(moved.primitives) == len(skill.primitives) > 0
    for a, b in zip(primitive_start_poses_W(skill), primitive_start_poses_W(moved)):
        assert _close(b, X_MOVE @ a, tol=1e-8)
    for a, b in zip(primitive_screws_W(skill), primitive_screws_W(moved)):
        expected = geometry.transform_screw(X_MOVE, a)
        assert b.kind == a.kind
        np.testing.assert_allclose(b.s, expected.s, atol=1e-9)
        if a.kind == "screw":
            np.testing.assert_allclose(b.q, expected.q, atol=1e-9)
            assert b.h == pytest.approx(a.h)
    # The recorded segment starts move too; the primitives' own numbers do not.
    for old, new in zip(skill.provenance["segments"], moved.provenance["segments"]):
        X_old = geometry.to_rigid_transform(
            geometry.quaternion_to_rotation(old["start_pose_W"]["quat_wxyz"]), old["start_pose_W"]["p"])
        X_new = geometry.to_rigid_transform(
            geometry.quaternion_to_rotation(new["start_pose_W"]["quat_wxyz"]), new["start_pose_W"]["p"])
        assert _close(X_new, X_MOVE @ X_old, tol=1e-8)
    for a, b in zip(skill.primitives, moved.primitives):
        np.testing.assert_array_equal(a.s, b.s)
        np.testing.assert_array_equal(a.q, b.q)


def test_retarget_is_new_target_times_inverse_demo_target(skill):
    X_demo = RigidTransform([0.5, 0.0, 0.1])
    X_new = RigidTransform(RollPitchYaw(0, 0, 0.3), [0.45, 0.12, 0.1])
    moved = retarget(skill, X_demo, X_new)
    # The contact pose keeps its pose relative to the target.
    assert _close(X_new.inverse() @ moved.X_WE_contact(), X_demo.inverse() @ skill.X_WE_contact())
    assert _close(retarget(skill, X_demo, X_demo).X_WE_contact(), skill.X_WE_contact())


@pytest.mark.parametrize("variant,original", [("novel_peg", "peg"), ("novel_battery", "battery"),
                                              ("novel_lock", "lock"), ("novel_screw", "screw"),
                                              ("novel_screw_pitch", "screw")])
def test_variants_learn_from_the_original_demonstration(variant, original):
    assert demonstrated_task(variant) == original
    assert bundled_demonstration_path(variant, 0) == bundled_demonstration_path(original, 0)
    assert type(make_task(variant)) is not type(make_task(original))


def test_novel_experiment_skill_is_the_original_moved_to_the_new_target():
    from screwlfd_drake.paths import EXPERIMENTS_DIR
    from screwlfd_drake.trial.scenario import load_experiment
    from screwlfd_drake.trial.skill_source import learn_experiment_skill
    e = load_experiment(EXPERIMENTS_DIR / "novel_peg_forward.yaml")
    original = load_experiment(EXPERIMENTS_DIR / "peg_forward.yaml")
    moved, base = learn_experiment_skill(e), learn_experiment_skill(original)
    X_demo = make_task("peg").default_object_pose()
    X_new = make_task("novel_peg").default_object_pose()
    assert _close(X_new.inverse() @ moved.X_WE_contact(), X_demo.inverse() @ base.X_WE_contact(),
                  tol=1e-9)
    assert moved.provenance["demonstration"].endswith("peg_0.npz")
