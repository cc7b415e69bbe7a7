"""Full lock trials on the simulated station (slow): forward and reverse,
from a complete and an unfinished bundled demonstration (seed 0), against
the seeded fixture error of randomization seed 1.

Known failures are marked `xfail(strict=True)` with the measured reason:
they fail the suite as soon as they start passing, so the mark goes with the
fix (issue 5).
"""

import pytest

from screwlfd_drake.trial.run import run_trial
from tests.trial_helpers import check, experiment

CASES = [
    ("forward", 1.0, None),
    ("forward", 0.6, None),
    ("reverse", 1.0, None),
    ("reverse", 0.6, None),
]


@pytest.mark.slow
@pytest.mark.parametrize("direction, unfinished", [
    pytest.param(d, u, id=f"{d}-{u}", marks=[pytest.mark.xfail(strict=True, reason=why)] if why else [])
    for d, u, why in CASES])
def test_lock_trial(direction, unfinished):
    check(run_trial(experiment("lock", direction, unfinished)), unfinished)
