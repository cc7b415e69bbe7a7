"""Full peg trials on the simulated station: learned skills, forward and reverse.

Each test learns from a bundled teacher demonstration (seed 0), runs the
experiment YAML of its task and direction against a fixture whose pose
carries the seeded AprilTag-like error, and checks the TrialResult: the
task's own success check and, from an unfinished demonstration, progress
beyond the demonstrated end. The peg pair (forward complete, reverse
unfinished) runs by default (a few tens of seconds each); the rest is marked
slow.

Known failures are marked `xfail(strict=True)` with the measured reason:
they fail the suite as soon as they start passing, so the mark is removed
with the fix (issue 5).
"""

import pytest

from screwlfd_drake.trial.run import run_trial
from tests.trial_helpers import check, experiment


def trial(task, direction, unfinished=1.0, seed=1):
    return run_trial(experiment(task, direction, unfinished, seed))


def test_peg_reverse_unfinished():
    # From the 60% demonstration: the extraction also goes past its end.
    check(trial("peg", "reverse", 0.6), 0.6)


def test_peg_forward_complete():
    check(trial("peg", "forward"), 1.0)


# The rest, measured with seed 1 (see the report of issue 5). A reason marks
# a known failure, strict xfail: it fails the suite once it passes.
SLOW_CASES = [
    ("peg", "forward", 0.6, None),
    ("peg", "reverse", 1.0, None),
]


@pytest.mark.slow
@pytest.mark.parametrize("task, direction, unfinished", [
    pytest.param(t, d, u, id=f"{t}-{d}-{u}",
                 marks=[pytest.mark.xfail(strict=True, reason=why)] if why else [])
    for t, d, u, why in SLOW_CASES])
def test_trial_slow(task, direction, unfinished):
    check(trial(task, direction, unfinished), unfinished)
