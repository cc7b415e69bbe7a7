#!/usr/bin/env python
"""Trials of one experiment, a JSON line each, for a loop over teacher seeds,
cuts and settings without a sweep file.

    python scripts/run_trials.py EXPERIMENT.yaml SEED [SEED ...] [--teacher S] [--unfinished F]
                                 [--set a.b=v ...]

--set overrides one field of the experiment (controller.probing.load_threshold=0.2;
booleans true/false). The development figures of decisions E19-E21 came from
it, e.g. `for t in $(seq 5 19); do python scripts/run_trials.py
experiments/battery_reverse.yaml 1 --teacher $t; done`.
"""

import argparse
import json
import time

from screwlfd_drake.trial.run import run_trial
from screwlfd_drake.trial.scenario import DemonstrationSource, load_experiment, validate


def configured_experiment(path, seed=None, teacher=None, unfinished=None, sets=()):
    """The experiment file with the seed, demonstration and field overrides applied."""
    e = load_experiment(path)
    if seed is not None:
        e.randomization_seed = seed
    if teacher is not None or unfinished is not None:
        d = e.demonstration
        e.demonstration = DemonstrationSource(
            file=d.file if teacher is None else "",
            teacher_seed=d.teacher_seed if teacher is None else teacher,
            unfinished=d.unfinished if unfinished is None else unfinished)
    for item in sets:
        name, text = item.split("=", 1)
        *parents, leaf = name.split(".")
        obj = e
        for part in parents:
            obj = getattr(obj, part)
        old = getattr(obj, leaf)
        setattr(obj, leaf, text == "true" if isinstance(old, bool) else type(old)(text))
    return validate(e)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("experiment")
    ap.add_argument("seeds", type=int, nargs="+")
    ap.add_argument("--teacher", type=int)
    ap.add_argument("--unfinished", type=float)
    ap.add_argument("--set", action="append", default=[], metavar="a.b=v")
    a = ap.parse_args()
    for seed in a.seeds:
        e = configured_experiment(a.experiment, seed, a.teacher, a.unfinished, a.set)
        t0 = time.time()
        r = run_trial(e)
        print(json.dumps({"teacher": e.demonstration.teacher_seed, "unfinished": e.demonstration.unfinished,
                          "seed": seed, "success": r.success, "reason": r.reason,
                          "duration_s": round(r.duration_s, 2), "peak_force_N": round(r.peak_force_N, 1),
                          "wall_s": round(time.time() - t0, 1)}), flush=True)


if __name__ == "__main__":
    main()
