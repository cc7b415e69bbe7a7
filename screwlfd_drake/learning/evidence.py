"""The motion a primitive was fitted on, and how far its direction can be trusted.

`Evidence(rotation_rad, translation_m, direction_uncertainty_rad)`:

- rotation_rad: the segment's accumulated rotation, |sum of the per-step
  rotation vectors| (rad);
- translation_m: the extent of its translation: for a translation primitive
  the range of the positions along the fitted direction, for a screw
  |p_end - p_start| (m);
- direction_uncertainty_rad: delta = atan(2 e / extent), the tilt of a line
  whose two ends are each moved e sideways, over the extent the fit saw.
  Translation: the extent is translation_m, e = sqrt(r^2 + e0^2) with r the
  positions' RMS distance from the fitted line and e0
  `ScrewFitConfig.direction_resolution_m`. Screw (its axis s): the extent is
  the fitted rotation theta_end, r the fit's RMS rotation residual and e0
  `direction_resolution_rad`. The floor e0 is the sideways play a
  demonstration in contact leaves unseen in a clean-looking motion: a 2 mm
  translation is uncertain by atan(2 x 0.5 / 2) = 27 deg at e0 = 0.5 mm,
  a 25 mm insertion by 2.3 deg.

A primitive without evidence (a skill file written before it was recorded,
or a primitive made by hand) counts as certain: `direction_uncertainty_rad`
returns 0 for it.
"""

import math
from dataclasses import dataclass

import numpy as np


@dataclass
class Evidence:
    """What a primitive was fitted on (module docstring)."""

    rotation_rad: float
    translation_m: float
    direction_uncertainty_rad: float

    def to_dict(self):
        return {"rotation_rad": float(self.rotation_rad), "translation_m": float(self.translation_m),
                "direction_uncertainty_rad": float(self.direction_uncertainty_rad)}

    @classmethod
    def from_dict(cls, d):
        return cls(float(d["rotation_rad"]), float(d["translation_m"]),
                   float(d["direction_uncertainty_rad"]))


def tilt_over(extent, residual, floor):
    """atan(2 sqrt(residual^2 + floor^2) / extent); pi / 2 for no extent."""
    e = math.hypot(float(residual), float(floor))
    return math.atan2(2.0 * e, max(float(extent), 0.0))


def translation_evidence(p_rel, direction, rotation_rad, floor_m):
    """Evidence of a translation fitted along `direction` to positions p_rel (N, 3)."""
    c = np.asarray(p_rel, float) - np.mean(p_rel, axis=0)
    along = c @ np.asarray(direction, float)
    across = c - np.outer(along, direction)
    extent = float(np.ptp(along))
    r = float(np.sqrt(np.mean(np.sum(across * across, axis=1))))
    return Evidence(float(rotation_rad), extent, tilt_over(extent, r, floor_m))


def screw_evidence(theta_end, rms_rotation_rad, rotation_rad, translation_m, floor_rad):
    """Evidence of a screw fitted over theta_end (rad) with an RMS rotation residual."""
    return Evidence(float(rotation_rad), float(translation_m),
                    tilt_over(abs(theta_end), rms_rotation_rad, floor_rad))


def direction_uncertainty_rad(primitive):
    """The primitive's direction uncertainty (rad); 0 (certain) when it has no evidence."""
    evidence = getattr(primitive, "evidence", None)
    return 0.0 if evidence is None else float(evidence.direction_uncertainty_rad)
