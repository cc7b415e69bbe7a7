"""Screw driving on the station: the fixture of fixtures/screw.py as a Task.

O is the block's frame H (top face, on the hole axis, z up, out of the
hole). The screw is pre-inserted: a trial starts in contact, the hand
grasping the knurled head with E on the head's axis 7 mm above its
underside, E's z pointing down the axis. Because the wrist cannot turn a
full revolution the hand regrasps: `grasp_poses` are one weld per
`GRASP_STEP_DEG` around the axis (the station activates the one nearest to
where the hand is). `threads_remaining` (1 to 3 in evaluation, 2 in the
demonstration) is part of the randomization.

Success as fixtures/screw.py defines it: forward, the joint at the
tightening stop; reverse, backed out to the final thread.
"""

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from screwlfd_drake.tasks.screw_fixture import (ENGAGED_TURNS, HEAD_RADIUS, PITCH_M, SCREW_SDF,
                                                ThreadCompliance, add_screw_fixture)
from screwlfd_drake.tasks.base import Task, TaskWrench, X_E_down

E_ABOVE_S = 0.007            # E on the axis, fingertips 2 mm above the underside
GRASP_STEP_DEG = 15.0
DEMO_THREADS = 2.0           # paper_parameters.yaml tasks.screw.threads_remaining_demo
EVAL_THREADS = (1.0, 3.0)    # tasks.screw.threads_remaining_eval


def X_SE(grasp_angle=0.0):
    """E grasping the head, turned by grasp_angle about the screw's axis."""
    return RigidTransform(RotationMatrix.MakeZRotation(grasp_angle) @ X_E_down(), [0, 0, E_ABOVE_S])


class ScrewTask(Task):
    name = "screw"
    wrench = {"screw": TaskWrench(1.0, 30.0, 0.1, 0.1, 25.0, 3.0, 10.0)}
    wrench_phases = ("screw", "screw")
    regrasp = True
    grasp_width = 2 * HEAD_RADIUS
    # Trials start grasped on the pre-inserted screw, in the contact phase.
    starts_in_contact = True
    # The screw and block model and its thread's length, for a variant (tasks/novel.py).
    model_file = SCREW_SDF
    engaged_turns = ENGAGED_TURNS

    def __init__(self, threads_remaining=DEMO_THREADS, reverse_threads_remaining=0.0,
                 thread_play=True):
        """thread_play False: the rigid thread (loose end a hard stop), on which
        the teacher demonstrates (see teacher_screw.demonstrate_screw)."""
        self.threads_remaining = float(threads_remaining)
        self.reverse_threads_remaining = float(reverse_threads_remaining)
        self.thread_play = bool(thread_play)

    def randomize(self, rng, scale=1.0):
        """The true block pose (its error times `scale`), and threads remaining
        drawn from the evaluation range (not scaled: the block's pose is the
        fixture error; the threads left are the task's variation)."""
        self.threads_remaining = float(rng.uniform(*EVAL_THREADS))
        return super().randomize(rng, scale)

    def add_to_plant(self, plant, X_WO, props=None):
        self.fixture = add_screw_fixture(plant, X_WO, self.threads_remaining, self.engaged_turns,
                                         compliance=ThreadCompliance() if self.thread_play else None,
                                         sdf=self.model_file)

    def add_systems(self, builder, plant):
        """The thread's play springs (fixtures/screw.ThreadCompliance), let go past the last thread."""
        if self.thread_play:
            self.fixture.add_engagement(builder, plant)

    def held_bodies(self, plant):
        return [plant.GetBodyByName("screw")]

    def grasp_poses(self):
        steps = int(round(360.0 / GRASP_STEP_DEG))
        return [X_SE(np.deg2rad(GRASP_STEP_DEG) * k).inverse() for k in range(steps)]

    def start_threads(self, reverse=False):
        return self.reverse_threads_remaining if reverse else self.threads_remaining

    def X_OS(self, threads):
        """The screw frame S at `threads` remaining: turned 2 pi per thread, raised a pitch."""
        pitch = self.fixture.pitch if hasattr(self, "fixture") else PITCH_M
        return RigidTransform(RotationMatrix.MakeZRotation(2 * np.pi * threads),
                              [0, 0, pitch * threads])

    def start_grasp_angle(self, threads):
        """The grasp (on the 15 degree grid) that leaves E's yaw in O within
        7.5 degrees of zero whatever the screw's angle, so that every trial's
        wrist starts mid-range with a quarter turn to go either way."""
        step = np.deg2rad(GRASP_STEP_DEG)
        return -step * np.round((2 * np.pi * threads) / step)

    def X_OE_start(self, reverse=False):
        threads = self.start_threads(reverse)
        return self.X_OS(threads) @ X_SE(self.start_grasp_angle(threads))

    def set_initial_state(self, plant, plant_context, reverse=False):
        self.fixture.set_threads_remaining(plant, plant_context, self.start_threads(reverse))

    def forward_success(self, plant, plant_context):
        return bool(self.fixture.tightened(plant, plant_context))

    def reverse_success(self, plant, plant_context):
        return bool(self.fixture.backed_out(plant, plant_context))
