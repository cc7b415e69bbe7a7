"""The README's main job, end to end, with both Meshcat replays (a localhost
Meshcat: CI runs under DRAKE_ALLOW_NETWORK=meshcat, which still refuses every
package download)."""

from screwlfd_drake.cli import main


def test_quickstart_learns_runs_both_directions_and_reports(tmp_path, capsys, meshcat_allowed):
    out = tmp_path / "qs"
    status = main(["quickstart", "-o", str(out)])
    printed = capsys.readouterr().out
    for name in ("skill.yaml", "segmentation.png", "trial_forward.png", "trial_reverse.png",
                 "diagram_forward.dot", "report.md", "replay_forward.html", "replay_reverse.html"):
        assert (out / name).is_file(), name
    for direction in ("forward", "reverse"):
        replay = (out / f"replay_{direction}.html").read_text()
        # A recorded animation, not an empty scene.
        assert len(replay) > 100_000 and "animation" in replay.lower(), direction
    report = (out / "report.md").read_text()
    assert "| forward |" in report and "| reverse |" in report
    # Exit status 0 means both trials succeeded (quickstart exits 1 otherwise).
    assert status == 0, printed


def test_quickstart_rejects_a_bad_fraction(tmp_path, capsys):
    assert main(["quickstart", "-o", str(tmp_path / "x"), "--unfinished", "0"]) == 2
    assert "--unfinished must be in (0, 1]" in capsys.readouterr().err
    assert not (tmp_path / "x").exists()
