"""Progress bars: simulated time out of the bound, the mode, the real-time factor."""

import io
import re

from screwlfd_drake.cli import main
from screwlfd_drake.display.progress import SimProgress, activated, report


def _last_line(text):
    return [line for line in re.split(r"[\r\n]", text) if line.strip()][-1]


def test_the_bar_ends_on_the_final_state():
    out = io.StringIO()
    with SimProgress(10.0, "peg forward", file=out) as bar:
        for k in range(1, 9):
            bar.update(0.5 * k, "free space")
        bar.finish("primitive 1 of 1: 12.0 mm, ended: completed", 4.2)
    line = _last_line(out.getvalue())
    assert line.startswith("peg forward:  42%")
    assert "4.2/10.0 s simulated [00:00, " in line and "left" not in line
    assert "primitive 1 of 1: 12.0 mm, ended: completed" in line
    assert re.search(r"\d+\.\d\dx real time\]$", line), line


def test_report_feeds_only_an_activated_bar():
    report(1.0, "ignored")   # no bar open: nothing happens
    out = io.StringIO()
    with activated(40.0, "lock demonstration", file=out) as bar:
        report(2.0, "insert", total_s=20.0)
        bar.finish("done")
    assert "2.0/20.0 s simulated" in _last_line(out.getvalue())


def test_run_shows_a_bar_that_ends_on_how_the_skill_ended(tmp_path, capsys):
    experiment = tmp_path / "short.yaml"
    experiment.write_text("task: peg\ndirection: forward\ndemonstration: {unfinished: 0.6}\n"
                          "simulation: {duration_s: 1.5}\n")
    status = main(["run", str(experiment), "--json"])
    err = capsys.readouterr().err
    assert status == 1   # 1.5 s is too short to insert the peg
    line = _last_line(err)
    assert line.startswith("peg_forward: 100%"), err
    assert "1.5/1.5 s simulated" in line
    assert "ended: timeout" in line
    assert re.search(r"\d+\.\d\dx real time\]$", line), line
    assert "Meshcat" not in err
