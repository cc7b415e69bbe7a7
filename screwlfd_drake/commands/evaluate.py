"""`screwlfd evaluate SWEEP.yaml -o report/`: run a sweep, write tables, CSV and a plot.

    screwlfd evaluate SWEEP.yaml -o DIR [--backend local|ray [--address ADDR]] [--retry-errors]
    screwlfd evaluate --report-only DIR
    screwlfd evaluate SWEEP.yaml -o DIR --plan

The sweep kinds and their files: evaluation/sweeps.py. The report files are
written after the sweep has run, each one atomically: a failed run leaves an
existing report as it was. A trial sweep also appends every finished trial
to DIR/trials.jsonl as it finishes; running the same command again runs
only the trials not there yet (--retry-errors: the crashed ones too), and
--report-only rebuilds the report from those rows at any point, and --plan
says what the command would run (nothing is run or written).
"""

import sys
from pathlib import Path

from screwlfd_drake.demonstrations.atomic_write import atomic_write
from screwlfd_drake.errors import UserError


def add_arguments(p):
    p.add_argument("sweep", nargs="?", metavar="SWEEP.yaml", help="the sweep to run (see experiments/)")
    p.add_argument("-o", "--output", metavar="DIR",
                   help="report directory (created if missing; its parent must exist)")
    p.add_argument("--report-only", metavar="DIR",
                   help="rebuild the report of a trial sweep in DIR from its trials.jsonl")
    p.add_argument("--backend", choices=("local", "ray"), default="local",
                   help="where trials run: worker processes here (default) or a Ray cluster")
    p.add_argument("--address", metavar="ADDR",
                   help="with --backend ray: the cluster (e.g. auto, HEAD:6379, "
                        "ray://HEAD:10001); default a local Ray")
    p.add_argument("--retry-errors", action="store_true",
                   help="run again the trials of DIR/trials.jsonl that crashed")
    p.add_argument("--plan", action="store_true",
                   help="print what a trial sweep would run into DIR, and run nothing")


def _output_dir(path):
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise UserError(f"{out}: exists and is not a directory")
    if not out.exists() and not out.parent.is_dir():
        raise UserError(f"{out}: its parent directory {out.parent} does not exist")
    return out


def _write(out, files):
    try:
        out.mkdir(exist_ok=True)
    except OSError as e:
        raise UserError(f"cannot create {out}: {e.strerror}") from None
    for name, (data, binary) in files.items():
        atomic_write(out / name, lambda f, d=data: f.write(d), binary=binary)
    print(f"wrote {', '.join(str(out / n) for n in files)}", file=sys.stderr)


def run(args):
    from screwlfd_drake.evaluation.sweeps import SWEEP_KINDS, load_sweep, trial_report_only

    if args.report_only:
        if args.sweep or args.output:
            raise UserError("--report-only DIR takes no SWEEP.yaml and no -o")
        out = Path(args.report_only)
        if not out.is_dir():
            raise UserError(f"{out}: no such directory")
        _write(out, trial_report_only(out))
        return 0
    if not args.sweep or not args.output:
        raise UserError("give SWEEP.yaml and -o DIR (or --report-only DIR)")
    if args.address and args.backend != "ray":
        raise UserError("--address is for --backend ray")
    kind, sweep = load_sweep(args.sweep)
    out = _output_dir(args.output)  # checked before the sweep runs
    if args.plan:
        if kind != "trials":
            raise UserError("--plan is for trial sweeps (kind: trials)")
        from screwlfd_drake.evaluation.trial_rows import FILE_NAME, read_rows
        from screwlfd_drake.evaluation.trials import plan_text
        print(plan_text(sweep, read_rows(out / FILE_NAME), args.retry_errors))
        return 0
    options = {"retry_errors": args.retry_errors}
    if kind == "trials":
        from screwlfd_drake.evaluation.backends import make_backend
        options["backend"] = make_backend(args.backend, sweep.workers, args.address)
    elif args.backend != "local" or args.retry_errors:
        raise UserError("--backend and --retry-errors are for trial sweeps")
    command = f"screwlfd evaluate {args.sweep} -o {args.output}"
    files = SWEEP_KINDS[kind][2](sweep, out, command, options)
    _write(out, files)
    return 0
