"""Known errors laid on fitted primitives, for the adaptation experiments (issue 13).

`inject(primitives, InjectionConfig)`: a screw's pitch h -> h (1 + e)
(pitch_error_fraction e); every primitive's s turned by tilt_deg about
a = unit(x - (x.s) s), x the start frame's x axis (its y axis when s is
within 1 deg of x), a screw keeping its point q (re-projected so that q.s = 0).
Zero settings return the primitives unchanged (the same objects).
"""

import dataclasses
import math

import numpy as np

from screwlfd_drake import geometry


def _tilt_axis(s):
    x = np.array([1.0, 0.0, 0.0]) if abs(s[0]) < math.cos(math.radians(1.0)) else np.array([0.0, 1.0, 0.0])
    a = x - (x @ s) * s
    return a / np.linalg.norm(a)


def inject(primitives, config):
    """The primitives with config's pitch error and tilt (module docstring)."""
    e, tilt = float(config.pitch_error_fraction), math.radians(float(config.tilt_deg))
    if e == 0.0 and tilt == 0.0:
        return primitives
    out = []
    for p in primitives:
        s = np.asarray(p.s, float)
        q, h = np.asarray(p.q, float), p.h
        if tilt != 0.0:
            s = geometry.exp_so3(_tilt_axis(s) * tilt) @ s
            q = q - (q @ s) * s
        if p.kind == "screw":
            h = h * (1.0 + e)
        out.append(dataclasses.replace(p, s=s, q=q, h=h))
    return out
