import numpy as np
import pytest
import yaml

from screwlfd_drake.demonstrations.demonstration import validate
from screwlfd_drake.demonstrations.editing import resample
from screwlfd_drake.errors import UserError
from screwlfd_drake.learning.config import LearningConfig
from screwlfd_drake.learning.skill import dumps_skill, learn, load_skill, save_skill
from screwlfd_drake.learning.synthetic import Motion, make_demonstration, random_demonstration


@pytest.fixture(scope="module")
def learned():
    demo, truth = random_demonstration(0)
    skill, trace = learn(demo, return_trace=True)
    return demo, truth, skill, trace


def test_learn_runs_the_pipeline(learned):
    demo, truth, skill, trace = learned
    assert trace.contact == (truth.contact_onset, truth.contact_end)
    assert len(skill.primitives) == len(truth.motions)
    assert [p.kind for p in skill.primitives] == [m.kind for m in truth.motions]
    np.testing.assert_allclose(skill.contact_p, trace.p[truth.contact_onset])
    assert skill.forward_dmp is not None and skill.reverse_dmp is not None
    np.testing.assert_allclose(skill.forward_dmp.goal_p, skill.contact_p)
    np.testing.assert_allclose(skill.reverse_dmp.p0, skill.contact_p)
    assert skill.sample_rate_hz == 1000.0
    prov = skill.provenance
    assert prov["contact_samples"] == list(trace.contact)
    assert [tuple(s["samples"]) for s in prov["segments"]] == trace.segments
    assert set(prov["learning_time_s"]) >= {"smoothing", "segmentation", "screw_fit", "dmp"}


def test_yaml_round_trip_is_exact(learned, tmp_path):
    skill = learned[2]
    path = tmp_path / "skill.yaml"
    save_skill(skill, path)
    back = load_skill(path)
    assert dumps_skill(back) == path.read_text()
    for a, b in zip(skill.primitives, back.primitives):
        assert a.kind == b.kind and a.h == b.h and a.theta_end == b.theta_end
        np.testing.assert_array_equal(a.s, b.s)
        np.testing.assert_array_equal(a.q, b.q)
    np.testing.assert_array_equal(back.forward_dmp.weights_p, skill.forward_dmp.weights_p)
    np.testing.assert_array_equal(back.contact_quat, skill.contact_quat)
    # Readable: named fields, one primitive per block.
    text = path.read_text()
    assert "kind: screw" in text and "theta_end:" in text and "forward_dmp:" in text


def test_reverse_primitives_are_negated_and_reversed(learned):
    skill = learned[2]
    rev = skill.reverse_primitives()
    assert len(rev) == len(skill.primitives)
    for r, f in zip(rev, reversed(skill.primitives)):
        np.testing.assert_allclose(r.twist(), -f.twist())


def test_bad_skill_files(tmp_path, learned):
    with pytest.raises(UserError, match="no such file"):
        load_skill(tmp_path / "none.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("a: [1, 2\n")
    with pytest.raises(UserError, match="not valid YAML"):
        load_skill(bad)
    bad.write_text("format: something-else\n")
    with pytest.raises(UserError, match="not a skill file"):
        load_skill(bad)
    d = learned[2].to_dict()
    del d["primitives"][0]["theta_end"]
    bad.write_text(yaml.safe_dump(d))
    with pytest.raises(UserError, match=r"primitives\[0\]: missing key 'theta_end'"):
        load_skill(bad)


def test_learn_resamples_to_1khz():
    demo, truth = random_demonstration(1)
    slow = resample(demo, 500.0)
    skill = learn(slow)
    assert skill.sample_rate_hz == 1000.0
    assert len(skill.primitives) == len(truth.motions)


def test_learn_stitches_regrasps():
    # Screw driving: three grasps turning 80 deg each about the tool axis with
    # 1 mm pitch per turn; the hand turns back while open. Stitched, they are
    # one 240 deg screw primitive.
    h = -0.001 / (2 * np.pi)
    turn = Motion("screw", np.array([0.0, 0.0, 1.0]), np.zeros(3), h, np.deg2rad(80), 1.2)
    back = Motion("screw", np.array([0.0, 0.0, 1.0]), np.zeros(3), 0.0, -np.deg2rad(80), 0.8)
    demo, truth = make_demonstration([turn, back, turn, back, turn], seed=3,
                                     dwell_s=(0.3, 0.3))
    g_closed = np.ones(demo.num_samples)
    for k in (1, 3):  # open from just after motion k-1 ends until just before motion k+1
        g_closed[truth.motion_ends[k - 1] + 100:truth.boundaries[k + 1] - 100] = 0
    demo.gripper_closed = g_closed
    skill, trace = learn(validate(demo), return_trace=True)
    assert trace.stitched is not None and len(skill.provenance["regrasp_intervals"]) == 3
    screws = [p for p in skill.primitives if p.kind == "screw"]
    assert len(screws) == 1
    np.testing.assert_allclose(screws[0].theta_end, np.deg2rad(240), atol=np.deg2rad(2))
    np.testing.assert_allclose(abs(screws[0].s @ [0, 0, 1]), 1, atol=1e-3)
    np.testing.assert_allclose(screws[0].h, h, atol=1e-4)  # 0.1 mm/rad: stitching joins add error


def test_learning_config_from_dict():
    cfg = LearningConfig.from_dict({"segmentation": {"block_length_samples": 200},
                                    "screw_fit": {"solver": "ipopt"}})
    assert cfg.segmentation.block_length_samples == 200 and cfg.screw_fit.solver == "ipopt"
    with pytest.raises(UserError, match="learning.segmentation.nope: unknown key"):
        LearningConfig.from_dict({"segmentation": {"nope": 1}})


def test_a_contact_phase_without_motion_gives_no_primitive():
    demo, truth = make_demonstration([], seed=1)
    skill = learn(demo)
    assert skill.primitives == []
    assert skill.provenance["segments_without_motion"] == [[truth.contact_onset, truth.contact_end]]


def test_a_demonstration_starting_in_contact_has_no_dmp():
    from screwlfd_drake.demonstrations.editing import slice_demo

    demo, truth = random_demonstration(0)
    skill = learn(validate(slice_demo(demo, truth.contact_onset, demo.num_samples)))
    assert skill.forward_dmp is None and skill.reverse_dmp is None
    assert len(skill.primitives) == len(truth.motions)


def test_a_recording_cut_while_the_peg_slides_on_keeps_its_slide():
    from screwlfd_drake.learning.skill import continues_after_contact
    # Approach down -z, contact from sample 100 to 200, then on down 5 mm
    # below the contact force (a cut demonstration) or back up 1 mm (released).
    z = np.concatenate([np.linspace(0.1, 0.05, 101)[:-1], np.full(100, 0.05),
                        np.linspace(0.05, 0.045, 100)])
    p = np.stack([np.zeros_like(z), np.zeros_like(z), z], axis=1)
    assert continues_after_contact(p, 100, 200, 1000.0)
    p[200:, 2] = np.linspace(0.05, 0.051, 100)
    assert not continues_after_contact(p, 100, 200, 1000.0)
    assert not continues_after_contact(p, 100, 300, 1000.0)   # ends in contact
