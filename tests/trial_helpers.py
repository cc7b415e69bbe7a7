"""Shared by the full-trial tests: an experiment of a task and direction, and the checks."""

from screwlfd_drake.trial.scenario import load_experiment
from screwlfd_drake.paths import EXPERIMENTS_DIR

# Set by `pytest --diff-ik KIND` (tests/conftest.py); None keeps the YAML's.
DIFF_IK = None


def experiment(task, direction, unfinished=1.0, seed=1):
    """The bundled experiment YAML of the task and direction, demonstration cut and seed set."""
    e = load_experiment(EXPERIMENTS_DIR / f"{task}_{direction}.yaml")
    e.demonstration.unfinished = unfinished
    e.randomization_seed = seed
    if DIFF_IK is not None:
        e.controller.diff_ik = DIFF_IK
    return e


def check(result, unfinished):
    """The task's own success check; from an unfinished demonstration also progress past its end."""
    print(f"diff_ik {DIFF_IK or 'as in the YAML'}: {result.summary()}")  # shown by `pytest -m slow -rA`: the figures behind the verdict
    assert result.success, f"{result.reason} after {result.duration_s:.2f} s"
    if unfinished < 1.0:
        assert result.theta_reached[-1] > result.theta_demonstrated[-1]

