import pytest

from screwlfd_drake.errors import UserError
from screwlfd_drake.trial.scenario import load_experiment


def write(tmp_path, text):
    path = tmp_path / "e.yaml"
    path.write_text(text)
    return path


def test_loads_and_resolves_relative_demo(tmp_path):
    (tmp_path / "d.npz").write_bytes(b"")
    e = load_experiment(write(tmp_path, "task: lock\ndirection: reverse\n"
                                        "demonstration: {file: d.npz, unfinished: 0.5}"))
    assert e.task == "lock" and e.direction == "reverse"
    assert e.demonstration.unfinished == 0.5
    assert e.base_dir == str(tmp_path.resolve())


@pytest.mark.parametrize("text, message", [
    ("task: cake", "task: unknown task 'cake'"),
    ("direction: sideways", "direction: must be one of"),
    ("demonstration: {unfinished: 0}", r"demonstration.unfinished: must be in \(0, 1\]"),
    ("demonstration: {file: missing.npz}", "demonstration.file: no such file"),
    ("simulation: {duration_s: -1}", "simulation.duration_s: must be positive"),
    ("simulaton: {duration_s: 1}", "simulaton: unknown field"),
    ("randomization_seed: one", "randomization_seed: expected an integer"),
    ("base_dir: /tmp", "base_dir: unknown field"),
    ("", "empty experiment"),
    ("controller: {admittance_6d: {B_diag: [1, 2, 3]}}",
     "controller.admittance_6d.B_diag: expected 6 numbers, got 3"),
    ("simulation: {duration_s: .nan}", "simulation.duration_s: expected a finite number"),
])
def test_bad_experiments_name_the_field(tmp_path, text, message):
    with pytest.raises(UserError, match=message):
        load_experiment(write(tmp_path, text))


def test_controller_overrides_layer_over_the_task_defaults(tmp_path):
    e = load_experiment(write(tmp_path, "task: lock\n"
                                        "controller: {admittance_6d: {B_diag: [80, 80, 80, 3, 3, 3]}}"))
    config = e.controller
    assert config.admittance_6d.B_diag == [80, 80, 80, 3, 3, 3]
    # Without overrides: the simulated station's adjustment, and on hardware the paper's.
    path = write(tmp_path, "task: lock\nsimulation: {duration_s: 33}")
    assert load_experiment(path).controller.admittance_6d.B_diag[:3] == [120, 120, 120]
    assert load_experiment(path, simulated=False).controller.admittance_6d.B_diag[:3] == [40, 40, 40]
    assert load_experiment(path).controller.supervisor.timeout_s == 33
    # The lock's own limits and weights are kept where nothing overrides them.
    assert config.limits.tz_limit_Nm == 0.6
    assert config.load_screw.kT_par == 30.0


@pytest.mark.parametrize("text, message", [
    ("controller: {admitance_6d: {}}", "controller.admitance_6d: unknown field"),
    ("controller: {admittance_6d: {B_diag: [a]}}", r"controller.admittance_6d.B_diag\[0\]: expected a number"),
])
def test_bad_controller_overrides_name_the_field(tmp_path, text, message):
    with pytest.raises(UserError, match=message):
        load_experiment(write(tmp_path, text))


def test_station_and_learning_sections_are_typed(tmp_path):
    e = load_experiment(write(tmp_path, "station: {point_contact_stiffness: 10000, "
                                        "ft_sensor: {lowpass_cutoff_hz: 50}}\n"
                                        "learning: {segmentation: {block_length_samples: 200}}"))
    assert e.learning.segmentation.block_length_samples == 200
    assert e.learning.segmentation.cos_threshold_rotation == 0.9
    config = e.station
    assert config.point_contact_stiffness == 10000 and config.ft_sensor.lowpass_cutoff_hz == 50
    with pytest.raises(UserError, match="station.ft_sensor.cutoff: unknown field"):
        load_experiment(write(tmp_path, "station: {ft_sensor: {cutoff: 50}}"))
