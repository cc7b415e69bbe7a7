"""Python entry points that are commands underneath (see the package docstring)."""

import argparse
import importlib


def _command(name, argv):
    """Runs `screwlfd NAME ARGV...` in-process; a UserError propagates (no exit)."""
    module = importlib.import_module(f"screwlfd_drake.commands.{name}")
    parser = argparse.ArgumentParser(prog=f"screwlfd {name}")
    module.add_arguments(parser)
    return int(module.run(parser.parse_args([str(a) for a in argv])) or 0)


def evaluate(sweep_path, out_dir):
    """Runs a sweep YAML as `screwlfd evaluate SWEEP -o OUT_DIR`; returns its exit status."""
    return _command("evaluate", [sweep_path, "-o", out_dir])
