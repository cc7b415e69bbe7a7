import numpy as np
import pytest

from screwlfd_drake import geometry
from screwlfd_drake.demonstrations.demonstration import (Demonstration, load_demonstration, save_demonstration, validate)
from screwlfd_drake.demonstrations.editing import resample, stitch_regrasps, truncate
from screwlfd_drake.errors import UserError


def make_demo(n=1000, rate=1000.0, onset=400, seed=0):
    rng = np.random.default_rng(seed)
    t = np.arange(n) / rate
    p = np.stack([0.1 * t, 0.02 * np.sin(t), 0.3 - 0.05 * t], axis=1)
    w = np.stack([0.3 * t, 0.1 * t, 0.5 * t], axis=1)
    q = geometry.rotvec_to_quaternion(w)
    f = np.zeros((n, 3))
    f[onset:, 2] = 5.0
    tau = 0.01 * rng.standard_normal((n, 3))
    return Demonstration(t=t, p_WE=p, quat_WE=q, force_E=f, torque_E=tau)


def same(a, b):
    for k in ("t", "p_WE", "quat_WE", "force_E", "torque_E"):
        np.testing.assert_array_equal(getattr(a, k), getattr(b, k))


@pytest.mark.parametrize("suffix", [".npz", ".csv"])
def test_round_trip_exact(tmp_path, suffix):
    d = validate(make_demo())
    d.gripper_closed = np.ones(d.num_samples)
    path = tmp_path / f"demo{suffix}"
    save_demonstration(d, path)
    e = load_demonstration(path)
    same(d, e)
    np.testing.assert_array_equal(e.gripper_closed, d.gripper_closed)


def test_npz_keeps_ground_truth(tmp_path):
    d = make_demo()
    d.boundaries = np.array([400, 700])
    d.contact_onset = 400
    save_demonstration(d, tmp_path / "d.npz")
    e = load_demonstration(tmp_path / "d.npz")
    assert e.contact_onset == 400
    np.testing.assert_array_equal(e.boundaries, [400, 700])


def test_quaternion_sign_continuity_on_load(tmp_path):
    d = make_demo()
    flip = np.ones(d.num_samples)
    flip[::7] = -1
    d.quat_WE = d.quat_WE * flip[:, None]
    np.savez(tmp_path / "d.npz", t=d.t, p_WE=d.p_WE, quat_WE=d.quat_WE,
             force_E=d.force_E, torque_E=d.torque_E)
    e = load_demonstration(tmp_path / "d.npz")
    assert (np.einsum("ij,ij->i", e.quat_WE[1:], e.quat_WE[:-1]) > 0).all()
    np.testing.assert_allclose(geometry.quaternion_to_rotation(e.quat_WE),
                               geometry.quaternion_to_rotation(d.quat_WE), atol=1e-12)


def write_npz(path, **kw):
    d = make_demo()
    data = dict(t=d.t, p_WE=d.p_WE, quat_WE=d.quat_WE, force_E=d.force_E, torque_E=d.torque_E)
    data.update(kw)
    data = {k: v for k, v in data.items() if v is not None}
    np.savez(path, **data)
    return path


def bad_cases():
    d = make_demo()
    nan_p = d.p_WE.copy()
    nan_p[17, 1] = np.nan
    inf_f = d.force_E.copy()
    inf_f[5, 0] = np.inf
    t_dup = d.t.copy()
    t_dup[30] = t_dup[29]
    q_bad = d.quat_WE.copy()
    q_bad[42] *= 1.5
    return [
        (dict(p_WE=None), "missing key 'p_WE'"),
        (dict(p_WE=d.p_WE[:, :2]), "'p_WE' has shape"),
        (dict(torque_E=d.torque_E[:-1]), "'torque_E' has 999 rows"),
        (dict(p_WE=nan_p), "'p_WE' row 17"),
        (dict(force_E=inf_f), "'force_E' row 5"),
        (dict(t=t_dup), "'t' row 30: time is not strictly increasing"),
        (dict(quat_WE=q_bad), "'quat_WE' row 42: quaternion norm"),
        (dict(gripper_closed=np.full(1000, 0.5)), "'gripper_closed' row 0"),
        (dict(boundaries=np.array([5, 2000])), "'boundaries'"),
    ]


@pytest.mark.parametrize("kw,msg", bad_cases())
def test_bad_npz_names_key_and_row(tmp_path, kw, msg):
    path = write_npz(tmp_path / "bad.npz", **kw)
    with pytest.raises(UserError, match=msg.replace("(", r"\(")):
        load_demonstration(path)


def test_too_few_samples(tmp_path):
    d = make_demo(n=200, onset=100)
    np.savez(tmp_path / "s.npz", t=d.t, p_WE=d.p_WE, quat_WE=d.quat_WE,
             force_E=d.force_E, torque_E=d.torque_E)
    with pytest.raises(UserError, match="only 200 samples"):
        load_demonstration(tmp_path / "s.npz")


def test_bad_files(tmp_path):
    with pytest.raises(UserError, match="expected .npz or .csv"):
        load_demonstration(tmp_path / "demo.txt")
    with pytest.raises(UserError, match="no such file"):
        load_demonstration(tmp_path / "none.npz")
    (tmp_path / "junk.npz").write_bytes(b"not a zip")
    with pytest.raises(UserError, match="not a readable .npz"):
        load_demonstration(tmp_path / "junk.npz")


def test_csv_errors_name_line(tmp_path):
    d = validate(make_demo())
    path = tmp_path / "d.csv"
    save_demonstration(d, path)
    lines = path.read_text().splitlines()
    bad = tmp_path / "hdr.csv"
    bad.write_text("\n".join(["t,x,y,z"] + lines[1:]) + "\n")
    with pytest.raises(UserError, match="line 1: wrong header"):
        load_demonstration(bad)
    bad = tmp_path / "row.csv"
    lines2 = list(lines)
    fields = lines2[10].split(",")
    fields[1] = "abc"
    lines2[10] = ",".join(fields)
    bad.write_text("\n".join(lines2) + "\n")
    with pytest.raises(UserError, match="line 11"):
        load_demonstration(bad)
    lines3 = list(lines)
    fields = lines3[20].split(",")
    fields[2] = "nan"
    lines3[20] = ",".join(fields)
    bad.write_text("\n".join(lines3) + "\n")
    with pytest.raises(UserError, match="line 21: 'p_WE' is NaN"):
        load_demonstration(bad)


def test_failed_save_leaves_file(tmp_path):
    path = tmp_path / "d.npz"
    path.write_bytes(b"old")
    d = make_demo()
    d.p_WE = d.p_WE.copy()
    d.p_WE[3, 0] = np.nan
    with pytest.raises(UserError):
        save_demonstration(d, path)
    assert path.read_bytes() == b"old"
    assert [p.name for p in tmp_path.iterdir()] == ["d.npz"]


def test_resample():
    d = validate(make_demo(n=1000, rate=1000.0))
    d.boundaries = np.array([400, 800])
    d.contact_onset = 400
    r = resample(d, 500.0)
    assert r.num_samples == 500
    np.testing.assert_allclose(np.diff(r.t), 0.002, atol=1e-12)
    np.testing.assert_allclose(r.p_WE, d.p_WE[::2], atol=1e-12)
    np.testing.assert_allclose(r.quat_WE, d.quat_WE[::2], atol=1e-9)
    assert r.contact_onset == 200
    np.testing.assert_array_equal(r.boundaries, [200, 400])
    # Upsampling a non-uniform demo: interpolation stays on the unit sphere.
    d2 = validate(make_demo())
    d2.t = d2.t + 1e-4 * np.sin(np.arange(d2.num_samples))
    u = resample(validate(d2), 2000.0)
    np.testing.assert_allclose(np.linalg.norm(u.quat_WE, axis=1), 1, atol=1e-12)


def test_truncate_contact_phase():
    d = make_demo(n=1000, onset=400)
    d.force_E[900:] = 0  # released at 900: contact phase 400..899
    d.boundaries = np.array([400, 700])
    half = truncate(d, 0.5)
    assert half.num_samples == 400 + 250
    np.testing.assert_array_equal(half.boundaries, [400])
    assert truncate(d, 1.0).num_samples == 1000
    with pytest.raises(UserError):
        truncate(d, 0.0)
    d.force_E[:] = 0
    with pytest.raises(UserError, match="no contact detected above 2.5 N"):
        truncate(d, 0.5)


def test_stitch_regrasps_chains_rotation():
    # Three grasps each rotating 60 deg about the tool z axis; between grasps
    # the hand rotates back 60 deg with the gripper open.
    n_g, n_o = 400, 200
    angles, grip = [], []
    for k in range(3):
        angles.append(np.linspace(0, np.pi / 3, n_g))
        grip.append(np.ones(n_g))
        angles.append(np.linspace(np.pi / 3, 0, n_o))
        grip.append(np.zeros(n_o))
    ang = np.concatenate(angles)
    n = len(ang)
    w = np.zeros((n, 3))
    w[:, 2] = ang
    p = np.zeros((n, 3))
    p[:, 2] = -0.001 / (2 * np.pi) * ang  # a screw with 1 mm pitch per turn
    d = Demonstration(t=np.arange(n) / 1000.0, p_WE=p, quat_WE=geometry.rotvec_to_quaternion(w),
                      force_E=np.ones((n, 3)) * 3, torque_E=np.zeros((n, 3)),
                      gripper_closed=np.concatenate(grip))
    s = stitch_regrasps(validate(d))
    assert len(s.index) == 3 * n_g
    assert s.intervals == [(0, 400), (600, 1000), (1200, 1600)]
    R, p_s = s.demo.poses()
    total = geometry.log_so3(R[0].T @ R[-1])
    # 3 x 60 deg = 180 deg about z; and the translation followed the pitch.
    assert np.isclose(np.linalg.norm(total), np.pi, atol=1e-9)
    np.testing.assert_allclose(p_s[-1, 2], -0.001 / 2, atol=1e-12)
    # Continuity: no jumps between consecutive stitched samples.
    steps = np.linalg.norm(geometry.relative_twists(R, p_s)[:, :3], axis=1)
    assert steps.max() < 2 * (np.pi / 3) / (n_g - 1)


def test_pose_helpers():
    d = validate(make_demo())
    X = d.X_WE(10)
    np.testing.assert_allclose(X.translation(), d.p_WE[10])
    R, p = d.poses()
    np.testing.assert_allclose(X.rotation().matrix(), R[10], atol=1e-12)
