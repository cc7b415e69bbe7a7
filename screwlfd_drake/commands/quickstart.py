"""`screwlfd quickstart`: the main job on the bundled default, in one folder.

Learns a skill from the bundled UNFINISHED peg demonstration (the teacher
stopped part-way into the hole), runs it forward (insertion, past the
demonstrated depth) and reverse (extraction) on a fixture with a pose error,
and writes into the output folder: the skill, the segmentation plot, both
trial plots and Meshcat replays, the diagram graph, and report.md.
"""

import time
from pathlib import Path

from screwlfd_drake.commands.diagram import render, render_hint
from screwlfd_drake.errors import UserError
from screwlfd_drake.learning.plots import plot_segmentation
from screwlfd_drake.learning.skill import save_skill
from screwlfd_drake.station.replay import set_live_viewer
from screwlfd_drake.tasks import TASK_NAMES
from screwlfd_drake.trial.diagram import build_diagram
from screwlfd_drake.trial.plot import plot_trial
from screwlfd_drake.trial.run import run_trial
from screwlfd_drake.trial.scenario import DemonstrationSource, SimulationSettings, make_experiment
from screwlfd_drake.trial.skill_source import demonstration_path, learn_experiment_skill
from screwlfd_drake.display.units import primitive_label, progress_text

TASK = "peg"
UNFINISHED = 0.6


def add_arguments(p):
    p.add_argument("-o", "--output", default="quickstart_out",
                   help="folder to write into (default: quickstart_out)")
    p.add_argument("--task", default=TASK, choices=TASK_NAMES,
                   help="task of the bundled demonstration (default: peg)")
    p.add_argument("--unfinished", type=float, default=UNFINISHED,
                   help=f"fraction of the contact phase kept (default {UNFINISHED})")
    p.add_argument("--seed", type=int, default=1, help="seed of the fixture's pose error")
    p.add_argument("--no-html", action="store_true", help="skip the Meshcat replays")
    p.add_argument("--meshcat", action="store_true",
                   help="serve a live Meshcat viewer of the trials (prints its URL)")


def _say(message):
    print(message, flush=True)


def run(args):
    if not 0.0 < args.unfinished <= 1.0:
        raise UserError(f"--unfinished must be in (0, 1], got {args.unfinished}")
    out = Path(args.output)
    if out.exists() and not out.is_dir():
        raise UserError(f"{out} exists and is not a folder")
    out.mkdir(parents=True, exist_ok=True)
    set_live_viewer(args.meshcat)
    start = time.perf_counter()
    source = DemonstrationSource(teacher_seed=0, unfinished=args.unfinished)
    experiments = {d: make_experiment(task=args.task, direction=d, demonstration=source,
                                      randomization_seed=args.seed,
                                      simulation=SimulationSettings(duration_s=60.0))
                   for d in ("forward", "reverse")}
    demo_path = demonstration_path(experiments["forward"])
    _say(f"[1/4] learning from {demo_path.name}, contact phase cut to "
         f"{100 * args.unfinished:.0f}% (an unfinished demonstration)")
    skill, trace = learn_experiment_skill(experiments["forward"], return_trace=True)
    save_skill(skill, out / "skill.yaml")
    plot_segmentation(trace.demo, trace.segments, out / "segmentation.png",
                      title=f"{args.task}: twist-direction segmentation (unfinished demo)")
    for k, p in enumerate(skill.primitives):
        _say(f"      {primitive_label(k)}: {p.kind}, demonstrated end "
             f"{progress_text(p.kind, abs(p.theta_end))}")

    _say("[2/4] exporting the diagram")
    dot_path, image = render(build_diagram(experiments["forward"], skill)
                             .diagram.GetGraphvizString(max_depth=1), out / "diagram_forward.svg")
    if image is None:
        _say(f"      {render_hint(dot_path, out / 'diagram_forward.svg')}")

    if not args.no_html and not _meshcat_allowed():
        _say("      (DRAKE_ALLOW_NETWORK forbids Meshcat: no replays; allow it with "
             "DRAKE_ALLOW_NETWORK=meshcat)")
        args.no_html = True
    results = {}
    for step, direction in ((3, "forward"), (4, "reverse")):
        _say(f"[{step}/4] simulating the {direction} skill")
        html = None if args.no_html else str(out / f"replay_{direction}.html")
        r = run_trial(experiments[direction], skill, html=html, progress=True)
        plot_trial(r, out / f"trial_{direction}.png",
                   title=f"{args.task} {direction}, learned from the "
                         f"{100 * args.unfinished:.0f}% demonstration, fixture seed {args.seed}")
        _say(f"      {r.summary()}")
        results[direction] = r

    wall = time.perf_counter() - start
    report = _report(args, demo_path, skill, results, image or dot_path, wall)
    (out / "report.md").write_text(report)
    _say(f"done in {wall:.0f} s: {out}/report.md")
    return 0 if all(r.success for r in results.values()) else 1


def _meshcat_allowed():
    """Drake refuses to start Meshcat unless DRAKE_ALLOW_NETWORK is unset or names it."""
    import os
    allowed = os.environ.get("DRAKE_ALLOW_NETWORK")
    return allowed is None or "meshcat" in allowed.split(":")


def _report(args, demo_path, skill, results, diagram_file, wall):
    lines = [f"# screwlfd quickstart: {args.task}", "",
             f"Demonstration: bundled `{demo_path.name}`, contact phase truncated to "
             f"{100 * args.unfinished:.0f}% (unfinished). Fixture pose error seed {args.seed}.",
             "", "## Learned primitives", "",
             "Numbered from 1; translation progress in mm, rotation in deg.", "",
             "| # | kind | demonstrated end |", "|---|---|---|"]
    for k, p in enumerate(skill.primitives):
        lines.append(f"| {k + 1} | {p.kind} | {progress_text(p.kind, abs(p.theta_end))} |")
    lines += ["", "## Trials", "",
              "| direction | success | reason | duration (s, simulated) | peak force (N) | "
              "progress reached / demonstrated |", "|---|---|---|---|---|---|"]
    for direction, r in results.items():
        kinds = r.primitive_kinds or [""] * len(r.theta_reached)
        progress = ", ".join(
            f"{k + 1}: {progress_text(kind, a)} / {progress_text(kind, b)}"
            for k, (kind, a, b) in enumerate(zip(kinds, r.theta_reached, r.theta_demonstrated)))
        lines.append(f"| {direction} | {r.success} | {r.reason} | {r.duration_s:.2f} | "
                     f"{r.peak_force_N:.1f} | {progress} |")
    lines += ["", "Files: `skill.yaml`, `segmentation.png`, `trial_forward.png`, "
              "`trial_reverse.png`, " + ("`replay_forward.html`, `replay_reverse.html`, "
                                         if not args.no_html else "")
              + f"`{Path(diagram_file).name}`.", "",
              f"Total wall time {wall:.0f} s.", ""]
    return "\n".join(lines)
