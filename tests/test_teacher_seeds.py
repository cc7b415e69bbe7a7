"""Every teacher at every seed: validated recordings within the task's force limit
(slow: a recording takes 10-60 s), and seed 0 still the bundled demonstration.

The 20 seeds per task are the unbundled 5-24 (the held-out sweep's 20-24
among them), read through the teacher cache: a seed is recorded, validated
and cached on first use, keyed by the teacher's code version, so a rerun
with the same teacher reads what the sweeps learn from."""

import numpy as np
import pytest

from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.tasks import TASK_NAMES, bundled_demonstration_path, make_task
from screwlfd_drake.teacher.cache import teacher_demonstration_path
from screwlfd_drake.teacher.demonstrate import record_demonstration


@pytest.mark.slow
@pytest.mark.parametrize("seed", range(5, 25))
@pytest.mark.parametrize("name", TASK_NAMES)
def test_every_seed_demonstrates_within_the_force_limit(name, seed):
    # Recording validates: success, wrench limits, touch, presses, ground
    # truth; a broken rule raises DemonstrationRejected (TeacherFailed) with
    # the figures, and nothing is cached.
    demo = load_demonstration(teacher_demonstration_path(name, seed, quiet=True))
    limit = min(w.force_limit_N for w in make_task(name).wrench.values())
    assert demo.force_norm().max() < limit
    assert demo.boundaries is not None and len(demo.boundaries) >= 1


@pytest.mark.slow
@pytest.mark.parametrize("name", TASK_NAMES)
def test_seed_0_reproduces_its_bundled_demonstration(name):
    """The bundled files stay the teacher's: same samples and ground truth,
    peak force and end pose as recorded (the hand's give and press pace
    moved seed 0's press by under a newton)."""
    demo, report = record_demonstration(name, 0)
    bundled = load_demonstration(bundled_demonstration_path(name, 0))
    assert demo.num_samples == bundled.num_samples
    assert demo.contact_onset == bundled.contact_onset
    np.testing.assert_array_equal(demo.boundaries, bundled.boundaries)
    assert report.peak_force_N == pytest.approx(bundled.force_norm().max(), abs=1.0)
    np.testing.assert_allclose(demo.p_WE[-1], bundled.p_WE[-1], atol=1e-3)
    assert (demo.gripper_closed is None) == (bundled.gripper_closed is None)
