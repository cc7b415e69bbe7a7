"""`screwlfd demo TASK`: record a simulated kinesthetic demonstration.

With `--bundled` it regenerates the seeded demonstrations shipped in
screwlfd_drake/data/ (TASK_SEED.npz, seeds 0-4) instead.
"""

from pathlib import Path

from screwlfd_drake.demonstrations.demonstration import save_demonstration
from screwlfd_drake.demonstrations.editing import truncate
from screwlfd_drake.errors import UserError
from screwlfd_drake.paths import DATA_DIR
from screwlfd_drake.display.progress import activated
from screwlfd_drake.station.replay import set_live_viewer
from screwlfd_drake.tasks import TASK_NAMES
from screwlfd_drake.teacher.demonstrate import record_demonstration
from screwlfd_drake.teacher.recorder import save_bundled

BUNDLED_SEEDS = range(5)
# The bar's bound until the recorder reports the teacher's own.
_BOUND_S = 40.0


def add_arguments(p):
    p.add_argument("task", choices=sorted(TASK_NAMES), help="the task to demonstrate")
    p.add_argument("--unfinished", type=float, metavar="FRACTION",
                   help="keep only this fraction (0, 1] of the contact phase")
    p.add_argument("--seed", type=int, default=0, help="varies the teacher's motion (default 0)")
    p.add_argument("-o", "--output", help="demonstration file to write (.npz or .csv)")
    p.add_argument("--html", help="also write a Meshcat replay of the demonstration here")
    p.add_argument("--meshcat", action="store_true",
                   help="serve a live Meshcat viewer while recording (prints its URL)")
    p.add_argument("--bundled", action="store_true",
                   help="regenerate the bundled demonstrations of TASK (seeds 0-4)")


def run(args):

    if args.unfinished is not None and not 0.0 < args.unfinished <= 1.0:
        raise UserError(f"--unfinished must be in (0, 1], got {args.unfinished}")
    if args.bundled and args.unfinished is not None:
        raise UserError("--bundled regenerates the complete bundled demonstrations; "
                        "--unfinished does not apply")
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
    set_live_viewer(args.meshcat)
    for seed, path in jobs:
        with activated(_BOUND_S, f"{args.task} demonstration (seed {seed})") as bar:
            demo, report = record_demonstration(args.task, seed,
                                                html=args.html if not args.bundled else None)
            bar.finish("recorded, task " + ("done" if report.success else "not done"),
                       report.duration_s)
        if not report.success:
            raise UserError(f"the {args.task} demonstration (seed {seed}) did not reach the "
                            f"task's success state; nothing written")
        if args.unfinished is not None:
            demo = truncate(demo, args.unfinished)
        if args.bundled:
            save_bundled(demo, path)
        else:
            save_demonstration(demo, path)
        print(f"{path}: {demo.num_samples} samples, {demo.t[-1]:.2f} s, {report.summary()}",
              flush=True)
    return 0
