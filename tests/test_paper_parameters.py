"""The package's defaults are the paper's published parameters.

screwlfd_drake/data/paper_parameters.yaml holds the numbers the paper
publishes; this test loads it and compares it with the defaults of the
learning config, the controller config, the per-task controller presets
(scalar-load weights and wrench limits) and the tasks. A deliberate
deviation (docs/decisions.md) is applied on top of these defaults, never in
them, so a failure here means a default drifted from the paper.

Modules that the package restructure moves are imported from their new path
first and their old path second (`_first_module`).
"""

import importlib
import math
from pathlib import Path

import pytest
import yaml

import screwlfd_drake

PARAMETERS_FILE = Path(screwlfd_drake.__file__).resolve().parent / "data" / "paper_parameters.yaml"
try:  # the task registry, where it exists
    from screwlfd_drake.tasks import TASK_NAMES as TASKS
except ImportError:
    TASKS = ("peg", "battery", "lock", "screw")


def _first_module(*names):
    """The first of the named modules that imports (new layout first, then old)."""
    errors = []
    for name in names:
        try:
            return importlib.import_module(name)
        except ImportError as e:
            errors.append(f"{name}: {e}")
    pytest.fail("none of these modules imports: " + "; ".join(errors))


def _controller_config_module():
    return _first_module("screwlfd_drake.controller.config", "screwlfd_drake.controller_config")


@pytest.fixture(scope="module")
def paper():
    with open(PARAMETERS_FILE) as f:
        return yaml.safe_load(f)


def test_the_file_is_the_paper_parameters_file(paper):
    assert paper["format"] == "screwlfd-paper-parameters"
    assert paper["version"] == 1
    assert set(paper["task_wrench"]) == {"peg", "battery", "lock_insertion", "lock_rotation",
                                         "screw"}


# ------------------------------------------------------------------ learning


def test_learning_defaults(paper):
    from screwlfd_drake.learning.config import LearningConfig

    c = LearningConfig()
    assert c.contact_force_threshold_n == paper["contact_detection"]["force_threshold_N"]
    assert c.sample_rate_hz == pytest.approx(1.0 / paper["control"]["timestep_s"])
    fit = paper["screw_fitting"]
    assert c.screw_fit.weight_rotation == fit["weight_rotation"]
    assert c.screw_fit.weight_translation == fit["weight_translation"]
    assert c.screw_fit.loss == fit["loss"]


def test_segmentation_defaults(paper):
    from screwlfd_drake.learning.config import LearningConfig

    s = LearningConfig().segmentation
    p = paper["segmentation"]
    assert s.block_length_samples == p["block_length_samples"]
    assert s.cos_threshold_rotation == p["cos_threshold_rotation"]
    assert s.cos_threshold_translation == p["cos_threshold_translation"]
    assert s.refinement_weight_rotation == p["refinement_weight_rotation"]
    assert s.refinement_weight_translation == p["refinement_weight_translation"]
    assert s.small_motion_translation_m == p["small_motion_block"]["translation_m"]
    assert s.small_motion_rotation_deg == p["small_motion_block"]["rotation_deg"]
    assert list(s.hysteresis_translation_m) == p["global_refinement_hysteresis"]["translation_m"]
    assert list(s.hysteresis_rotation_deg) == p["global_refinement_hysteresis"]["rotation_deg"]
    assert s.dwell_translation_m == p["dwell_cleanup"]["translation_m"]
    assert s.dwell_rotation_deg == p["dwell_cleanup"]["rotation_deg"]


# ---------------------------------------------------------------- controller


def test_controller_defaults(paper):
    c = _controller_config_module().ControllerConfig()
    assert c.timestep_s == paper["control"]["timestep_s"]
    assert c.contact.force_threshold_N == paper["contact_detection"]["force_threshold_N"]

    spiral = paper["spiral_search"]
    for name in ("rate_hz", "max_radius_m", "angular_rate_rad_s", "radial_rate_m_s",
                 "termination_force_N", "termination_stable_samples"):
        assert getattr(c.spiral, name) == spiral[name], name

    adm = paper["admittance_6d"]
    for name in ("M_diag", "B_diag", "K_diag"):
        assert list(getattr(c.admittance_6d, name)) == adm[name], name
    assert c.admittance_6d.correction_limit_translation_m == adm["correction_limit_translation_m"]
    assert c.admittance_6d.correction_limit_rotation_rad == adm["correction_limit_rotation_rad"]

    prog = paper["progress_admittance_1d"]
    for name in ("damping_speed_product", "mass_to_damping", "termination_speed_fraction",
                 "termination_duration_s"):
        assert getattr(c.progress, name) == prog[name], name


def test_regrasp_rotation(paper):
    c = _controller_config_module().ControllerConfig()
    angle = math.radians(paper["tasks"]["screw"]["regrasp_rotation_deg"])
    assert c.regrasp.trigger_rotation_rad == pytest.approx(angle)
    assert c.regrasp.rotate_back_rad == pytest.approx(angle)


# The controller's two load-weight sets: translation primitives and screw
# primitives. The lock's insertion is a translation and its turn a screw.
PHASES = {"peg": ("peg", "peg"), "battery": ("battery", "battery"),
          "lock": ("lock_insertion", "lock_rotation"), "screw": ("screw", "screw")}


def _weights(w):
    return {"kF_par": w.kF_par, "kT_par": w.kT_par, "kF_perp": w.kF_perp, "kT_perp": w.kT_perp}


@pytest.mark.parametrize("task", TASKS)
def test_task_controller_presets(paper, task):
    c = _controller_config_module().controller_config_for_task(task)
    translation, screw = PHASES[task]
    table = paper["task_wrench"]
    assert _weights(c.load_translation) == table[translation]["load_weights"]
    assert _weights(c.load_screw) == table[screw]["load_weights"]
    # One WrenchSafety watches the whole run; the lock's two phases share their limits.
    assert table[translation]["limits"] == table[screw]["limits"]
    limits = c.limits
    assert {"force_limit_N": limits.force_limit_N, "torque_limit_Nm": limits.torque_limit_Nm,
            "tz_limit_Nm": limits.tz_limit_Nm} == table[translation]["limits"]
    assert c.regrasp.enabled == (task == "screw")


@pytest.mark.parametrize("task", TASKS)
def test_task_wrench_table(paper, task):
    """The task registry's own table: phase -> weights and limits."""
    from screwlfd_drake.tasks import make_task

    t = make_task(task)
    table = paper["task_wrench"]
    if getattr(t, "wrench", None):
        # Task.wrench: phase -> TaskWrench; Task.wrench_phases: (translation, screw).
        assert tuple(t.wrench_phases) == PHASES[task]
        assert set(t.wrench) == set(PHASES[task])
        for phase, w in t.wrench.items():
            weights = dict(zip(("kF_par", "kT_par", "kF_perp", "kT_perp"), w.weights))
            assert weights == table[phase]["load_weights"], phase
            assert w.limits == table[phase]["limits"], phase
    else:
        # Before the table moved into the tasks: Task.wrench_limits, phase -> limits.
        assert set(t.wrench_limits) == set(PHASES[task])
        for phase, values in t.wrench_limits.items():
            assert values == table[phase]["limits"], phase


# --------------------------------------------------------------------- tasks


def test_peg_geometry(paper):
    from screwlfd_drake.tasks import peg

    p = paper["tasks"]["peg"]
    assert peg.CLEARANCE == p["clearance_m"]
    assert peg.SUCCESS_DEPTH == p["success_depth_m"]
    assert peg.DEPTH == p["max_depth_m"]


def test_lock_clearance_is_below_the_paper_bound(paper):
    from screwlfd_drake.tasks import lock

    # The paper's bound is an upper bound ("less than 0.5 mm"); the value we
    # use is in docs/decisions.md.
    assert 0.0 < lock.CLEARANCE < paper["tasks"]["lock"]["clearance_below_m"]


def test_battery_success_fraction(paper):
    fixture = _first_module("screwlfd_drake.tasks.battery_fixture",
                            "screwlfd_drake.fixtures.battery")
    battery = paper["tasks"]["battery"]
    assert fixture.SUCCESS_INSIDE_FRACTION == battery["success_left_surface_inside"]


def test_screw_threads_and_clearance(paper):
    from screwlfd_drake.tasks import screw

    fixture = _first_module("screwlfd_drake.tasks.screw_fixture", "screwlfd_drake.fixtures.screw")
    p = paper["tasks"]["screw"]
    assert screw.DEMO_THREADS == p["threads_remaining_demo"]
    assert list(screw.EVAL_THREADS) == p["threads_remaining_eval"]
    assert fixture.HOLE_SIDE - 2 * fixture.SHANK_RADIUS == pytest.approx(p["clearance_m"])


# ---------------------------------------------------------------- evaluation


def test_trial_sweep_defaults(paper):
    trials = _first_module("screwlfd_drake.evaluation.trials", "screwlfd_drake.trial_sweep")
    assert trials.TrialSweep().trials_per_cell == paper["evaluation"]["trials_per_cell"]


def test_segmentation_evaluation_tolerances(paper):
    seg = _first_module("screwlfd_drake.evaluation.segmentation",
                        "screwlfd_drake.segmentation_eval")
    assert list(seg.TOLERANCES_S) == paper["evaluation"]["boundary_f1_tolerances_s"]


@pytest.mark.parametrize("task", TASKS)
def test_bundled_demonstrations_per_task(paper, task):
    package = Path(screwlfd_drake.__file__).resolve().parent
    demos = sorted(p.name for p in package.rglob(f"{task}_[0-9]*.npz"))
    assert len(demos) == paper["evaluation"]["segmentation_demos_per_task"], demos
