"""Grasp and release as weld constraints switched at run time.

A weld constraint keeps the relative pose it was created with, so every
grasp pose an object may be held at gets its own constraint, created before
Finalize (e.g. one per regrasp angle of a screw). On a close command the
candidate nearest to where the object now is in the hand is activated, if it
is within reach; on open all are released.

Constraint activity is a plant parameter, which no system may write during a
simulation; the manager runs as the Simulator's monitor (after each step),
which may. Call `install(simulator)` once the simulator exists. Listeners
(`add_listener`) hear of every grasp and release made with a root context,
e.g. the F/T sensor, which compensates the held object's weight at its grasp
pose while it is held.

`ring_grasp_poses` fills a task's ring of grasp poses in to a finer step
(StationConfig.grasp_step_deg: a screw held at any whole degree, 360
welds; the screws' experiments now use `where_closed` instead).

`where_closed` (StationConfig.grasp_where_closed, decisions S9): the hand
holds the object where it closes, as fingers on a knurled head do, not
snapped onto the nearest grasp pose. Each held body B gets a massless-ish
grip body G on a floating joint, and one weld E = G. A close within reach
of a grasp pose (the same `nearest` rule) first sets the joint to
X_BG = X_BE (now), locks it, then activates the weld: no error to pull in.
The grasp poses then only say where a close takes hold.

`sync` runs every step, so it does not poll every constraint (a screw has
24, 360, or one grip weld): `set_grasp` is the only writer of the constraints' status, and it
records whether it left one active, with the plant context it wrote. A
context it has not written (a new one: every weld is active by default) is
polled once.
"""

from dataclasses import dataclass

import numpy as np
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.multibody.tree import QuaternionFloatingJoint, SpatialInertia

from screwlfd_drake.errors import UserError


@dataclass
class GraspCandidate:
    constraint_id: object
    body: object              # the held body
    X_EH: RigidTransform      # its pose in E while this constraint is active


def ring_grasp_poses(poses, step_deg):
    """`poses` (X_EH, in order) filled in to one every `step_deg` where they
    form a ring: each the one before turned by the same angle about the same
    axis through H's origin, the last turning back to the first. Anything
    else, or step_deg 0, is returned as it is; UserError (naming
    station.grasp_step_deg) if the ring's step is not a whole multiple of it.

    X_EH_j = X_EH_0 R_H(a, j step) with R_H the rotation about the ring's
    axis a in H: the hand held at any angle round the object."""
    if step_deg <= 0 or len(poses) < 2:
        return list(poses)
    steps = [poses[k].inverse() @ poses[(k + 1) % len(poses)] for k in range(len(poses))]
    first = steps[0]
    ring = all(np.allclose(d.GetAsMatrix4(), first.GetAsMatrix4(), atol=1e-9) for d in steps)
    if not ring or np.linalg.norm(first.translation()) > 1e-9:
        return list(poses)
    axis_angle = first.rotation().ToAngleAxis()
    turns = len(poses) * axis_angle.angle() / (2 * np.pi)
    per = np.rad2deg(axis_angle.angle()) / step_deg
    if abs(turns - 1) > 1e-6 or abs(per - round(per)) > 1e-6:
        raise UserError(f"station.grasp_step_deg: the task's grasp ring of "
                        f"{np.rad2deg(axis_angle.angle()):g} deg steps cannot be filled in "
                        f"every {step_deg:g} deg")
    count = int(round(360.0 / step_deg))
    return [poses[0] @ RigidTransform(RotationMatrix(AngleAxis(np.deg2rad(step_deg) * j,
                                                               axis_angle.axis())))
            for j in range(count)]


class GraspManager:
    max_distance_m = 0.01
    max_angle_rad = np.deg2rad(20)

    grip_mass_kg = 1e-4

    def __init__(self, plant, frame_E, where_closed=False, reach_m=None):
        if reach_m is not None:
            self.max_distance_m = reach_m
        self._plant = plant
        self._frame_E = frame_E
        self._where_closed = where_closed
        self._grips = {}    # held body index -> (grip joint, its weld's constraint id)
        # Per close that took hold: (mm, deg) from the grasp pose it was
        # matched to; with welds, how far the weld pulled the hand (a trial's row).
        self.close_offsets = []
        self.candidates: list[GraspCandidate] = []
        self._grasped_port = None
        self._hand = None
        self._listeners = []
        # (plant context, whether a weld is active in it): the last context
        # set_grasp wrote or sync polled (kept alive, so `is` identifies it).
        self._held = (None, False)
        # (root context, its plant context, its hand context) of the last sync.
        self._subcontexts = (None, None, None)

    def add_candidate(self, body, X_EH):
        """Creates the weld constraint for holding `body` at X_EH (where_closed:
        the body's one grip weld, made once); before Finalize."""
        E = self._frame_E
        if not self._where_closed:
            cid = self._plant.AddWeldConstraint(E.body(), E.GetFixedPoseInBodyFrame() @ X_EH,
                                                body, RigidTransform())
        elif body.index() in self._grips:
            cid = self._grips[body.index()][1]
        else:
            grip = self._plant.AddRigidBody(f"{body.name()}_grip", body.model_instance(),
                                            SpatialInertia.SolidSphereWithMass(
                                                self.grip_mass_kg, 1e-3))
            joint = self._plant.AddJoint(QuaternionFloatingJoint(
                f"{body.name()}_grip", body.body_frame(), grip.body_frame()))
            # A new context's weld is active: G starts at the first grasp pose.
            joint.SetDefaultPose(X_EH.inverse())
            cid = self._plant.AddWeldConstraint(E.body(), E.GetFixedPoseInBodyFrame(),
                                                grip, RigidTransform())
            self._grips[body.index()] = (joint, cid)
        self.candidates.append(GraspCandidate(cid, body, X_EH))

    def set_command_port(self, grasped_port):
        self._grasped_port = grasped_port
        self._hand = grasped_port.get_system()

    def add_listener(self, on_grasp):
        """on_grasp(root_context, candidate or None) after each set_grasp with a root context."""
        self._listeners.append(on_grasp)

    def active(self, plant_context):
        """The grasps held in `plant_context` (where_closed: at the pose it closed at)."""
        status = self._plant.GetConstraintActiveStatus
        if not self._where_closed:
            return [c for c in self.candidates if status(plant_context, c.constraint_id)]
        return [GraspCandidate(cid, self._plant.get_body(b),
                               joint.GetPose(plant_context).inverse())
                for b, (joint, cid) in self._grips.items() if status(plant_context, cid)]

    def _constraint_ids(self):
        if self._where_closed:
            return [cid for _, cid in self._grips.values()]
        return [c.constraint_id for c in self.candidates]

    def set_grasp(self, plant_context, candidate=None, root_context=None):
        """Activates exactly `candidate` (None: release all); tells the
        listeners if `root_context` is given. where_closed: the candidate's
        body is held where it is now in E, and the listeners hear of that pose."""
        if candidate is not None and self._where_closed:
            joint, cid = self._grips[candidate.body.index()]
            X_BE = self._plant.CalcRelativeTransform(plant_context, candidate.body.body_frame(),
                                                     self._frame_E)
            joint.SetPose(plant_context, X_BE)
            joint.Lock(plant_context)      # G rides on B; locking also zeroes its velocity
            candidate = GraspCandidate(cid, candidate.body, X_BE.inverse())
        chosen = None if candidate is None else candidate.constraint_id
        for cid in self._constraint_ids():
            self._plant.SetConstraintActiveStatus(plant_context, cid, cid == chosen)
        self._held = (plant_context, candidate is not None)
        if root_context is not None:
            for on_grasp in self._listeners:
                on_grasp(root_context, candidate)

    def nearest(self, plant_context, offset=None):
        """The candidate within reach with the least cost (None if none);
        `offset` (a list) gets its (mm, deg) from where the body is."""
        best, best_cost, best_offset = None, np.inf, None
        X_EB_of = {}    # a screw's 360 candidates share one body
        for c in self.candidates:
            X_EB = X_EB_of.get(c.body.index())
            if X_EB is None:
                X_EB = X_EB_of[c.body.index()] = self._plant.CalcRelativeTransform(
                    plant_context, self._frame_E, c.body.body_frame())
            X_err = c.X_EH.inverse() @ X_EB
            dist = np.linalg.norm(X_err.translation())
            angle = abs(X_err.rotation().ToAngleAxis().angle())
            cost = dist / self.max_distance_m + angle / self.max_angle_rad
            if dist <= self.max_distance_m and angle <= self.max_angle_rad and cost < best_cost:
                best, best_cost, best_offset = c, cost, (1e3 * dist, float(np.rad2deg(angle)))
        if offset is not None and best is not None:
            offset.append(best_offset)
        return best

    def sync(self, root_context):
        """Makes the constraints follow the hand's grasp command."""
        root, plant_context, hand_context = self._subcontexts
        if root is not root_context:
            plant_context = self._plant.GetMyMutableContextFromRoot(root_context)
            hand_context = self._hand.GetMyContextFromRoot(root_context)
            self._subcontexts = (root_context, plant_context, hand_context)
        want = self._grasped_port.Eval(hand_context)[0] > 0.5
        known, have = self._held
        if known is not plant_context:
            status = self._plant.GetConstraintActiveStatus
            have = any(status(plant_context, cid) for cid in self._constraint_ids())
            self._held = (plant_context, have)
            for joint, _ in self._grips.values():   # a new context: every joint unlocked
                joint.Lock(plant_context)
        if want and not have:
            candidate = self.nearest(plant_context, self.close_offsets)
            if candidate is not None:
                self.set_grasp(plant_context, candidate, root_context)
        elif not want and have:
            self.set_grasp(plant_context, None, root_context)

    def install(self, simulator):
        from pydrake.systems.framework import EventStatus

        def monitor(root_context):
            self.sync(root_context)
            return EventStatus.Succeeded()
        simulator.set_monitor(monitor)
