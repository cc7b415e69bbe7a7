"""`screwlfd learn / segment / inspect` end to end, and their handling of bad input."""

import json
import subprocess
import sys

import numpy as np
import pytest

from screwlfd_drake.cli import main
from screwlfd_drake.demonstrations.demonstration import save_demonstration
from screwlfd_drake.learning.synthetic import random_demonstration
from screwlfd_drake.paths import DATA_DIR

BUNDLED = DATA_DIR / "synthetic_demo.npz"


@pytest.fixture(scope="module")
def demo_file(tmp_path_factory):
    demo, truth = random_demonstration(2)
    path = tmp_path_factory.mktemp("demo") / "demo.npz"
    save_demonstration(demo, path)
    return path, demo, truth


def test_bundled_demo_exists_and_is_small():
    assert BUNDLED.is_file() and BUNDLED.stat().st_size < 1_000_000


def test_learn_then_inspect(demo_file, tmp_path, capsys):
    path, demo, truth = demo_file
    out = tmp_path / "skill.yaml"
    assert main(["learn", str(path), "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert f"learned {len(truth.motions)} primitive(s)" in text and out.is_file()
    assert main(["inspect", str(out)]) == 0
    table = capsys.readouterr().out
    assert "kind" in table and "axis s" in table and "pitch h" in table and "theta_end" in table
    assert table.count("screw") + table.count("translation") >= len(truth.motions)


def test_segment_writes_json_and_plot(demo_file, tmp_path, capsys):
    path, demo, truth = demo_file
    out, png = tmp_path / "seg.json", tmp_path / "seg.png"
    assert main(["segment", str(path), "--method", "ours", "-o", str(out), "--plot", str(png)]) == 0
    segs = json.loads(out.read_text())["segments"]
    assert segs[0][0] == truth.contact_onset and segs[-1][1] == truth.contact_end
    assert all(b == c for (_, b), (c, _) in zip(segs[:-1], segs[1:]))
    assert len(segs) == len(truth.motions)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "F1@0.2s" in capsys.readouterr().out


def test_segment_on_the_bundled_demo(tmp_path):
    assert main(["segment", str(BUNDLED), "-o", str(tmp_path / "s.json")]) == 0


def test_unknown_method_is_rejected(demo_file, tmp_path):
    with pytest.raises(SystemExit) as e:
        main(["segment", str(demo_file[0]), "--method", "nope", "-o", str(tmp_path / "s.json")])
    assert e.value.code == 2


def bad_demos(tmp_path):
    demo, _ = random_demonstration(2)
    base = dict(t=demo.t, p_WE=demo.p_WE, quat_WE=demo.quat_WE, force_E=demo.force_E,
                torque_E=demo.torque_E)
    cases = {}

    def npz(name, **kw):
        d = dict(base)
        d.update(kw)
        d = {k: v for k, v in d.items() if v is not None}
        path = tmp_path / f"{name}.npz"
        np.savez(path, **d)
        cases[name] = path

    nan = demo.p_WE.copy()
    nan[7, 2] = np.nan
    t = demo.t.copy()
    t[12] = t[11]
    q = demo.quat_WE.copy()
    q[3] *= 2
    npz("missing_key", torque_E=None)
    npz("wrong_shape", p_WE=demo.p_WE[:, :2])
    npz("nan", p_WE=nan)
    npz("time", t=t)
    npz("short", **{k: v[:100] for k, v in base.items()})
    npz("quat", quat_WE=q)
    npz("no_contact", force_E=np.zeros_like(demo.force_E))
    csv = tmp_path / "header.csv"
    csv.write_text("t,x,y\n0,1,2\n")
    cases["header"] = csv
    txt = tmp_path / "demo.txt"
    txt.write_text("hello")
    cases["not_npz_csv"] = txt
    junk = tmp_path / "junk.npz"
    junk.write_bytes(b"garbage")
    cases["junk"] = junk
    return cases


MESSAGES = {
    "missing_key": "missing key 'torque_E'",
    "wrong_shape": "'p_WE' has shape",
    "nan": "'p_WE' row 7",
    "time": "row 12: time is not strictly increasing",
    "short": "only 100 samples",
    "quat": "row 3: quaternion norm",
    "no_contact": "no contact detected above 2.5 N — is force_E in newtons?",
    "header": "line 1: wrong header",
    "not_npz_csv": "expected .npz or .csv",
    "junk": "not a readable .npz",
}


@pytest.mark.parametrize("command", ["learn", "segment"])
def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, capsys, command):
    for name, path in bad_demos(tmp_path).items():
        out = tmp_path / "out.yaml"
        out.write_text("previous result\n")
        assert main([command, str(path), "-o", str(out)]) == 2, name
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and MESSAGES[name] in err[0], (name, err)
        assert out.read_text() == "previous result\n", name
        assert sorted(p.name for p in tmp_path.iterdir() if p.name.startswith(".")) == []


def test_no_traceback_from_the_console_script(tmp_path):
    bad = tmp_path / "demo.npz"
    bad.write_bytes(b"garbage")
    r = subprocess.run([sys.executable, "-m", "screwlfd_drake.cli", "learn", str(bad), "-o",
                        str(tmp_path / "s.yaml")], capture_output=True, text=True)
    assert r.returncode == 2
    assert "Traceback" not in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "s.yaml").exists()


def test_inspect_bad_skill(tmp_path, capsys):
    bad = tmp_path / "skill.yaml"
    bad.write_text("format: nope\n")
    assert main(["inspect", str(bad)]) == 2
    assert "not a skill file" in capsys.readouterr().err
