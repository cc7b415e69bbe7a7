"""The controller sub-diagram of a skill: the execution LeafSystems wired together.

  pose sources                          selection         compliance
  DmpSource ──────────────────────────┐
  SpiralSearch (forward, if blocked) ─┼─► PoseSelector ─► CartesianAdmittance ─► X_WE_command
  ScrewPrimitiveGenerator ─► ReleaseProber (reverse) ─┘  ▲ pose_source
      ▲ theta        │ axis_E                              │
  ProgressAdmittance ◄┘                              SkillSupervisor ─► hand.command, mode
  ContactDetector, WrenchSafety, and the flags above ──────►┘
  OnlineScrewAdaptation (config.adaptation.enabled only) ─► screw_W of the generator

The selected pose is also every source's start pose: DMP, spiral and
primitive each begin where the command was when the supervisor switched.

`build_controller_for_skill(skill, direction, config)` builds it from a
learned Skill; `build_controller` takes the primitives in the order they
run (for the reverse skill `Skill.reverse_primitives()`), the DMP of the
free-space part (forward DMP for forward, the time-reversed one for
reverse) and the controller parameters. The station connects to the
exported ports:

  in  X_WE_measured      abstract RigidTransform
  in  wrench_E_measured  6-vector [tx, ty, tz, fx, fy, fz], environment on
                         tool, in E about E's origin
  out X_WE_command       abstract RigidTransform, to the Cartesian-to-joint stage
  out hand.command       1-vector, 1 close / 0 open
  out mode, end_reason   SkillMode and EndReason codes
  out primitive_index, theta, theta_dot, load, X_WE_desired, contact,
      limit_reason       for logs and plots
"""

import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from screwlfd_drake.controller import evidence
from screwlfd_drake.controller.config import ControllerConfig
from screwlfd_drake.systems.cartesian_admittance import CartesianAdmittance
from screwlfd_drake.systems.contact_detector import ContactDetector
from screwlfd_drake.systems.dmp_source import DmpSource
from screwlfd_drake.systems.modes import EarlyStallFallback, PoseSource
from screwlfd_drake.systems.online_screw_adaptation import OnlineScrewAdaptation
from screwlfd_drake.systems.pose_selector import PoseSelector
from screwlfd_drake.systems.progress_admittance import ProgressAdmittance
from screwlfd_drake.systems.release_prober import ReleaseProber
from screwlfd_drake.systems.screw_primitive_generator import ScrewPrimitiveGenerator
from screwlfd_drake.systems.skill_supervisor import SkillSupervisor
from screwlfd_drake.systems.spiral_search import SpiralSearch
from screwlfd_drake.systems.wrench_safety import WrenchSafety

_SELECTOR_NAMES = [s.name.lower() for s in sorted(PoseSource, key=int) if s != PoseSource.HOLD]


def build_controller_for_skill(skill, direction, config=None):
    """The controller Diagram of a learned `learning.skill.Skill`, forward or reverse.

    Forward runs skill.forward_dmp with a guarded approach along the
    demonstrated approach axis (skill.approach_axis_E), then the primitives.
    When the skill's alignment check found the approach blocked, the spiral
    search first turns the tool's z axis toward the insertion direction (see
    `insertion_direction_W`), by at most the tilt the alignment check
    measured (`measured_tilt_rad`). Reverse runs the negated primitives in reverse
    order, then skill.reverse_dmp.
    """
    config = ControllerConfig() if config is None else config
    if direction == "forward":
        direction_W = insertion_direction_W(
            skill, max_uncertainty_rad=config.evidence.max_insertion_uncertainty_rad)
        # The search is over once the tool is at the depth the demonstrated
        # first primitive started at (an object set down, no insertion along
        # the tool axis) or a drop's travel past it (an insertion the approach
        # already went into, SpiralSearch).
        travel = config.spiral.drop_travel_m
        return build_controller("forward", skill.primitives, skill.forward_dmp, config,
                                needs_alignment=skill.needs_alignment,
                                insertion_direction_W=direction_W,
                                approach_axis_E=skill.approach_axis_E,
                                entrance_point_W=np.asarray(skill.contact_p, float),
                                max_realignment_rad=measured_tilt_rad(skill),
                                past_entrance_m=-travel if direction_W is None else travel)
    return build_controller("reverse", skill.reverse_primitives(), skill.reverse_dmp, config)


# A first contact motion further off the tool's axis than this is no
# insertion along it (the battery's slide along the channel after the cell is
# set down): the search then keeps the orientation and looks for the
# demonstrated entrance depth instead.
MAX_REALIGNMENT_RAD = evidence.MAX_AXIS_ANGLE_RAD


def measured_tilt_rad(skill):
    """The angle between the approach and the motion after contact, acos(alignment_cosine).

    The re-alignment corrects a tilt no larger than this: the evidence the
    alignment check has for one (0 when the motion was blocked outright).
    """
    return float(np.arccos(np.clip(skill.alignment_cosine, -1.0, 1.0)))


def insertion_direction_W(skill, max_angle_rad=MAX_REALIGNMENT_RAD, max_uncertainty_rad=np.inf):
    """The world direction the spiral search turns the tool's z axis onto, or None.

    The first primitive's direction s (its axis, for a screw), taken into
    the world through the demonstrated contact orientation, when it lies
    within max_angle_rad of the tool's z axis there; None otherwise: then
    the search keeps the tool's orientation and presses along its z axis.
    A first primitive whose direction uncertainty is above
    max_uncertainty_rad gives the tool's z axis at contact (no turn; an
    insertion along the tool's axis).
    """
    R_WC = skill.X_WE_contact().rotation().matrix()
    first = skill.primitives[0]
    if evidence.direction_uncertainty_rad(first) > max_uncertainty_rad:
        return R_WC[:, 2].copy()
    s_W = R_WC @ np.asarray(first.s, float)
    s_W = s_W / np.linalg.norm(s_W)
    return s_W if s_W @ R_WC[:, 2] >= np.cos(max_angle_rad) else None


def build_controller(direction, primitives, dmp, config=ControllerConfig(), needs_alignment=False,
                     insertion_direction_W=None, approach_axis_E=None, entrance_point_W=None,
                     max_realignment_rad=np.pi, past_entrance_m=None):
    """The controller Diagram for one direction of a skill (ports in the module docstring).

    primitives: in execution order, `learning.screw_fit.Primitive`s (or
    objects with the same fields); for the reverse skill the negated ones in
    reverse order, `Skill.reverse_primitives()`.
    dmp: the free-space DMP (DmpSource's API), or None for a skill without
    free-space motion (the forward skill then starts in contact, the
    reverse one ends at release).
    needs_alignment: forward only, run the re-alignment and spiral search at
    contact (and, with config.supervisor.early_stall_fraction > 0, when the
    first primitive stalls early).
    insertion_direction_W: the world direction the tool's z axis is turned
    onto before the spiral (None keeps its orientation).
    approach_axis_E: forward only, the EE axis of the guarded approach after
    the DMP ends (None: no guarded approach).
    entrance_point_W: forward only, where the first primitive started in the
    demonstration, for SpiralSearch (None: the search ends on a drop only);
    past_entrance_m: how far past its depth the tool must be for the search
    to count as found (SpiralSearch's default: drop_travel_m short of it).
    max_realignment_rad: the largest turn of the tool's z axis the search
    makes toward insertion_direction_W.
    Forward, the first primitive's evidence decides whether it runs along
    its fitted direction and how an early stall falls back
    (controller/evidence.py, config.evidence).
    """
    if direction not in ("forward", "reverse"):
        raise ValueError(f"direction must be 'forward' or 'reverse', not {direction!r}")
    forward = direction == "forward"
    dt = config.timestep_s
    b = DiagramBuilder()
    add = b.AddNamedSystem
    fraction = config.supervisor.early_stall_fraction
    early_stall = fraction * abs(float(primitives[0].theta_end)) if forward and fraction > 0 else None
    n_primitives = len(primitives)
    fallback = EarlyStallFallback.SPIRAL
    if forward:
        primitives, _ = evidence.run_first_along_tool_axis(primitives, config.evidence)
        if early_stall is not None:
            fallback = evidence.early_stall_fallback(primitives, config.evidence)
        if fallback == EarlyStallFallback.APPROACH:  # run as primitive index n
            primitives = primitives + [evidence.approach_primitive(primitives[0], config.approach)]
    supervisor = add("supervisor", SkillSupervisor(
        direction, n_primitives, needs_alignment and forward, config.regrasp, config.supervisor, dt,
        free_space=dmp is not None, early_stall_theta=early_stall, early_stall_fallback=fallback,
        unload=[i for i, p in enumerate(primitives[:n_primitives]) if p.kind == "screw"],
        probe_from={i: abs(float(p.theta_end)) for i, p in enumerate(primitives[:n_primitives])}
        if config.supervisor.probe_after_demonstrated_length and not config.regrasp.enabled
        else None,
        bounds={i: config.supervisor.intermediate_bound_factor * abs(float(p.theta_end))
                for i, p in enumerate(primitives[:n_primitives]) if 0 < i < n_primitives - 1}
        if config.supervisor.intermediate_bound_factor > 0 else None))
    safety = add("wrench_safety", WrenchSafety(config.limits, dt))
    adapt = config.adaptation.enabled
    generator = add("primitive_generator", ScrewPrimitiveGenerator(
        primitives, dt, adaptive=adapt,
        reanchor_after_regrasp=config.regrasp.enabled and config.regrasp.reanchor_along_axis))
    measured_stall = not forward and config.progress.measured_window_stall
    progress = add("progress_admittance", ProgressAdmittance(
        primitives, config.load_translation, config.load_screw, config.progress, dt,
        probe_filter_s=0.0 if forward else config.probing.wrench_filter_s,
        probe_unsigned=not forward and config.probing.unsigned_load,
        measured_stall=measured_stall,
        past_end_speed=config.progress.past_end_speed_m_s if forward else 0.0))
    if measured_stall:
        b.Connect(generator.GetOutputPort("theta_measured"),
                  progress.GetInputPort("theta_measured"))
    selector = add("pose_selector", PoseSelector(_SELECTOR_NAMES, dt))
    admittance = add("cartesian_admittance", CartesianAdmittance(config.admittance_6d, dt))

    def wire(src, out, dst, inp):
        b.Connect(src.GetOutputPort(out), dst.GetInputPort(inp))

    measured_inputs = [(selector, "X_WE_measured"), (generator, "X_WE_measured")]
    wrench_inputs = [(safety, "wrench_E"), (progress, "wrench_E"), (admittance, "wrench_E")]
    selected = selector.GetOutputPort("X_WE_selected")
    b.Connect(selected, generator.GetInputPort("X_WE_start"))
    b.Connect(selected, admittance.GetInputPort("X_WE_desired"))
    if dmp is not None:
        approach = config.approach
        reach = evidence.guarded_reach(primitives[0], approach_axis_E if forward else None,
                                       approach)
        dmp_source = add("dmp", DmpSource(dmp, dt, approach_axis_E if forward else None,
                                          approach.speed_m_s, reach))
        b.Connect(selected, dmp_source.GetInputPort("X_WE_start"))
        wire(supervisor, "dmp_enable", dmp_source, "enable")
        wire(dmp_source, "X_WE_desired", selector, "X_WE_dmp")
        wire(dmp_source, "done", supervisor, "dmp_done")

    wire(supervisor, "pose_source", selector, "source")
    wire(supervisor, "admittance_mode", admittance, "mode")
    wire(supervisor, "rewind_angle", generator, "rewind_angle")
    for system in (generator, progress):
        wire(supervisor, "primitive_index", system, "primitive_index")
        wire(supervisor, "primitive_epoch", system, "primitive_epoch")
    wire(supervisor, "progress_enable", progress, "enable")
    wire(progress, "theta", generator, "theta")
    wire(generator, "axis_E", progress, "axis_E")
    wire(safety, "abort", supervisor, "abort")
    wire(progress, "done", supervisor, "progress_done")
    wire(generator, "rotation", supervisor, "rotation")
    if adapt:
        adaptation = add("screw_adaptation", OnlineScrewAdaptation(primitives, config.adaptation))
        measured_inputs.append((adaptation, "X_WE_measured"))
        for name in ("mode", "primitive_index", "primitive_epoch"):
            wire(supervisor, name, adaptation, name)
        wire(generator, "axis_E", adaptation, "axis_E")
        wire(adaptation, "screw_W", generator, "screw_W")

    if forward:
        contact = add("contact_detector", ContactDetector(config.contact, dt))
        wrench_inputs.append((contact, "wrench_E"))
        wire(contact, "contact", supervisor, "contact")
        wire(generator, "X_WE_desired", selector, "X_WE_primitive")
        b.ExportOutput(contact.GetOutputPort("contact"), "contact")
        wire(generator, "theta_measured", supervisor, "theta_measured")
        if needs_alignment or fallback == EarlyStallFallback.SPIRAL and early_stall is not None:
            spiral = add("spiral_search", SpiralSearch(config.spiral, insertion_direction_W, dt,
                                                       entrance_point_W, max_realignment_rad,
                                                       past_entrance_m))
            wrench_inputs.append((spiral, "wrench_E"))
            measured_inputs.append((spiral, "X_WE_measured"))
            b.Connect(selected, spiral.GetInputPort("X_WE_start"))
            wire(supervisor, "spiral_enable", spiral, "enable")
            wire(spiral, "status", supervisor, "spiral_status")
            wire(spiral, "X_WE_desired", selector, "X_WE_spiral")
            wire(spiral, "realignment_E", generator, "realignment_E")
    else:
        prober = add("release_prober", ReleaseProber(config.probing, dt))
        wire(progress, "probe_load", prober, "load")
        if config.probing.noise_floor and progress.HasOutputPort("probe_floor"):
            wire(progress, "probe_floor", prober, "load_floor")
        wire(generator, "axis_E", prober, "axis_E")
        wire(generator, "X_WE_desired", prober, "X_WE_nominal")
        wire(supervisor, "primitive_epoch", prober, "primitive_epoch")
        wire(supervisor, "probe_enable", prober, "enable")
        wire(prober, "released", supervisor, "released")
        wire(generator, "theta_measured", supervisor, "theta_measured")
        wire(prober, "X_WE_desired", selector, "X_WE_primitive")

    _export_input(b, "X_WE_measured", measured_inputs)
    _export_input(b, "wrench_E_measured", wrench_inputs)
    b.ExportOutput(admittance.GetOutputPort("X_WE_command"), "X_WE_command")
    b.ExportOutput(selected, "X_WE_desired")
    for name in ("hand.command", "mode", "end_reason", "primitive_index"):
        b.ExportOutput(supervisor.GetOutputPort(name), name)
    for name in ("theta", "theta_dot", "load"):
        b.ExportOutput(progress.GetOutputPort(name), name)
    b.ExportOutput(safety.GetOutputPort("reason"), "limit_reason")
    diagram = b.Build()
    diagram.set_name(f"{direction}_controller")
    return diagram


def _export_input(builder, name, targets):
    index = builder.ExportInput(targets[0][0].GetInputPort(targets[0][1]), name)
    for system, port in targets[1:]:
        builder.ConnectInput(index, system.GetInputPort(port))


def controller_tick_times(controller, X_WE_measured, wrench_E_measured, ticks=2000, warmup_ticks=100):
    """Wall time (s) of each 1 ms tick of a controller Diagram run alone.

    The inputs are fixed (no plant), so this is the controller's own cost:
    its periodic updates plus evaluating X_WE_command and hand.command once
    per tick, as the station would. Returns an array of `ticks` durations.
    """
    context = controller.CreateDefaultContext()
    controller.GetInputPort("X_WE_measured").FixValue(context, X_WE_measured)
    controller.GetInputPort("wrench_E_measured").FixValue(context, np.asarray(wrench_E_measured, float))
    simulator = Simulator(controller, context)
    simulator.AdvanceTo(warmup_ticks * 1e-3)
    command = controller.GetOutputPort("X_WE_command")
    hand = controller.GetOutputPort("hand.command")
    out = np.empty(ticks)
    for k in range(ticks):
        start = time.perf_counter()
        simulator.AdvanceTo((warmup_ticks + k + 1) * 1e-3)
        command.Eval(context)
        hand.Eval(context)
        out[k] = time.perf_counter() - start
    return out
