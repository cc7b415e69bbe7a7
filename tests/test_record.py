"""`screwlfd record --hardware --loopback`: a teacher's demonstration played back
through the loopback driver (its poses through IK as joint status, its wrench
as the sensor's message) is recorded back as it was, and learns the same skill."""

import os
import signal

import numpy as np
import pytest

from screwlfd_drake.cli import main
from screwlfd_drake.demonstrations.demonstration import Demonstration, load_demonstration
from screwlfd_drake.learning.skill import learn
from screwlfd_drake.station.config import HardwareStationConfig
from screwlfd_drake.station.ik import solve_ik
from screwlfd_drake.station.loopback_driver import Playback
from screwlfd_drake.station.panda import FINGER_OPEN, Q_HOME, make_control_plant
from screwlfd_drake.station.recording import record_demonstration
from screwlfd_drake.station.stream_relay import StreamSwitch
from screwlfd_drake.tasks import bundled_demonstration_path


def _playback(demo):
    """The demonstration as the driver would report it: joints by IK (each
    solve starting from the last), the wrench, the hand's opening."""
    plant, frame_E = make_control_plant()
    q, guess = np.empty((demo.num_samples, 7)), Q_HOME
    for i in range(demo.num_samples):
        q[i] = guess = solve_ik(plant, frame_E, demo.X_WE(i), guess, tol=1e-9)
    closed = (np.ones(demo.num_samples) if demo.gripper_closed is None
              else np.asarray(demo.gripper_closed, float))
    grasp = HardwareStationConfig().grasp_width
    opening = np.where(closed > 0.5, grasp, 2 * FINGER_OPEN)
    return Playback(demo.t, q, np.hstack([demo.torque_E, demo.force_E]), opening)


@pytest.fixture(scope="module")
def teacher_and_recording():
    demo = load_demonstration(bundled_demonstration_path("peg", 0))
    recording = record_demonstration(playback=_playback(demo), duration_s=demo.duration + 0.01)
    return demo, recording


def test_record_reproduces_the_teachers_demonstration(teacher_and_recording):
    demo, recording = teacher_and_recording
    got = recording.demonstration
    assert recording.stopped_by == "duration"
    # Past the playback's end (duration + 10 ms) the arm stands at the last sample.
    assert demo.num_samples + 8 <= got.num_samples <= demo.num_samples + 10
    got = truncate(got, demo.num_samples)
    np.testing.assert_allclose(got.t, demo.t, atol=1e-6)
    assert np.abs(got.p_WE - demo.p_WE).max() < 1e-4                 # 0.1 mm
    dots = np.abs(np.sum(got.quat_WE * demo.quat_WE, axis=1))
    assert 2 * np.degrees(np.arccos(np.clip(dots, -1, 1))).max() < 0.01  # deg
    # Within a tenth of a real wrist sensor's noise (~0.1 N): the loopback sensor
    # adds none; what is left (0.8 mN) is the bundled t being float32 while the
    # playback runs on exact 1 ms ticks, at the contact's fastest force changes.
    # The recording is tared over its first 0.2 s (the teacher's sensor read
    # 0.13 N there): compare with the teacher's wrench tared the same way.
    still = int(np.sum(got.t < 0.2))
    np.testing.assert_allclose(recording.tare[3:], demo.force_E[:still].mean(axis=0), atol=1e-4)
    force, torque = (demo.force_E - recording.tare[3:], demo.torque_E - recording.tare[:3])
    assert np.abs(got.force_E - force).max() < 1e-2
    assert np.abs(got.torque_E - torque).max() < 1e-3
    assert "tared over the first 200 ms" in recording.note
    assert (got.gripper_closed == 1).all()


def truncate(demo, n):
    return Demonstration(demo.t[:n], demo.p_WE[:n], demo.quat_WE[:n], demo.force_E[:n],
                         demo.torque_E[:n], demo.gripper_closed[:n])


def test_the_recording_learns_the_same_primitives(teacher_and_recording):
    demo, recording = teacher_and_recording
    taught, recorded = learn(demo), learn(recording.demonstration)
    assert [p.kind for p in recorded.primitives] == [p.kind for p in taught.primitives]
    for a, b in zip(taught.primitives, recorded.primitives):
        assert np.dot(a.s, b.s) > 0.999
        assert abs(a.theta_end - b.theta_end) <= 0.01 * abs(a.theta_end)
    assert recorded.needs_alignment == taught.needs_alignment
    assert np.abs(recorded.contact_p - taught.contact_p).max() < 1e-4


def test_a_stop_keeps_what_was_recorded():
    polls = iter(range(10**9))
    recording = record_demonstration(loopback=True, stop=lambda: next(polls) > 1500)
    assert recording.stopped_by == "interrupt"
    assert 300 <= recording.demonstration.num_samples <= 1501


def test_a_stale_stream_stops_the_recording_and_keeps_it():
    recording = record_demonstration(loopback=True, duration_s=2.0,
                                     switches=[StreamSwitch("FT_SENSOR", 0.5)])
    assert recording.stopped_by == "fault: FT_SENSOR stale"
    assert abs(recording.station_time_s - 0.521) < 0.003
    assert recording.demonstration.num_samples >= 500


def test_cli_record_loopback_writes_the_file(tmp_path, capsys):
    out = tmp_path / "taught.npz"
    assert main(["record", str(out), "--hardware", "--loopback", "--duration", "0.5"]) == 0
    demo = load_demonstration(out)
    assert 499 <= demo.num_samples <= 502
    assert "wrote" in capsys.readouterr().out


def test_cli_record_ctrl_c_writes_what_was_recorded(tmp_path, capsys, monkeypatch):
    # The real SIGINT, sent after 2000 polls of the stop flag (polled every
    # step, about 1 s of station time): a 3 s wall-clock timer recorded too
    # little on a loaded machine (287 samples).
    from screwlfd_drake.station import recording
    polls = {"n": 0}
    poll = recording.StopOnInterrupt.__call__

    def counting_poll(self):
        polls["n"] += 1
        if polls["n"] == 2000:
            os.kill(os.getpid(), signal.SIGINT)
        return poll(self)
    monkeypatch.setattr(recording.StopOnInterrupt, "__call__", counting_poll)
    out = tmp_path / "taught.csv"
    code = main(["record", str(out), "--hardware", "--loopback", "--duration", "600"])
    assert code == 0
    assert "stopped by interrupt" in capsys.readouterr().out
    assert load_demonstration(out).num_samples >= 300


@pytest.mark.parametrize("argv, message", [
    (["record", "x.npz"], "record needs --hardware"),
    (["record", "x.txt", "--hardware", "--loopback", "--duration", "1"], "written as .npz or .csv"),
    (["record", "nowhere/x.npz", "--hardware", "--loopback", "--duration", "1"],
     "does not exist"),
    (["record", "x.npz", "--hardware", "--loopback", "--duration", "-1"], "positive"),
    (["record", "x.npz", "--hardware", "--loopback", "--duration", "nan"], "positive"),
    (["record", "x.npz", "--hardware", "--loopback"], "give --duration"),
    (["record", "x.npz", "--hardware", "--loopback", "--duration", "0.1"],
     "a demonstration needs 300"),
])
def test_cli_record_bad_input_is_one_line(tmp_path, monkeypatch, capsys, argv, message):
    monkeypatch.chdir(tmp_path)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_missed_status_messages_are_reported():
    recording = record_demonstration(loopback=True, duration_s=1.0,
                                     switches=[StreamSwitch("PANDA_STATUS", 0.5, 0.01)])
    assert recording.stopped_by == "duration"
    assert "10 arm status messages were missed" in recording.note
