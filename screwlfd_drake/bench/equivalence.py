"""Behaviour check for speed work: short trials of two trees, compared sample by sample.

    PYTHONPATH=TREE python screwlfd_drake/bench/equivalence.py dump OUT.npz
    python screwlfd_drake/bench/equivalence.py compare A.npz B.npz [--tol 1e-12]

`dump` runs, with the package of TREE (any commit: run as a file, not with -m), each trial of TRIALS (bundled
demonstration 0, fixture seed 1, the duration cut to a few simulated
seconds, log every 1 ms) and stores its TrialResult log, outcome and the
root context's final discrete state (plant included). `compare` prints
the largest absolute difference of each differing array (NaN equal to NaN)
and exits 1 if any is above --tol (0: bit-identical). The script only reads the trial API that
both trees share (trial/run.py), so it can run against an older commit by
importing that commit's package.
"""

import argparse
import sys

import numpy as np

# (task, direction, simulated seconds): every task forward, lock and screw reverse,
# long enough to reach contact in the forward trials.
TRIALS = [("peg", "forward", 10.0), ("battery", "forward", 6.0), ("lock", "forward", 10.0),
          ("screw", "forward", 3.0), ("peg", "reverse", 3.0), ("lock", "reverse", 3.0),
          ("screw", "reverse", 3.0)]


def _run(task, direction, seconds):
    from screwlfd_drake.paths import EXPERIMENTS_DIR
    from screwlfd_drake.trial import run as trial_run
    from screwlfd_drake.trial.scenario import load_experiment

    e = load_experiment(EXPERIMENTS_DIR / f"{task}_{direction}.yaml")
    e.demonstration.teacher_seed = 0
    e.randomization_seed = 1
    e.simulation.duration_s = seconds
    e.simulation.log_period_s = 1e-3
    e.controller.supervisor.timeout_s = seconds
    final = {}
    original = trial_run.judge_simulated

    def judge(td, skill, context, wall, released):
        values = context.get_discrete_state()
        final["state"] = np.concatenate([values.get_vector(i).CopyToVector()
                                         for i in range(values.num_groups())])
        return original(td, skill, context, wall, released)

    trial_run.judge_simulated = judge
    try:
        result = trial_run.run_trial(e)
    finally:
        trial_run.judge_simulated = original
    out = {f"log/{k}": np.asarray(v) for k, v in result.log.items()}
    out["state"] = final["state"]
    out["outcome"] = np.array([float(result.success), result.duration_s, result.peak_force_N,
                               result.peak_torque_Nm] + list(result.theta_reached))
    return out, result


def dump(path):
    data = {}
    for task, direction, seconds in TRIALS:
        out, result = _run(task, direction, seconds)
        print(f"{task} {direction}: {result.reason}, modes {sorted(set(out['log/mode'].tolist()))}, "
              f"{result.wall_time_s:.1f} s wall", flush=True)
        data.update({f"{task}_{direction}/{k}": v for k, v in out.items()})
    np.savez_compressed(path, **data)


def compare(path_a, path_b, tol, verbose=False):
    a, b = np.load(path_a), np.load(path_b)
    worst = 0.0
    for key in sorted(set(a.files) | set(b.files)):
        if key not in a.files or key not in b.files or a[key].shape != b[key].shape:
            print(f"{key}: missing or shape differs")
            worst = np.inf
            continue
        x, y = a[key].astype(float), b[key].astype(float)
        same_nan = np.isnan(x) & np.isnan(y)
        diff = np.where(same_nan, 0.0, np.abs(x - y))
        diff = float(np.max(np.where(np.isnan(diff), np.inf, diff), initial=0.0))
        worst = max(worst, diff)
        if diff > 0 or verbose:
            print(f"{key}: max |diff| {diff:.3g}")
    print(f"{len(a.files)} arrays compared, worst max |diff| {worst:.3g} (tolerance {tol:g})")
    return 0 if worst <= tol else 1


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    d = sub.add_parser("dump")
    d.add_argument("out")
    c = sub.add_parser("compare")
    c.add_argument("a")
    c.add_argument("b")
    c.add_argument("--tol", type=float, default=0.0)
    c.add_argument("--verbose", action="store_true", help="print every array, not only differing ones")
    args = parser.parse_args(argv)
    if args.command == "dump":
        dump(args.out)
        return 0
    return compare(args.a, args.b, args.tol, args.verbose)


if __name__ == "__main__":
    sys.exit(main())
