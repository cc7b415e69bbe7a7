#!/usr/bin/env python
"""Our fitted screw primitives beside the twist baseline's start-to-end twists.

    python scripts/compare_twist_fit.py [TASK ...]

For each task's bundled demonstration 0, complete and cut as in
experiments/paper_tables.yaml: every primitive's kind, axis, point, pitch and
extent, ours then the twist baseline's, and the angle between their axes.
"""

import sys

import numpy as np

from screwlfd_drake.baselines.twist_primitives import twist_skill
from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.demonstrations.editing import truncate
from screwlfd_drake.learning.skill import learn
from screwlfd_drake.paths import DATA_DIR

CUTS = {"peg": 0.6, "battery": 0.8, "lock": 0.6, "screw": 0.6}


def describe(p):
    pitch = "inf" if not np.isfinite(p.h) else f"{p.h * 2 * np.pi * 1e3:.3f} mm/rev"
    extent = (f"{np.rad2deg(p.theta_end):.1f} deg" if p.kind == "screw"
              else f"{p.theta_end * 1e3:.1f} mm")
    return (f"{p.kind:11s} s={np.round(p.s, 3)} q={np.round(np.asarray(p.q) * 1e3, 2)} mm "
            f"pitch {pitch}, {extent}")


def main(tasks):
    for task in tasks:
        for fraction in (1.0, CUTS[task]):
            demo = load_demonstration(DATA_DIR / f"{task}_0.npz")
            if fraction < 1.0:
                demo = truncate(demo, fraction)
            skill, trace = learn(demo, return_trace=True)
            print(f"== {task}, {fraction:.0%} of the contact phase")
            for k, (ours, twist) in enumerate(zip(skill.primitives, twist_skill(skill, trace).primitives)):
                angle = np.rad2deg(np.arccos(np.clip(abs(np.dot(ours.s, twist.s)), 0.0, 1.0)))
                print(f"  {k + 1} ours : {describe(ours)}\n    twist: {describe(twist)}"
                      f"  (axes {angle:.2f} deg apart)")


if __name__ == "__main__":
    main(sys.argv[1:] or list(CUTS))
