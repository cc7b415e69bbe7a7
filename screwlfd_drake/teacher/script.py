"""What the teacher does, phase by phase, for each task (seeded variations).

Poses are X_OE in the fixture frame O (entrance centre, z out of the hole).
A phase moves from its anchor (the desired pose when it began) towards
`target(anchor)`; a guarded phase moves at constant speed and ends early
once the teacher feels contact; a press phase keeps an axial force instead
of a fixed depth, as a person leaning on the tool does.

What a person varies, each script draws per seed: the speed (every phase's
duration and speed-profile skew, the touch at 8-12 mm/s), the dwell before
the touch (0.2-0.5 s), the approach offset (a miss of 1.5 mm s.d. per axis,
corrected, and where on the entrance the touch lands) and the press forces
(each pressing phase's axial force, at most 7 N). A pose target the part
blocks costs at most the CompliantHand's push limit (15 N), not its depth.
"""

from dataclasses import dataclass
from typing import Callable, Optional

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from screwlfd_drake.tasks.battery_fixture import GEOMETRY
from screwlfd_drake.tasks.stand_scenarios import X_FB_pivot
from screwlfd_drake.tasks.battery import START_TILT_DEG, X_BE
from screwlfd_drake.tasks.base import X_E_down
from screwlfd_drake.tasks.peg import DEPTH, TIP_IN_P
from screwlfd_drake.tasks.lock import BLADE, CLEARANCE, FULL_DEPTH, OPEN_ANGLE, TIP_IN_K

CONTACT_N = 2.5   # paper_parameters.yaml contact_detection.force_threshold_N


@dataclass
class Phase:
    name: str
    duration: float
    target: Optional[Callable] = None    # anchor X_OE -> end X_OE; None holds
    skew: float = 1.0
    press_N: float = 0.0                 # > 0: keep this axial force
    until_contact_N: float = 0.0         # > 0: guarded move, ends on |F| >= this
    segment_start: bool = False          # ground truth: a contact segment starts here
    # (a guarded phase's end is the ground-truth contact onset and the first
    # segment's start)


def X_OE_tip(tip_in_E, x=0.0, y=0.0, height=0.0, yaw=0.0):
    """E such that the held object's tip is at (x, y, height) in O, pointing down O's z."""
    return RigidTransform(X_E_down(yaw), [x, y, height + tip_in_E])


def turned(angle):
    return lambda A: RigidTransform(RotationMatrix.MakeZRotation(angle) @ A.rotation(),
                                    RotationMatrix.MakeZRotation(angle) @ A.translation())


def _approach(rng, tip, x, y, height):
    """Reach to above the entrance with a miss, correct it, pause."""
    miss = rng.normal(0.0, 0.0015, 2)
    return [
        Phase("approach", rng.uniform(1.8, 2.6),
              lambda A: X_OE_tip(tip, x + miss[0], y + miss[1], height), skew=rng.uniform(0.6, 0.9)),
        Phase("correct", rng.uniform(0.3, 0.5), lambda A: X_OE_tip(tip, x, y, height),
              skew=rng.uniform(0.8, 1.2)),
        Phase("dwell", rng.uniform(0.2, 0.5)),
    ]


def _touch(height, speed):
    """A guarded move down from `height` above the entrance at `speed`, ending on contact."""
    return Phase("touch", (height + 0.005) / speed,
                 lambda A: RigidTransform(A.rotation(), A.translation() - [0, 0, height + 0.005]),
                 until_contact_N=CONTACT_N)


def peg_script(task, rng):
    tip = TIP_IN_P
    # A person lines the peg up over the hole by eye and ends 1.3-1.7 mm off
    # along one side (the other within the 0.5 mm clearance): the peg's
    # rounded edge lands on the rim's corner with a mostly axial reaction,
    # so the slow touch reads a clear press before the corner guides it.
    # Beyond about 1.57 mm the corner's normal lies inside the friction cone
    # (mu 0.3): the peg sticks on the rim until the push, held at the hand's
    # push limit, tips it in.
    off = rng.choice([-1.0, 1.0]) * rng.uniform(0.0013, 0.0017)
    side = rng.uniform(-0.0003, 0.0003)
    along_x = rng.integers(2) == 0
    x, y = (off, side) if along_x else (side, off)
    # Pushing it home, the person leans it on the wall it entered by, as one
    # keeps a loose peg from rattling: the wall contact stays above 2.5 N.
    lean = np.sign(off) * 0.0006
    lx, ly = (lean, 0.0) if along_x else (0.0, lean)
    height = rng.uniform(0.006, 0.010)
    speed = rng.uniform(0.008, 0.012)
    return (_approach(rng, tip, x, y, height)
            + [Phase("touch", (height + 0.005) / speed,
                     lambda A: RigidTransform(A.rotation(), A.translation() - [0, 0, height + 0.005]),
                     until_contact_N=CONTACT_N),
               # A reaction time pressing on the rim: the move is blocked.
               Phase("feel", rng.uniform(0.25, 0.4), press_N=rng.uniform(3.0, 4.0)),
               # Straight in: the corner and the hand's give guide the peg.
               Phase("insert", rng.uniform(2.0, 2.8), lambda A: X_OE_tip(tip, lx, ly, -DEPTH + 0.0005),
                     skew=rng.uniform(0.7, 1.3)),
               Phase("press", rng.uniform(0.6, 0.9), press_N=rng.uniform(5.0, 7.0)),
               Phase("relax", rng.uniform(0.3, 0.5),
                     lambda A: RigidTransform(A.rotation(), A.translation() + [0, 0, 0.0008]))])


def lock_script(task, rng):
    tip = TIP_IN_K
    # A person lines the key up by eye and ends about a millimetre off,
    # across the blade or along it: the blade's rounded tip edge (radius
    # half its thickness) lands on the keyway's corner, its centre 0-0.2 mm
    # inside it, so the touch reads a mostly axial press. Feeling the key
    # blocked, the person shifts it onto the keyway's axis, still pressing,
    # and it drops in; then pushes it straight home. (A miss far onto the
    # plug's face needs a long slide, which tilts the learned insertion axis.)
    corner = (BLADE[0] + CLEARANCE) / 2      # the edge's centre right above the corner
    off = rng.choice([-1.0, 1.0]) * (corner - rng.uniform(0.0, 0.0002))
    side = rng.uniform(-0.5, 0.5) * CLEARANCE / 2
    x, y = (off, side) if rng.integers(2) == 0 else (side, off)
    height, speed, press = rng.uniform(0.006, 0.010), rng.uniform(0.008, 0.012), rng.uniform(3.0, 4.0)
    return (_approach(rng, tip, x, y, height)
            + [_touch(height, speed),
               Phase("feel", rng.uniform(0.25, 0.4), press_N=press),
               Phase("centre", rng.uniform(0.25, 0.4),
                     lambda A: RigidTransform(A.rotation(), [0, 0, A.translation()[2]]),
                     skew=rng.uniform(0.8, 1.2), press_N=press),
               Phase("insert", rng.uniform(1.4, 1.9), lambda A: X_OE_tip(tip, 0, 0, -FULL_DEPTH + 0.0005),
                     skew=rng.uniform(0.7, 1.3)),
               Phase("seat", rng.uniform(0.4, 0.6), press_N=press),
               # A lock is turned slowly, leaning on the key so it stays home.
               Phase("turn", rng.uniform(3.5, 4.5), turned(OPEN_ANGLE + np.deg2rad(rng.uniform(3, 5))),
                     skew=rng.uniform(0.8, 1.25), press_N=press, segment_start=True),
               Phase("hold", rng.uniform(0.3, 0.5), press_N=press)])


# -- battery insertion --------------------------------------------------------
# Where the top end edge is pushed, past the plate's rest: the plate meets
# the end face lower down (fixtures/battery.py), so it is pushed back less
# while the cell is tilted; the cell seated 3 mm, so the seat is ~8 mm.
COMPRESSION_M = 0.011
BEYOND_M = 0.002            # commanded past the target: the teacher's hand yields


def X_OE_cell(corner_x, corner_z, tilt, corner_y=0.0):
    """E holding the cell with its negative bottom edge at (corner_x, corner_y, corner_z)."""
    X = X_FB_pivot(corner_x, corner_z, tilt)
    X.set_translation(X.translation() + [0.0, corner_y, 0.0])
    return X @ X_BE()


def _corner_z(A, tilt):
    """Height of the negative bottom edge when E is at A with the given tilt."""
    return (A @ X_BE().inverse() @ np.array([GEOMETRY.cell_size[0] / 2, 0.0,
                                             -GEOMETRY.cell_size[2] / 2]))[2]


def battery_script(task, rng):
    g = GEOMETRY
    h = g.cell_size[2]
    a0 = np.deg2rad(START_TILT_DEG + rng.uniform(-2.0, 2.0))
    entry_x = rng.uniform(0.006, 0.012)
    # The negative edge stays above the 10 mm rim until the miss is corrected.
    height = rng.uniform(0.013, 0.018)
    miss = rng.normal(0.0, 0.0015, 2)
    plate = g.plate_rest_x + COMPRESSION_M + BEYOND_M
    mid = a0 / 2 + np.deg2rad(rng.uniform(-2.0, 2.0))
    speed = rng.uniform(0.008, 0.012)

    def at(x, tilt):
        return lambda A: X_OE_cell(x, _corner_z(A, tilt), tilt)

    def on_plate(tilt):
        return lambda A: X_OE_cell(plate - h * np.sin(tilt), _corner_z(A, tilt), tilt)

    return [
        Phase("approach", rng.uniform(1.8, 2.6),
              lambda A: X_OE_cell(entry_x + miss[0], height, a0, miss[1]),
              skew=rng.uniform(0.6, 0.9)),
        Phase("correct", rng.uniform(0.3, 0.5), lambda A: X_OE_cell(entry_x, height, a0),
              skew=rng.uniform(0.8, 1.2)),
        Phase("dwell", rng.uniform(0.2, 0.5)),
        Phase("touch", (height + 0.005) / speed, lambda A: X_OE_cell(entry_x, -0.005, a0),
              until_contact_N=CONTACT_N),
        Phase("slide", rng.uniform(1.4, 2.0), lambda A: X_OE_cell(
            plate - h * np.sin(a0), _corner_z(A, a0), a0), skew=rng.uniform(0.8, 1.3),
            press_N=rng.uniform(1.5, 2.5)),
        Phase("tilt", rng.uniform(0.8, 1.2), on_plate(mid), skew=rng.uniform(0.8, 1.2),
              segment_start=True),
        Phase("tilt_down", rng.uniform(0.8, 1.2), on_plate(0.0), skew=rng.uniform(0.8, 1.2)),
        Phase("seat", rng.uniform(1.0, 1.5), at(g.positive_wall_x + g.cell_size[0] - BEYOND_M, 0.0),
              skew=rng.uniform(0.8, 1.3), segment_start=True),
        Phase("press", rng.uniform(0.5, 0.8), press_N=rng.uniform(3.0, 4.0)),
    ]

