"""The trial and segmentation figures: mode band, progress per unit, legends."""

import numpy as np

from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.learning.plots import plot_segmentation
from screwlfd_drake.paths import DATA_DIR
from screwlfd_drake.systems.modes import SkillMode
from screwlfd_drake.trial.plot import end_label, mode_spans, plot_trial, primitive_progress
from screwlfd_drake.trial.result import TrialResult


def _result(reason="completed"):
    """A screw-driving-like log: translation primitive, then a screw split by a regrasp."""
    t = np.arange(0.0, 10.0, 0.01)
    mode = np.full(len(t), int(SkillMode.FREE_SPACE))
    index = np.zeros(len(t))
    theta = np.zeros(len(t))
    mode[200:400] = SkillMode.PRIMITIVE
    theta[200:400] = np.linspace(0, 0.02, 200)          # 20 mm
    mode[400:700] = SkillMode.PRIMITIVE
    index[400:] = 1
    theta[400:700] = np.linspace(0, 2.0, 300)           # 2 rad, then a regrasp
    mode[700:750] = SkillMode.REGRASP_ROTATE
    mode[750:] = SkillMode.PRIMITIVE
    theta[750:] = np.linspace(0, 1.0, 250)              # 1 rad more
    log = {"t": t, "p_WE": np.zeros((len(t), 3)), "rpy_WE": np.zeros((len(t), 3)),
           "wrench_E": np.zeros((len(t), 6)), "theta": theta, "mode": mode,
           "primitive_index": index}
    return TrialResult(success=True, reason=reason, duration_s=10.0, peak_force_N=0.0,
                       peak_torque_Nm=0.0, theta_reached=[0.02, 3.0],
                       theta_demonstrated=[0.015, 1.5], log=log,
                       mode_names=[m.name for m in SkillMode],
                       primitive_kinds=["translation", "screw"],
                       wrench_limits={"force_limit_N": 25.0, "torque_limit_Nm": 2.0,
                                      "tz_limit_Nm": 10.0})


def test_mode_spans_name_each_primitive_and_the_end():
    r = _result()
    names = [name for _, _, name in mode_spans(r)]
    assert names == ["FREE_SPACE", "PRIMITIVE 1", "PRIMITIVE 2", "REGRASP_ROTATE",
                     "PRIMITIVE 2"]
    assert end_label(r) == "DONE"
    assert end_label(_result("timeout")) == "TIMEOUT"


def test_progress_is_summed_over_the_grasps():
    p = primitive_progress(_result().log, 1)
    assert np.isnan(p[:400]).all() and np.isnan(p[700:750]).all()
    assert np.isclose(np.nanmax(p), 3.0)


def test_summary_shows_units():
    text = _result().summary()
    assert "20.0 mm / 15.0 mm" in text and "171.9 deg / 85.9 deg" in text


def test_figures_are_written(tmp_path):
    plot_trial(_result(), tmp_path / "trial.png", title="screw forward")
    assert (tmp_path / "trial.png").stat().st_size > 10_000
    demo = load_demonstration(DATA_DIR / "lock_0.npz")
    plot_segmentation(demo, [(3756, 6743), (6743, 11096)], tmp_path / "seg.png", title="lock")
    assert (tmp_path / "seg.png").stat().st_size > 10_000
