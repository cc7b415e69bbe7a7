"""Plant-free test doubles for closed-loop controller tests.

A kinematic robot that reaches every pose command one tick later, and a
point-tipped tool (E's origin) over a flat surface with a round hole whose
walls and floor are linear springs. The wrench is the environment's on the
tool, in E about E's origin, [tx, ty, tz, fx, fy, fz] like the station's.
"""

import math

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from screwlfd_drake.systems._pose import make_pose, pose_to_vector, vector_to_matrices

TOOL_DOWN = RotationMatrix.MakeXRotation(math.pi)  # E's z axis along world -z


class KinematicRobot(LeafSystem):
    """X_WE_measured(k + 1) = X_WE_command(k)."""

    def __init__(self, X_WE0, period_s=1e-3):
        super().__init__()
        self._command = self.DeclareAbstractInputPort("X_WE_command", AbstractValue.Make(RigidTransform()))
        self._pose = self.DeclareDiscreteState(pose_to_vector(X_WE0))
        self.DeclareAbstractOutputPort(
            "X_WE_measured", lambda: AbstractValue.Make(RigidTransform()), self._calc,
            {self.discrete_state_ticket(self._pose)})
        self.DeclarePeriodicDiscreteUpdateEvent(period_s, 0.0, self._update)

    def _update(self, context, state):
        state.get_mutable_vector(self._pose).SetFromVector(pose_to_vector(self._command.Eval(context)))

    def _calc(self, context, output):
        output.set_value(make_pose(*vector_to_matrices(context.get_discrete_state(self._pose).get_value())))


class HoleWorld(LeafSystem):
    """Surface z = 0 with a hole of radius `clearance` at `centre`, floor at -depth.

    Outside the hole's footprint a tip less than `wall_m` below the surface
    is on the surface (pushed up); deeper, it is in the hole and pressing a
    wall (pushed back towards the axis).
    """

    def __init__(self, centre=(0.0, 0.0), clearance=0.0005, depth=0.010, stiffness=1e4, wall_m=0.001):
        super().__init__()
        self._centre = np.asarray(centre, float)
        self._clearance, self._depth, self._k, self._wall = clearance, depth, stiffness, wall_m
        self._pose = self.DeclareAbstractInputPort("X_WE", AbstractValue.Make(RigidTransform()))
        self.DeclareVectorOutputPort("wrench_E", 6, self._calc)

    def force_W(self, p):
        d = p[:2] - self._centre
        r = np.linalg.norm(d)
        f = np.zeros(3)
        if r <= self._clearance:
            f[2] = self._k * max(-self._depth - p[2], 0.0)
        elif p[2] > -self._wall:
            f[2] = self._k * max(-p[2], 0.0)
        else:
            f[:2] = -self._k * (r - self._clearance) * d / r
            f[2] = self._k * max(-self._depth - p[2], 0.0)
        return f

    def _calc(self, context, output):
        X = self._pose.Eval(context)
        f = self.force_W(X.translation())
        output.SetFromVector(np.concatenate([np.zeros(3), X.rotation().matrix().T @ f]))
