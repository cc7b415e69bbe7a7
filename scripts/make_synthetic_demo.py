#!/usr/bin/env python
"""Write a synthetic kinesthetic demonstration made of known constant-screw motions.

    python scripts/make_synthetic_demo.py -o demo.npz [--seed N] [--motions K]
    python scripts/make_synthetic_demo.py --bundled      # rewrite screwlfd_drake/data/

The generator is screwlfd_drake.learning.synthetic (the tests use it too):
a free-space approach, contact above 2.5 N, K motions (random screws, pure
rotations and pure translations) with human-like speed profiles, dwells of
0.2-1 s between them, and 0.1 mm / 0.1 deg tremor. The true motion starts
are saved as `boundaries`, the first contact sample as `contact_onset`, and
the true screws are printed.
"""

import argparse
import sys

import numpy as np

from screwlfd_drake.demonstrations.demonstration import save_demonstration
from screwlfd_drake.learning.synthetic import (Motion, make_demonstration,
                                               random_demonstration)
from screwlfd_drake.paths import DATA_DIR

BUNDLED = DATA_DIR / "synthetic_demo.npz"


def bundled_motions():
    """The bundled demonstration: insert 15 mm, turn 60 deg about the tool axis
    through a point 5 mm off it, then a screw of 2 mm/rad for 45 deg."""
    return [
        Motion("translation", np.array([0.0, 0.0, 1.0]), np.zeros(3), float("inf"), 0.015, 1.5),
        Motion("screw", np.array([0.0, 0.0, 1.0]), np.array([0.005, 0.0, 0.0]), 0.0,
               np.deg2rad(60.0), 1.6),
        Motion("screw", np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.01, 0.0]), 0.002,
               np.deg2rad(45.0), 1.4),
    ]


def describe(truth):
    for k, m in enumerate(truth.motions):
        if m.kind == "translation":
            print(f"  motion {k + 1}: translation along {np.round(m.s, 3)} "
                  f"for {m.theta_end * 1e3:.1f} mm, starts at sample {truth.boundaries[k]}")
        else:
            print(f"  motion {k + 1}: screw s {np.round(m.s, 3)} q {np.round(m.q * 1e3, 1)} mm "
                  f"h {m.h * 1e3:.2f} mm/rad for {np.degrees(m.theta_end):.1f} deg, "
                  f"starts at sample {truth.boundaries[k]}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("-o", "--output", help="output .npz or .csv")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--motions", type=int, help="number of motions (default: random 1..4)")
    ap.add_argument("--retreat", action="store_true", help="end with a release and retreat")
    ap.add_argument("--bundled", action="store_true",
                    help=f"rewrite the bundled demonstration {BUNDLED.name}")
    args = ap.parse_args(argv)
    if args.bundled:
        demo, truth = make_demonstration(bundled_motions(), seed=1, retreat=True,
                                         dwell_s=(0.3, 0.6), approach_s=(1.0, 1.3))
        out = BUNDLED
    elif args.output:
        demo, truth = random_demonstration(args.seed, args.motions, retreat=args.retreat)
        out = args.output
    else:
        ap.error("give -o OUTPUT or --bundled")
    save_demonstration(demo, out)
    print(f"wrote {out}: {demo.num_samples} samples, {demo.duration:.1f} s, "
          f"contact onset at sample {truth.contact_onset}")
    describe(truth)
    return 0


if __name__ == "__main__":
    sys.exit(main())
