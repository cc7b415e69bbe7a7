"""The CompliantHand's force rules against a model wall, and the scripts' commanded
forces and human variation over 20 seeds: fast, nothing simulated in the station.

The wall model: the arm tracks the command with a 40 ms lag and presses
into a rigid part as a 10 kN/m spring (the station's arm at E, measured
about 45 N at 4.5 mm with the peg blocked on the rim).
"""

import numpy as np
import pytest
from pydrake.math import RigidTransform

from screwlfd_drake.tasks import make_task
from screwlfd_drake.teacher import script as scripts
from screwlfd_drake.teacher.compliant_hand import CompliantHand
from screwlfd_drake.teacher.script import CONTACT_N, Phase

SEEDS = range(20)
SCRIPTS = {"peg": scripts.peg_script, "lock": scripts.lock_script,
           "battery": scripts.battery_script}


def against_wall(phases, wall_m, duration, k=1e4, lag=0.04, **hand_settings):
    """(peak push N, peak command speed towards the wall before touching it, m/s)."""
    hand = CompliantHand(phases, RigidTransform(), RigidTransform(), lambda t: np.zeros(6))
    for name, value in hand_settings.items():
        setattr(hand, name, value)
    context = hand.CreateDefaultContext()
    port = hand.GetInputPort("wrench_E")
    tool = push = peak = speed = 0.0
    z_prev = None
    for step in range(int(duration / 1e-3)):
        context.SetTime(step * 1e-3)
        port.FixValue(context, [0, 0, 0, 0, 0, -push])   # the part pushes back along -z_E
        z = hand.GetOutputPort("X_WE_command").Eval(context).translation()[2]
        if z_prev is not None and tool < wall_m:
            speed = max(speed, (z - z_prev) / 1e-3)
        z_prev = z
        tool += 1e-3 / lag * (z - tool)
        push = max(0.0, z - wall_m) * k if tool >= wall_m else 0.0
        peak = max(peak, push)
        context.SetDiscreteState(hand.EvalUniquePeriodicDiscreteUpdate(context).value())
    return peak, speed


def down(depth):
    return lambda A: RigidTransform(A.rotation(), A.translation() + [0, 0, depth])


def test_a_blocked_pose_target_costs_the_push_limit_not_its_depth():
    # The peg teacher's insertion is a pose 24.5 mm deep; blocked on the rim
    # 1 mm down, the hand's spring alone (its 10 mm give along z) pushed ~45 N.
    phases = [Phase("insert", 2.4, down(0.025))]
    stiff, _ = against_wall(phases, 0.001, 3.0, push_limit_N=np.inf)
    assert stiff > 40.0
    peak, _ = against_wall(phases, 0.001, 3.0)
    assert peak < CompliantHand.push_limit_N + 3.0


def test_a_press_comes_onto_the_surface_at_a_walking_pace():
    # Pressing where the surface is 1 mm further: the press law advances the
    # hand at most at press_speed until it feels the surface, then keeps the force.
    phases = [Phase("press", 1.5, press_N=6.0)]
    peak, speed = against_wall(phases, 0.001, 1.5)
    assert speed <= CompliantHand.press_speed + 1e-6
    assert 4.0 < peak < 9.0


def test_the_hand_gives_way_below_every_tasks_force_limit():
    margin = 5.0        # what the give lets through while it catches up (1.9 N above)
    for name in SCRIPTS:
        limit = min(w.force_limit_N for w in make_task(name).wrench.values())
        assert CompliantHand.push_limit_N + margin <= limit


@pytest.mark.parametrize("name", sorted(SCRIPTS))
def test_scripts_command_human_forces_and_phases_at_every_seed(name):
    task = make_task(name)
    for seed in SEEDS:
        phases = SCRIPTS[name](task, np.random.default_rng(seed))
        names = [p.name for p in phases]
        # The touch, then pressing phases, then the insertion's phases.
        (touch,) = [p for p in phases if p.until_contact_N > 0]
        assert touch.name == "touch" and touch.until_contact_N == CONTACT_N
        assert names.index("touch") < names.index("insert" if name != "battery" else "seat")
        presses = [p.press_N for p in phases if p.press_N > 0]
        assert presses and max(presses) <= CompliantHand.push_limit_N
        assert all(0.1 <= p.duration <= 5.0 for p in phases if p is not touch)


@pytest.mark.parametrize("name", sorted(SCRIPTS))
def test_the_randomization_varies_what_a_person_varies(name):
    """Speed (touch speed, phase durations), dwell, approach offset and press
    force each differ between seeds, within what a person does."""
    task = make_task(name)
    rows = []
    for seed in SEEDS:
        phases = SCRIPTS[name](task, np.random.default_rng(seed))
        by_name = {p.name: p for p in phases}
        A = task.X_OE_start(False)
        aim = by_name["approach"].target(A)           # where the miss lands, above the entrance
        corrected = by_name["correct"].target(aim)
        touch = by_name["touch"]
        travel = np.linalg.norm(touch.target(corrected).translation() - corrected.translation())
        rows.append((travel / touch.duration, by_name["dwell"].duration,
                     1e3 * np.linalg.norm(aim.translation()[:2] - corrected.translation()[:2]),
                     max(p.press_N for p in phases),
                     sum(p.duration for p in phases if p is not touch)))
    speed, dwell, miss, press, total = np.array(rows).T
    assert np.all((0.005 < speed) & (speed < 0.02)) and speed.std() > 0.0005
    assert np.all((0.1 < dwell) & (dwell < 1.0)) and dwell.std() > 0.05
    assert np.all(miss < 6.0) and miss.std() > 0.3
    assert np.all((1.0 < press) & (press < 10.0)) and press.std() > 0.2
    assert total.std() > 0.2
