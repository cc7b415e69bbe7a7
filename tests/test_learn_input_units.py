"""`screwlfd learn` on demonstrations not at 1 kHz or not in metres (issue 14, item 5)."""

import re
from dataclasses import replace

import numpy as np
import pytest

from screwlfd_drake.cli import main
from screwlfd_drake.demonstrations.demonstration import load_demonstration, save_demonstration, validate
from screwlfd_drake.errors import UserError
from screwlfd_drake.learning.synthetic import random_demonstration


def test_learn_on_a_200_hz_csv_prints_contact_in_the_files_own_samples(tmp_path, capsys):
    demo, truth = random_demonstration(2, n_motions=1, rate_hz=200.0)
    path = tmp_path / "demo.csv"
    save_demonstration(demo, path)
    assert main(["learn", str(path), "-o", str(tmp_path / "skill.yaml")]) == 0
    line = capsys.readouterr().out.splitlines()[0]
    m = re.search(r"\((\d+) samples, contact ([\d.]+)\.\.([\d.]+) s = samples (\d+)\.\.(\d+)\)", line)
    assert m, line
    n, t_on, t_end, i_on, i_end = (float(g) for g in m.groups())
    assert n == demo.num_samples and 0 < i_on < i_end <= n
    # The file's onset, within a sample at 200 Hz, in seconds and in samples.
    assert abs(i_on - truth.contact_onset) <= 1
    assert abs(t_on - demo.t[truth.contact_onset] + demo.t[0]) <= 0.0055


def test_positions_in_millimetres_are_refused_with_a_hint(tmp_path, capsys):
    demo, _ = random_demonstration(2, n_motions=1)
    mm = replace(demo, p_WE=demo.p_WE * 1000.0)
    with pytest.raises(UserError, match=r"positions up to .* m: are p_WE in metres\?"):
        validate(mm)
    path = tmp_path / "demo_mm.npz"
    np.savez(path, t=mm.t, p_WE=mm.p_WE, quat_WE=mm.quat_WE, force_E=mm.force_E,
             torque_E=mm.torque_E)
    with pytest.raises(UserError):
        load_demonstration(path)
    assert main(["learn", str(path), "-o", str(tmp_path / "skill.yaml")]) == 2
    assert "are p_WE in metres?" in capsys.readouterr().err


def test_positions_in_metres_are_accepted():
    demo, _ = random_demonstration(2, n_motions=1)
    validate(demo)
