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
    A cutoff of 0 disables the first-order low-pass.
    """

    bias: list[float] = field(default_factory=lambda: [0.0] * 6)
    force_noise_std: float = 0.0
    torque_noise_std: float = 0.0
    lowpass_cutoff_hz: float = 0.0
    compensate_tool_weight: bool = True
    compensate_grasped_object: bool = True
    seed: int = 0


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
    ft_sensor: FtSensorConfig = field(default_factory=FtSensorConfig)
    # The real station's settings (make_station(..., hardware=True)).
    hardware: HardwareStationConfig = field(default_factory=HardwareStationConfig)


def load_station_config(path=None, data=None) -> StationConfig:
    """Reads a StationConfig from a YAML file or string; defaults fill gaps."""
    return yaml_load_typed(schema=StationConfig, filename=path, data=data,
                           defaults=StationConfig()) if (path or data) else StationConfig()
