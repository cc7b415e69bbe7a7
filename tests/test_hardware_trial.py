"""A whole reverse skill on the hardware station against the loopback driver (memq://)."""

import threading
import time

import numpy as np
from pydrake.lcm import DrakeLcm

from drake import lcmt_panda_status
from screwlfd_drake.trial.scenario import DemonstrationSource, SimulationSettings, make_experiment
from screwlfd_drake.trial.run import run_hardware_trial
from screwlfd_drake.station.make_station import wait_for_joint_positions
from screwlfd_drake.station.ik import solve_ik
from screwlfd_drake.station.panda import Q_HOME, make_control_plant


def test_wait_for_joint_positions_reads_the_first_status():
    lcm = DrakeLcm("memq://")
    msg = lcmt_panda_status()
    msg.num_joints = 7
    msg.joint_position = list(Q_HOME)
    for name in ("joint_position_desired", "joint_velocity", "joint_velocity_desired",
                 "joint_acceleration_desired", "joint_torque", "joint_torque_desired",
                 "joint_torque_external"):
        setattr(msg, name, [0.0] * 7)
    # A driver publishes continually; subscribers see what comes after they subscribe.
    stop = threading.Event()

    def driver():
        while not stop.is_set():
            lcm.Publish("PANDA_STATUS", msg.encode())
            time.sleep(0.01)
    thread = threading.Thread(target=driver)
    thread.start()
    try:
        np.testing.assert_allclose(wait_for_joint_positions(lcm, "PANDA_STATUS", 2.0), Q_HOME)
    finally:
        stop.set()
        thread.join()


def test_forward_free_space_on_the_loopback_robot_moves_it_along_the_dmp():
    """In free air the loopback robot never touches anything, so the forward skill
    runs its DMP to the end and ends without contact: the pipeline and the
    hardware ports work end to end, and the robot went where the DMP said."""
    from screwlfd_drake.trial.skill_source import learn_experiment_skill
    e = make_experiment(task="peg", direction="forward", simulated=False,
                        demonstration=DemonstrationSource(teacher_seed=0),
                        simulation=SimulationSettings(duration_s=15.0, log_period_s=0.01))
    skill = learn_experiment_skill(e)
    plant, frame_E = make_control_plant()
    # The robot stands where the demonstration started.
    dmp = skill.forward_dmp
    q0 = solve_ik(plant, frame_E, dmp.pose(dmp.initial_state()), Q_HOME)
    result = run_hardware_trial(e, skill, loopback=True, q0=q0, realtime_rate=0.0)
    assert result.reason == "no_contact"
    assert not result.success
    assert result.peak_force_N < 0.5        # the free tool's weight is compensated
    travel = np.linalg.norm(result.log["p_WE"][-1] - result.log["p_WE"][0])
    assert travel > 0.05                    # the DMP's 12 cm approach, most of it
