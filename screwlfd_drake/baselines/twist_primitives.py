"""The "DMP + twist + admittance" baseline's primitives: one constant twist per segment.

Same segmentation as ours, but instead of the se(3) screw fit each segment
is the twist of its start-to-end displacement, log(T_start^-1 T_end), spread
over the segment's duration. Execution is ours (admittance, progress
regulation, stall termination), so the comparison isolates the screw fit:
a start-to-end twist misses the rotation accumulated along the way (a lock
turned 90 degrees and a screw turned several times are different motions
with the same end points) and the extraction geometry of the reverse skill.
"""

import dataclasses

import numpy as np

from screwlfd_drake import geometry
from screwlfd_drake.learning.screw_fit import Primitive
from screwlfd_drake.learning.config import LearningConfig


def twist_primitive(R0, p0, R1, p1, duration_s, min_rotation_rad=np.deg2rad(5.0)):
    """The Primitive of the constant twist taking pose 0 to pose 1 (body frame of 0).

    Below `min_rotation_rad` of end-to-end rotation the segment is a pure
    translation, by the same rule (and default) as the screw fit's.
    """
    dR = R0.T @ R1
    dp = R0.T @ (p1 - p0)
    xi = geometry.log_se3_matrix(dR, dp)
    if np.linalg.norm(xi[:3]) < min_rotation_rad:
        distance = float(np.linalg.norm(dp))
        return Primitive("translation", dp / distance, np.zeros(3), float("inf"), distance,
                         float(duration_s))
    screw, magnitude = geometry.twist_to_screw(xi)
    return Primitive(screw.kind, screw.s, screw.q, float(screw.h), float(magnitude),
                     float(duration_s))


def twist_skill(skill, trace, config=None):
    """The skill with each fitted primitive replaced by its segment's end-point twist."""
    min_rotation = np.deg2rad((config or LearningConfig()).screw_fit.pure_translation_rotation_deg)
    stitched = trace.stitched
    if stitched is not None:
        R, p = stitched.demo.poses()
        t = stitched.demo.t
        local = lambda i: int(np.searchsorted(stitched.index, i))  # noqa: E731
    else:
        R, p, t = trace.R, trace.p, trace.demo.t
        local = lambda i: i  # noqa: E731
    primitives = []
    for segment, fitted in zip(skill.provenance["segments"], skill.primitives):
        a, b = segment["samples"]
        i, j = local(a), min(local(b - 1) + 1, len(t) - 1)
        primitives.append(twist_primitive(R[i], p[i], R[j], p[j], fitted.duration_s,
                                          min_rotation))
    return dataclasses.replace(skill, primitives=primitives)
