"""The `screwlfd` command line.

Each subcommand lives in `screwlfd_drake/commands/<name>.py` and provides
`add_arguments(parser)` and `run(args) -> int`. Modules are imported only
when their command runs, so `screwlfd learn` never pays for importing the
simulation stack.
"""

import argparse
import importlib
import sys

from screwlfd_drake import __version__
from screwlfd_drake.errors import UserError

# name -> one-line help; the module is screwlfd_drake.commands.<name>.
COMMANDS = {
    "quickstart": "the main job on the bundled default demonstration",
    "demo": "record a simulated kinesthetic demonstration of a task",
    "record": "record a kinesthetic demonstration on the robot (--hardware)",
    "segment": "segment the contact phase of a demonstration",
    "learn": "learn a forward+reverse skill from one demonstration",
    "inspect": "print the primitives of a skill file",
    "run": "simulate one experiment YAML",
    "evaluate": "run a sweep of experiments and write tables and plots",
    "diagram": "export the Drake diagram of an experiment as Graphviz",
    "bench": "measure the performance figures",
}


def _load(name):
    return importlib.import_module(f"screwlfd_drake.commands.{name}")


def build_parser(argv):
    parser = argparse.ArgumentParser(prog="screwlfd", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"screwlfd {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    wanted = next((a for a in argv if not a.startswith("-")), None)
    for name, help_text in COMMANDS.items():
        p = sub.add_parser(name, help=help_text, description=help_text)
        # Only the chosen command's module is imported (argument setup included).
        if name == wanted:
            try:
                _load(name).add_arguments(p)
            except ModuleNotFoundError as e:
                if e.name == f"screwlfd_drake.commands.{name}":
                    raise UserError(f"command '{name}' is not implemented yet") from None
                raise
    return parser


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    try:
        parser = build_parser(argv)
        args = parser.parse_args(argv)
        if args.command is None:
            parser.print_help()
            return 2
        return int(_load(args.command).run(args) or 0)
    except UserError as e:
        print(f"screwlfd: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("screwlfd: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
