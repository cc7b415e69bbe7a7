"""Peg in hole: a 20 x 20 mm peg, a 21 x 21 mm hole 25 mm deep built of boxes.

O is the hole's entrance centre, z out of the hole. The peg is held with its
frame P on E (P's z along the peg, towards its tip); the tip is 30 mm beyond E.
"""

import numpy as np
from pydrake.geometry import Sphere
from pydrake.math import RigidTransform
from pydrake.multibody.tree import SpatialInertia, UnitInertia

from screwlfd_drake.tasks.base import Task, TaskWrench, X_E_down
from screwlfd_drake.tasks.shapes import add_box

PEG_SIDE, PEG_LENGTH, PEG_MASS = 0.020, 0.060, 0.1
PEG_CENTER_IN_E = 0.0       # the peg's centre sits on E, its tip 30 mm beyond
TIP_IN_P = PEG_LENGTH / 2
CLEARANCE = 0.001           # paper_parameters.yaml tasks.peg.clearance_m
DEPTH = 0.025               # tasks.peg.max_depth_m
SUCCESS_DEPTH = 0.023       # tasks.peg.success_depth_m
WALL, FLOOR = 0.015, 0.01
EDGE_RADIUS = 0.0015


class PegTask(Task):
    name = "peg"
    wrench = {"peg": TaskWrench(1.0, 5.0, 0.1, 0.1, 25.0, 2.0, 10.0)}
    wrench_phases = ("peg", "peg")
    grasp_width = PEG_SIDE
    # The object's numbers, for a variant of another size (tasks/novel.py).
    peg_section = (PEG_SIDE, PEG_SIDE)      # along E's x and y (y: across the fingers)
    peg_length = PEG_LENGTH
    hole_depth = DEPTH
    success_depth = SUCCESS_DEPTH

    @property
    def tip_in_p(self):
        return self.peg_length / 2

    def add_to_plant(self, plant, X_WO, props):
        hole = plant.AddModelInstance("hole")
        body = plant.AddRigidBody("hole", hole, SpatialInertia(1.0, np.zeros(3), UnitInertia.SolidBox(.05, .05, .035)))
        plant.WeldFrames(plant.world_frame(), body.body_frame(), X_WO)
        (ax, ay), depth, length = self.peg_section, self.hole_depth, self.peg_length
        ix, iy = ax + CLEARANCE, ay + CLEARANCE
        grey = np.array([0.55, 0.55, 0.6, 1.0])
        z = -depth / 2
        for s in (1, -1):
            add_box(plant, body, f"wall_x{s:+d}", (WALL, iy + 2 * WALL, depth), (s * (ix + WALL) / 2, 0, z), props, grey)
            add_box(plant, body, f"wall_y{s:+d}", (ix, WALL, depth), (0, s * (iy + WALL) / 2, z), props, grey)
        add_box(plant, body, "floor", (ix + 2 * WALL, iy + 2 * WALL, FLOOR), (0, 0, -depth - FLOOR / 2), props, grey)
        peg = plant.AddModelInstance("peg")
        self._peg = plant.AddRigidBody("peg", peg, SpatialInertia(
            PEG_MASS, np.zeros(3), UnitInertia.SolidBox(ax, ay, length)))
        add_box(plant, self._peg, "peg", (ax, ay, length), (0, 0, 0), props,
                np.array([0.85, 0.45, 0.1, 1.0]), collide=False)
        # The peg collides as spheres along its four lower edges, tangent to
        # its faces: a flat box face on a box floor makes point contact jump
        # between corners, spheres give steady contacts and a rounded edge
        # (a small chamfer) at the tip.
        r, tip = EDGE_RADIUS, self.tip_in_p
        cx, cy = ax / 2 - r, ay / 2 - r
        for k, z in enumerate(np.linspace(tip - r, tip - depth - 0.003, 4)):
            for sx, sy in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
                plant.RegisterCollisionGeometry(self._peg, RigidTransform([sx * cx, sy * cy, z]),
                                                Sphere(r), f"edge_{sx:+d}{sy:+d}_{k}", props)
        self._hole = body

    def held_bodies(self, plant):
        return [plant.GetBodyByName("peg")]

    def grasp_poses(self):
        return [RigidTransform([0, 0, PEG_CENTER_IN_E])]

    def X_OE_start(self, reverse=False):
        tip_height = 0.001 - self.hole_depth if reverse else self.approach_height
        return RigidTransform(X_E_down(), [0, 0, tip_height + PEG_CENTER_IN_E + self.tip_in_p])

    def depth(self, plant, plant_context, p_P=None):
        """How far a point of the peg (default its tip's centre) is below the
        entrance, m (negative: above)."""
        p_P = (0.0, 0.0, self.tip_in_p) if p_P is None else p_P
        X_OP = plant.CalcRelativeTransform(plant_context, plant.GetBodyByName("hole").body_frame(),
                                           plant.GetBodyByName("peg").body_frame())
        return -(X_OP @ np.asarray(p_P, float))[2]

    def forward_success(self, plant, plant_context):
        return bool(self.depth(plant, plant_context) > self.success_depth)

    def reverse_success(self, plant, plant_context):
        return bool(self.depth(plant, plant_context) < -0.002)

    def clear_of_fixture(self, plant, plant_context):
        """Out of the hole: every corner of the tip face above the entrance
        (the rounded edges lie inside the corners, so this is conservative)."""
        hx, hy = np.asarray(self.peg_section) / 2
        return bool(max(self.depth(plant, plant_context, (sx * hx, sy * hy, self.tip_in_p))
                        for sx in (1, -1) for sy in (1, -1)) < 0.0)
