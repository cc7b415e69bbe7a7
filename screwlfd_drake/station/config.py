"""Station configuration, loadable from YAML with `yaml_load_typed`.

Example (every field optional):

    time_step: 0.001
    point_contact_stiffness: 30000
    ft_sensor: {force_noise_std: 0.05, lowpass_cutoff_hz: 200}
"""

from dataclasses import dataclass, field

from pydrake.common.yaml import yaml_load_typed


@dataclass
class FtSensorConfig:
    """The wrist F/T sensor's imperfections; defaults are an ideal sensor.

    bias is [tx, ty, tz, fx, fy, fz] added to every reading (Nm, N).
    A cutoff of 0 disables the first-order low-pass. The simulated trial
    tares the sensor first (tare_window_s), as a user of a real one does.
    """

    bias: list[float] = field(default_factory=lambda: [0.0] * 6)
    force_noise_std: float = 0.0
    torque_noise_std: float = 0.0
    lowpass_cutoff_hz: float = 0.0
    compensate_tool_weight: bool = True
    compensate_grasped_object: bool = True
    seed: int = 0
    # Before each simulated trial the sensor is tared over this long, held
    # still at the forward start (station/tare.py); 0: no tare.
    tare_window_s: float = 0.2
    # Where the task starts in contact (the screw: pre-inserted), the object
    # rests in the fixture, so with the hand closed on it the tare would also
    # absorb the part of its weight the fixture carries (the M10 screw:
    # 0.144 N, read as load once the screw comes free). So the tare there is
    # taken with the hand open around it, as a user tares before grasping
    # (decisions S7).
    tare_hand_open_in_contact: bool = True


@dataclass
class HardwareStationConfig:
    """LCM channels and the wrist sensor's calibration of the real station."""

    panda_command_channel: str = "PANDA_COMMAND"
    panda_status_channel: str = "PANDA_STATUS"
    ft_channel: str = "FT_SENSOR"
    hand_command_channel: str = "HAND_COMMAND"
    hand_status_channel: str = "HAND_STATUS"
    publish_period: float = 0.001
    grasp_width: float = 0.02          # m, the opening while holding
    gripper_force_limit: float = 40.0  # N
    ft_bias: list[float] = field(default_factory=lambda: [0.0] * 6)
    # Roll-pitch-yaw of E in W when the sensor's driver was tared with the
    # tool hanging free; empty if the driver sends untared loads.
    ft_tare_rpy: list[float] = field(default_factory=list)
    # How long initialization waits for the first arm status and sensor
    # message, so that no tick ever sees the subscribers' empty defaults.
    wait_for_first_message_s: float = 5.0
    # The watchdog (station/watchdog.py): the oldest a stream's newest
    # message may be before the station holds. Arm and sensor stream at
    # 1 kHz; a gripper bridge reports at tens of Hz and its state only
    # changes on grasps, so it gets more room.
    panda_status_max_age_s: float = 0.02
    ft_max_age_s: float = 0.02
    hand_status_max_age_s: float = 0.1
    # Before each hardware trial the sensor is tared over this long with the
    # arm held still at its start (station/tare.py); 0: no tare.
    tare_window_s: float = 0.2


@dataclass
class StationConfig:
    """Plant, contact and joint-controller settings of the simulated station."""

    time_step: float = 0.001
    contact_model: str = "point"            # point | hydroelastic_with_fallback
    discrete_contact_approximation: str = "sap"
    # Moderate so that contact in series with the 6D admittance of the
    # controller stays stable at 1 ms.
    point_contact_stiffness: float = 3.0e4  # N/m
    hunt_crossley_dissipation: float = 5.0  # s/m (TAMSI, Lagged, Similar)
    relaxation_time: float = 0.01           # s (SAP's contact dissipation)
    friction: float = 0.3
    # Stiff implicit joint PD standing in for Franka's joint controller.
    # Arm gravity is switched off (Franka compensates it internally).
    joint_stiffness: list[float] = field(
        default_factory=lambda: [3000.0] * 4 + [800.0] * 3)
    joint_damping: list[float] = field(
        default_factory=lambda: [120.0] * 4 + [10.0] * 3)
    # Desired joint velocity = the command's rate instead of zero (Franka
    # tracks with velocity feed-forward). It cuts the tracking lag of the
    # big joints from ~40 ms to 2-6 ms (tests/test_station_tracking.py),
    # but then the paper's 6D admittance (M = 0.2 kg, B = 40 Ns/m) is
    # unstable against this station: peg reverse trips the wrench limit
    # after 0.24 s in an 88 Hz oscillation, the hand's 0.8 kg inertia read
    # by the wrist sensor closing a loop of gain m_tool / M = 4 (M = 1 kg
    # runs clean). Off until the contact loop is fixed (see the report of
    # issue 5), so the default stays the lagging but stable arm.
    joint_velocity_feedforward: bool = False
    finger_stiffness: float = 500.0
    finger_damping: float = 20.0
    # A task's grasp poses that form a ring about one axis of the held body
    # (the screw's, every 15 deg) get one weld per grasp_step_deg instead
    # (station/grasp.ring_grasp_poses); 0: the task's own. A close snaps the
    # hand onto the nearest weld, and near the screw's stop a 3.8 deg snap
    # tripped the twist limit (decisions S8). The screws' experiments set 1
    # until grasp_where_closed replaced it (S9); the teacher records with the
    # task's own.
    grasp_step_deg: float = 0.0
    # The hand holds the object where it closes (a grip body locked at the
    # hand's pose, station/grasp.py), not snapped onto the nearest grasp pose;
    # those then only bound where a close takes hold. A close 1.25 mm along
    # the screw's axis from its grasp pose snapped at 231 N (decisions S9).
    # The screws' experiments set it; the teacher records without.
    grasp_where_closed: bool = False
    # A close takes hold only this near a grasp pose (and within 20 deg).
    # The screws' experiments set 6 mm: the fingertips sit 2 mm above the
    # 10 mm head's underside, so a hand 6 mm up it has 2 mm of pad on the
    # head (S9); lower, the fingertips meet the block, which is modelled.
    grasp_reach_m: float = 0.01
    ft_sensor: FtSensorConfig = field(default_factory=FtSensorConfig)
    # The real station's settings (make_station(..., hardware=True)).
    hardware: HardwareStationConfig = field(default_factory=HardwareStationConfig)


def load_station_config(path=None, data=None) -> StationConfig:
    """Reads a StationConfig from a YAML file or string; defaults fill gaps;
    UserError on a bad field (config_io, check_station_config)."""
    if not (path or data):
        return StationConfig()
    from screwlfd_drake.config_io import load_yaml_config
    config = load_yaml_config(StationConfig, path, text=data)
    return check_station_config(config, str(path) if path else "<yaml>")


CONTACT_MODELS = ("point", "hydroelastic_with_fallback", "hydroelastic")
CONTACT_APPROXIMATIONS = ("sap", "tamsi", "lagged", "similar", "")


def check_station_config(c: StationConfig, label="station") -> StationConfig:
    """Range and choice checks the type schema cannot express; UserError
    `label: station.field: ...` naming the first bad field. Returns c."""
    from screwlfd_drake.errors import UserError

    def bad(name, message):
        raise UserError(f"{label}: station.{name}: {message}")

    def at_least(name, value, low=0.0, strict=False):
        values = value if isinstance(value, (list, tuple)) else [value]
        for v in values:
            if v < low or (strict and v == low):
                sign = ">" if strict else ">="
                shown = f"[{', '.join(f'{x:g}' for x in values)}]" if len(values) > 1 else f"{v:g}"
                bad(name, f"must be {sign} {low:g}, got {shown}")

    if c.contact_model not in CONTACT_MODELS:
        bad("contact_model", f"must be one of {', '.join(CONTACT_MODELS)}, got {c.contact_model!r}")
    if c.discrete_contact_approximation not in CONTACT_APPROXIMATIONS:
        bad("discrete_contact_approximation", f"must be one of "
            f"{', '.join(CONTACT_APPROXIMATIONS)}, got {c.discrete_contact_approximation!r}")
    if not 0 < c.time_step <= 0.01:
        bad("time_step", f"must be in (0, 0.01], got {c.time_step:g}")
    at_least("point_contact_stiffness", c.point_contact_stiffness, strict=True)
    for name in ("hunt_crossley_dissipation", "relaxation_time", "friction", "finger_stiffness",
                 "finger_damping", "joint_stiffness", "joint_damping"):
        at_least(name, getattr(c, name))
    if len(c.joint_stiffness) != 7 or len(c.joint_damping) != 7:
        bad("joint_stiffness" if len(c.joint_stiffness) != 7 else "joint_damping",
            "expected 7 numbers, one per arm joint")
    if not 0 < c.grasp_reach_m <= 0.05:
        bad("grasp_reach_m", f"must be in (0, 0.05] m, got {c.grasp_reach_m:g}")
    if c.grasp_step_deg != 0 and not 0.1 <= c.grasp_step_deg <= 90:
        bad("grasp_step_deg", f"must be 0 (the task's grasp poses) or in [0.1, 90] deg, "
            f"got {c.grasp_step_deg:g}")
    ft = c.ft_sensor
    for name in ("force_noise_std", "torque_noise_std", "lowpass_cutoff_hz"):
        at_least(f"ft_sensor.{name}", getattr(ft, name))
    at_least("ft_sensor.seed", ft.seed)
    if ft.tare_window_s != 0 and not 0.02 <= ft.tare_window_s <= 10:
        bad("ft_sensor.tare_window_s", f"must be 0 (no tare) or in [0.02, 10] s, "
            f"got {ft.tare_window_s:g}")
    if len(ft.bias) != 6:
        bad("ft_sensor.bias", f"expected 6 numbers [tx, ty, tz, fx, fy, fz], got {len(ft.bias)}")
    hw = c.hardware
    for name in ("publish_period", "gripper_force_limit", "panda_status_max_age_s",
                 "ft_max_age_s", "hand_status_max_age_s"):
        at_least(f"hardware.{name}", getattr(hw, name), strict=True)
    at_least("hardware.wait_for_first_message_s", hw.wait_for_first_message_s)
    if hw.tare_window_s != 0 and not 0.02 <= hw.tare_window_s <= 10:
        bad("hardware.tare_window_s", f"must be 0 (no tare) or in [0.02, 10] s, "
            f"got {hw.tare_window_s:g}")
    if not 0 <= hw.grasp_width < 0.08:
        bad("hardware.grasp_width", f"must be in [0, 0.08) m (the hand's stroke), "
            f"got {hw.grasp_width:g}")
    if len(hw.ft_bias) != 6:
        bad("hardware.ft_bias", f"expected 6 numbers [tx, ty, tz, fx, fy, fz], got {len(hw.ft_bias)}")
    if len(hw.ft_tare_rpy) not in (0, 3):
        bad("hardware.ft_tare_rpy", f"expected 3 numbers (roll, pitch, yaw) or none, "
            f"got {len(hw.ft_tare_rpy)}")
    for name in ("panda_command_channel", "panda_status_channel", "ft_channel",
                 "hand_command_channel", "hand_status_channel"):
        if not getattr(hw, name):
            bad(f"hardware.{name}", "must not be empty")
    return c
