"""Full battery trials on the simulated station (slow): forward and reverse,
from a complete and an unfinished bundled demonstration (seed 0), against
the seeded fixture error of randomization seed 1.

Known failures are marked `xfail(strict=True)` with the measured reason:
they fail the suite as soon as they start passing, so the mark goes with the
fix (issue 5).
"""

import pytest

from screwlfd_drake.experiment import run_trial
from tests.trial_helpers import check, experiment

_BATTERY_REVERSE = (
    "the reversed tilt (cell up about its end at the spring) has no stop and is never "
    "released (the spring keeps the load at ~2, threshold 0.1): it turns on (~5 rad) until "
    "the wrench limit (33-41 s)")


@pytest.mark.slow
@pytest.mark.parametrize("direction", [
    "forward",
    pytest.param("reverse", marks=pytest.mark.xfail(strict=True, reason=_BATTERY_REVERSE))])
@pytest.mark.parametrize("unfinished", [1.0, 0.8])  # 0.8 keeps part of the seating move
def test_battery_trial(direction, unfinished):
    check(run_trial(experiment("battery", direction, unfinished)), unfinished)
