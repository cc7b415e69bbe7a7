"""A full screw trial with a stitching pitch error, adapted online (slow).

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
