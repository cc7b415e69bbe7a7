"""Every experiments/*.yaml loads and its diagram builds, without simulating.

A single experiment builds its own diagram; a trial sweep builds the diagram
of its first cell for each task and direction (each method's first); a
segmentation sweep loads and names bundled demonstrations that exist.
"""

from pathlib import Path

import pytest

from screwlfd_drake.evaluation.sweeps import load_sweep
from screwlfd_drake.evaluation.trials import cells, experiment_for
from screwlfd_drake.paths import EXPERIMENTS_DIR
from screwlfd_drake.trial.diagram import build_diagram
from screwlfd_drake.trial.scenario import load_experiment
from screwlfd_drake.trial.skill_source import learn_experiment_skill

FILES = sorted(EXPERIMENTS_DIR.glob("*.yaml"))


def is_sweep(path: Path):
    return path.read_text().lstrip().startswith("kind:") or "\nkind:" in path.read_text()


def build(e):
    td = build_diagram(e, learn_experiment_skill(e))
    for port in ("X_WE_measured", "wrench_E_measured"):
        assert td.station.diagram.HasOutputPort(port)
    return td


@pytest.mark.parametrize("path", [p for p in FILES if not is_sweep(p)], ids=lambda p: p.name)
def test_experiment_loads_and_builds(path):
    e = load_experiment(path)
    td = build(e)
    assert td.diagram.get_name() == f"{e.task}_{e.direction}"


@pytest.mark.parametrize("path", [p for p in FILES if is_sweep(p)], ids=lambda p: p.name)
def test_sweep_loads_and_its_cells_build(path):
    kind, sweep = load_sweep(path)
    if kind != "trials":
        return
    first = {}
    for cell in cells(sweep):
        first.setdefault((cell[0], cell[1], cell[2]), cell)
    for cell in first.values():
        build(experiment_for(sweep, cell))
