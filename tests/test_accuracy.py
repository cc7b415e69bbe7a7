"""The issue's accuracy requirement, on synthetic demonstrations with known screws.

At least 50 random sequences of 1 to 4 constant-screw motions (random axes,
points and pitches; pure translations and pure rotations) as a person
demonstrates them (`human_like_demonstration`): each motion starts smoothly
from rest with a variable-speed, minimum-jerk-like profile after a dwell of
0.1 to 0.4 s, under 0.1 mm / 0.1 deg tremor and white sensor noise; and
the earlier set (`random_demonstration`: min-jerk under a time warp, dwells
of 0.2 to 1 s). Boundary F1 at 0.2 s >= 0.95 over each set, and every
fitted primitive within 1 deg (axis direction), 1 mm (axis line) and
0.2 mm/rad (pitch) of the true one. Primitives are compared where they live
and act: in the EE frame at the motion's start (a constant screw has the
same coordinates in every EE frame along its motion), so the tremor of one
demonstrated pose does not enter the comparison. And an insertion whose
first second is 5-10x slower than the rest stays one segment (issue 10).
"""

import numpy as np
import pytest

from screwlfd_drake.learning.skill import learn
from screwlfd_drake.learning.synthetic import (human_like_demonstration, random_demonstration,
                                               slow_start_insertion)
from screwlfd_drake.evaluation.metrics import BoundaryMatch, score_segmentation

import os
NUM_SEQUENCES = int(os.environ.get("SCREWLFD_ACCURACY_SEQUENCES", "50"))


def line_distance(s1, q1, s2, q2):
    """Largest distance of each line's reference point from the other line (m)."""
    return max(np.linalg.norm(np.cross(q2 - q1, s1)), np.linalg.norm(np.cross(q1 - q2, s2)))


def overlap(a, b, c, d):
    return max(0, min(b, d) - max(a, c))


GENERATORS = {"human_like": human_like_demonstration, "min_jerk": random_demonstration}


@pytest.fixture(scope="module", params=list(GENERATORS))
def results(request):
    out = []
    for seed in range(NUM_SEQUENCES):
        demo, truth = GENERATORS[request.param](seed)
        skill, trace = learn(demo, return_trace=True)
        out.append((demo, truth, skill, trace))
    return out


def test_boundary_f1_at_0_2_s(results):
    total = BoundaryMatch(0, 0, 0)
    for demo, truth, skill, trace in results:
        sc = score_segmentation(trace.segments, truth.boundaries, demo.t, trace.contact, (0.2,))
        total = total + sc.matches[0.2]
    print(f"boundary F1@0.2s over {len(results)} sequences: {total.f1:.3f} "
          f"(P {total.precision:.3f}, R {total.recall:.3f}, {total.num_true} transitions)")
    assert total.num_true >= 50
    assert total.f1 >= 0.95


def test_fitted_screws_match_the_true_ones(results):
    worst = {"axis_deg": 0.0, "line_mm": 0.0, "pitch_mm_rad": 0.0}
    failures = []
    n = 0
    for demo, truth, skill, trace in results:
        segs = trace.segments
        for k, m in enumerate(truth.motions):
            a, b = truth.boundaries[k], truth.motion_ends[k]
            j = int(np.argmax([overlap(a, b, s, e) for s, e in segs]))
            prim = skill.primitives[j]
            ang = np.degrees(np.arccos(np.clip(prim.s @ m.s, -1, 1)))
            worst["axis_deg"] = max(worst["axis_deg"], ang)
            bad = prim.kind != m.kind or ang > 1.0
            if m.kind == "screw" and prim.kind == "screw":
                ld = line_distance(prim.s, prim.q, m.s, m.q) * 1e3
                dh = abs(prim.h - m.h) * 1e3
                worst["line_mm"] = max(worst["line_mm"], ld)
                worst["pitch_mm_rad"] = max(worst["pitch_mm_rad"], dh)
                bad = bad or ld > 1.0 or dh > 0.2
            n += 1
            if bad:
                failures.append((k, m.kind, prim.kind, round(ang, 3)))
    print(f"{n} motions; worst: axis {worst['axis_deg']:.3f} deg, line {worst['line_mm']:.3f} mm, "
          f"pitch {worst['pitch_mm_rad']:.3f} mm/rad")
    assert not failures, failures


@pytest.mark.parametrize("seed", range(5))
def test_an_insertion_with_a_slow_first_second_stays_one_segment(seed):
    demo, truth = slow_start_insertion(seed)
    skill, trace = learn(demo, return_trace=True)
    assert len(trace.segments) == 1, trace.segments
    prim = skill.primitives[0]
    assert prim.kind == "translation"
    assert np.degrees(np.arccos(np.clip(prim.s @ truth.motions[0].s, -1, 1))) < 1.0
