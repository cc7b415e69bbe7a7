"""How the forward controller uses its first primitive's evidence (docs/decisions.md E13).

The tool's approach axis is its z axis at contact, the axis the spiral
search turns and presses along (TOOL_AXIS_E; not the DMP's last motion
direction, which comes in at an angle for an aimed-off approach). A
primitive is trusted when its direction_uncertainty_rad
(learning/evidence.py; 0 without evidence) is at most
`EvidenceConfig.max_insertion_uncertainty_rad`.

- Insertion direction (diagram.insertion_direction_W): an untrusted first
  primitive gives the tool's z axis, so the spiral turns nothing toward it.
- First translation (`run_first_along_tool_axis`): one more uncertain than
  `max_first_translation_uncertainty_rad` runs along the tool's z axis,
  with its demonstrated length and duration (and no evidence of its own).
- Early stall (`early_stall_fallback`), from the primitive as it runs:
  trusted and within MAX_AXIS_ANGLE_RAD of the tool's axis: SPIRAL (both
  directions agree and it is blocked: a misplaced target, searched once);
  trusted and further off: APPROACH (the approach contradicts it: try the
  axis the tool came in along); untrusted: NEXT when there is a next
  primitive (the demonstrated motion continues there), else APPROACH.
  APPROACH runs `approach_primitive`, then the next primitive or the end.
- Guarded approach's reach (`guarded_reach`): the configured distance plus
  the first primitive's travel along the approach, when it is a
  translation: a target that is aligned lets the tool slide down its
  insertion untouched, and contact comes only at its bottom (decisions E2).
"""

import math

import numpy as np

from screwlfd_drake.learning.evidence import direction_uncertainty_rad
from screwlfd_drake.learning.screw_fit import Primitive
from screwlfd_drake.systems.modes import EarlyStallFallback

TOOL_AXIS_E = np.array([0.0, 0.0, 1.0])
# A first motion further off the tool's axis than this is no motion along
# it (the battery's slide along the channel after the cell is set down).
MAX_AXIS_ANGLE_RAD = math.pi / 4


def trusted(primitive, config):
    """Is the primitive's direction within the evidence bound?"""
    return direction_uncertainty_rad(primitive) <= config.max_insertion_uncertainty_rad


def along_tool_axis(primitive):
    """A translation along the tool's z axis of the primitive's start frame, its
    demonstrated length and duration kept (theta_end in m for a translation)."""
    return _translation(TOOL_AXIS_E, primitive.theta_end, primitive.duration_s)


def _translation(s, theta_end, duration_s):
    return Primitive("translation", np.array(s, float), np.zeros(3), math.inf, float(theta_end),
                     float(duration_s))


def run_first_along_tool_axis(primitives, config):
    """(primitives, replaced): the first one along the tool's z axis when it is a
    translation more uncertain than max_first_translation_uncertainty_rad."""
    first = primitives[0]
    if (first.kind == "translation"
            and direction_uncertainty_rad(first) > config.max_first_translation_uncertainty_rad):
        return [along_tool_axis(first)] + list(primitives[1:]), True
    return list(primitives), False


def axis_angle_rad(primitive):
    """The angle between the primitive's direction s and the tool's z axis."""
    s = np.asarray(primitive.s, float)
    return math.acos(float(np.clip(s @ TOOL_AXIS_E / np.linalg.norm(s), -1.0, 1.0)))


def early_stall_fallback(primitives, config):
    """The EarlyStallFallback for the first of `primitives` (as they run)."""
    first = primitives[0]
    if not trusted(first, config):
        return EarlyStallFallback.NEXT if len(primitives) > 1 else EarlyStallFallback.APPROACH
    if axis_angle_rad(first) <= MAX_AXIS_ANGLE_RAD:
        return EarlyStallFallback.SPIRAL
    return EarlyStallFallback.APPROACH


def approach_primitive(first, approach):
    """The APPROACH fallback: along the tool's z axis, the first primitive's
    length and duration if it is a translation, else the guarded approach's
    reach and speed (`GuardedApproachConfig`)."""
    if first.kind == "translation":
        return along_tool_axis(first)
    return _translation(TOOL_AXIS_E, approach.max_distance_m,
                        approach.max_distance_m / approach.speed_m_s)


def guarded_reach(first, approach_axis_E, approach):
    """How far the guarded approach goes on after the DMP (`GuardedApproachConfig`
    max_distance_m, plus the first translation's travel along approach_axis_E)."""
    reach = approach.max_distance_m
    if first.kind == "translation" and approach_axis_E is not None:
        s = np.asarray(first.s, float)
        along = float(s @ np.asarray(approach_axis_E, float)) / np.linalg.norm(s)
        reach += max(0.0, abs(float(first.theta_end)) * along)
    return reach
