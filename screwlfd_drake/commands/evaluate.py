"""`screwlfd evaluate SWEEP.yaml -o report/`: run a sweep, write tables, CSV and a plot.

The sweep kinds and their files: evaluation/sweeps.py. Every output file is
written only after the whole sweep has run, each one atomically: a failed or
interrupted run leaves an existing report as it was.
"""

import sys
from pathlib import Path

from screwlfd_drake.demonstrations.atomic_write import atomic_write
from screwlfd_drake.errors import UserError
from screwlfd_drake.evaluation.sweeps import SWEEP_KINDS, load_sweep


def add_arguments(p):
    p.add_argument("sweep", metavar="SWEEP.yaml", help="the sweep to run (see experiments/)")
    p.add_argument("-o", "--output", required=True, metavar="DIR",
                   help="report directory (created if missing; its parent must exist)")


def _output_dir(path):
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise UserError(f"{out}: exists and is not a directory")
    if not out.exists() and not out.parent.is_dir():
        raise UserError(f"{out}: its parent directory {out.parent} does not exist")
    return out


def run(args):
    kind, sweep = load_sweep(args.sweep)
    out = _output_dir(args.output)  # checked before the sweep runs, created after
    command = f"screwlfd evaluate {args.sweep} -o {args.output}"
    files = SWEEP_KINDS[kind][2](sweep, out, command)
    try:
        out.mkdir(exist_ok=True)
    except OSError as e:
        raise UserError(f"cannot create {out}: {e.strerror}") from None
    for name, (data, binary) in files.items():
        atomic_write(out / name, lambda f, d=data: f.write(d), binary=binary)
    print(f"wrote {', '.join(str(out / n) for n in files)}", file=sys.stderr)
    return 0
