import numpy as np
import pytest

from screwlfd_drake import geometry as g
from screwlfd_drake.errors import UserError
from screwlfd_drake.demonstrations.contact import (alignment_check, contact_onset_index,
                                             last_contact_index)


def test_onset_is_first_sample_at_threshold():
    f = np.zeros((100, 3))
    f[40:60, 1] = 2.5
    f[30, 0] = 2.49
    assert contact_onset_index(f) == 40
    assert last_contact_index(f) == 59
    assert contact_onset_index(f, threshold_n=2.0) == 30


def test_no_contact_is_a_user_error_naming_the_unit():
    with pytest.raises(UserError, match=r"no contact detected above 2.5 N — is force_E in newtons\?"):
        contact_onset_index(np.full((50, 3), 1.0))


def straight_line(n_before, n_after, after_dir, speed=0.05):
    t = np.arange(n_before + n_after) / 1000.0
    p = np.zeros((len(t), 3))
    p[:n_before, 2] = -speed * t[:n_before]
    d = np.asarray(after_dir, float)
    p[n_before:] = p[n_before - 1] + speed * (t[n_before:] - t[n_before - 1])[:, None] * d
    R = np.repeat(np.eye(3)[None], len(t), axis=0)
    f = np.zeros((len(t), 3))
    f[n_before:, 2] = 5.0
    return t, p, R, f


def test_blocked_approach_needs_alignment():
    # Keeps pushing the same way after contact while the force is significant.
    t, p, R, f = straight_line(500, 300, [0, 0, -1])
    a = alignment_check(t, p, R, f, 500)
    assert a.needs_alignment and a.cosine > 0.99
    np.testing.assert_allclose(a.approach_axis_W, [0, 0, -1], atol=1e-9)


def test_changed_direction_does_not():
    t, p, R, f = straight_line(500, 300, [1, 0, 0])
    a = alignment_check(t, p, R, f, 500)
    assert not a.needs_alignment and abs(a.cosine) < 0.05


def test_stopped_against_the_force_counts_as_blocked():
    t, p, R, f = straight_line(500, 300, [0, 0, 0])
    f[500:, 2] = 5.0  # pushing back up: opposes the downward approach
    a = alignment_check(t, p, R, f, 500)
    assert a.needs_alignment


def test_approach_axis_in_ee_frame():
    t, p, R, f = straight_line(500, 300, [0, 0, -1])
    Rz = g.exp_so3(np.array([np.pi / 2, 0, 0]))
    R[:] = Rz
    a = alignment_check(t, p, R, f, 500)
    np.testing.assert_allclose(a.approach_axis_E, Rz.T @ [0, 0, -1], atol=1e-9)


def test_light_touch_that_continues_still_needs_alignment():
    # The demonstration's force right after onset is below the contact
    # threshold (a light touch), the motion keeps its direction: flagged,
    # since "significant force" is the execution-time condition.
    t, p, R, f = straight_line(500, 300, [0, 0, -1])
    f[500, 2] = 2.6
    f[501:, 2] = 1.0
    a = alignment_check(t, p, R, f, 500)
    assert a.needs_alignment


def test_slide_on_the_rim_is_not_flagged():
    # Landing beside the hole and sliding sideways into it at full force.
    t, p, R, f = straight_line(500, 300, [0.9, 0, -0.44])
    a = alignment_check(t, p, R, f, 500)
    assert not a.needs_alignment and a.cosine < 0.9


def test_stopped_with_the_force_along_the_approach_is_not_blocked():
    t, p, R, f = straight_line(500, 300, [0, 0, 0])
    f[500:, 2] = -5.0  # the reading points along the approach: no obstacle ahead
    a = alignment_check(t, p, R, f, 500)
    assert not a.needs_alignment and a.cosine == 0.0


def test_give_and_tremor_after_a_fast_approach_count_as_stopped():
    # 1.5 mm in the window before, then 0.3 mm sideways (the hand yielding
    # on the rim): stopped relative to the approach; the force opposes it.
    t, p, R, f = straight_line(500, 300, [1, 0, 0], speed=0.015)
    p[500:, 0] = np.minimum(p[500:, 0], 0.0003)
    a = alignment_check(t, p, R, f, 500)
    assert a.needs_alignment and a.cosine == 1.0
    # After a slow approach (0.4 mm) it is still the hand's give, not a
    # direction: under 1 mm in the window (the teachers' 0.04-0.7 mm).
    t, p, R, f = straight_line(500, 300, [1, 0, 0], speed=0.004)
    p[500:, 0] = np.minimum(p[500:, 0], 0.0003)
    a = alignment_check(t, p, R, f, 500)
    assert a.needs_alignment and a.cosine == 1.0
    # A 1.5 mm slide sideways in the window is a change of direction.
    t, p, R, f = straight_line(500, 300, [1, 0, 0], speed=0.004)
    p[500:, 0] = np.minimum(0.015 * (t[500:] - t[499]), 0.0015)
    a = alignment_check(t, p, R, f, 500)
    assert not a.needs_alignment and abs(a.cosine) < 0.1


def test_an_oblique_push_back_on_a_rim_edge_blocks_the_approach():
    # Stopped; the force at onset 63 deg off head-on (the peg teacher's seed 2).
    t, p, R, f = straight_line(500, 300, [0, 0, 0])
    f[500:] = [2.26, 0.0, 1.14]          # |f| 2.53 N, 1.14 N against the approach
    a = alignment_check(t, p, R, f, 500)
    assert a.needs_alignment and a.cosine == 1.0
