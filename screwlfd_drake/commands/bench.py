"""`screwlfd bench`: the performance figures, one section per benchmark module."""

import importlib
import platform
import time

from screwlfd_drake.bench import SECTIONS
from screwlfd_drake.bench.calibration import calibration_rows
from screwlfd_drake.errors import UserError


def add_arguments(p):
    p.add_argument("--only", choices=SECTIONS, action="append",
                   help="run only this section (repeatable)")
    p.add_argument("--quick", action="store_true",
                   help="fewer repetitions (for a smoke test)")
    p.add_argument("-o", "--output", help="also write the report as markdown here")


def run(args):
    if args.output:
        from pathlib import Path
        out = Path(args.output)
        if out.is_dir() or not out.parent.is_dir():
            raise UserError(f"cannot write {out}: " + ("it is a folder" if out.is_dir() else
                                                      f"folder {out.parent} does not exist"))
    sections = args.only or SECTIONS
    lines = [f"# screwlfd bench ({time.strftime('%Y-%m-%d %H:%M')})", "",
             f"machine: {platform.machine()}, {platform.processor() or 'cpu'}, "
             f"python {platform.python_version()}", ""]
    print("\n".join(lines), flush=True)
    for name in sections:
        try:
            mod = importlib.import_module(f"screwlfd_drake.bench.{name}")
        except ModuleNotFoundError as e:
            if e.name == f"screwlfd_drake.bench.{name}":
                print(f"## {name}\n\n(not implemented yet)\n", flush=True)
                lines += [f"## {name}", "", "(not implemented yet)", ""]
                continue
            raise
        print(f"## {mod.TITLE}\n", flush=True)
        # Each section's own calibration: the load of a shared machine drifts
        # between sections.
        rows = calibration_rows() + mod.run(quick=args.quick)
        block = ["| figure | value |", "|---|---|"] + [f"| {k} | {v} |" for k, v in rows]
        print("\n".join(block) + "\n", flush=True)
        lines += [f"## {mod.TITLE}", ""] + block + [""]
    if args.output:
        try:
            with open(args.output, "w") as f:
                f.write("\n".join(lines) + "\n")
        except OSError as e:
            raise UserError(f"cannot write {args.output}: {e.strerror}") from None
    return 0
