"""The teacher's screw-driving demonstration: grasp, turn, release, turn back, regrasp.

The screw starts with `threads` remaining (2 for the demonstration). The
hand holds the head, presses lightly along the axis (as a person does, and
so that the wrist sensor sees the contact), turns about 90 degrees while
following the thread's helix, releases, lifts a few millimetres, turns back
about 90 degrees, comes down and regrasps; repeated until the head seats,
where a last small turn snugs it against the stop. Durations and angles
vary per cycle (seeded) and the hand trembles.

The thread holds the screw's axis, and the station's arm is stiff at E and
couples rotations: a turn's joint dampers (the arm lags about 1 degree
behind the command) and the snug's 0.1 degree into the stop each bend the
held screw with 2-3 N m, up to the task's 3 N m limit. A person's wrist
gives way to that: the PoseScriptHand does beyond 1.5 N m.

Ground truth, from the teacher's own phase switches: contact_onset is the
first sample of the press at which the wrist reads the contact threshold
(2.5 N), as the person feels it; boundaries are the first samples of each
grasped rotation segment (the paper evaluates the screw task per grasped
rotation segment).
"""

from dataclasses import dataclass

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from screwlfd_drake.teacher.pose_script_hand import PoseScriptHand
from screwlfd_drake.teacher.recorder import record, write_bundled
from screwlfd_drake.teacher.report import finish
from screwlfd_drake.tasks.screw import DEMO_THREADS, ScrewTask, X_SE
from screwlfd_drake.teacher.motion import Tremor, min_jerk
from screwlfd_drake.teacher.script import CONTACT_N

PRESS_M = 0.00014           # commanded below the head: about 3.5 N along the axis
# The station's arm tracks poses stiffly, where a person's arm would yield:
# while the screw is held only a fraction of the tremor reaches the hand.
HELD_TREMOR = 0.15
LIFT_M = 0.008
TURN_DEG = 90.0
SNUG_DEG = 0.1


@dataclass
class Phase:
    kind: str               # hold | press | turn | release | lift | back | lower | settle | grasp
    t0: float
    t1: float
    turn0: float = 0.0      # screw turned (rad, tightening positive) at start and end
    turn1: float = 0.0
    grasp0: float = 0.0     # E's angle about the axis relative to the screw (rad)
    grasp1: float = 0.0
    z0: float = 0.0         # E's offset along O's z (m)
    z1: float = 0.0
    closed: bool = True

    @property
    def name(self):
        return self.kind


def plan(rng, threads=DEMO_THREADS):
    """The teacher's phases: a list of Phase covering [0, duration]."""
    phases = []
    t, turned, grasp = 0.0, 0.0, 0.0
    total = 2 * np.pi * threads + np.deg2rad(SNUG_DEG)

    def add(kind, duration, **kw):
        nonlocal t
        p = Phase(kind, t, t + duration, turned, turned, grasp, grasp, **kw)
        phases.append(p)
        t += duration
        return p

    add("hold", rng.uniform(0.3, 0.5))
    add("press", rng.uniform(0.25, 0.35), z0=0.0, z1=-PRESS_M)
    while True:
        step = min(np.deg2rad(TURN_DEG + rng.uniform(-2.0, 2.0)), total - turned)
        last = total - turned - step < np.deg2rad(5.0)
        if last:
            step = total - turned
        # About 45 deg/s: faster, the arm's lag in turning about the axis
        # bends the screw in its (rigid) thread with several N m.
        p = add("turn", rng.uniform(1.8, 2.4) * step / np.deg2rad(TURN_DEG) + 0.1,
                z0=-PRESS_M, z1=-PRESS_M)
        turned += step
        p.turn1 = turned
        add("hold", rng.uniform(0.1, 0.2), z0=-PRESS_M, z1=-PRESS_M)
        add("release", rng.uniform(0.2, 0.3), z0=-PRESS_M, z1=0.0, closed=False)
        if last:
            add("lift", rng.uniform(0.5, 0.7), z0=0.0, z1=5 * LIFT_M, closed=False)
            add("hold", 0.3, z0=5 * LIFT_M, z1=5 * LIFT_M, closed=False)
            return phases
        add("lift", rng.uniform(0.25, 0.35), z0=0.0, z1=LIFT_M, closed=False)
        # Back by exactly the grasp grid's 90 degrees: the station's grasp
        # welds sit every 15 degrees and snap any remainder out in one step.
        back = np.deg2rad(TURN_DEG)
        p = add("back", rng.uniform(0.7, 0.9), z0=LIFT_M, z1=LIFT_M, closed=False)
        grasp += back
        p.grasp1 = grasp
        add("lower", rng.uniform(0.25, 0.35), z0=LIFT_M, z1=0.0, closed=False)
        # The hand settles, steady, on the head before the fingers close.
        add("settle", rng.uniform(0.45, 0.55), closed=False)
        add("grasp", rng.uniform(0.25, 0.35), z0=0.0, z1=-PRESS_M)


class ScrewScript:
    """t -> (X_WE, closed) from the phases, on the thread's helix.

    Ground truth (recorder.ground_truth): the contact is felt in the first
    press; each grasped turn starts a segment.
    """

    contact_threshold_N = CONTACT_N
    onset_starts_segment = False

    def __init__(self, phases, task, X_WO, rng, threads):
        self.phases = phases
        self._task, self._X_WO, self._threads = task, X_WO, threads
        self._tremor = Tremor(rng, amplitude_m=3e-5, amplitude_rad=np.deg2rad(0.03))
        self._starts = np.array([p.t0 for p in phases])
        self._grasp0 = task.start_grasp_angle(threads)
        self.duration = phases[-1].t1
        self.contact_phase = next(i for i, p in enumerate(phases) if p.kind == "press")
        self.segment_phases = [i for i, p in enumerate(phases) if p.kind == "turn"]

    def __call__(self, t):
        p = self.phases[max(0, int(np.searchsorted(self._starts, t, side="right")) - 1)]
        s = min_jerk((t - p.t0) / (p.t1 - p.t0))
        turned = p.turn0 + s * (p.turn1 - p.turn0)
        grasp = self._grasp0 + p.grasp0 + s * (p.grasp1 - p.grasp0)
        z = p.z0 + s * (p.z1 - p.z0)
        X_OS = self._task.X_OS(self._threads - turned / (2 * np.pi))
        X_OE = RigidTransform([0, 0, z]) @ X_OS @ X_SE(grasp)
        e = self._tremor(t) * _tremor_scale(p.kind, (t - p.t0) / (p.t1 - p.t0))
        X_OE = X_OE @ RigidTransform(RotationMatrix(_rotvec(e[:3])), e[3:])
        return self._X_WO @ X_OE, p.closed


def _tremor_scale(kind, s):
    """A hand steadies to grasp: the tremor fades while lowering onto the head,
    is off while settling and closing, and returns (at HELD_TREMOR) as the
    turn gets going.

    The grasp is a weld that keeps the pose it was made for, so a tremor
    offset at the moment of closing would be snapped out in one step.
    """
    if kind == "lower":
        return 1.0 - min_jerk(s)
    if kind in ("settle", "grasp"):
        return 0.0
    if kind == "turn":
        return HELD_TREMOR * min_jerk(min(1.0, 4.0 * s))
    if kind in ("hold", "press"):
        return HELD_TREMOR
    return 1.0


def _rotvec(w):
    from pydrake.common.eigen_geometry import AngleAxis
    angle = np.linalg.norm(w)
    return AngleAxis(angle, w / angle if angle > 0 else np.array([0.0, 0.0, 1.0]))


def demonstrate_screw(seed=0, threads=DEMO_THREADS, html=None, config=None, validate=True):
    """One seeded screw-driving demonstration: (Demonstration, DemoReport).

    The block is at its nominal pose, as for the station's other teachers;
    the seed varies the person (angles, timing, tremor).

    The teacher turns the rigid thread (no play): the scripted hand is stiff
    (but for its give in tilt), and in series with the thread's play the grasp gave along the axis under
    the press (the hand sank 1.6 mm at 3.6 N) and the stitched pitch came
    out 1.466 mm/rev, 17% over the thread's (measured; cause not pinned
    down). The bundled demonstrations were recorded on the rigid thread too.
    """
    rng = np.random.default_rng(seed)
    task = ScrewTask(threads_remaining=threads, thread_play=False)
    X_WO = task.default_object_pose()
    script = ScrewScript(plan(rng, threads), task, X_WO, rng, threads)
    recording = record(task, lambda station: PoseScriptHand(script), X_WO=X_WO, config=config,
                       html=html)
    return finish(task, recording, seed, validate)


if __name__ == "__main__":
    write_bundled("screw", demonstrate_screw)
