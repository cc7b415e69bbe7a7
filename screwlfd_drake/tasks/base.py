"""The task interface every fixture (peg, lock, and later battery, screw) follows.

A task is its fixtures, the object the hand holds, its randomization and its
success checks measured on the plant state. The station calls, in order:
`add_to_plant(plant, X_WO, props)` (before Finalize; `props` are the
station's contact properties for every collision geometry), then
`held_bodies` and `grasp_poses` (one weld constraint per pose), then
`add_systems(builder, plant)` (after Finalize), and at start
`initial_X_WE` / `set_initial_state`. Frames: O is the fixture's frame
(its entrance centre, z out of the hole), E the hand's TCP (see
station/panda.py); the held object's pose in E is fixed by the grasp.

Randomization: `randomize(rng)` returns the TRUE fixture pose, the nominal
one perturbed by an AprilTag-like error; the controller is given the
NOMINAL pose (`default_object_pose`), as it would be given the tag estimate.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix


@dataclass
class PoseError:
    """Standard deviations of the fixture pose error (AprilTag-like)."""

    translation_m: float = 0.002
    rotation_deg: float = 1.5


@dataclass(frozen=True)
class TaskWrench:
    """One phase's scalar-load weights and safety limits (the paper's task_wrench table)."""

    kF_par: float
    kT_par: float
    kF_perp: float
    kT_perp: float
    force_limit_N: float
    torque_limit_Nm: float
    tz_limit_Nm: float

    @property
    def weights(self):
        return (self.kF_par, self.kT_par, self.kF_perp, self.kT_perp)

    @property
    def limits(self):
        return {"force_limit_N": self.force_limit_N, "torque_limit_Nm": self.torque_limit_Nm,
                "tz_limit_Nm": self.tz_limit_Nm}


class Task:
    """Base class; subclasses set `name`, `wrench` and implement the hooks.

    `wrench` maps a phase to its TaskWrench; `wrench_phases` names the phase
    whose weights the translation primitives use and the one the screw
    primitives use (the lock's insertion and turn differ, other tasks have one).
    """

    name = ""
    wrench: dict = {}
    wrench_phases: tuple = ()
    # The skill regrasps when a screw primitive turns past the hand's range.
    regrasp = False
    pose_error = PoseError()
    # E above the fixture's entrance when a forward run starts, in O.
    approach_height = 0.12
    # Trials of a task whose skill starts in contact (the screw: already
    # threaded) run no free-space DMP and no alignment search.
    starts_in_contact = False

    def default_object_pose(self) -> RigidTransform:
        return RigidTransform([0.5, 0.0, 0.1])

    def randomize(self, rng, scale=1.0) -> RigidTransform:
        """The true fixture pose for one trial: nominal times a seeded error.

        The error is planar, as for a fixture standing on a table seen by a
        tag: x, y offsets and a yaw, plus a small tilt a tenth of the yaw's.
        `scale` multiplies every standard deviation (the same draws, scaled:
        a seed's error direction stays, its size grows).
        """
        e = self.pose_error
        dx, dy = scale * rng.normal(0.0, e.translation_m, 2)
        yaw = np.deg2rad(scale * rng.normal(0.0, e.rotation_deg))
        roll, pitch = np.deg2rad(scale * rng.normal(0.0, 0.1 * e.rotation_deg, 2))
        X = self.default_object_pose()
        return RigidTransform(RotationMatrix(RollPitchYaw(roll, pitch, yaw)) @ X.rotation(),
                              X.translation() + [dx, dy, 0.0])

    # -- building -----------------------------------------------------------
    def add_to_plant(self, plant, X_WO, props):
        """Adds fixtures (at X_WO) and the held object's body; returns nothing."""
        raise NotImplementedError

    def held_bodies(self, plant):
        """Bodies the hand holds (their weight is compensated while grasped)."""
        raise NotImplementedError

    def grasp_poses(self):
        """X_EH for each pre-created grasp weld (H: the held body's frame)."""
        raise NotImplementedError

    grasp_width = 0.02   # finger opening while holding, m

    def add_systems(self, builder, plant):
        """Task systems wired to the plant (e.g. the lock's latch)."""

    # -- start state --------------------------------------------------------
    def X_OE_start(self, reverse=False) -> RigidTransform:
        """Where E starts, in O: above the entrance, or at the done state."""
        raise NotImplementedError

    def initial_X_WE(self, X_WO, reverse=False) -> RigidTransform:
        return X_WO @ self.X_OE_start(reverse)

    def set_initial_state(self, plant, plant_context, reverse=False):
        """Fixture joints at the done state for a reverse run, else closed."""

    # -- success (on the plant state) -----------------------------------------
    def forward_success(self, plant, plant_context) -> bool:
        raise NotImplementedError

    def reverse_success(self, plant, plant_context) -> bool:
        """The state part of reverse success; see `within_wrench_limits`."""
        raise NotImplementedError

    def clear_of_fixture(self, plant, plant_context) -> bool:
        """Whether nothing of the fixture holds the object any more, taken when
        the reverse skill's contact primitives hand over (release): the paper
        counts an extraction only if the primitives did it, not the reverse
        DMP after them. Default: the reverse success check itself."""
        return self.reverse_success(plant, plant_context)

    @property
    def wrench_limits(self):
        """phase -> {force_limit_N, torque_limit_Nm, tz_limit_Nm}."""
        return {phase: w.limits for phase, w in self.wrench.items()}

    def within_wrench_limits(self, wrench_E, phase=None) -> bool:
        """True if a logged (N, 6) wrench [tx, ty, tz, fx, fy, fz] stays inside
        the limits of `phase` (default: the loosest of the task's phases)."""
        w = np.atleast_2d(wrench_E)
        limits = (self.wrench_limits[phase] if phase else
                  {k: max(v[k] for v in self.wrench_limits.values())
                   for k in next(iter(self.wrench_limits.values()))})
        return bool(np.all(np.linalg.norm(w[:, 3:], axis=1) <= limits["force_limit_N"])
                    and np.all(np.linalg.norm(w[:, :2], axis=1) <= limits["torque_limit_Nm"])
                    and np.all(np.abs(w[:, 2]) <= limits["tz_limit_Nm"]))


def X_E_down(yaw=0.0) -> RotationMatrix:
    """E pointing down (z to -W z), turned by yaw about the approach axis."""
    return RotationMatrix.MakeXRotation(np.pi) @ RotationMatrix.MakeZRotation(yaw)


def box_inertia(mass, size):
    from pydrake.multibody.tree import SpatialInertia, UnitInertia
    return SpatialInertia(mass, np.zeros(3), UnitInertia.SolidBox(*size))
