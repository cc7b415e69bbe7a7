"""A trials sweep's conditions: parsed, applied, in rows and keys; old keys unchanged."""

import copy
import itertools
import json
import subprocess
import sys
from pathlib import Path

import pytest

from screwlfd_drake.errors import UserError
from screwlfd_drake.evaluation.conditions import key_dict, parse_conditions
from screwlfd_drake.evaluation.robustness_report import limit_ratios, past_limit_without_hold
from screwlfd_drake.evaluation.sweeps import load_sweep
from screwlfd_drake.evaluation.trial_report import report_files
from screwlfd_drake.evaluation import trials as trial_sweep
from screwlfd_drake.evaluation.trials import Job, base_row, cells, experiment_for, plan

ROOT = Path(__file__).resolve().parents[1]
SWEEP = """kind: trials
methods: [ours]
tasks: [peg]
directions: [forward]
demonstrations: [unfinished]
trials_per_cell: 2
"""
CONDITIONS = """conditions:
  - {name: nominal}
  - name: noisy
    station: {ft_sensor: {force_noise_std: 0.3, bias: [0.05, 0, 0, 1.5, 0, 0]}}
  - {name: wide, fixture_error_scale: 2}
"""


def _load(tmp_path, text):
    path = tmp_path / "sweep.yaml"
    path.write_text(text)
    return load_sweep(path)[1]


def _plan_as_run(monkeypatch, sweep, probe=True, reanchor=True, models=True, grip=True,
                 gripper=True):
    """The sweep's jobs as planned with E24's probe, E25's re-anchoring,
    F4b's battery models (today's, or those every row before had), the
    screws held where the hand closes (S9; off: S8's 1 deg welds) and D5's
    gripper replay of the DMP baselines on or off."""
    from screwlfd_drake.evaluation import conditions
    original = trial_sweep._task_experiment

    def as_run(task, direction):
        e = copy.deepcopy(original(task, direction))
        if not probe:
            e.controller.spiral.set_down_probe_radius_m = 0.0
        if not reanchor:
            e.controller.regrasp.reanchor_along_axis = False
        if not grip and e.station.grasp_where_closed:
            e.station.grasp_where_closed, e.station.grasp_step_deg = False, 1.0
            e.station.grasp_reach_m = 0.01
        if not gripper:
            e.controller.supervisor.dmp_replay_gripper = False
        return e

    with monkeypatch.context() as m:
        m.setattr(trial_sweep, "_task_experiment", as_run)
        if not models:
            m.setattr(conditions, "models_changed", lambda task: False)
        jobs, _ = plan(sweep, [])
    return jobs


def test_new_execution_rules_key_again_only_the_rows_that_read_them(monkeypatch):
    # The set-down probe (decisions E24) keys again only the forward rows of
    # the methods that run the spiral search (ours, the twist baseline) in
    # the tasks that start in free space; the re-anchoring after a regrasp
    # (E25) only the rows of those methods on the screw, the task that
    # regrasps; the battery's closed-face models (F4b) every battery row; the
    # grip where the hand closes (S9, after S8's 1 deg welds) every screw
    # row; the DMP baselines' gripper replay (D5) their screw rows.
    # Every committed row of report/paper_tables has the key of one of the
    # combinations.
    rows = [json.loads(line) for line in
            (ROOT / "report/paper_tables/trials.jsonl").read_text().splitlines()]
    _, sweep = load_sweep(ROOT / "experiments/paper_tables.yaml")
    plans = {flags: _plan_as_run(monkeypatch, sweep, *flags)
             for flags in itertools.product((True, False), repeat=5)}
    assert {r["key"] for r in rows} <= {j.key for jobs in plans.values() for j in jobs}
    today = plans[True, True, True, True, True]
    no_probe, no_reanchor, old_models, old_grip, no_gripper = (
        plans[False, True, True, True, True], plans[True, False, True, True, True],
        plans[True, True, False, True, True], plans[True, True, True, False, True],
        plans[True, True, True, True, False])
    primitives = ("ours", "dmp_twist_admittance")
    for job, probe_off, reanchor_off, models_off, grip_off, gripper_off in zip(
            today, no_probe, no_reanchor, old_models, old_grip, no_gripper):
        method, task, direction = job.cell[:3]
        assert job.cell == probe_off.cell == reanchor_off.cell == models_off.cell
        assert (job.key != probe_off.key) == (direction == "forward" and method in primitives
                                              and task != "screw")
        assert (job.key != reanchor_off.key) == (method in primitives and task == "screw")
        assert (job.key != models_off.key) == (task == "battery")
        assert (job.key != grip_off.key) == (task == "screw")
        assert (job.key != gripper_off.key) == (task == "screw" and method in ("dmp", "dmp_admittance"))
    assert all("condition" not in base_row(j) for j in today[:3])


def test_conditions_apply_and_enter_rows_and_keys(tmp_path):
    sweep = _load(tmp_path, SWEEP + CONDITIONS)
    assert [c[6] for c in cells(sweep)] == ["nominal"] * 2 + ["noisy"] * 2 + ["wide"] * 2
    nominal, noisy, wide = (experiment_for(sweep, c) for c in cells(sweep)[::2])
    assert noisy.station.ft_sensor.force_noise_std == 0.3
    assert noisy.station.ft_sensor.bias == [0.05, 0, 0, 1.5, 0, 0]
    # the other station fields stay the task experiment's
    assert noisy.station.point_contact_stiffness == nominal.station.point_contact_stiffness
    assert (nominal.fixture_error_scale, wide.fixture_error_scale) == (1.0, 2.0)
    # each trial draws its own noise
    assert [experiment_for(sweep, c).station.ft_sensor.seed for c in cells(sweep)[2:4]] == [1, 2]
    jobs, _ = plan(sweep, [])
    assert len({j.key for j in jobs}) == 6
    assert base_row(jobs[2])["condition"] == "noisy"
    # a condition without changes is still its own trial, not the unconditioned one
    plain, _ = plan(_load(tmp_path, SWEEP), [])
    assert not {j.key for j in plain} & {j.key for j in jobs}


def test_conditions_overlay_controller_and_learning(tmp_path):
    sweep = _load(tmp_path, SWEEP + """conditions:
  - {name: adapt_off}
  - name: adapt_on
    controller: {adaptation: {enabled: true}}
    learning: {injection: {pitch_error_fraction: 0.06}}
""")
    off, on = (experiment_for(sweep, c) for c in cells(sweep)[::2])
    assert (off.controller.adaptation.enabled, on.controller.adaptation.enabled) == (False, True)
    assert on.learning.injection.pitch_error_fraction == 0.06
    assert off.learning.injection.pitch_error_fraction == 0.0
    # the rest of the sections stays the task experiment's
    assert on.controller.limits == off.controller.limits
    assert on.learning.segmentation == off.learning.segmentation


def test_key_dict_drops_added_fields_at_their_old_value_only():
    d = {"fixture_error_scale": 1.0, "station": {"ft_sensor": {"tare_window_s": 0.2, "seed": 0}}}
    assert key_dict(d) == {"station": {"ft_sensor": {"seed": 0}}}
    d["fixture_error_scale"] = 2.0
    assert key_dict(d)["fixture_error_scale"] == 2.0


@pytest.mark.parametrize("tree, message", [
    ([{"name": "a", "noise": 1}], r"conditions\[0\]\.noise: unknown field"),
    ([{"name": "a", "station": {"ft_sensor": {"force_noise": 1}}}],
     r"conditions\[0\]\.station\.ft_sensor\.force_noise"),
    ([{"name": "a", "station": {"ft_sensor": {"force_noise_std": -1}}}], "force_noise_std"),
    ([{"station": {}}], r"conditions\[0\]\.name"),
    ([{"name": True}], "quote it"),
    ([{"name": "a", "controller": {"adaptation": {"enable": True}}}],
     r"conditions\[0\]\.controller\.adaptation\.enable"),
    ([{"name": "a", "learning": {"injection": []}}], r"conditions\[0\]\.learning\.injection"),
    ([{"name": "a"}, {"name": "a"}], "listed twice"),
    ([{"name": "a", "fixture_error_scale": "x"}], "fixture_error_scale"),
    ([], "non-empty list"),
])
def test_bad_conditions_name_the_field(tree, message):
    with pytest.raises(UserError, match=message):
        parse_conditions(tree, "s.yaml")


def test_an_unknown_condition_field_is_one_line_exit_2(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(SWEEP + "conditions:\n  - {name: a, station: {ft_sensor: {noise: 1}}}\n")
    p = subprocess.run([sys.executable, "-m", "screwlfd_drake", "evaluate", str(path), "-o",
                        str(tmp_path / "out")], capture_output=True, text=True, cwd=ROOT)
    assert p.returncode == 2
    assert len(p.stderr.strip().splitlines()) == 1 and "ft_sensor.noise" in p.stderr


def test_an_experiment_takes_a_fixture_error_scale(tmp_path):
    from screwlfd_drake.trial.scenario import load_experiment
    path = tmp_path / "e.yaml"
    path.write_text("task: peg\nfixture_error_scale: 2\n")
    assert load_experiment(path).fixture_error_scale == 2.0
    path.write_text("task: peg\nfixture_error_scale: -1\n")
    with pytest.raises(UserError, match="fixture_error_scale"):
        load_experiment(path)


def _row(condition, force, reason, success=True):
    return {"condition": condition, "method": "ours", "task": "peg", "direction": "forward",
            "demonstration": "unfinished", "teacher_seed": 0, "seed": 1, "success": success,
            "reason": reason, "peak_force_N": force, "peak_torque_Nm": 0.1,
            "peak_torque_xy_Nm": 0.1, "peak_tz_Nm": 0.05,
            "experiment": {"controller": {"limits": {"force_limit_N": 20.0,
                                                     "torque_limit_Nm": 2.0,
                                                     "tz_limit_Nm": 1.0}}}}


def test_the_robustness_report_counts_limits_passed_without_the_hold(tmp_path):
    sweep = _load(tmp_path, SWEEP + CONDITIONS)
    rows = [_row("nominal", 10.0, "completed"), _row("noisy", 23.0, "completed"),
            _row("noisy", 30.0, "wrench_limit", False), _row("wide", 21.0, "timeout", False)]
    assert limit_ratios(rows[0]) == (0.5, 0.05, 0.05)
    assert [past_limit_without_hold(r) for r in rows] == [False, True, False, False]
    files = report_files(rows, sweep, "screwlfd evaluate s.yaml -o r")
    md = files["robustness.md"][0]
    assert "| nominal | 1/1 | 1/1 |" in md and "| noisy | 1/2 | 1/2 |" in md
    assert "without the hold: 1 of 4 trials" in md
    assert "| noisy | ours | peg | forward | unfinished | 1 | completed | 1.15 |" in md
    assert files["robustness.png"][0][:4] == b"\x89PNG"
    assert "# Condition wide" in files["trials.md"][0]


def test_a_contact_start_field_enters_only_the_screws_keys():
    field = {"station": {"ft_sensor": {"tare_hand_open_in_contact": True}}}
    assert key_dict({"task": "peg", **copy.deepcopy(field)})["station"]["ft_sensor"] == {}
    for task in ("screw", "novel_screw"):
        assert key_dict({"task": task, **copy.deepcopy(field)}) == {"task": task, **field}


def test_the_adaptation_is_on_for_the_screws_and_enters_only_ours_keys():
    from screwlfd_drake.controller.config import controller_config_for_task
    assert controller_config_for_task("screw").adaptation.enabled
    assert controller_config_for_task("novel_screw_pitch").adaptation.enabled
    assert not controller_config_for_task("peg").adaptation.enabled
    on = {"controller": {"adaptation": {"enabled": True}}}
    assert key_dict({"method": "ours", "task": "screw", **copy.deepcopy(on)})["controller"] == \
        on["controller"]
    for method in ("dmp", "dmp_admittance", "dmp_twist_admittance"):
        assert key_dict({"method": method, "task": "screw", **copy.deepcopy(on)})["controller"] == {}


def test_the_noise_floor_keys_again_only_the_noisy_reverse_rows_of_the_primitives(monkeypatch):
    # E27's release threshold over the tare's noise: the robustness sweep's
    # rows under F/T noise (ft_noise_bias, both) in reverse run again; the
    # noiseless ones, where the floor is below 1e-5 (tests/test_tare.py),
    # and every forward row keep their keys.
    _, sweep = load_sweep(ROOT / "experiments/robustness.yaml")
    original = trial_sweep._task_experiment

    def without_floor(task, direction):
        e = copy.deepcopy(original(task, direction))
        e.controller.probing.noise_floor = False
        return e
    today, _ = plan(sweep, [])
    monkeypatch.setattr(trial_sweep, "_task_experiment", without_floor)
    before, _ = plan(sweep, [])
    assert [j.cell for j in today] == [j.cell for j in before]
    changed = [j.key != old.key for j, old in zip(today, before)]
    assert sum(changed) == 40
    for job, again in zip(today, changed):
        direction, condition = job.cell[2], base_row(job)["condition"]
        assert again == (direction == "reverse" and condition in ("ft_noise_bias", "both"))


def test_the_past_end_speed_enters_only_the_forward_keys_of_the_primitives():
    field = {"controller": {"progress": {"past_end_speed_m_s": 0.005}}}
    assert key_dict({"method": "ours", "task": "peg", "direction": "forward",
                     **copy.deepcopy(field)})["controller"] == field["controller"]
    assert key_dict({"method": "ours", "task": "peg", "direction": "reverse",
                     **copy.deepcopy(field)})["controller"]["progress"] == {}
    assert key_dict({"method": "dmp", "task": "peg", "direction": "forward",
                     **copy.deepcopy(field)})["controller"]["progress"] == {}
