"""The teacher: phase switching, a short run in the station, full demos (slow), bundled data."""

import subprocess
import sys

import numpy as np
import pytest
from pydrake.math import RigidTransform

from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.paths import DATA_DIR
from screwlfd_drake.tasks import make_task
from screwlfd_drake.teacher import recorder
from screwlfd_drake.teacher.compliant_hand import CompliantHand
from screwlfd_drake.teacher.demonstrate import compliant_hand, record_demonstration
from screwlfd_drake.teacher.motion import Tremor, skewed_progress
from screwlfd_drake.teacher.script import CONTACT_N, Phase, peg_script


def test_progress_is_bell_shaped_and_skewable():
    s = np.linspace(0, 1, 1001)
    for skew in (0.7, 1.0, 1.4):
        k = skewed_progress(s, skew)
        assert k[0] == 0 and k[-1] == pytest.approx(1) and np.all(np.diff(k) >= 0)
    peak = [s[np.argmax(np.diff(skewed_progress(s, skew)))] for skew in (0.7, 1.0, 1.4)]
    assert peak[0] > peak[1] > peak[2] or peak[0] < peak[1] < peak[2]
    assert peak[1] == pytest.approx(0.5, abs=0.01)


def test_tremor_amplitude():
    tremor = Tremor(np.random.default_rng(0))
    x = np.array([tremor(t) for t in np.arange(0, 20, 1e-3)])
    np.testing.assert_allclose(x[:, 3:].std(axis=0), 1e-4, rtol=0.3)
    np.testing.assert_allclose(np.degrees(x[:, :3].std(axis=0)), 0.1, rtol=0.3)


def test_guarded_phase_ends_on_contact_force():
    down = lambda A: RigidTransform(A.rotation(), A.translation() - [0, 0, 0.01])
    phases = [Phase("touch", 1.0, down, until_contact_N=CONTACT_N), Phase("hold", 0.5)]
    hand = CompliantHand(phases, RigidTransform(), RigidTransform(), lambda t: np.zeros(6))
    context = hand.CreateDefaultContext()
    port = hand.GetInputPort("wrench_E")
    port.FixValue(context, np.zeros(6))
    def step(t):
        context.SetTime(t)
        context.SetDiscreteState(hand.EvalUniquePeriodicDiscreteUpdate(context).value())
    for k in range(5):
        step(k * 1e-3)
    assert hand.GetOutputPort("phase").Eval(context)[0] == 0
    port.FixValue(context, [0, 0, 0, 0.0, 1.0, -2.6])   # |F| = 2.79 N
    step(0.006)
    assert hand.GetOutputPort("phase").Eval(context)[0] == 1
    z = hand.GetOutputPort("X_WE_command").Eval(context).translation()[2]
    assert z == pytest.approx(-0.01 * 0.006, abs=2e-5)   # stopped where contact was felt


def test_short_teacher_run_reaches_contact():
    """The peg teacher's first seconds in the station: free space, then contact."""
    task = make_task("peg")
    diagram, station, teacher, integrator = recorder.build(
        task, compliant_hand(task, peg_script, seed=1), X_WO=task.default_object_pose())
    simulator = recorder.start(diagram, station, integrator)
    station.grasp.install(simulator)
    simulator.Initialize()
    context = simulator.get_mutable_context()
    tc = teacher.GetMyContextFromRoot(context)
    sc = station.diagram.GetMyContextFromRoot(context)
    guarded = teacher.contact_phase
    phase, force = [], []
    while teacher.GetOutputPort("phase").Eval(tc)[0] <= guarded and context.get_time() < 8.0:
        simulator.AdvanceTo(context.get_time() + 1e-3)
        phase.append(teacher.GetOutputPort("phase").Eval(tc)[0])
        wrench = station.diagram.GetOutputPort("wrench_E_measured").Eval(sc)
        force.append(np.linalg.norm(wrench[3:]))
    phase, force = np.array(phase), np.array(force)
    switch = int(np.argmax(phase > guarded))
    assert switch > 0
    # The switch follows the first reading at or above the threshold by at
    # most a sample; everything before that reading is free space.
    first = int(np.argmax(force >= CONTACT_N))
    assert switch - 1 <= first <= switch
    assert force[:first].max() < CONTACT_N


def check_demo(task_name, demo, report):
    task = make_task(task_name)
    assert report.success
    f = demo.force_norm()
    assert f.max() < task.wrench_limits[next(iter(task.wrench_limits))]["force_limit_N"]
    assert f[demo.contact_onset] >= CONTACT_N and f[:demo.contact_onset].max() < CONTACT_N
    assert np.allclose(np.diff(demo.t), 1e-3, atol=1e-6)
    assert demo.boundaries[0] == demo.contact_onset and np.all(np.diff(demo.boundaries) > 0)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["peg", "lock"])
def test_full_demonstration(name, tmp_path, meshcat_allowed):
    demo, report = record_demonstration(name, seed=7, html=tmp_path / "replay.html")
    check_demo(name, demo, report)
    html = (tmp_path / "replay.html").read_text()
    assert "meshcat" in html.lower() and len(html) > 100_000


@pytest.mark.parametrize("name", ["peg", "lock"])
@pytest.mark.parametrize("seed", range(5))
def test_bundled_demonstrations(name, seed):
    path = DATA_DIR / f"{name}_{seed}.npz"
    assert path.stat().st_size < 700_000
    demo = load_demonstration(path)
    assert demo.num_samples > 5000 and demo.contact_onset is not None
    assert len(demo.boundaries) == (1 if name == "peg" else 2)
    f = demo.force_norm()
    assert f[demo.contact_onset] >= CONTACT_N and f[:demo.contact_onset].max() < CONTACT_N
    assert f.max() < 25.0
    assert np.allclose(np.diff(demo.t), 1e-3, atol=1e-5)


def test_bundled_peg_demonstration_learns_a_blocked_straight_insertion():
    # The trials learn from seed 0: its touch is a blocked press on the rim
    # (the alignment check flags it, so execution searches) and its
    # insertion runs along the hole's axis.
    from screwlfd_drake.learning.skill import learn
    skill = learn(load_demonstration(DATA_DIR / "peg_0.npz"))
    assert skill.needs_alignment
    (insertion,) = skill.primitives
    assert insertion.kind == "translation"
    assert np.degrees(np.arccos(abs(insertion.s[2]))) < 3.0


def test_bundled_lock_demonstration_learns_a_blocked_straight_insertion_and_a_turn():
    # The lock trials learn from seed 0: its touch lands on the keyway's
    # corner (flagged, so execution searches), it shifts onto the axis by
    # under a millimetre (the insertion's fitted axis stays near the
    # keyway's), and 60 % of its contact phase already holds part of the turn.
    from screwlfd_drake.demonstrations.editing import truncate
    from screwlfd_drake.learning.skill import learn
    demo = load_demonstration(DATA_DIR / "lock_0.npz")
    skill = learn(demo)
    assert skill.needs_alignment
    insertion, turn = skill.primitives
    assert insertion.kind == "translation" and turn.kind == "screw"
    assert np.degrees(np.arccos(abs(insertion.s[2]))) < 1.5
    unfinished = learn(truncate(demo, 0.6))
    assert [p.kind for p in unfinished.primitives] == ["translation", "screw"]
    assert 0.2 < unfinished.primitives[1].theta_end < turn.theta_end


@pytest.mark.parametrize("args, message", [
    (["--unfinished", "1.5", "-o", "x.npz"], "--unfinished must be in (0, 1]"),
    (["-o", "x.txt"], "unknown demonstration format"),
    ([], "give -o FILE"),
    (["-o", "x.npz", "--html", "missing/r.html"], "no directory missing"),
    (["-o", "missing/x.npz"], "no directory missing"),
])
def test_demo_command_rejects_bad_input(args, message, tmp_path):
    out = subprocess.run([sys.executable, "-m", "screwlfd_drake.cli", "demo", "peg", *args],
                         cwd=tmp_path, capture_output=True, text=True, timeout=120)
    assert out.returncode == 2
    assert message in out.stderr and "Traceback" not in out.stderr
    assert not (tmp_path / "x.npz").exists()
