"""Novel objects: each task's class with another object's numbers, at another place.

The skill is learned from the ORIGINAL task's demonstration and given only
this fixture's nominal pose (`default_object_pose`, as read from a tag);
trial/skill_source.py moves it there (learning/retarget.py). O is defined
as for the original task (peg and lock: the entrance centre; battery: the
bed's F on the cavity floor at the seated cell's centre; screw: the hole's
axis on the block's top face), so the move is X_W_O_new * X_W_O_demo^-1.

- NovelPegTask: a 16 x 24 mm rectangular peg (the demonstrated 20 x 20 mm
  square), 70 mm long, in a 30 mm deep hole (success past 28 mm, the same
  2 mm short of the floor), 1 mm clearance, at (0.45, 0.12) and turned 20 deg.
- NovelBatteryTask: a 14500 cell (50 x 14 x 14 mm) in its own bed
  (models/battery/battery_bed_14500.sdf), E 2 mm below the cell's top as for
  the 18650, at (0.55, -0.10).
- NovelLockTask: a 32 mm blade in a 32.5 mm keyway (the demonstrated 25 mm),
  the plug stopping at 120 deg (90), at (0.45, -0.12).
- NovelScrewTask: an M10 x 1.25 screw, 5 engaged turns (the demonstrated
  M8 x 1.25, 4 turns), at (0.55, 0.10); NovelScrewPitchTask: M6 x 1.0,
  4 turns, the pitch 20 % finer than demonstrated, at the same place.
"""

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from screwlfd_drake.paths import MODELS_DIR
from screwlfd_drake.tasks.battery import BatteryTask
from screwlfd_drake.tasks.battery_fixture import BatteryGeometry
from screwlfd_drake.tasks.lock import LockTask
from screwlfd_drake.tasks.peg import PegTask
from screwlfd_drake.tasks.screw import ScrewTask

TABLE_HEIGHT = 0.1          # the fixtures' base height of the original tasks


def _on_table(x, y, yaw_deg=0.0):
    return RigidTransform(RotationMatrix.MakeZRotation(np.deg2rad(yaw_deg)), [x, y, TABLE_HEIGHT])


class NovelPegTask(PegTask):
    name = "novel_peg"
    peg_section = (0.016, 0.024)
    peg_length = 0.070
    hole_depth = 0.030
    success_depth = 0.028
    grasp_width = peg_section[1]

    def default_object_pose(self):
        return _on_table(0.45, 0.12, 20.0)


# The 14500 bed's numbers (models/battery/generate_battery_14500.py; the
# novel tests check they agree with the model files).
GEOMETRY_14500 = BatteryGeometry(cell_size=(0.050, 0.014, 0.014), cell_mass=0.020,
                                 positive_wall_x=-0.025, plate_rest_x=0.022, plate_travel=0.012,
                                 plate_top=0.011, cavity_half_width=0.0075, rim_height=0.008)


class NovelBatteryTask(BatteryTask):
    name = "novel_battery"
    geometry = GEOMETRY_14500
    models = (MODELS_DIR / "battery" / "battery_bed_14500.sdf",
              MODELS_DIR / "battery" / "battery_14500.sdf")
    E_in_B = np.array([0.0, 0.0, 0.005])       # 2 mm below the top, as the 18650's
    grasp_width = GEOMETRY_14500.cell_size[1]

    def default_object_pose(self):
        return _on_table(0.55, -0.10)


class NovelLockTask(LockTask):
    name = "novel_lock"
    blade_length = 0.032
    open_angle = np.deg2rad(120.0)

    def default_object_pose(self):
        return _on_table(0.45, -0.12)


class NovelScrewTask(ScrewTask):
    name = "novel_screw"
    model_file = MODELS_DIR / "screw" / "screw_block_m10.sdf"
    engaged_turns = 5.0
    grasp_width = 0.020

    def default_object_pose(self):
        return _on_table(0.55, 0.10)


class NovelScrewPitchTask(NovelScrewTask):
    name = "novel_screw_pitch"
    model_file = MODELS_DIR / "screw" / "screw_block_m6.sdf"
    engaged_turns = 4.0
    grasp_width = 0.013
