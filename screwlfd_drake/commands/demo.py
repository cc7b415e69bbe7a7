"""`screwlfd demo TASK`: record a simulated kinesthetic demonstration.

With `--bundled` it regenerates the seeded demonstrations shipped in
screwlfd_drake/data/ (TASK_SEED.npz, seeds 0-4) instead.
"""

from pathlib import Path

from screwlfd_drake.errors import UserError
from screwlfd_drake.tasks import TASK_NAMES, task_info
from screwlfd_drake.teacher.demonstrate import record_demonstration
from screwlfd_drake.teacher.screw import demonstrate_screw
from screwlfd_drake.demonstrations.demonstration import save_demonstration
from screwlfd_drake.paths import DATA_DIR
from screwlfd_drake.demonstrations.editing import truncate
from screwlfd_drake.teacher.recorder import save_bundled

BUNDLED_SEEDS = range(5)


def _station_teacher(task):
    def demonstrate(seed, html):
        demo, report = record_demonstration(task, seed, html=html)
        return demo, report.success, (
            f"contact onset at sample {demo.contact_onset} ({report.onset_force_N:.1f} N), "
            f"peak {report.peak_force_N:.1f} N, simulated at {report.real_time_factor:.2f}x "
            "real time")
    return demonstrate


def _screw(seed, html):
    demo, rec = demonstrate_screw(seed, html=html)
    success = rec.station.task.forward_success(rec.station.plant, rec.plant_context)
    return demo, success, (f"{len(demo.grasp_intervals())} grasps, peak "
                           f"{demo.force_norm().max():.1f} N, simulated at "
                           f"{rec.real_time_factor:.2f}x real time")


# task -> demonstrate(seed, html) -> (Demonstration, success, summary line)
TEACHERS = {name: _station_teacher(name) if task_info(name).teacher_script else _screw
            for name in TASK_NAMES}


def add_arguments(p):
    p.add_argument("task", choices=sorted(TEACHERS), help="the task to demonstrate")
    p.add_argument("--unfinished", type=float, metavar="FRACTION",
                   help="keep only this fraction (0, 1] of the contact phase")
    p.add_argument("--seed", type=int, default=0, help="varies the teacher's motion (default 0)")
    p.add_argument("-o", "--output", help="demonstration file to write (.npz or .csv)")
    p.add_argument("--html", help="also write a Meshcat replay of the demonstration here")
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
    for seed, path in jobs:
        demo, success, summary = TEACHERS[args.task](
            seed, args.html if not args.bundled else None)
        if not success:
            raise UserError(f"the {args.task} demonstration (seed {seed}) did not reach the "
                            f"task's success state; nothing written")
        if args.unfinished is not None:
            demo = truncate(demo, args.unfinished)
        if args.bundled:
            save_bundled(demo, path)
        else:
            save_demonstration(demo, path)
        print(f"{path}: {demo.num_samples} samples, {demo.t[-1]:.2f} s, {summary}", flush=True)
    return 0
