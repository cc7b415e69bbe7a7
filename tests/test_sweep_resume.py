"""A trial sweep interrupted after its first trial, rerun: it finishes without
rerunning that trial; the Ray backend gives the same rows and resumes alike.

Two peg trials of 2 simulated seconds each (they time out; what is compared
is the rows, not success). The Ray test starts its own Ray on 127.0.0.1.
"""

import json
import os
import signal
import subprocess
import sys
import time

import pytest

from screwlfd_drake.cli import main

SWEEP = """kind: trials
methods: [ours]
tasks: [peg]
directions: [forward]
demonstrations: [complete]
trials_per_cell: 2
first_seed: 1
teacher_seeds: [0]
duration_s: 2
workers: {workers}
"""
# Differ from run to run and machine to machine; everything else must match.
RUN_FIELDS = ("wall_time_s", "host", "finished_at")


def lines(path):
    return path.read_text().splitlines() if path.exists() else []


@pytest.fixture(scope="module")
def resumed(tmp_path_factory):
    """(folder, jsonl lines after the interrupt, stderr of the interrupted run,
    exit status, stderr of the rerun)."""
    tmp = tmp_path_factory.mktemp("resume")
    sweep = tmp / "sweep.yaml"
    sweep.write_text(SWEEP.format(workers=1))
    out = tmp / "report"
    rows = out / "trials.jsonl"
    command = [sys.executable, "-c", "import sys; from screwlfd_drake.cli import main; "
               f"sys.exit(main(['evaluate', {str(sweep)!r}, '-o', {str(out)!r}]))"]
    # A background job of a shell without job control has SIGINT ignored, and
    # a child inherits it (then Python raises no KeyboardInterrupt): the
    # sweep gets Ctrl-C's default, whatever started pytest.
    proc = subprocess.Popen(command, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 300
    while not lines(rows) and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.1)
    os.killpg(proc.pid, signal.SIGINT)  # Ctrl-C reaches the driver and its workers
    _, err = proc.communicate(timeout=120)
    after_interrupt = lines(rows)
    from_rerun = subprocess.run(command, stderr=subprocess.PIPE, text=True, timeout=300)
    return out, after_interrupt, err, proc.returncode, from_rerun


def test_interrupted_sweep_keeps_its_finished_trial(resumed):
    out, after_interrupt, err, status, _ = resumed
    assert status == 130, err
    assert len(after_interrupt) == 1
    assert "interrupted: 1 of 2 trials are in" in err and "--report-only" in err


def test_rerun_runs_only_the_trial_not_done(resumed):
    out, after_interrupt, _, _, rerun = resumed
    assert rerun.returncode == 0, rerun.stderr
    assert "2 trials, 1 already in" in rerun.stderr and "1 to run" in rerun.stderr
    now = lines(out / "trials.jsonl")
    assert len(now) == 2 and now[0] == after_interrupt[0]
    assert sorted(json.loads(line)["seed"] for line in now) == [1, 2]
    md = (out / "trials.md").read_text()
    assert "2 simulated trials" in md and "| ours | 0/2 (5) |" in md
    assert (out / "trials.png").read_bytes()[:4] == b"\x89PNG"
    assert len((out / "trials.csv").read_text().splitlines()) == 3


def test_report_only_rebuilds_the_report_from_the_rows(resumed, capsys):
    out = resumed[0]
    (out / "trials.md").unlink()
    assert main(["evaluate", "--report-only", str(out)]) == 0
    md = (out / "trials.md").read_text()
    assert "2 simulated trials" in md and "Produced by `screwlfd evaluate " in md


def _comparable(path):
    rows = [json.loads(line) for line in lines(path)]
    return sorted(({k: v for k, v in r.items() if k not in RUN_FIELDS} for r in rows),
                  key=lambda r: r["seed"])


def test_ray_backend_gives_the_local_rows_and_resumes(resumed, tmp_path, capsys, monkeypatch):
    ray = pytest.importorskip("ray")
    monkeypatch.setenv("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")  # undone after the test
    monkeypatch.setattr(ray._private.ray_constants, "ENABLE_RAY_CLUSTER", False)
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(SWEEP.format(workers=2))
    out = tmp_path / "ray_report"
    from screwlfd_drake.evaluation.backends import loopback_only
    loopback_only(ray)
    ray.init(num_cpus=2, _node_ip_address="127.0.0.1", include_dashboard=False)
    assert [n["NodeManagerAddress"] for n in ray.nodes()] == ["127.0.0.1"]
    try:
        assert main(["evaluate", str(sweep), "-o", str(out), "--backend", "ray"]) == 0
        assert "a Ray cluster of 2 CPU(s)" in capsys.readouterr().err
        assert _comparable(out / "trials.jsonl") == _comparable(resumed[0] / "trials.jsonl")
        assert main(["evaluate", str(sweep), "-o", str(out), "--backend", "ray"]) == 0
        assert "2 trials, 2 already in" in capsys.readouterr().err
        assert len(lines(out / "trials.jsonl")) == 2
    finally:
        ray.shutdown()
