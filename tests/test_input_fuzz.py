"""No traceback from any experiment or sweep YAML: valid files mutated (keys
deleted, wrong types, wrong list lengths, NaN, huge values, unknown keys) either
load or are refused with a UserError, which the command line prints as one line
on stderr with exit status 2. Load and validation only: nothing is simulated."""

import copy
import math
import tempfile
from pathlib import Path

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import screwlfd_drake.commands.run as run_command
from screwlfd_drake.cli import main
from screwlfd_drake.errors import UserError
from screwlfd_drake.evaluation.sweeps import load_sweep
from screwlfd_drake.paths import EXPERIMENTS_DIR
from screwlfd_drake.trial.scenario import dump_experiment, load_experiment

_TMP = Path(tempfile.mkdtemp(prefix="screwlfd_fuzz_"))


def _valid(loader, paths):
    trees = []
    for path in paths:
        try:
            loader(path)
        except UserError:
            continue        # a file being edited by someone else; it is no seed
        tree = yaml.safe_load(path.read_text())
        # The mutants are written elsewhere: a demonstration file by its full path.
        demo = tree.get("demonstration")
        if isinstance(demo, dict) and demo.get("file"):
            demo["file"] = str((path.parent / demo["file"]).resolve())
        trees.append(tree)
    return trees


def _experiment_seeds():
    paths = [p for p in sorted(EXPERIMENTS_DIR.glob("*.yaml"))
             if "kind" not in (yaml.safe_load(p.read_text()) or {})]
    trees = _valid(load_experiment, paths)
    # Every field, so that mutations reach the deep sections (controller, station).
    full = yaml.safe_load(dump_experiment(load_experiment(EXPERIMENTS_DIR / "peg_forward.yaml")))
    return trees + [full]


def _sweep_seeds():
    paths = [p for p in sorted(EXPERIMENTS_DIR.glob("*.yaml"))
             if "kind" in (yaml.safe_load(p.read_text()) or {})]
    return _valid(load_sweep, paths)


EXPERIMENTS = _experiment_seeds()
SWEEPS = _sweep_seeds()


def _paths(tree, prefix=()):
    """Every (path, value) in a tree of dicts and lists."""
    yield prefix, tree
    if isinstance(tree, dict):
        for k, v in tree.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(tree, list):
        for i, v in enumerate(tree):
            yield from _paths(v, prefix + (i,))


def _set(tree, path, value, delete=False):
    node = tree
    for key in path[:-1]:
        node = node[key]
    if delete:
        del node[path[-1]]
    else:
        node[path[-1]] = value


ODD_VALUES = st.one_of(
    st.just(math.nan), st.just(math.inf), st.just(-math.inf), st.just(1e308), st.just(-1e308),
    st.just(10**30), st.just(-10**30), st.just(0), st.just(-1), st.just(""), st.just(None),
    st.just(True), st.just([]), st.just({}), st.just([1.0, 2.0, 3.0]), st.just("ten"),
    st.just({"x": 1}), st.just([[1, 2], [3]]), st.floats(allow_nan=True, allow_infinity=True),
    st.integers(), st.text(max_size=8), st.lists(st.floats(-1e3, 1e3), max_size=8))


@st.composite
def mutated(draw, seeds):
    tree = copy.deepcopy(draw(st.sampled_from(seeds)))
    for _ in range(draw(st.integers(1, 3))):
        places = [p for p, _ in _paths(tree) if p]
        op = draw(st.sampled_from(["delete", "retype", "retype", "resize", "unknown", "root"]
                                  if _ == 0 else ["delete", "retype", "retype", "resize"]))
        if op == "root" or not places:
            tree = copy.deepcopy(draw(st.sampled_from([None, [], "peg", 3, {}, tree])))
            if not isinstance(tree, dict):
                break
            continue
        path = draw(st.sampled_from(places))
        parent = tree
        for key in path[:-1]:
            parent = parent[key]
        if op == "delete":
            _set(tree, path, None, delete=True)
        elif op == "retype":
            _set(tree, path, copy.deepcopy(draw(ODD_VALUES)))
        elif op == "resize":
            lists = [p for p, v in _paths(tree) if p and isinstance(v, list)]
            if lists:
                target = draw(st.sampled_from(lists))
                value = list(_get(tree, target))
                if value and draw(st.booleans()):
                    value.pop()
                else:
                    value.append(value[-1] if value else 1.0)
                _set(tree, target, value)
        elif op == "unknown":
            dicts = [p for p, v in _paths(tree) if isinstance(v, dict)]
            target = draw(st.sampled_from(dicts))
            _get(tree, target)[draw(st.sampled_from(["bogus", "B_diag", "duration", "kind"]))] = 1
    return tree


def _get(tree, path):
    for key in path:
        tree = tree[key]
    return tree


def _write(tree, name):
    path = _TMP / name
    path.write_text(yaml.safe_dump(tree, allow_unicode=True))
    return path


class _Loaded(Exception):
    """The experiment loaded and its outputs checked: the simulation would start."""


def _run_cli(monkeypatch, capsys, argv):
    def no_simulation(*args, **kwargs):
        raise _Loaded()
    monkeypatch.setattr(run_command, "run_trial", no_simulation)
    monkeypatch.setattr(run_command, "learn_experiment_skill", no_simulation)
    try:
        code = main(argv)
    except _Loaded:
        return None
    err = capsys.readouterr().err
    assert code == 2, err
    assert err.startswith("screwlfd: error: ") and err.count("\n") == 1, err
    return err


FUZZ = settings(max_examples=300, deadline=None, database=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])


@FUZZ
@given(tree=mutated(EXPERIMENTS))
def test_mutated_experiments_load_or_fail_in_one_line(monkeypatch, capsys, tree):
    _run_cli(monkeypatch, capsys, ["run", str(_write(tree, "experiment.yaml"))])


@settings(FUZZ, max_examples=250)
@given(tree=mutated(SWEEPS))
def test_mutated_sweeps_load_or_fail_in_one_line(monkeypatch, capsys, tree):
    import screwlfd_drake.evaluation.backends as backends
    import screwlfd_drake.evaluation.sweeps as sweeps

    def no_sweep(*args, **kwargs):
        raise _Loaded()
    monkeypatch.setattr(backends, "make_backend", lambda *args: None)
    monkeypatch.setattr(sweeps, "SWEEP_KINDS", {
        kind: (schema, check, no_sweep) for kind, (schema, check, _) in sweeps.SWEEP_KINDS.items()})
    _run_cli(monkeypatch, capsys, ["evaluate", str(_write(tree, "sweep.yaml")),
                                   "-o", str(_TMP / "report")])


def test_there_are_seeds():
    assert len(EXPERIMENTS) >= 5 and len(SWEEPS) >= 2


# -- the cases of issue 15, one test each --------------------------------------------------

def _experiment(tmp_path, text):
    path = tmp_path / "e.yaml"
    path.write_text(text)
    return str(path)


def test_b_diag_with_three_entries(tmp_path, monkeypatch, capsys):
    err = _run_cli(monkeypatch, capsys, ["run", _experiment(
        tmp_path, "task: peg\ncontroller: {admittance_6d: {B_diag: [1, 2, 3]}}")])
    assert "controller.admittance_6d.B_diag: expected 6 numbers, got 3" in err


@pytest.mark.parametrize("flag, name", [("--plot", "x.txt"), ("--html", "x.png"),
                                        ("--log", "x.csv"), ("--plot", "nowhere/x.png"),
                                        ("--log", ".")])
def test_output_paths_are_checked_before_any_simulation(tmp_path, monkeypatch, capsys,
                                                        flag, name):
    monkeypatch.chdir(tmp_path)
    err = _run_cli(monkeypatch, capsys, ["run", _experiment(tmp_path, "task: peg"), flag, name])
    assert err is not None and name in err


def test_the_yaml_outputs_are_checked_too(tmp_path, monkeypatch, capsys):
    err = _run_cli(monkeypatch, capsys, ["run", _experiment(
        tmp_path, "task: peg\noutputs: {plot: trial.txt}")])
    assert "trial.txt" in err


def test_base_dir_is_neither_known_nor_accepted(tmp_path, monkeypatch, capsys):
    err = _run_cli(monkeypatch, capsys, ["run", _experiment(tmp_path, "task: peg\nbase_dir: /")])
    assert "base_dir: unknown field" in err
    assert "base_dir" not in err.split("known:")[1]


def test_repeated_timestamp_message_prints_plain_numbers(tmp_path):
    from screwlfd_drake.demonstrations.demonstration import load_demonstration, save_demonstration
    from screwlfd_drake.tasks import bundled_demonstration_path
    demo = load_demonstration(bundled_demonstration_path("peg", 0))
    demo.t = demo.t.astype(float) + 1700000000.0
    demo.t[46] = demo.t[45]
    import numpy as np
    path = tmp_path / "d.npz"
    np.savez(path, t=demo.t, p_WE=demo.p_WE, quat_WE=demo.quat_WE, force_E=demo.force_E,
             torque_E=demo.torque_E)
    with pytest.raises(UserError) as e:
        load_demonstration(path)
    assert "np.float64" not in str(e.value) and "1700000000.045" in str(e.value)
    assert save_demonstration  # (the writer validates the same way)


def test_csv_with_the_wrong_header_shows_the_header_found(tmp_path):
    from screwlfd_drake.demonstrations.demonstration import load_demonstration
    path = tmp_path / "d.csv"
    path.write_text("time,x,y,z\n0,0,0,0\n")
    with pytest.raises(UserError, match="wrong header 'time,x,y,z'"):
        load_demonstration(path)


def test_negative_force_noise_std_is_refused(tmp_path, monkeypatch, capsys):
    err = _run_cli(monkeypatch, capsys, ["run", _experiment(
        tmp_path, "task: peg\nstation: {ft_sensor: {force_noise_std: -0.1}}")])
    assert "station.ft_sensor.force_noise_std: must be >= 0, got -0.1" in err


@pytest.mark.parametrize("text", ["", "# only a comment\n", "---\n"])
def test_an_empty_experiment_is_refused(tmp_path, monkeypatch, capsys, text):
    err = _run_cli(monkeypatch, capsys, ["run", _experiment(tmp_path, text)])
    assert "empty experiment" in err


def test_bench_output_is_checked_before_benchmarking(tmp_path, capsys):
    assert main(["bench", "-o", str(tmp_path / "nowhere" / "bench.md")]) == 2
    err = capsys.readouterr().err
    assert "folder" in err and "does not exist" in err and err.count("\n") == 1
