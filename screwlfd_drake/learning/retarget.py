"""Moving a learned Skill onto another target pose (novel objects).

A skill learned where the demonstration's target stood (X_W_demo) is run on
a target at X_W_new by moving every world-frame part of it by

    X = X_W_new * X_W_demo^-1        (a pose in W, applied on the left)

- DMPs: start and goal poses X p, R q; start velocities and the forcing
  weights of both position and orientation rotated by R_X (the orientation
  error log(g q^-1) and the forcing live in W, and rotate as vectors);
- the contact-onset pose X_WE_contact -> X * X_WE_contact (this moves the
  spiral search's entrance point and insertion direction);
- primitives: each is expressed in its own start frame and anchored, at run
  time, where the command is when it starts, so its numbers stay; its world
  screw (`primitive_screws_W`) moves with the contact pose. The recorded
  segment start poses in the provenance move too.

approach_axis_E is in the tool's frame and stays.
"""

import copy
import dataclasses

import numpy as np
from pydrake.math import RigidTransform

from screwlfd_drake import geometry


def move_dmp(dmp, X: RigidTransform):
    """The CartesianDmp moved by X (see the module docstring)."""
    if dmp is None:
        return None
    R = X.rotation().matrix()

    def pose(p, quat):
        # q_X * q keeps each quaternion's sign, so start and goal stay on the
        # demonstrated hemispheres relative to each other.
        return X @ np.asarray(p, float), _rotate_quaternion(X, quat)

    p0, quat0 = pose(dmp.p0, dmp.quat0)
    goal_p, goal_quat = pose(dmp.goal_p, dmp.goal_quat)
    return dataclasses.replace(dmp, p0=p0, quat0=quat0, goal_p=goal_p, goal_quat=goal_quat,
                               v0=R @ dmp.v0, w0=R @ dmp.w0,
                               weights_p=np.asarray(dmp.weights_p) @ R.T,
                               weights_o=np.asarray(dmp.weights_o) @ R.T)


def _rotate_quaternion(X, quat):
    q_X = geometry.rotation_to_quaternion(X.rotation().matrix())
    return geometry.quaternion_multiply(q_X, np.asarray(quat, float))


def _move_pose_record(record, X):
    X_new = X @ geometry.to_rigid_transform(
        geometry.quaternion_to_rotation(record["quat_wxyz"]), record["p"])
    return {"p": X_new.translation(),
            "quat_wxyz": geometry.rotation_to_quaternion(X_new.rotation().matrix())}


def moved_skill(skill, X: RigidTransform, note=None):
    """A copy of `skill` with its world-frame parts moved by X (left-multiplied)."""
    X_contact = X @ skill.X_WE_contact()
    provenance = copy.deepcopy(skill.provenance)
    for segment in provenance.get("segments", []):
        if "start_pose_W" in segment:
            segment["start_pose_W"] = _move_pose_record(segment["start_pose_W"], X)
    provenance["moved_by"] = {"p": X.translation().copy(),
                              "quat_wxyz": geometry.rotation_to_quaternion(X.rotation().matrix()),
                              **({"note": note} if note else {})}
    return dataclasses.replace(
        skill, forward_dmp=move_dmp(skill.forward_dmp, X), reverse_dmp=move_dmp(skill.reverse_dmp, X),
        contact_p=X_contact.translation().copy(),
        contact_quat=_rotate_quaternion(X, skill.contact_quat),
        approach_axis_E=np.asarray(skill.approach_axis_E, float).copy(),
        primitives=list(skill.primitives), provenance=provenance)


def retarget(skill, X_W_target_demo: RigidTransform, X_W_target_new: RigidTransform, note=None):
    """The skill moved from the demonstrated target pose to a new one."""
    return moved_skill(skill, X_W_target_new @ X_W_target_demo.inverse(), note)


def primitive_start_poses_W(skill):
    """X_W of each forward primitive's start as executed nominally: the first
    at the contact pose, each next one where the previous ended (theta_end)."""
    X = skill.X_WE_contact()
    poses = []
    for prim in skill.primitives:
        poses.append(X)
        R, p = prim.displacement()
        X = X @ geometry.to_rigid_transform(R, p)
    return poses


def primitive_screws_W(skill):
    """Each forward primitive's screw in W (geometry.Screw), from its start pose."""
    return [geometry.transform_screw(X, prim.screw())
            for X, prim in zip(primitive_start_poses_W(skill), skill.primitives)]
