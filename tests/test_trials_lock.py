"""Full lock trials on the simulated station (slow): forward and reverse,
from a complete and an unfinished bundled demonstration (seed 0), against
the seeded fixture error of randomization seed 1.

Known failures are marked `xfail(strict=True)` with the measured reason:
they fail the suite as soon as they start passing, so the mark goes with the
fix (issue 5).
"""

import pytest

from screwlfd_drake.experiment import run_trial
from tests.trial_helpers import check, experiment

CASES = [
    ("forward", 1.0, "after the search the insertion stalls at 20.4 mm of 25.1 mm (the "
                             "learned direction is 1.6 deg off, the teacher's slide), the turn then "
                             "trips the wrench limit"),
    ("forward", 0.6, "after the search the insertion stalls at 20.4 mm, task not done"),
    ("reverse", 1.0, "lateral oscillation (+-18 N) while turning back, wrench limit at 2.1 s "
                             "past the end stop"),
    ("reverse", 0.6, "wrench limit after 0.3 s"),
]


@pytest.mark.slow
@pytest.mark.parametrize("direction, unfinished", [
    pytest.param(d, u, id=f"{d}-{u}", marks=[pytest.mark.xfail(strict=True, reason=why)] if why else [])
    for d, u, why in CASES])
def test_lock_trial(direction, unfinished):
    check(run_trial(experiment("lock", direction, unfinished)), unfinished)
