"""Full battery trials on the simulated station (slow): forward and reverse,
from a complete and an unfinished bundled demonstration (seed 0), against
the seeded fixture error of randomization seed 1 (the bed 1.6 mm off across
the cavity, which has 0.5 mm side clearance: the forward skill sets the cell
down on the side wall's rim and finds the cavity by the spiral search).

All four pass at seed 1. Forward from the complete demonstration also runs
at randomization seeds 0, 2, 3 and 4, whose bed errors differ (the cell
lands straight in at 0, 2 and 4; on a rim at 1 and 3).
"""

import pytest

from screwlfd_drake.trial.run import run_trial
from tests.trial_helpers import check, experiment


@pytest.mark.slow
@pytest.mark.parametrize("direction, unfinished", [  # 0.8 keeps part of the seating move
    ("forward", 1.0), ("reverse", 1.0), ("forward", 0.8), ("reverse", 0.8)])
def test_battery_trial(direction, unfinished):
    result = run_trial(experiment("battery", direction, unfinished))
    # Progress past the demonstrated end is the forward skill's requirement
    # (issue 5). The reverse skill's last primitive ends at release, probed
    # only once it has undone its demonstrated length; the turn before it
    # ends at twice its demonstrated length (decisions E20): from the 0.8
    # cut, 13.4 s at seed 1 (before E20 the turn ran on to 91.5 deg and hit
    # 25.5 N).
    check(result, unfinished if direction == "forward" else 1.0)


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 2, 3, 4])
def test_battery_forward_at_other_seeds(seed):
    # Seed 3 (the bed 4.1 mm off along and 5.1 mm across the cavity) rests on
    # the side wall's top and finds the cavity by the search: 86.0 s in the
    # paper tables at b0920e7 (decisions F4b, V2).
    check(run_trial(experiment("battery", "forward", 1.0, seed)), 1.0)
