"""Full screw trials with a stitching pitch error (slow).

The unfinished bundled screw demonstration (0.6 cut, as in
experiments/adaptation_pitch.yaml), its fitted pitch made 6 % too large
(learning.injection.pitch_error_fraction), run forward against the seeded
fixture error of randomization seed 1 with the online screw adaptation on
(controller.adaptation.enabled). The sweep's rows of the same trial are in
report/adaptation_pitch.
"""

import dataclasses

import pytest

from screwlfd_drake.trial.run import run_trial
from tests.trial_helpers import check, experiment


@pytest.mark.slow
def test_a_pitch_error_screw_trial_completes_with_the_adaptation_on():
    e = experiment("screw", "forward", unfinished=0.6)
    e.learning.injection = dataclasses.replace(e.learning.injection, pitch_error_fraction=0.06)
    e.controller.adaptation = dataclasses.replace(e.controller.adaptation, enabled=True)
    check(run_trial(e), 0.6)


@pytest.mark.slow
def test_a_pitch_error_screw_backs_out_without_adaptation_since_each_regrasp_reanchors():
    # Pitch 10 % too large, adaptation off: before E25 every grasp interval
    # started at the last one's desired pose, the error added up over the
    # 16 regrasps, and the hand's close snapped the tool back by it (the
    # sweep's row: 65.7 N, a failure); re-anchored, one interval's error
    # remains (7.4 N a snap, 16.2 N at the last close, in development).
    e = experiment("screw", "reverse", unfinished=0.6)
    e.learning.injection = dataclasses.replace(e.learning.injection, pitch_error_fraction=0.10)
    e.controller.adaptation = dataclasses.replace(e.controller.adaptation, enabled=False)
    result = run_trial(e)
    check(result, 0.6)
    assert result.peak_force_N < e.controller.limits.force_limit_N
