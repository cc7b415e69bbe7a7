"""`screwlfd demo TASK`: record a simulated kinesthetic demonstration.

With `--bundled` it regenerates the seeded demonstrations shipped in
screwlfd_drake/data/ (TASK_SEED.npz, seeds 0-4) instead.
"""

from pathlib import Path

from screwlfd_drake.errors import UserError

BUNDLED_SEEDS = range(5)


def add_arguments(p):
    p.add_argument("task", choices=["peg", "lock"], help="the task to demonstrate")
    p.add_argument("--unfinished", type=float, metavar="FRACTION",
                   help="keep only this fraction (0, 1] of the contact phase")
    p.add_argument("--seed", type=int, default=0, help="varies the teacher's motion (default 0)")
    p.add_argument("-o", "--output", help="demonstration file to write (.npz or .csv)")
    p.add_argument("--html", help="also write a Meshcat replay of the demonstration here")
    p.add_argument("--bundled", action="store_true",
                   help="regenerate the bundled demonstrations of TASK (seeds 0-4)")


def _save_compact(demo, path):
    """The bundled files: the .npz format with float32 samples (a quarter of
    the size after compression; 1 ms and 0.1 um resolution are kept)."""
    import numpy as np
    from screwlfd_drake.demonstration import atomic_write

    data = {k: np.asarray(getattr(demo, k), np.float32)
            for k in ("t", "p_WE", "quat_WE", "force_E", "torque_E")}
    data["boundaries"] = np.asarray(demo.boundaries, np.int64)
    data["contact_onset"] = np.int64(demo.contact_onset)
    atomic_write(path, lambda f: np.savez_compressed(f, **data), binary=True)


def run(args):
    from screwlfd_drake.demonstration import save_demonstration
    from screwlfd_drake.paths import DATA_DIR
    from screwlfd_drake.teacher import record_demonstration

    if args.unfinished is not None and not 0.0 < args.unfinished <= 1.0:
        raise UserError(f"--unfinished must be in (0, 1], got {args.unfinished}")
    if args.bundled:
        jobs = [(seed, DATA_DIR / f"{args.task}_{seed}.npz") for seed in BUNDLED_SEEDS]
    elif args.output:
        if Path(args.output).suffix.lower() not in (".npz", ".csv"):
            raise UserError(f"{args.output}: unknown demonstration format (use .npz or .csv)")
        jobs = [(args.seed, Path(args.output))]
    else:
        raise UserError("give -o FILE (or --bundled)")
    # Fail before a run of many seconds, not after it.
    for target in [p for _, p in jobs] + ([Path(args.html)] if args.html else []):
        if not target.resolve().parent.is_dir():
            raise UserError(f"cannot write {target}: no directory {target.parent}")
    for seed, path in jobs:
        demo, report = record_demonstration(args.task, seed, unfinished=args.unfinished,
                                            html=args.html if not args.bundled else None)
        if not report.success:
            raise UserError(f"the {args.task} demonstration (seed {seed}) did not reach the "
                            f"task's success state; nothing written")
        if args.bundled:
            _save_compact(demo, path)
        else:
            save_demonstration(demo, path)
        print(f"{path}: {demo.num_samples} samples, {demo.t[-1]:.2f} s, contact onset at "
              f"sample {demo.contact_onset} ({report.onset_force_N:.1f} N), peak "
              f"{report.peak_force_N:.1f} N, simulated at {report.real_time_factor:.2f}x real time")
    return 0
