"""What a user reads: diagram without Graphviz, units and numbering, a quiet Meshcat."""

import logging
import shutil

import numpy as np
import pytest

from screwlfd_drake.cli import main
from screwlfd_drake.commands.inspect import primitive_table
from screwlfd_drake.learning.skill import load_skill
from screwlfd_drake.station import replay
from screwlfd_drake.display.units import progress_text


def test_diagram_without_graphviz_writes_the_dot_says_how_and_fails(tmp_path, capsys,
                                                                    monkeypatch):
    real_which = shutil.which
    monkeypatch.setattr(shutil, "which", lambda name: None if name == "dot" else real_which(name))
    out = tmp_path / "x.svg"
    assert main(["diagram", "experiments/peg_forward.yaml", "-o", str(out), "--depth", "1"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert (tmp_path / "x.dot").read_text().startswith("digraph")
    assert not out.exists()
    assert len(err) == 1 and f"dot -Tsvg {tmp_path / 'x.dot'} -o {out}" in err[0]


def test_units_and_one_numbering(tmp_path, capsys):
    assert progress_text("translation", 0.0255) == "25.5 mm"
    assert progress_text("screw", np.pi / 2) == "90.0 deg"
    assert main(["learn", "screwlfd_drake/data/lock_0.npz", "-o", str(tmp_path / "s.yaml")]) == 0
    rows = primitive_table(load_skill(tmp_path / "s.yaml")).splitlines()[2:]
    assert [r.split()[0] for r in rows] == ["1", "2"]
    assert rows[0].split()[1] == "translation" and " mm " in rows[0]
    assert rows[1].split()[1] == "screw" and " deg (" in rows[1]


@pytest.mark.usefixtures("meshcat_allowed")
def test_meshcat_announces_itself_only_for_a_live_viewer(caplog):
    caplog.set_level(logging.INFO, logger="drake")
    replay.set_live_viewer(False)
    replay.make_meshcat()
    assert "Meshcat listening" not in caplog.text
    try:
        replay.set_live_viewer(True)
        replay.make_meshcat()
        assert "Meshcat listening" in caplog.text
    finally:
        replay.set_live_viewer(False)
