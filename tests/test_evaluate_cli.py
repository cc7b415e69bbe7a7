"""`screwlfd evaluate SWEEP.yaml -o report/`: bad sweeps fail in one line, good ones report."""

import pytest

from screwlfd_drake.cli import main


def write(tmp_path, text):
    p = tmp_path / "sweep.yaml"
    p.write_text(text)
    return p


@pytest.mark.parametrize("text, field", [
    ("kind: segmentation\nmethods: [ours, magic]\n", "methods[1]"),
    ("kind: segmentation\nmethods: []\n", "methods"),
    ("kind: segmentation\ntasks: [peg, juggling]\n", "tasks[1]"),
    ("kind: segmentation\nseeds: [0, two]\n", "seeds[1]"),
    ("kind: segmentation\nseeds: [0, 0]\n", "seeds[1]"),
    ("kind: segmentation\nseeds: [-1]\n", "seeds[0]"),
    ("kind: segmentation\nmethod: [ours]\n", "method"),
    ("kind: juggling\n", "kind"),
    ("methods: [ours]\n", "kind"),
    ("kind: [segmentation]\n", "kind"),
    ("kind: segmentation\nseeds: [0\n", "line"),
])
def test_bad_sweep_fails_in_one_line_naming_the_field(tmp_path, capsys, text, field):
    out = tmp_path / "report"
    assert main(["evaluate", str(write(tmp_path, text)), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("screwlfd: error: ")
    assert field in err
    assert not out.exists()


def test_missing_sweep_file(tmp_path, capsys):
    assert main(["evaluate", str(tmp_path / "nope.yaml"), "-o", str(tmp_path / "r")]) == 2
    assert "no such file" in capsys.readouterr().err


def test_output_parent_must_exist(tmp_path, capsys):
    sweep = write(tmp_path, "kind: segmentation\nmethods: [ours]\ntasks: [peg]\nseeds: [0]\n")
    assert main(["evaluate", str(sweep), "-o", str(tmp_path / "no" / "report")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_sweep_writes_table_csv_and_plot(tmp_path, capsys):
    sweep = write(tmp_path, "kind: segmentation\nmethods: [ours, kts]\ntasks: [peg]\n"
                            "seeds: [0, 1]\n")
    out = tmp_path / "report"
    assert main(["evaluate", str(sweep), "-o", str(out)]) == 0
    captured = capsys.readouterr()
    assert "[4/4] kts" in captured.err  # progress, one line per segmentation
    md = (out / "segmentation.md").read_text()
    assert "| ours |" in md and "| kts |" in md and "2 demonstrations (peg; seeds 0-1 bundled)" in md
    assert len((out / "segmentation.csv").read_text().splitlines()) == 1 + 4
    assert (out / "segmentation.png").read_bytes()[:4] == b"\x89PNG"


def test_failed_sweep_leaves_an_existing_report(tmp_path):
    out = tmp_path / "report"
    out.mkdir()
    (out / "segmentation.md").write_text("old")
    bad = write(tmp_path, "kind: segmentation\nmethods: [x]\n")
    assert main(["evaluate", str(bad), "-o", str(out)]) == 2
    assert (out / "segmentation.md").read_text() == "old"
