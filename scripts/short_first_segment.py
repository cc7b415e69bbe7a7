"""Issue 10's peg case, constructed: a first primitive fitted on a short motion, tilted.

    PYTHONPATH=. python scripts/short_first_segment.py [--split-mm 3] [--tilt-deg 24]
        [--seed 1] [--duration 40]

Learns peg forward from teacher demonstration 0 (complete), splits its one
contact segment where the tool has moved --split-mm from the segment's start
(the slow start the issue's segmentation split off), fits each part with
fit_segment (so the first carries the evidence of its short motion), tilts
the first by --tilt-deg (learning.injection, the issue's measured 24 deg),
and runs one trial with controller.evidence at its defaults and one with
both bounds at inf (the controller of before). Prints each trial's outcome.
"""

import argparse
import copy
import dataclasses
import math

import numpy as np

from screwlfd_drake.learning.config import InjectionConfig
from screwlfd_drake.learning.injection import inject
from screwlfd_drake.learning.screw_fit import fit_segment
from screwlfd_drake.paths import EXPERIMENTS_DIR
from screwlfd_drake.trial.run import run_trial
from screwlfd_drake.trial.scenario import load_experiment
from screwlfd_drake.trial.skill_source import learn_experiment_skill


def split_skill(e, split_m, tilt_deg):
    skill, trace = learn_experiment_skill(e, return_trace=True)
    (a, b), = trace.segments
    t, R, p = trace.demo.t, trace.R, trace.p
    moved = np.linalg.norm(p[a:b] - p[a], axis=1)
    k = a + int(np.argmax(moved >= split_m))
    first, _ = fit_segment(t[a:k + 1], R[a:k + 1], p[a:k + 1], e.learning.screw_fit)
    rest, _ = fit_segment(t[k:b], R[k:b], p[k:b], e.learning.screw_fit)
    first, = inject([first], InjectionConfig(tilt_deg=tilt_deg))
    return dataclasses.replace(skill, primitives=[first, rest]), (a, k, b)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--split-mm", type=float, default=3.0)
    ap.add_argument("--tilt-deg", type=float, default=24.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--duration", type=float, default=40.0)
    args = ap.parse_args()
    e = load_experiment(EXPERIMENTS_DIR / "peg_forward.yaml")
    e.randomization_seed = args.seed
    e.simulation.duration_s = args.duration
    e.controller.supervisor.timeout_s = args.duration
    skill, (a, k, b) = split_skill(e, args.split_mm / 1000, args.tilt_deg)
    print(f"contact segment samples {a}-{b}, split at {k} ({(k - a) / 1000:.3f} s)")
    for i, pr in enumerate(skill.primitives):
        ev = pr.evidence
        print(f"primitive {i + 1}: {pr.kind}, s {np.round(pr.s, 3)}, theta_end {pr.theta_end * 1000:.2f} mm "
              f"in {pr.duration_s:.2f} s, uncertainty {math.degrees(ev.direction_uncertainty_rad):.1f} deg")
    for label, bound in (("evidence used (defaults)", None), ("evidence ignored (bounds inf)", math.inf)):
        ex = copy.deepcopy(e)
        if bound is not None:
            ex.controller.evidence.max_insertion_uncertainty_rad = bound
            ex.controller.evidence.max_first_translation_uncertainty_rad = bound
        r = run_trial(ex, skill)
        print(f"{label}: success {r.success}, {r.reason}, {r.duration_s:.2f} s simulated, "
              f"reached {[round(x * 1000, 2) for x in r.theta_reached]} mm of "
              f"{[round(x * 1000, 2) for x in r.theta_demonstrated]}, peak |F| {r.peak_force_N:.1f} N, "
              f"{r.wall_time_s:.0f} s wall", flush=True)


if __name__ == "__main__":
    main()
