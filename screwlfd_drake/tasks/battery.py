"""Battery insertion on the station: the fixture of fixtures/battery.py as a Task.

O is the bed's frame F (on the cavity floor, x along the cavity towards the
spring, z up). The cell is held from above with E on its top half: E's z
along -z_B, E's y (finger motion) across the cell, the fingertips 2 mm above
the cell's mid-height, so that they clear the 10 mm walls while it is
seated. Success as fixtures/battery.py defines it: forward, at least 75 % of
the cell's left surface inside the bed; reverse, the cell fully extracted.
"""

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix

from screwlfd_drake.tasks.battery_fixture import (BATTERY_SDF, BED_SDF, GEOMETRY, X_FB_seated,
                                                  add_battery_fixture)
from screwlfd_drake.tasks.base import Task, TaskWrench

E_IN_B = np.array([0.0, 0.0, 0.007])
# A forward run starts with the cell tilted positive end up over the channel.
START_TILT_DEG = 20.0
START_HEIGHT = 0.06


def X_BE(E_in_B=E_IN_B):
    return RigidTransform(RotationMatrix.MakeXRotation(np.pi), E_in_B)


class BatteryTask(Task):
    name = "battery"
    wrench = {"battery": TaskWrench(1.5, 10.0, 1.0, 1.0, 25.0, 3.0, 10.0)}
    wrench_phases = ("battery", "battery")
    grasp_width = GEOMETRY.cell_size[1]
    approach_height = START_HEIGHT
    # The object, for a variant of another cell size (tasks/novel.py).
    geometry = GEOMETRY
    models = (BED_SDF, BATTERY_SDF)
    E_in_B = E_IN_B

    def add_to_plant(self, plant, X_WO, props=None):
        """The bed at X_WO and the free cell; the models carry their own contact
        properties (the cell collides through spheres, see models/battery)."""
        self.fixture = add_battery_fixture(plant, X_WO, models=self.models, geometry=self.geometry)

    def held_bodies(self, plant):
        return [plant.GetBodyByName("battery")]

    def grasp_poses(self):
        return [X_BE(self.E_in_B).inverse()]

    def X_OB_start(self, reverse=False):
        if reverse:
            return X_FB_seated(self.geometry)
        L, _, h = self.geometry.cell_size
        R = RotationMatrix.MakeYRotation(np.deg2rad(START_TILT_DEG))
        corner = np.array([0.010, 0.0, self.approach_height])
        return RigidTransform(R, corner - R @ np.array([L / 2, 0.0, -h / 2]))

    def X_OE_start(self, reverse=False):
        return self.X_OB_start(reverse) @ X_BE(self.E_in_B)

    def set_initial_state(self, plant, plant_context, reverse=False):
        """Reverse: the seated cell pushes the spring plate back; forward: plate at rest."""
        g = self.geometry
        seated_end = g.positive_wall_x + g.cell_size[0]
        self.fixture.spring.set_translation(plant_context,
                                            seated_end - g.plate_rest_x if reverse else 0.0)

    def forward_success(self, plant, plant_context):
        return bool(self.fixture.inserted(plant, plant_context))

    def reverse_success(self, plant, plant_context):
        return bool(self.fixture.extracted(plant, plant_context))
