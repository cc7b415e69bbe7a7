"""Resumable sweeps without simulating: trials.jsonl, the plan of what is left,
crash rows, and the local backend's handling of a dying worker."""

import json

import pool_helpers
import pytest

from screwlfd_drake.cli import main
from screwlfd_drake.evaluation import trials
from screwlfd_drake.evaluation.backends import LocalBackend
from screwlfd_drake.evaluation.trial_rows import RowWriter, read_rows
from screwlfd_drake.evaluation.trials import TrialSweep, plan, run_one


def small_sweep(**changes):
    fields = dict(methods=["ours"], tasks=["peg"], directions=["forward"],
                  demonstrations=["complete"], trials_per_cell=2, duration_s=2.0, workers=1)
    fields.update(changes)
    return TrialSweep(**fields)


def test_a_line_cut_off_by_a_kill_is_skipped_and_the_next_row_starts_anew(tmp_path, capsys):
    path = tmp_path / "trials.jsonl"
    path.write_text(json.dumps({"key": "a", "reason": "completed"}) + "\n" + '{"key": "b", "rea')
    with RowWriter(path) as w:
        w.append({"key": "c", "reason": "timeout"})
    assert [r["key"] for r in read_rows(path)] == ["a", "c"]
    assert "skipped 1 unreadable line" in capsys.readouterr().err


def test_plan_skips_finished_trials_and_crashed_ones_unless_retried():
    sweep = small_sweep(trials_per_cell=3)
    jobs, todo = plan(sweep, [])
    assert len(jobs) == len(todo) == 3 and len({j.key for j in jobs}) == 3
    rows = [{"key": jobs[0].key, "reason": "timeout"},
            {"key": jobs[1].key, "reason": "error: RuntimeError: boom"}]
    assert [j.cell for j in plan(sweep, rows)[1]] == [jobs[2].cell]
    assert [j.cell for j in plan(sweep, rows, retry_errors=True)[1]] == [jobs[1].cell,
                                                                         jobs[2].cell]
    # Another configuration of the same cell is another trial.
    assert plan(small_sweep(trials_per_cell=3, duration_s=3.0), rows)[1][0].key != jobs[0].key


def test_a_crashing_trial_is_a_row_with_its_reason(monkeypatch):
    import screwlfd_drake.trial.run as trial_run

    def boom(e):
        raise RuntimeError("the solver gave up")

    monkeypatch.setattr(trial_run, "run_trial", boom)
    job = plan(small_sweep(), [])[0][0]
    row = run_one(job)
    assert row["success"] is False
    assert row["reason"] == "error: RuntimeError: the solver gave up"
    assert row["key"] == job.key and row["experiment"]["simulation"]["duration_s"] == 2.0
    assert (row["task"], row["teacher_seed"], row["seed"]) == ("peg", 0, 1)


def test_a_dying_worker_fails_its_job_only():
    results = sorted(LocalBackend(2, max_jobs_per_worker=2).map(
        pool_helpers.double_or_die, [1, "die", 3, "raise", 5, 6]))
    assert results == [(0, True, 2), (1, False, "worker process died (exit code 9)"),
                       (2, True, 6), (3, False, "ValueError: bad input"), (4, True, 10),
                       (5, True, 12)]


def test_failed_teacher_demonstration_makes_error_rows(tmp_path, monkeypatch):
    from screwlfd_drake.teacher import cache

    monkeypatch.setenv("SCREWLFD_CACHE_DIR", str(tmp_path / "cache"))

    class InProcess(LocalBackend):
        def map(self, function, payloads):
            for i, p in enumerate(payloads):
                try:
                    yield i, True, function(p)
                except Exception as e:
                    yield i, False, f"{type(e).__name__}: {e}"

    monkeypatch.setattr(cache, "record", lambda task, seed: (None, False))
    rows = trials.run(small_sweep(teacher_seeds=[9]), tmp_path, InProcess(1))
    assert len(rows) == 2 and not any(r["success"] for r in rows)
    assert all(r["reason"].startswith("error: teacher demonstration failed: TeacherFailed")
               for r in rows)
    assert not cache.cached_path("peg", 9).exists()


def test_report_only_needs_a_trial_sweep_folder(tmp_path, capsys):
    assert main(["evaluate", "--report-only", str(tmp_path)]) == 2
    assert "no trials.jsonl and sweep.yaml" in capsys.readouterr().err
    assert main(["evaluate", "--report-only", str(tmp_path), "-o", str(tmp_path)]) == 2


def test_old_teacher_seed_field_says_what_replaced_it(tmp_path, capsys):
    p = tmp_path / "s.yaml"
    p.write_text("kind: trials\nteacher_seed: 3\n")
    assert main(["evaluate", str(p), "-o", str(tmp_path / "r")]) == 2
    assert "teacher_seed: now a list, teacher_seeds: [3]" in capsys.readouterr().err


def test_ray_backend_without_ray_says_how_to_install_it(tmp_path, capsys, monkeypatch):
    import sys
    monkeypatch.setitem(sys.modules, "ray", None)
    p = tmp_path / "s.yaml"
    p.write_text("kind: trials\ntasks: [peg]\n")
    assert main(["evaluate", str(p), "-o", str(tmp_path / "r"), "--backend", "ray"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "pip install -e '.[cluster]'" in err
    assert not (tmp_path / "r").exists()


def test_workers_exit_when_the_sweep_is_killed_outright(tmp_path):
    import os
    import signal
    import subprocess
    import sys
    import time

    note = tmp_path / "worker.pid"
    driver = subprocess.Popen([sys.executable, "-c", (
        "import sys; sys.path[:0] = sys.argv[1:3]; import pool_helpers; "
        "from screwlfd_drake.evaluation.backends import LocalBackend; "
        "list(LocalBackend(1).map(pool_helpers.note_pid_and_sleep, [sys.argv[3]]))"),
        os.path.dirname(pool_helpers.__file__), os.getcwd(), str(note)])
    deadline = time.monotonic() + 60
    while not (note.exists() and note.read_text()) and time.monotonic() < deadline:
        time.sleep(0.1)
    worker = int(note.read_text())
    driver.send_signal(signal.SIGKILL)
    driver.wait()
    deadline = time.monotonic() + 10
    while time.monotonic() < deadline:
        try:
            os.kill(worker, 0)
        except ProcessLookupError:
            return
        time.sleep(0.1)
    os.kill(worker, signal.SIGKILL)
    raise AssertionError("the worker outlived the killed sweep by 10 s")
