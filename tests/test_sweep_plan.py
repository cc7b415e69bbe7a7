"""`screwlfd evaluate SWEEP -o DIR --plan` and the report's count of rows not
at today's keys, without simulating: rows are written by hand."""

import json

import yaml

from screwlfd_drake.cli import main
from screwlfd_drake.evaluation.trials import TrialSweep, plan

SWEEP = dict(kind="trials", methods=["ours"], tasks=["peg"], directions=["forward"],
             demonstrations=["complete"], trials_per_cell=3, duration_s=2.0, workers=1)


def row(job, **changes):
    cell = dict(zip(("method", "task", "direction", "demonstration", "teacher_seed", "seed"),
                    job.cell))
    r = dict(cell, key=job.key, success=True, reason="completed", duration_s=30.0,
             peak_force_N=1.0)
    r.update(changes)
    return r


def folder(tmp_path, rows):
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(yaml.safe_dump(SWEEP))
    out = tmp_path / "report"
    out.mkdir()
    (out / "sweep.yaml").write_text(yaml.safe_dump(SWEEP))
    (out / "trials.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    return sweep, out


def test_plan_says_what_would_run_and_runs_nothing(tmp_path, capsys):
    jobs, _ = plan(TrialSweep(**{k: v for k, v in SWEEP.items() if k != "kind"}), [])
    # one trial done at today's key, one at a key no longer planned, one not run
    rows = [row(jobs[0]), row(jobs[1], key="0123456789abcdef", duration_s=90.0)]
    sweep, out = folder(tmp_path, rows)
    before = (out / "trials.jsonl").read_text()
    assert main(["evaluate", str(sweep), "-o", str(out), "--plan"]) == 0
    text = capsys.readouterr().out
    assert text.splitlines()[0] == "3 trials planned, 1 already done at today's keys, 2 to run"
    assert "ours peg forward: 2 (1 replace older rows, which simulated 1.5 min)" in text
    assert "1 row(s) of trials.jsonl are at keys this sweep no longer plans" in text
    assert (out / "trials.jsonl").read_text() == before and not (out / "trials.md").exists()


def test_report_counts_the_rows_not_at_todays_keys(tmp_path, capsys):
    jobs, _ = plan(TrialSweep(**{k: v for k, v in SWEEP.items() if k != "kind"}), [])
    rows = [row(jobs[0]), row(jobs[1], key="0123456789abcdef"), row(jobs[2])]
    _, out = folder(tmp_path, rows)
    assert main(["evaluate", "--report-only", str(out)]) == 0
    md = (out / "trials.md").read_text()
    assert "**1 of these 3 trials are not at today's keys**" in md
    rows[1]["key"] = jobs[1].key
    (out / "trials.jsonl").write_text("".join(json.dumps(r) + "\n" for r in rows))
    assert main(["evaluate", "--report-only", str(out)]) == 0
    assert "today's keys" not in (out / "trials.md").read_text()


def test_plan_is_for_trial_sweeps(tmp_path, capsys):
    sweep = tmp_path / "seg.yaml"
    sweep.write_text("kind: segmentation\nmethods: [ours]\ntasks: [peg]\nseeds: [0]\n")
    assert main(["evaluate", str(sweep), "-o", str(tmp_path / "r"), "--plan"]) == 2
    assert "--plan is for trial sweeps" in capsys.readouterr().err
