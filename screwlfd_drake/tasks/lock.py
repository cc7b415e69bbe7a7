"""Lock: a pre-grasped key, a plug with a keyway turning in a fixed housing.

O is the keyway's entrance centre, z out of the keyway; the plug turns about
O's z, from 0 (locked) to OPEN_ANGLE, where a joint limit stops it. The
keyway is 2.4 x 10.4 mm for a 2 x 10 mm blade (0.4 mm clearance: the paper's
lock has "less than 0.5 mm"; at 0.5 mm the teacher's touch on the corner
turned into a slide or a hang more often). The key's frame K sits on E (z along the blade, towards
its tip); the bow is held, the blade starts 10 mm beyond E. The key is fully
in when its bow rests on the plug (depth 25 mm). A ward plate holds a turned
key in: it comes out only at angle 0.
"""

import numpy as np
from pydrake.geometry import ProximityProperties, Sphere
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.tree import (PdControllerGains, RevoluteJoint,
                                    SpatialInertia, UnitInertia)

from screwlfd_drake.tasks.base import Task, TaskWrench, X_E_down
from screwlfd_drake.tasks.lock_latch import LockLatch
from screwlfd_drake.tasks.shapes import add_box

BLADE = (0.002, 0.010, 0.025)        # thickness (x), width (y), length (z)
BOW = (0.020, 0.004, 0.020)
CLEARANCE = 0.0004
KEY_MASS = 0.1
TIP_IN_K = BOW[2] / 2 + BLADE[2]
FULL_DEPTH = BLADE[2]
KEYWAY_DEPTH = BLADE[2] + 0.0005
PLUG_WALL = 0.004
WARD_TOP, WARD_THICKNESS, WARD_WIDTH = 0.002, 0.002, 0.006   # below the plug's face
OPEN_ANGLE = np.pi / 2
FACE_HOLE = 0.0055                   # half-size of the housing face's hole: the key sweeps 5.1 mm
FACE_THICKNESS = 0.004
# Plug PD: holds the plug shut up to the effort limit while latched.
PLUG_KP, PLUG_KD, PLUG_EFFORT = 20.0, 0.05, 2.0
RETURN_SPRING = 0.08                 # Nm/rad while free: ~0.13 Nm at the open stop
ANGLE_TOLERANCE = np.deg2rad(5)   # more than the key's free play in the keyway (~3 deg)
# Metal key in a metal keyway: with the station's moderate contact stiffness
# the key, turned back against the shut stop until the progress stalls
# (0.3 Nm), stood 11 deg past the plug, hooked under the ward and could not
# be drawn out; ten times stiffer it stands 7 deg past (100 times: no less).
KEYWAY_STIFFNESS_FACTOR = 10.0


class LockTask(Task):
    name = "lock"
    wrench = {"lock_insertion": TaskWrench(0.5, 1.0, 0.1, 0.1, 25.0, 2.0, 0.6),
              "lock_rotation": TaskWrench(1.0, 30.0, 0.1, 0.1, 25.0, 2.0, 0.6)}
    wrench_phases = ("lock_insertion", "lock_rotation")
    grasp_width = BOW[1]
    # The object's numbers, for a variant (tasks/novel.py): the keyway is the
    # blade's length deep (plus 0.5 mm), the plug stops at open_angle.
    blade_length = BLADE[2]
    open_angle = OPEN_ANGLE

    @property
    def tip_in_k(self):
        return BOW[2] / 2 + self.blade_length

    @property
    def full_depth(self):
        return self.blade_length

    def add_to_plant(self, plant, X_WO, props):
        props = ProximityProperties(props)
        props.UpdateProperty("material", "point_contact_stiffness", KEYWAY_STIFFNESS_FACTOR
                             * props.GetProperty("material", "point_contact_stiffness"))
        lock = plant.AddModelInstance("lock")
        housing = plant.AddRigidBody("lock_housing", lock, SpatialInertia(
            1.0, np.zeros(3), UnitInertia.SolidBox(0.04, 0.04, 0.04)))
        plant.WeldFrames(plant.world_frame(), housing.body_frame(), X_WO)
        brass = np.array([0.8, 0.65, 0.25, 1.0])
        add_box(plant, housing, "housing", (0.05, 0.05, 0.035), (0, 0, -0.0185), props,
                np.array([0.5, 0.5, 0.55, 0.4]), collide=False)
        # The housing's face, flush with the plug's, around a hole the turning
        # key sweeps freely: without it a key searching several millimetres
        # off dropped beside the plug and read as found.
        hole, outer = FACE_HOLE, 0.025
        for sx_, sy_, cx, cy in ((outer - hole, 2 * outer, (outer + hole) / 2, 0),
                                 (2 * hole, outer - hole, 0, (outer + hole) / 2)):
            for s in (1, -1):
                add_box(plant, housing, f"face_{'x' if cy == 0 else 'y'}{s:+d}",
                        (sx_, sy_, FACE_THICKNESS), (s * cx, s * cy, -FACE_THICKNESS / 2), props,
                        np.array([0.5, 0.5, 0.55, 0.4]))
        plug = plant.AddRigidBody("lock_plug", lock, SpatialInertia(
            0.2, np.zeros(3), UnitInertia.SolidCylinder(0.015, 0.03, [0, 0, 1])))
        joint = plant.AddJoint(RevoluteJoint("lock_plug", housing.body_frame(), plug.body_frame(),
                                             [0, 0, 1], 0.0))
        joint.set_position_limits([0.0], [self.open_angle])
        actuator = plant.AddJointActuator("lock_plug", joint, PLUG_EFFORT)
        actuator.set_controller_gains(PdControllerGains(p=PLUG_KP, d=PLUG_KD))
        keyway_depth = self.blade_length + (KEYWAY_DEPTH - BLADE[2])
        sx, sy = BLADE[0] + CLEARANCE, BLADE[1] + CLEARANCE
        w, z = PLUG_WALL, -keyway_depth / 2
        for s in (1, -1):
            add_box(plant, plug, f"plug_x{s:+d}", (w, sy + 2 * w, keyway_depth),
                    (s * (sx + w) / 2, 0, z), props, brass)
            add_box(plant, plug, f"plug_y{s:+d}", (sx, w, keyway_depth), (0, s * (sy + w) / 2, z),
                    props, brass)
        add_box(plant, plug, "plug_floor", (sx + 2 * w, sy + 2 * w, w),
                (0, 0, -keyway_depth - w / 2), props, brass)
        # The ward: a housing-fixed plate across the keyway just below the
        # plug's face, slotted like the keyway at angle 0. The key's blade is
        # notched where the plate sits when the key is fully in, so the key
        # turns freely there, but once turned its edges hook under the plate
        # and it comes out only when turned back. (Housing and plug share a
        # joint, so Drake does not collide them with each other.)
        wp, zc = WARD_WIDTH, -(WARD_TOP + WARD_THICKNESS / 2)
        grey = np.array([0.4, 0.4, 0.45, 0.6])
        for s in (1, -1):
            add_box(plant, housing, f"ward_x{s:+d}", (wp, sy + 2 * wp, WARD_THICKNESS),
                    (s * (sx + wp) / 2, 0, zc), props, grey)
            add_box(plant, housing, f"ward_y{s:+d}", (sx, wp, WARD_THICKNESS),
                    (0, s * (sy + wp) / 2, zc), props, grey)
        key = plant.AddModelInstance("key")
        self._key = plant.AddRigidBody("key", key, SpatialInertia(
            KEY_MASS, np.zeros(3), UnitInertia.SolidBox(*BOW)))
        silver = np.array([0.75, 0.75, 0.8, 1.0])
        add_box(plant, self._key, "key_bow", BOW, (0, 0, 0), props, silver)
        blade = (BLADE[0], BLADE[1], self.blade_length)
        blade_center = (0, 0, BOW[2] / 2 + self.blade_length / 2)
        add_box(plant, self._key, "key_blade", blade, blade_center, props, silver, collide=False)
        # The blade collides as rows of spheres along its edges: box-box point
        # contact between a 2 mm blade and the keyway walls picks wrong normals
        # once a corner is in, sphere-box contact does not. No edge spheres in
        # the notch, which lies at the ward plate when the key is fully in.
        r = BLADE[0] / 2
        notch_end = BOW[2] / 2 + WARD_TOP + WARD_THICKNESS + 0.0005
        for side in (1, -1):
            for k, z in enumerate(np.linspace(notch_end + r, self.tip_in_k - r, 4)):
                X = RigidTransform([0, side * (BLADE[1] / 2 - r), z])
                plant.RegisterCollisionGeometry(self._key, X, Sphere(r), f"blade_{side:+d}_{k}", props)
        self._lock = lock

    def held_bodies(self, plant):
        return [plant.GetBodyByName("key")]

    def grasp_poses(self):
        return [RigidTransform()]

    def add_systems(self, builder, plant):
        latch = builder.AddSystem(LockLatch(plant, plant.GetBodyByName("lock_housing"),
                                            plant.GetBodyByName("key"), [0, 0, self.tip_in_k],
                                            self.full_depth - 0.001, PLUG_KP, RETURN_SPRING))
        builder.Connect(plant.get_state_output_port(), latch.GetInputPort("plant_state"))
        builder.Connect(plant.get_state_output_port(self._lock), latch.GetInputPort("plug_state"))
        builder.Connect(latch.get_output_port(), plant.get_desired_state_input_port(self._lock))
        self.latch = latch

    def X_OE_start(self, reverse=False):
        if reverse:
            return RigidTransform(RotationMatrix.MakeZRotation(self.open_angle) @ X_E_down(),
                                  [0, 0, self.tip_in_k - self.full_depth])
        return RigidTransform(X_E_down(), [0, 0, self.approach_height + self.tip_in_k])

    def set_initial_state(self, plant, plant_context, reverse=False):
        plant.GetJointByName("lock_plug").set_angle(plant_context,
                                                    self.open_angle if reverse else 0.0)

    def angle(self, plant, plant_context):
        return plant.GetJointByName("lock_plug").get_angle(plant_context)

    def key_depth(self, plant, plant_context):
        X_OK = plant.CalcRelativeTransform(plant_context,
                                           plant.GetBodyByName("lock_housing").body_frame(),
                                           plant.GetBodyByName("key").body_frame())
        return -(X_OK @ np.array([0, 0, self.tip_in_k]))[2]

    def forward_success(self, plant, plant_context):
        return bool(self.angle(plant, plant_context) >= self.open_angle - ANGLE_TOLERANCE)

    def reverse_success(self, plant, plant_context):
        return bool(self.angle(plant, plant_context) <= ANGLE_TOLERANCE
                    and self.key_depth(plant, plant_context) < -0.002)
