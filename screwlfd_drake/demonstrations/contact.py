"""Contact onset from the measured force, and the alignment check at onset.

Onset is the first sample whose force norm reaches the threshold
(paper_parameters.yaml contact_detection.force_threshold_N = 2.5 N). The alignment
check compares the motion direction over a short window before the onset with
the one after it.

The paper: "If the directions remain consistent (i.e., high cosine
similarity) while significant contact force is measured, the intended motion
is considered blocked by misalignment." The two conditions are read at two
different times. What the demonstration can tell is the first: the intended
motion continues through the contact (an insertion along the approach), so
the skill is flagged `needs_alignment` on the cosine alone. The second is an
execution-time condition: contact (>= 2.5 N) with the flag set is the
blocked motion, and the executor re-aligns the approach axis and runs the
spiral search, which ends by itself once the axial force drops (an aligned
start costs a short search). Requiring significant force in the
demonstration's window as well made the flag depend on how lightly the
person touched: the bundled lock demonstration (cosine 1.0, a 2-3 N touch)
was never flagged, and no forward trial ever searched, though every seeded
fixture error (1.1-6.5 mm) exceeds the clearance.
"""

from dataclasses import dataclass

import numpy as np

from screwlfd_drake.errors import UserError

FORCE_THRESHOLD_N = 2.5
STOPPED_FRACTION = 0.25   # after-window motion below this share of the approach's: stopped
OPPOSING_COSINE = 0.25    # cos 75 deg: a force this close to head-on blocks the approach


def _force_norm(force_E):
    return np.linalg.norm(np.asarray(force_E, dtype=float), axis=-1)


def no_contact_message(threshold_n):
    return f"no contact detected above {threshold_n:g} N — is force_E in newtons?"


def contact_onset_index(force_E, threshold_n=None):
    """Index of the first sample with |force_E| >= threshold; UserError if none."""
    threshold_n = FORCE_THRESHOLD_N if threshold_n is None else float(threshold_n)
    above = _force_norm(force_E) >= threshold_n
    if not above.any():
        raise UserError(no_contact_message(threshold_n))
    return int(np.argmax(above))


def last_contact_index(force_E, threshold_n=None):
    """Index of the last sample with |force_E| >= threshold; UserError if none."""
    threshold_n = FORCE_THRESHOLD_N if threshold_n is None else float(threshold_n)
    above = _force_norm(force_E) >= threshold_n
    if not above.any():
        raise UserError(no_contact_message(threshold_n))
    return int(len(above) - 1 - np.argmax(above[::-1]))


@dataclass(frozen=True)
class Alignment:
    """Result of the alignment check at contact onset.

    needs_alignment: the motion kept its direction through the onset (in
    execution, contact then means blocked by misalignment: spiral search);
    cosine: cosine of the mean motion directions before and after the onset;
    approach_axis_W: unit approach direction before onset, world frame;
    approach_axis_E: the same in the EE frame at onset.
    """

    needs_alignment: bool
    cosine: float
    approach_axis_W: np.ndarray
    approach_axis_E: np.ndarray


def _window_direction(p, a, b):
    d = p[min(b, len(p) - 1)] - p[max(a, 0)]
    n = np.linalg.norm(d)
    return d / n if n > 0 else np.zeros(3), n


def alignment_check(t, p_WE, R_WE, force_E, onset, window_s=0.1, cos_threshold=0.9,
                    min_motion_m=2e-4, threshold_n=None, min_motion_after_m=1e-3):
    """Compare short-window motion directions before and after the onset.

    The window before is [onset - window, onset]; the one after is
    [onset, onset + window]. If the EE moves less than min_motion_after_m
    (or a quarter of the approach's motion) after the onset, its direction
    is the hand's tremor and give, not the motion's, and the cosine is
    reported as 1 when the force at onset points against the approach (the
    motion is blocked), else 0. (At 0.2 mm, the tremor's direction decided:
    5 of the 10 peg teacher demonstrations 0-4 and 20-24 came out
    unflagged, decisions L10.)
    needs_alignment is cosine >= cos_threshold (see the module docstring
    for why the force is not required again here).
    """
    threshold_n = FORCE_THRESHOLD_N if threshold_n is None else float(threshold_n)
    t = np.asarray(t, dtype=float)
    p = np.asarray(p_WE, dtype=float)
    dt = float(np.median(np.diff(t)))
    w = max(2, int(round(window_s / dt)))
    d_before, n_before = _window_direction(p, onset - w, onset)
    if n_before < min_motion_m:  # no approach motion: use the longer history
        d_before, n_before = _window_direction(p, 0, onset)
    d_after, n_after = _window_direction(p, onset, onset + w)
    # Stopped relative to the approach: at a rim the remaining motion is the
    # hand's give and tremor, whose direction says nothing.
    if n_after >= max(min_motion_m, min_motion_after_m, STOPPED_FRACTION * n_before):
        cosine = float(d_before @ d_after)
    else:
        # Blocked outright: motion stops while the force opposes the approach,
        # within 75 deg of head-on (a touch on a chamfer or a rim's edge
        # pushes back obliquely: the peg teacher's seed 2 at 63 deg).
        R0 = np.asarray(R_WE[onset])
        f_W = R0 @ np.asarray(force_E[onset], dtype=float)
        cosine = 1.0 if -(f_W @ d_before) >= OPPOSING_COSINE * np.linalg.norm(f_W) else 0.0
    axis_E = np.asarray(R_WE[onset]).T @ d_before
    return Alignment(needs_alignment=bool(cosine >= cos_threshold),
                     cosine=cosine, approach_axis_W=d_before, approach_axis_E=axis_E)
