import pytest

from screwlfd_drake.errors import UserError
from screwlfd_drake.evaluation.trial_report import report_files, table
from screwlfd_drake.evaluation.trials import TrialSweep, cells, check


def _rows(sweep, succeed):
    return [{"method": m, "task": t, "direction": d, "demonstration": demo, "teacher_seed": k,
             "seed": s, "success": succeed(m, t, d, demo, s), "reason": "completed"}
            for m, t, d, demo, k, s, _ in cells(sweep)]


def test_cells_cover_the_whole_sweep():
    sweep = TrialSweep(methods=["ours", "dmp"], tasks=["peg", "lock"], trials_per_cell=3)
    assert len(cells(sweep)) == 2 * 2 * 2 * 2 * 3
    assert len(set(cells(sweep))) == len(cells(sweep))
    two_teachers = TrialSweep(methods=["ours"], tasks=["peg"], trials_per_cell=3,
                              teacher_seeds=[0, 7])
    assert len(cells(two_teachers)) == 2 * 2 * 2 * 3
    assert {c[4] for c in cells(two_teachers)} == {0, 7}


def test_table_counts_successes_per_cell_and_direction():
    sweep = TrialSweep(methods=["ours", "dmp"], tasks=["peg", "lock"], trials_per_cell=5)
    rows = _rows(sweep, lambda m, t, d, demo, s: m == "ours" or (t == "peg" and s <= 2))
    text = table(rows, sweep, "complete", with_paper=False)
    # the paper's count beside ours where it has the cell
    assert table(rows, sweep, "complete").splitlines()[2].startswith("| ours | 5/5 (5) |")
    ours = next(line for line in text.splitlines() if line.startswith("| ours"))
    dmp = next(line for line in text.splitlines() if line.startswith("| dmp"))
    assert ours == "| ours | 5/5 | 5/5 | 5/5 | 5/5 | 10/10 | 10/10 |"
    assert dmp == "| dmp | 2/5 | 0/5 | 2/5 | 0/5 | 2/10 | 2/10 |"
    files = report_files(rows, sweep, "screwlfd evaluate x.yaml -o r")
    assert "## Why trials failed" in files["trials.md"][0]
    assert "Partial" not in files["trials.md"][0]
    assert "Partial: 80 of 100 trials done" in report_files(rows, sweep, "c", 100)["trials.md"][0]
    assert files["trials.csv"][0].count("\n") == len(rows) + 1
    assert files["trials.png"][0][:4] == b"\x89PNG"


@pytest.mark.parametrize("changes, message", [
    ({"methods": ["mine"]}, r"methods\[0\]: unknown 'mine'"),
    ({"tasks": []}, "tasks: must not be empty"),
    ({"unfinished_fraction": {"peg": 1.5}}, "unfinished_fraction.peg: must be in"),
    ({"unfinished_fraction": {}}, "unfinished_fraction: no fraction for task 'peg'"),
    ({"trials_per_cell": 0}, "trials_per_cell: must be at least 1"),
    ({"teacher_seeds": []}, "teacher_seeds: must not be empty"),
    ({"teacher_seeds": [0, -1]}, r"teacher_seeds\[1\]: must be >= 0"),
    ({"teacher_seeds": [3, 3]}, r"teacher_seeds\[1\]: 3 is listed twice"),
])
def test_bad_sweeps_name_the_field(changes, message):
    sweep = TrialSweep(tasks=["peg"], **changes) if "tasks" not in changes else TrialSweep(**changes)
    with pytest.raises(UserError, match=message):
        check(sweep, "sweep.yaml")


def test_progress_reached_adds_up_the_grasps_of_a_regrasped_primitive():
    import numpy as np
    from screwlfd_drake.trial.result import progress_reached as _progress_reached
    from screwlfd_drake.systems.modes import SkillMode
    P, O = int(SkillMode.PRIMITIVE), int(SkillMode.REGRASP_OPEN)
    mode = np.array([P, P, P, O, O, P, P, P])
    theta = np.array([0.0, 0.8, 1.5, 1.5, 0.0, 0.1, 0.9, 1.4])
    log = {"mode": mode, "primitive_index": np.zeros(8), "theta": theta}
    assert abs(_progress_reached(log, 0) - 2.9) < 1e-12
    assert _progress_reached(log, 1) == 0.0
