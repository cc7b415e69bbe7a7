import pytest

from screwlfd_drake.errors import UserError
from screwlfd_drake.trial_sweep import TrialSweep, cells, check, report_files, table


def _rows(sweep, succeed):
    return [{"method": m, "task": t, "direction": d, "demonstration": demo, "seed": s,
             "success": succeed(m, t, d, demo, s), "reason": "completed"}
            for m, t, d, demo, s in cells(sweep)]


def test_cells_cover_the_whole_sweep():
    sweep = TrialSweep(methods=["ours", "dmp"], tasks=["peg", "lock"], trials_per_cell=3)
    assert len(cells(sweep)) == 2 * 2 * 2 * 2 * 3
    assert len(set(cells(sweep))) == len(cells(sweep))


def test_table_counts_successes_per_cell_and_direction():
    sweep = TrialSweep(methods=["ours", "dmp"], tasks=["peg", "lock"], trials_per_cell=5)
    rows = _rows(sweep, lambda m, t, d, demo, s: m == "ours" or (t == "peg" and s <= 2))
    text = table(rows, sweep, "complete")
    ours = next(line for line in text.splitlines() if line.startswith("| ours"))
    dmp = next(line for line in text.splitlines() if line.startswith("| dmp"))
    assert ours == "| ours | 5/5 | 5/5 | 5/5 | 5/5 | 10/10 | 10/10 |"
    assert dmp == "| dmp | 2/5 | 0/5 | 2/5 | 0/5 | 2/10 | 2/10 |"
    files = report_files(rows, sweep, "screwlfd evaluate x.yaml -o r")
    assert "## Why trials failed" in files["trials.md"][0]
    assert files["trials.csv"][0].count("\n") == len(rows) + 1
    assert files["trials.png"][0][:4] == b"\x89PNG"


@pytest.mark.parametrize("changes, message", [
    ({"methods": ["mine"]}, r"methods\[0\]: unknown 'mine'"),
    ({"tasks": []}, "tasks: must not be empty"),
    ({"unfinished_fraction": {"peg": 1.5}}, "unfinished_fraction.peg: must be in"),
    ({"unfinished_fraction": {}}, "unfinished_fraction: no fraction for task 'peg'"),
    ({"trials_per_cell": 0}, "trials_per_cell: must be at least 1"),
])
def test_bad_sweeps_name_the_field(changes, message):
    sweep = TrialSweep(tasks=["peg"], **changes) if "tasks" not in changes else TrialSweep(**changes)
    with pytest.raises(UserError, match=message):
        check(sweep, "sweep.yaml")
