"""The recorder's ground truth and the validation of a recording, on a synthetic
four-phase recording (approach, touch, press, insert): fast, nothing simulated."""

import numpy as np
import pytest

from screwlfd_drake.demonstrations.demonstration import Demonstration
from screwlfd_drake.errors import UserError
from screwlfd_drake.tasks import make_task
from screwlfd_drake.teacher.recorder import Recording, ground_truth
from screwlfd_drake.teacher.script import Phase
from screwlfd_drake.teacher.validation import DemonstrationRejected, check, problems


class Hand:
    phases = [Phase("approach", 1.0), Phase("touch", 1.0, until_contact_N=2.5),
              Phase("press", 1.0, press_N=4.0), Phase("insert", 1.0, segment_start=True)]
    contact_phase, contact_threshold_N = 1, 2.5
    segment_phases, onset_starts_segment = [3], True


def recording(push_from=1500, push_N=5.0, press_N=None, spike_N=0.0, boundaries=None,
              torque=None):
    n = 4000
    t = np.arange(n) * 1e-3
    phase = (t // 1.0).astype(float)
    force = np.zeros((n, 3))
    force[push_from:, 2] = -push_N          # the part pushes back along -z_E
    if press_N is not None:
        force[2000:3000, 2] = -press_N
    force[3500, 2] -= spike_N
    onset, truth = ground_truth(Hand, np.linalg.norm(force, axis=1), phase)
    demo = Demonstration(t=t, p_WE=np.zeros((n, 3)), quat_WE=np.tile([1.0, 0, 0, 0], (n, 1)),
                         force_E=force, torque_E=np.zeros((n, 3)) if torque is None else torque,
                         boundaries=truth if boundaries is None else np.array(boundaries),
                         contact_onset=onset)
    return Recording(demo, phase, Hand, None, None, 1.0)


def test_ground_truth_is_the_first_felt_sample_of_the_touch_and_the_segment_starts():
    demo = recording().demo
    assert demo.contact_onset == 1500
    assert demo.boundaries.tolist() == [1500, 3000]


def test_a_human_recording_passes():
    assert problems(make_task("peg"), recording(), True) == []


@pytest.mark.parametrize("change, message", [
    (dict(spike_N=30.0), "left the task's limits: peak |F| 35.0 N at t 3.50 s (limit 25 N)"),
    (dict(push_from=2200), "first felt in phase press, not in touch"),
    (dict(press_N=1.5), "phase press pressed at most 1.5 N of its 4.0 N"),
    (dict(boundaries=[1500, 1400]), "inconsistent ground truth"),
])
def test_a_recording_that_breaks_a_rule_is_rejected(change, message):
    found = problems(make_task("peg"), recording(**change), True)
    assert any(message in p for p in found), found


def test_a_rejection_is_one_user_error_naming_task_seed_and_every_rule():
    with pytest.raises(DemonstrationRejected) as e:
        check(make_task("peg"), recording(spike_N=30.0), False, seed=8)
    assert isinstance(e.value, UserError)
    text = str(e.value)
    assert text.startswith("the peg teacher demonstration, seed 8, is rejected: ")
    assert "success check failed" in text and "35.0 N" in text and "\n" not in text


def _bending(n=4000, at=3200, txy=(3.0, 4.0), tz=0.0):
    torque = np.zeros((n, 3))
    torque[at, :2] = txy
    torque[at + 100, 2] = tz
    return torque


def test_a_bending_moment_past_the_limit_is_named_as_such_not_as_force():
    # The screw's limits: 25 N, 3 N m bending, 10 N m about the axis; |F| stays 5 N.
    found = problems(make_task("screw"), recording(torque=_bending()), True)
    (wrench,) = [p for p in found if "wrench" in p]
    assert "limits: peak |t_xy| 5.00 N m at t 3.20 s (limit 3 N m)" in wrench
    assert "|F|" not in wrench and "|tz|" not in wrench


def test_every_limit_broken_is_named_with_its_peak_and_time():
    found = problems(make_task("screw"), recording(spike_N=30.0, torque=_bending(tz=-12.5)), True)
    (wrench,) = [p for p in found if "wrench" in p]
    assert "peak |F| 35.0 N at t 3.50 s (limit 25 N), " in wrench
    assert "peak |t_xy| 5.00 N m at t 3.20 s" in wrench
    assert "peak |tz| 12.50 N m at t 3.30 s (limit 10 N m)" in wrench


def test_a_wrench_inside_every_limit_is_not_reported():
    found = problems(make_task("screw"), recording(torque=_bending(txy=(1.8, 2.4), tz=9.0)), True)
    assert not any("wrench" in p for p in found), found
