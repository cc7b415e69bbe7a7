"""Learning parameters, with the published defaults (data/paper_parameters.yaml).

Every default below is the paper's published value where it has one (the key
in data/paper_parameters.yaml is named beside it); the few the paper leaves open
(smoothing cutoff, Huber width, DMP basis count) are ours and say so.
"""

from dataclasses import asdict, dataclass, field, fields, is_dataclass

from screwlfd_drake.errors import UserError


@dataclass
class SmoothingConfig:
    # Ours: Gaussian kernel on the incremental twists (zero phase, and no
    # overshoot, so a smoothed increment never points backwards). Human motion
    # is below ~2 Hz, physiological tremor at 8-12 Hz: sigma 50 ms passes the
    # first and attenuates 8 Hz 20-fold.
    sigma_s: float = 0.05


@dataclass
class SegmentationConfig:
    block_length_samples: int = 300            # segmentation.block_length_samples
    cos_threshold_rotation: float = 0.9        # tau_omega
    cos_threshold_translation: float = 0.9     # tau_v
    refinement_weight_rotation: float = 1.0    # w_omega
    refinement_weight_translation: float = 1.0  # w_v
    small_motion_translation_m: float = 0.0002  # small_motion_block.translation_m
    small_motion_rotation_deg: float = 0.2      # small_motion_block.rotation_deg
    hysteresis_translation_m: list[float] = field(
        default_factory=lambda: [0.002, 0.005])   # global_refinement_hysteresis (min, max)
    hysteresis_rotation_deg: list[float] = field(default_factory=lambda: [5.0, 10.0])
    dwell_translation_m: float = 0.005          # dwell_cleanup.translation_m
    dwell_rotation_deg: float = 10.0            # dwell_cleanup.rotation_deg
    # Ours: a step slower than this is directionless in that part ("negligible
    # rotations and translations"): 1.5x the small-motion block rate, about
    # the 99th percentile of the smoothed tremor of a hand at rest.
    feature_min_rotation_deg_s: float = 1.0
    feature_min_translation_m_s: float = 0.001
    # Ours: a last segment still clearly moving where the recording ends is the
    # begun motion of a cut demonstration, never a dwell (decisions L11).
    keep_begun_end: bool = True


@dataclass
class ScrewFitConfig:
    weight_rotation: float = 1.0      # screw_fitting.weight_rotation (w_R)
    weight_translation: float = 1.0   # screw_fitting.weight_translation (w_T)
    loss: str = "huber"               # screw_fitting.loss ("huber" or "l2")
    huber_delta: float = 0.002        # ours: |weighted residual| where Huber turns linear
    resample_points: int = 100        # ours: samples after uniform-progress resampling
    # Ours: a segment whose accumulated rotation is below this is a pure
    # translation, if its translation is the better resolved part
    # (translation_by_resolution; decisions L11) or always (False).
    pure_translation_rotation_deg: float = 5.0
    translation_by_resolution: bool = True
    # Ours: the sideways play a demonstration in contact can leave unseen
    # (the peg's 0.5 mm radial clearance, the lock's 0.4 mm keyway play), the
    # floor of a primitive's direction uncertainty (learning/evidence.py).
    direction_resolution_m: float = 0.0005
    direction_resolution_rad: float = 0.0087  # 0.5 deg
    solver: str = "snopt"             # snopt | ipopt | nlopt


@dataclass
class DmpConfig:
    n_basis: int = 50                 # ours
    alpha_z: float = 25.0             # critically damped: beta_z = alpha_z / 4
    alpha_x: float = 4.605170185988091  # phase decays to 0.01 over the duration


@dataclass
class InjectionConfig:
    """Ours, for the adaptation experiments only (issue 13); zero injects nothing.

    Errors laid on the fitted primitives after the fit (learning/injection.py):
    pitch_error_fraction multiplies every screw primitive's pitch by
    1 + pitch_error_fraction (a stitching pitch error: the chained grasps
    advance too far or too little per turn); tilt_deg turns every
    primitive's direction s by tilt_deg about the axis perpendicular to s
    nearest the start frame's x axis (a screw's axis about its point q).
    """

    pitch_error_fraction: float = 0.0
    tilt_deg: float = 0.0


@dataclass
class LearningConfig:
    contact_force_threshold_n: float = 2.5   # contact_detection.force_threshold_N
    sample_rate_hz: float = 1000.0           # control.timestep_s: demos are resampled to it
    alignment_window_s: float = 0.1          # ours: short windows before/after onset
    alignment_cos_threshold: float = 0.9     # ours (the segmentation's tau)
    # ours: motion after the onset shorter than this is the hand's tremor and
    # give, not a direction (the teachers' move 0.04-0.7 mm in the window).
    alignment_min_motion_after_m: float = 1e-3
    # ours: a demonstration cut while moving gives its last primitive the
    # speed it had in its last 0.1 s, not its mean: a turn cut 1-5 deg after
    # it began averages a tenth of its cruising speed (decisions L11).
    begun_end_speed: bool = True
    # ours: a recording that ends with the tool still going on along its
    # approach after the last forceful sample was cut inside the task (a peg
    # sliding down its hole below the 2.5 N contact force): its contact phase
    # runs to the recording's end (decisions L12).
    cut_in_free_slide: bool = True
    smoothing: SmoothingConfig = field(default_factory=SmoothingConfig)
    segmentation: SegmentationConfig = field(default_factory=SegmentationConfig)
    screw_fit: ScrewFitConfig = field(default_factory=ScrewFitConfig)
    dmp: DmpConfig = field(default_factory=DmpConfig)
    injection: InjectionConfig = field(default_factory=InjectionConfig)

    def to_dict(self):
        return asdict(self)

    @classmethod
    def from_dict(cls, d, where="learning"):
        return _from_dict(cls, d or {}, where)


def _from_dict(cls, d, where):
    if not isinstance(d, dict):
        raise UserError(f"{where}: expected a mapping")
    known = {f.name: f for f in fields(cls)}
    kwargs = {}
    for k, v in d.items():
        if k not in known:
            raise UserError(f"{where}.{k}: unknown key (known: {', '.join(known)})")
        default = known[k].default_factory() if callable(known[k].default_factory) else known[k].default
        if is_dataclass(default):
            kwargs[k] = _from_dict(type(default), v, f"{where}.{k}")
        elif isinstance(default, (tuple, list)):
            kwargs[k] = [float(x) for x in v]
        elif isinstance(default, str):
            kwargs[k] = str(v)
        elif isinstance(default, bool):
            kwargs[k] = bool(v)
        elif isinstance(default, int):
            kwargs[k] = int(v)
        else:
            try:
                kwargs[k] = float(v)
            except (TypeError, ValueError):
                raise UserError(f"{where}.{k}: expected a number, got {v!r}") from None
    return cls(**kwargs)
