"""The controller sub-diagram of a skill: the execution LeafSystems wired together.

    X_WE_measured ─────┬──────────────────────────────► PoseSelector ─► CartesianAdmittance ─► X_WE_command
    wrench_E_measured ─┤  DmpSource ───────────────────►     ▲   │                ▲
                       │  SpiralSearch (forward, blocked) ►   │   └─ start poses   │ wrench
                       │  ScrewPrimitiveGenerator ─(ReleaseProber, reverse)─►      │
                       │  ProgressAdmittance ◄─ axis ─┘   SkillSupervisor ─► hand.command, mode
                       └─► ContactDetector, WrenchSafety ──► SkillSupervisor

`build_controller` takes the primitives in the order they run (for the
reverse skill use `reversed_primitives`), the DMP of the free-space part
(forward DMP for forward, the time-reversed one for reverse) and the
controller parameters. The station connects to the exported ports:

  in  X_WE_measured      abstract RigidTransform
  in  wrench_E_measured  6-vector [tx, ty, tz, fx, fy, fz], environment on
                         tool, in E about E's origin
  out X_WE_command       abstract RigidTransform, to the Cartesian-to-joint stage
  out hand.command       1-vector, 1 close / 0 open
  out mode, end_reason   SkillMode and EndReason codes
  out primitive_index, theta, theta_dot, load, X_WE_desired, contact,
      limit_reason       for logs and plots
"""

from pydrake.systems.framework import DiagramBuilder

from screwlfd_drake.controller_config import ControllerConfig
from screwlfd_drake.systems.cartesian_admittance import CartesianAdmittance
from screwlfd_drake.systems.contact_detector import ContactDetector
from screwlfd_drake.systems.dmp_source import DmpSource
from screwlfd_drake.systems.modes import PoseSource
from screwlfd_drake.systems.pose_selector import PoseSelector
from screwlfd_drake.systems.progress_admittance import ProgressAdmittance
from screwlfd_drake.systems.release_prober import ReleaseProber
from screwlfd_drake.systems.screw_primitive_generator import PrimitiveSpec, ScrewPrimitiveGenerator
from screwlfd_drake.systems.skill_supervisor import SkillSupervisor
from screwlfd_drake.systems.spiral_search import SpiralSearch
from screwlfd_drake.systems.wrench_safety import WrenchSafety

_SELECTOR_NAMES = [s.name.lower() for s in sorted(PoseSource, key=int) if s != PoseSource.HOLD]


def reversed_primitives(primitives):
    """The reverse skill's primitives: order reversed, twists negated.

    Negating (w, v) keeps q and h and flips s. A screw maps its own axis
    onto itself, so the axis has the same coordinates in the primitive's end
    frame as in its start frame: the negated primitive, started where the
    forward one ended, needs no change of frame.
    """
    return [PrimitiveSpec(p.kind, tuple(-float(x) for x in p.s), tuple(float(x) for x in p.q),
                          float(p.h), float(p.theta_end), float(p.duration_s))
            for p in reversed(list(primitives))]


def build_controller(direction, primitives, dmp, config=ControllerConfig(), needs_alignment=False,
                     insertion_direction_W=None):
    """The controller Diagram for one direction of a skill (ports in the module docstring).

    primitives: in execution order, objects with kind, s, q, h, theta_end,
    duration_s (see PrimitiveSpec). dmp: the free-space DMP (DmpSource's
    API). needs_alignment: forward only, run the re-alignment and spiral
    search at contact; insertion_direction_W is then the world direction
    the tool's z axis is turned onto (None keeps its orientation).
    """
    if direction not in ("forward", "reverse"):
        raise ValueError(f"direction must be 'forward' or 'reverse', not {direction!r}")
    forward = direction == "forward"
    dt = config.timestep_s
    b = DiagramBuilder()
    add = b.AddNamedSystem
    supervisor = add("supervisor", SkillSupervisor(
        direction, len(primitives), needs_alignment and forward, config.regrasp, config.supervisor, dt))
    safety = add("wrench_safety", WrenchSafety(config.limits, dt))
    dmp_source = add("dmp", DmpSource(dmp, dt))
    generator = add("primitive_generator", ScrewPrimitiveGenerator(primitives, dt))
    progress = add("progress_admittance", ProgressAdmittance(
        primitives, config.load_translation, config.load_screw, config.progress, dt))
    selector = add("pose_selector", PoseSelector(_SELECTOR_NAMES, dt))
    admittance = add("cartesian_admittance", CartesianAdmittance(config.admittance_6d, dt))

    def wire(src, out, dst, inp):
        b.Connect(src.GetOutputPort(out), dst.GetInputPort(inp))

    measured_inputs = [(selector, "X_WE_measured"), (generator, "X_WE_measured")]
    wrench_inputs = [(safety, "wrench_E"), (progress, "wrench_E"), (admittance, "wrench_E")]
    selected = selector.GetOutputPort("X_WE_selected")
    for system in (dmp_source, generator):
        b.Connect(selected, system.GetInputPort("X_WE_start"))
    b.Connect(selected, admittance.GetInputPort("X_WE_desired"))

    wire(supervisor, "pose_source", selector, "source")
    wire(supervisor, "dmp_enable", dmp_source, "enable")
    wire(supervisor, "admittance_mode", admittance, "mode")
    wire(supervisor, "rewind_angle", generator, "rewind_angle")
    for system in (generator, progress):
        wire(supervisor, "primitive_index", system, "primitive_index")
        wire(supervisor, "primitive_epoch", system, "primitive_epoch")
    wire(supervisor, "progress_enable", progress, "enable")
    wire(progress, "theta", generator, "theta")
    wire(generator, "axis_E", progress, "axis_E")
    wire(dmp_source, "X_WE_desired", selector, "X_WE_dmp")
    wire(safety, "abort", supervisor, "abort")
    wire(progress, "done", supervisor, "progress_done")
    wire(dmp_source, "done", supervisor, "dmp_done")
    wire(generator, "rotation", supervisor, "rotation")

    if forward:
        contact = add("contact_detector", ContactDetector(config.contact, dt))
        wrench_inputs.append((contact, "wrench_E"))
        wire(contact, "contact", supervisor, "contact")
        wire(generator, "X_WE_desired", selector, "X_WE_primitive")
        b.ExportOutput(contact.GetOutputPort("contact"), "contact")
        if needs_alignment:
            spiral = add("spiral_search", SpiralSearch(config.spiral, insertion_direction_W, dt))
            wrench_inputs.append((spiral, "wrench_E"))
            b.Connect(selected, spiral.GetInputPort("X_WE_start"))
            wire(supervisor, "spiral_enable", spiral, "enable")
            wire(spiral, "status", supervisor, "spiral_status")
            wire(spiral, "X_WE_desired", selector, "X_WE_spiral")
    else:
        prober = add("release_prober", ReleaseProber(config.probing, dt))
        wire(progress, "load", prober, "load")
        wire(generator, "axis_E", prober, "axis_E")
        wire(generator, "X_WE_desired", prober, "X_WE_nominal")
        wire(supervisor, "primitive_epoch", prober, "primitive_epoch")
        wire(supervisor, "probe_enable", prober, "enable")
        wire(prober, "released", supervisor, "released")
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
