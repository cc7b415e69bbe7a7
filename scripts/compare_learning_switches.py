#!/usr/bin/env python
"""The skills learned with and without the cut-demonstration rules (decisions L11, L12).

    python scripts/compare_learning_switches.py [TASK ...]

For teacher seeds 0-4 and 20-24 of each task (recorded and cached on first
use), complete and cut: every demonstration whose primitives (kind, extent
in mm or deg, duration in s) differ between the rules off and on, both
lists. A demonstration not printed learns the same skill either way.
"""

import sys

import numpy as np

from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.demonstrations.editing import truncate
from screwlfd_drake.learning.config import LearningConfig, ScrewFitConfig, SegmentationConfig
from screwlfd_drake.learning.skill import learn
from screwlfd_drake.teacher.cache import teacher_demonstration_path

SEEDS = [0, 1, 2, 3, 4, 20, 21, 22, 23, 24]
CUTS = {"peg": [1.0, 0.5, 0.6, 0.75, 0.9], "battery": [1.0, 0.75, 0.8, 0.85],
        "lock": [1.0, 0.5, 0.6, 0.65], "screw": [1.0, 0.5, 0.7]}
RULES_OFF = LearningConfig(cut_in_free_slide=False, begun_end_speed=False,
                           segmentation=SegmentationConfig(keep_begun_end=False),
                           screw_fit=ScrewFitConfig(translation_by_resolution=False))


def describe(skill):
    def extent(p):
        return float(np.degrees(p.theta_end) if p.kind == "screw" else p.theta_end * 1e3)
    return [(p.kind, round(extent(p), 1), round(p.duration_s, 2)) for p in skill.primitives]


def main(tasks):
    for task in tasks:
        for seed in SEEDS:
            demo = load_demonstration(teacher_demonstration_path(task, seed, quiet=True))
            for fraction in CUTS[task]:
                cut = truncate(demo, fraction)
                off, on = describe(learn(cut, RULES_OFF)), describe(learn(cut))
                if off != on:
                    print(f"{task} teacher {seed} cut {fraction}: off {off}", flush=True)
                    print(f"    on  {on}", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:] or list(CUTS))
