"""Parameters of the skill controller, as dataclasses for `yaml_load_typed`.

Defaults are the paper's published values (data/paper_parameters.yaml)
wherever the paper gives one; fields the paper leaves open (debounce times,
the spiral's pressing force, the release probe's dither) carry our own
defaults, each marked "ours" with the reason.

Load a file with `pydrake.common.yaml.yaml_load_typed(schema=ControllerConfig,
filename=...)` or, for one-line user errors, `screwlfd_drake.config_io`.
"""

import math
from dataclasses import dataclass, field
from screwlfd_drake.tasks import make_task


@dataclass
class ContactDetectionConfig:
    force_threshold_N: float = 2.5
    # Ours: a contact must persist this long, so one noisy sample is no contact.
    debounce_s: float = 0.005
    # Ours: contact ends below this fraction of the threshold (hysteresis).
    release_fraction: float = 0.6


@dataclass
class SpiralSearchConfig:
    rate_hz: float = 2.0
    max_radius_m: float = 0.015
    angular_rate_rad_s: float = 0.5
    radial_rate_m_s: float = 0.000125
    termination_force_N: float = 4.0
    termination_stable_samples: int = 5
    # Ours: time to turn the approach axis onto the insertion direction.
    align_duration_s: float = 1.0
    # Ours: the axial force the search keeps while it slides over the surface;
    # above termination_force_N so that "force dropped" means "fell in".
    press_force_N: float = 6.0
    # Ours: integral gain (m/s per N) and speed cap of the pressing depth.
    press_gain_m_per_Ns: float = 0.0005
    press_max_speed_m_s: float = 0.005
    # Ours: the tool advancing this far along the approach axis shows that no
    # surface blocks it (the peg is going in), so from then on a push below
    # termination_force_N is a drop too; on a surface the advance stays near
    # zero (the contact's give), while the press builds the push.
    drop_travel_m: float = 0.002
    # Ours (E24): where the object is set down (no insertion along the tool
    # axis, E5), a rest under the press is confirmed by a lateral probe with
    # the push released: one circle of this radius. An object in its cavity
    # moves no further than its clearance (0.5 mm a side for the cells) across
    # it, one on a rim moves with the circle; 3 mm is that clearance plus the
    # admittance's yield to a 1-2 N wall load, with margin. 0: the entrance
    # depth rule alone (before E24).
    set_down_probe_radius_m: float = 0.003
    set_down_probe_duration_s: float = 1.5
    # Confined: the measured path's spread across its narrowest direction
    # (sqrt(2 lambda_min) of its covariance; the radius for a free circle) is
    # below this fraction of the radius.
    set_down_confined_fraction: float = 0.5


@dataclass
class CartesianAdmittanceConfig:
    """Order x, y, z (translation), rx, ry, rz (rotation), EE frame."""

    M_diag: list[float] = field(default_factory=lambda: [0.2, 0.2, 0.2, 0.05, 0.05, 0.05])
    B_diag: list[float] = field(default_factory=lambda: [40.0, 40.0, 40.0, 3.0, 3.0, 3.0])
    K_diag: list[float] = field(default_factory=lambda: [1000.0, 1000.0, 1000.0, 4.0, 4.0, 4.0])
    correction_limit_translation_m: float = 0.004
    correction_limit_rotation_rad: float = 0.1


@dataclass
class ProgressAdmittanceConfig:
    """B_theta = damping_speed_product / |nominal speed|, M_theta = mass_to_damping * B_theta."""

    damping_speed_product: float = 10.0
    mass_to_damping: float = 0.05
    termination_speed_fraction: float = 0.10
    termination_duration_s: float = 0.3
    # Ours: progress has also stalled when theta advanced less than
    # window_stall_speed_fraction x nominal speed x window_stall_s over the
    # last window_stall_s (checked every 10 ms; 0 s: off). At a hard stop the
    # admittance can bounce instead of settling (the screw's stop at 0.55 m
    # reach: theta_dot between -40 % and +44 % of nominal every 58 ms, net
    # progress ~1 %), and the per-tick rule above never holds for 0.3 s
    # (docs/decisions.md E16). 5 % stays below the ~10 % mean of a bounce that
    # is still dying out, which the per-tick rule ends as before.
    window_stall_s: float = 1.0
    window_stall_speed_fraction: float = 0.05
    # Ours, read in reverse only (decisions E21, E22): the window rule also
    # reads the measured progress, so commanded progress the arm does not
    # follow (DiffIK stuck at the battery's reversed turn at 70 deg, the
    # measured progress frozen for 25 s while the commanded ran on at 68 %
    # of nominal) is a stall too. A reversed primitive ends on release or
    # stall, and a release test cannot pass while the arm is stuck.
    measured_window_stall: bool = True
    # Ours, off (0) by default: read in forward only. A translation past its
    # demonstrated length runs at most this fast (m/s): progress, the
    # admittance's speed included, is scaled by it / the nominal speed.
    # A cut demonstration's last translation carries its cruise speed (the
    # peg's held-out teacher 25: 9.5 mm/s complete, 14.4 from the 0.6 cut,
    # 20.7 from the 0.45 cut, which struck the hole's floor at 24 N; E28).
    past_end_speed_m_s: float = 0.0


@dataclass
class LoadWeights:
    """The weights of the scalar load L (paper eq. load)."""

    kF_par: float = 1.0
    kT_par: float = 5.0
    kF_perp: float = 0.1
    kT_perp: float = 0.1


@dataclass
class WrenchLimits:
    """Safety limits: |F|, the torque perpendicular to the tool z axis, |tz|."""

    force_limit_N: float = 25.0
    torque_limit_Nm: float = 2.0
    tz_limit_Nm: float = 10.0
    # Ours: a limit must be exceeded this many consecutive ticks (1 ms each),
    # so that a single contact-solver spike does not end a trial.
    debounce_samples: int = 3


@dataclass
class ReleaseProbingConfig:
    # All ours: the paper says "every short period", "small circular dither".
    period_s: float = 1.5          # one probe starts every period ...
    window_s: float = 1.0          # ... and dithers this long (one turn)
    # The dither circle passes through the nominal pose, so it reaches 2 r
    # from it. The 6D admittance's lateral stiffness (K = 1000 N/m) caps the
    # force a blocked dither builds at about K x (2 r - clearance): 2.5 N for
    # r = 1.5 mm in a 0.5 mm gap, L = 0.25 with kF_perp = 0.1, while a free
    # tool reads L ~ 0; the threshold sits between. The dither is slow, one
    # turn a second, because the wrist sensor also feels the hand's own
    # inertia (~0.8 kg) under it, r (2 pi f)^2: at 4 Hz (0.95 m/s^2) a free
    # probe read 0.07 on the peg (kF_perp 0.1), 0.7 on the battery (kF_perp
    # 1) and 0.099-0.113 on the free screw (kT_par 30 amplifies the hand's
    # wobble), against the 0.1 threshold; at 1 Hz the free battery and screw
    # read 0.05 and 0.013, while a blocked peg still reads 0.24-0.41 (2 Hz).
    radius_m: float = 0.0015
    frequency_hz: float = 1.0      # dither revolutions per second
    # The release test reads the load of the wrench low-passed with this time
    # constant (ProgressAdmittance's probe_load): with a real sensor's 0.3 N
    # noise the per-tick median |L| of a free tool is 0.2 (the threshold is
    # 0.1) and every reverse trial timed out; filtered, 0.03-0.06. The 1 Hz
    # dither's contact load keeps 95% of its amplitude. 0 reads the raw load.
    wrench_filter_s: float = 0.05
    load_threshold: float = 0.1    # released when median |L| over a window is below
    # The release test reads every term of L in magnitude (wrench.contact_load,
    # decisions E18): signed, a spring that drives the motion cancels the
    # dither's contact and the lock's key read released 22 deg before shut.
    unsigned_load: bool = True
    # The threshold sits above what the sensor's noise alone reads: median
    # |L| < load_threshold + the noise's mean load, from the noise the trial's
    # tare measured (decisions E27). In magnitude every term's noise adds: a
    # real sensor's 0.3 N read 0.08 on the battery's free cell, and it never
    # released.
    noise_floor: bool = True


@dataclass
class RegraspConfig:
    enabled: bool = False
    trigger_rotation_rad: float = math.radians(90.0)
    rotate_back_rad: float = math.radians(90.0)
    # Ours: gripper and rewind timing.
    rotate_speed_rad_s: float = 0.5
    open_duration_s: float = 0.5
    close_duration_s: float = 0.5
    # After a regrasp the next grasp interval starts as far ahead of the
    # measured pose along the screw axis as the primitive's first start was,
    # not where the last interval's desired pose ended (decisions E25).
    reanchor_along_axis: bool = True


@dataclass
class GuardedApproachConfig:
    """Ours: after the forward DMP ends without contact, creep on along the approach axis."""

    speed_m_s: float = 0.005
    max_distance_m: float = 0.02


@dataclass
class SupervisorConfig:
    timeout_s: float = 120.0
    # Ours: if the DMP ends without contact, wait this long before giving up.
    no_contact_grace_s: float = 1.0
    # Ours, off by default (the paper has no such rule): a first forward
    # primitive whose measured progress stalls below this fraction of its
    # demonstrated theta_end falls back by its evidence (controller/evidence.py,
    # decisions E9, E13): one spiral search when its direction is trusted and
    # along the tool's axis, the tool's axis when it is trusted and off it,
    # the next primitive (or the tool's axis) when it is not trusted. 0.2
    # rescues a demonstration whose short slide into the hole the
    # segmentation merged away; but a run already at the end of travel at
    # contact then searches in vain.
    early_stall_fraction: float = 0.0
    # Reverse: a rotation that stalls before the last primitive is wound
    # against a stop (the key past the lock's shut plug); before the next
    # primitive it backs off about its own axis until that load is gone
    # (UNLOAD, decisions E17), for at most unload_timeout_s. A stalled
    # translation keeps its load (the battery's plate, held compressed).
    unload_after_stall: bool = True
    unload_timeout_s: float = 2.0
    # Reverse, ours: a reversed primitive is probed for release only once it
    # has undone its demonstrated motion (decisions E20): the demonstration
    # was in contact all along it. Free is not out: the battery's cell, freed
    # by its turn, slid 1.5 s and was released 3.8 mm inside its open bed.
    # Not with regrasp (progress restarts per grasp).
    probe_after_demonstrated_length: bool = True
    # Reverse, ours: a primitive between the first and the last (done whole in
    # the demonstration, and followed by another) ends as released at this
    # multiple of its demonstrated length (E20). The probe cannot catch the
    # battery's freed cell, which lies within the dither's reach of floor and
    # plate (E19); its turn ran on to 70 deg, where DiffIK stuck. The first
    # (the forward's last, cut or run past it) and the last (it ends at
    # release: an object longer than demonstrated) are unbounded. 0 disables.
    intermediate_bound_factor: float = 2.0
    # The DMP baselines: open and close the hand as the demonstration's
    # gripper channel did (the screw's regrasps; decisions D5). False keeps it
    # closed throughout, as the rows before D5 ran.
    dmp_replay_gripper: bool = True


@dataclass
class AdaptationConfig:
    """Ours: online re-estimation of the running primitive's screw; off by
    default, on for the tasks that regrasp (controller_config_for_task, E23).

    systems/online_screw_adaptation.py fits the screw (axis, point, pitch) or
    translation direction to the measured motion of the primitive's
    advancing intervals (its grasps, chained across regrasps) over the last
    `window_s` of advancing time, at `rate_hz`, and blends it into the
    primitive generator once the window holds at least `min_rotation_rad`
    (screw) or `min_translation_m` (translation) of motion and the fit's RMS
    residuals are below the `max_rms_*` bounds; the blended screw moves
    toward the estimate by at most the `*_rate` bounds per second.
    """

    enabled: bool = False
    rate_hz: float = 25.0
    window_s: float = 20.0
    # Samples of the window the fit uses (equal steps of progress, as offline).
    fit_points: int = 60
    min_rotation_rad: float = 1.0
    min_translation_m: float = 0.004
    max_rms_rotation_rad: float = 0.01
    max_rms_translation_m: float = 0.0003
    axis_rate_rad_s: float = math.radians(2.0)
    point_rate_m_s: float = 0.0005
    pitch_rate_m_per_rad_s: float = 2e-5


@dataclass
class EvidenceConfig:
    """Ours: how far the forward controller trusts its first primitive's direction.

    A primitive's direction_uncertainty_rad (learning/evidence.py) above a
    bound counts as no evidence for its direction, and the tool's z axis
    (the axis it approached and pressed along) is used instead; a primitive
    without evidence counts as certain. Rules: controller/evidence.py;
    reasons: docs/decisions.md E13.
    """

    # The spiral search's re-alignment and the search's found test trust the
    # first primitive's direction only up to this uncertainty (10 deg: a
    # translation of less than ~6 mm, a rotation of less than ~6 deg).
    max_insertion_uncertainty_rad: float = math.radians(10.0)
    # A first translation primitive more uncertain than this runs along the
    # tool's z axis instead of its fitted direction (inf: never).
    max_first_translation_uncertainty_rad: float = math.radians(10.0)


@dataclass
class ControllerConfig:
    timestep_s: float = 0.001
    contact: ContactDetectionConfig = field(default_factory=ContactDetectionConfig)
    spiral: SpiralSearchConfig = field(default_factory=SpiralSearchConfig)
    admittance_6d: CartesianAdmittanceConfig = field(default_factory=CartesianAdmittanceConfig)
    progress: ProgressAdmittanceConfig = field(default_factory=ProgressAdmittanceConfig)
    # Load weights for translation and for screw primitives: the lock's two
    # phases have different weights; every other task uses one set for both.
    load_translation: LoadWeights = field(default_factory=LoadWeights)
    load_screw: LoadWeights = field(default_factory=LoadWeights)
    limits: WrenchLimits = field(default_factory=WrenchLimits)
    probing: ReleaseProbingConfig = field(default_factory=ReleaseProbingConfig)
    regrasp: RegraspConfig = field(default_factory=RegraspConfig)
    approach: GuardedApproachConfig = field(default_factory=GuardedApproachConfig)
    supervisor: SupervisorConfig = field(default_factory=SupervisorConfig)
    adaptation: AdaptationConfig = field(default_factory=AdaptationConfig)
    evidence: EvidenceConfig = field(default_factory=EvidenceConfig)
    # The pose-to-joint stage: "drake" (DifferentialInverseKinematicsIntegrator,
    # a QP every step) or "closed_form" (station/closed_form_diff_ik.py: the
    # same QP's optimum in closed form where no limit binds; decisions E26).
    diff_ik: str = "drake"


def controller_config_for_task(task):
    """ControllerConfig with the task's load weights, limits, regrasp flag and
    online adaptation (on for a task that regrasps, E23).

    `task`: a name of the task registry, or a Task. The translation
    primitives use the weights of the task's first wrench phase, the screw
    primitives those of its second; the limits are the first phase's.
    """
    if isinstance(task, str):
        task = make_task(task)
    translation, screw = (task.wrench[phase] for phase in task.wrench_phases)
    return ControllerConfig(
        load_translation=LoadWeights(*translation.weights),
        load_screw=LoadWeights(*screw.weights),
        limits=WrenchLimits(**translation.limits),
        regrasp=RegraspConfig(enabled=task.regrasp),
        # On where it was measured to help: the screws, turned over many
        # rotations with regrasps (docs/decisions.md E23).
        adaptation=AdaptationConfig(enabled=task.regrasp),
    )
