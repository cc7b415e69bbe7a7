"""How progress and primitives are shown to a user: one convention.

Progress theta of a translation primitive is metres, of a screw primitive
radians; a user sees millimetres and degrees. Primitives are numbered from 1
("primitive 1 of 2") wherever a person reads them; ports and logs keep the
0-based index.
"""

import math

UNIT = {"translation": "mm", "screw": "deg"}
_SCALE = {"translation": 1e3, "screw": 180.0 / math.pi}


def shown(kind, theta):
    """theta (m or rad) in the unit a user sees (mm or deg)."""
    return theta * _SCALE[kind]


def progress_text(kind, theta):
    """'25.0 mm' or '93.0 deg'; a bare number for an unknown kind."""
    if kind not in UNIT:
        return f"{theta:.4g}"
    return f"{shown(kind, theta):.1f} {UNIT[kind]}"


def primitive_label(k):
    """The name of 0-based primitive k: 'primitive 1'."""
    return f"primitive {k + 1}"
