"""Small pose helpers for the 1 kHz systems: plain numpy, no Drake objects.

Poses that live in discrete state are stored as 12 floats: the rotation
matrix row by row, then the translation.
"""

import math

import numpy as np
from pydrake.math import RigidTransform, RotationMatrix


def axis_angle_matrix(s, angle):
    """Rotation matrix of `angle` about the unit axis s (Rodrigues)."""
    x, y, z = s
    c, si = math.cos(angle), math.sin(angle)
    C = 1.0 - c
    return np.array([
        [c + x * x * C, x * y * C - z * si, x * z * C + y * si],
        [y * x * C + z * si, c + y * y * C, y * z * C - x * si],
        [z * x * C - y * si, z * y * C + x * si, c + z * z * C],
    ])


# Copied, not rebuilt, where a tick needs an identity (np.eye costs ten times more).
_IDENTITY = np.eye(3)


def identity():
    """A new 3x3 identity matrix."""
    return _IDENTITY.copy()


def rotvec_matrix(w):
    """Rotation matrix exp([w]x) of a rotation vector w."""
    angle = math.sqrt(w[0] * w[0] + w[1] * w[1] + w[2] * w[2])
    if angle < 1e-12:
        return identity()
    return axis_angle_matrix((w[0] / angle, w[1] / angle, w[2] / angle), angle)


def pose_to_vector(X):
    """12 floats (R row-major, p) of a RigidTransform."""
    return np.concatenate([X.rotation().matrix().ravel(), X.translation()])


def vector_to_matrices(v):
    """(R, p) views of a 12-float pose."""
    v = np.asarray(v)
    return v[:9].reshape(3, 3), v[9:12]


def make_pose(R, p):
    """RigidTransform from a rotation matrix and a translation.

    The matrices built here are products of exact rotations, orthonormal to
    rounding, so the orthonormality check is skipped.
    """
    return RigidTransform(RotationMatrix.MakeUnchecked(R), p)
