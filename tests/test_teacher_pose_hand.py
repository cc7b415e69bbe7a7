"""The PoseScriptHand's give in tilt, against a model of a held screw whose axis
the thread holds: fast, the hand alone with its wrench input fixed.

The model: the screw resists a tilt of the command away from its axis as a
stiff spring (1000 N m/rad, about the station arm's at E); `misalign` is the
command's tilt the script itself asks for (a snug into the stop, a lagging
turn), so the unyielded moment is 1000 N m/rad times it.
"""

import numpy as np
import pytest
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix

from screwlfd_drake.teacher.pose_script_hand import PoseScriptHand

K_TILT = 1000.0
X_SCRIPT = RigidTransform(RotationMatrix(RollPitchYaw(np.pi, 0.1, 0.3)), [0.5, 0.0, 0.15])


class Phase:
    def __init__(self, t0, t1):
        self.t0, self.t1, self.name = t0, t1, "turn"


class Script:
    phases = [Phase(0.0, 10.0)]
    duration = 10.0
    contact_phase, contact_threshold_N, segment_phases, onset_starts_segment = 0, 2.5, [0], False

    def __call__(self, t):
        return X_SCRIPT, True


def hold(misalign, duration, hand=None, context=None):
    """Steps the hand for `duration` s with the moment of the model; returns
    (hand, context, the bending moments felt, the command's tilt from the script's)."""
    hand = hand or PoseScriptHand(Script())
    context = context or hand.CreateDefaultContext()
    port = hand.GetInputPort("wrench_E")
    start = context.get_time()
    bends = []
    for step in range(int(round(duration / 1e-3))):
        context.SetTime(start + step * 1e-3)
        X = hand.GetOutputPort("X_WE_command").Eval(context)
        tilt = RotationMatrix(X_SCRIPT.rotation().inverse() @ X.rotation()).ToAngleAxis()
        tilt = tilt.axis() * tilt.angle()
        moment = -K_TILT * (np.array(misalign) + tilt[:2])      # environment on tool
        bends.append(np.linalg.norm(moment))
        port.FixValue(context, np.concatenate([moment, [0.0, 0.0, 0.0, -3.0]]))
        context.SetDiscreteState(hand.EvalUniquePeriodicDiscreteUpdate(context).value())
    return hand, context, np.array(bends), tilt


def test_below_the_bend_limit_the_script_is_replayed_exactly():
    misalign = 0.9 * PoseScriptHand.bend_limit_Nm / K_TILT
    hand, context, bends, _ = hold([misalign, 0.0], 0.5)
    X = hand.GetOutputPort("X_WE_command").Eval(context)
    assert np.array_equal(X.GetAsMatrix4(), X_SCRIPT.GetAsMatrix4())
    assert bends.max() < PoseScriptHand.bend_limit_Nm


@pytest.mark.parametrize("misalign", [[0.003, 0.0], [-0.002, 0.0025]])
def test_beyond_the_bend_limit_the_hand_gives_in_the_moment_s_direction(misalign):
    # 3-3.2 N m unyielded, the screw task's 3 N m limit.
    _, _, bends, tilt = hold(misalign, 0.3)
    assert bends[0] == pytest.approx(K_TILT * np.linalg.norm(misalign))
    assert bends[-1] == pytest.approx(PoseScriptHand.bend_limit_Nm, abs=0.05)
    # The command tilts back towards the axis the thread holds, not about it.
    assert np.dot(tilt[:2], misalign) < 0
    assert abs(tilt[2]) < 1e-12
    # Half of the excess goes within 20 ms.
    assert bends[20] - PoseScriptHand.bend_limit_Nm < 0.5 * (bends[0] - PoseScriptHand.bend_limit_Nm)


def test_the_hand_straightens_once_the_moment_is_gone():
    hand, context, _, tilt = hold([0.003, 0.0], 0.3)
    given = np.linalg.norm(tilt)
    assert given > 1e-3
    _, _, _, tilt = hold([0.0, 0.0], 1.0, hand, context)
    assert np.linalg.norm(tilt) < 0.01 * given


def test_the_give_is_bounded():
    _, _, _, tilt = hold([0.5, 0.0], 2.0)
    assert np.linalg.norm(tilt) == pytest.approx(PoseScriptHand.max_give)
