"""Full trials on the simulated station: learned skills, forward and reverse.

Each test learns from a bundled teacher demonstration (seed 0), runs the
experiment YAML of its task and direction against a fixture whose pose
carries the seeded AprilTag-like error, and checks the TrialResult: the
task's own success check and, from an unfinished demonstration, progress
beyond the demonstrated end. The peg pair runs by default (a few tens of
seconds each); the rest is marked slow.

Known failures are marked `xfail(strict=True)` with the measured reason:
they fail the suite as soon as they start passing, so the mark is removed
with the fix (issue 5).
"""

import pytest

from screwlfd_drake.experiment import run_trial
from screwlfd_drake.experiment_config import load_experiment
from screwlfd_drake.paths import EXPERIMENTS_DIR


def trial(task, direction, unfinished=1.0, seed=1):
    e = load_experiment(EXPERIMENTS_DIR / f"{task}_{direction}.yaml")
    e.demonstration.unfinished = unfinished
    e.randomization_seed = seed
    return run_trial(e)


def check(result, unfinished):
    assert result.success, f"{result.reason} after {result.duration_s:.2f} s"
    if unfinished < 1.0:
        # From an unfinished demonstration the skill goes past its end.
        assert result.theta_reached[-1] > result.theta_demonstrated[-1]


def test_peg_reverse_complete():
    check(trial("peg", "reverse"), 1.0)


def test_peg_forward_complete():
    check(trial("peg", "forward"), 1.0)


# The rest, measured with seed 1 (see the report of issue 5): each fails for
# the reason given; most share one cause, the 6D admittance's translation
# channel oscillating against the station's contacts (with the translation
# correction switched off, lock reverse succeeds).
SLOW_KNOWN_FAILURES = [
    ("peg", "forward", 0.6, "stalls at 14 mm, task not done: the learned direction mixes the "
                            "teacher's 3-4 mm slide on the rim into the insertion"),
    ("peg", "reverse", 0.6, "stalls at 11.6 mm with 23.8 N: extracting along the same mixed direction"),
    ("lock", "forward", 1.0, "insertion blocked at 6.5 mm of 25 mm, the turn then trips the wrench limit"),
    ("lock", "forward", 0.6, "insertion blocked at 6.6 mm, task not done"),
    ("lock", "reverse", 1.0, "lateral oscillation (+-18 N) while turning back, wrench limit at 2.1 s "
                             "past the end stop"),
    ("lock", "reverse", 0.6, "wrench limit after 0.3 s"),
]


@pytest.mark.slow
@pytest.mark.parametrize("task, direction, unfinished", [
    pytest.param(t, d, u, marks=pytest.mark.xfail(strict=True, reason=why), id=f"{t}-{d}-{u}")
    for t, d, u, why in SLOW_KNOWN_FAILURES])
def test_trial_slow(task, direction, unfinished):
    check(trial(task, direction, unfinished), unfinished)
