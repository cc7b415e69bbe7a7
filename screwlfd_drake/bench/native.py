"""Where a trial's CPU goes inside `AdvanceTo`, by owner (the `native` section).

The `trials` section splits a trial's CPU into our Python callbacks and "C++"
(everything else). This section takes that C++ apart with the kernel's
sampling profiler: each trial (experiments/TASK_DIRECTION.yaml, demonstration
0, fixture seed 1, cut after PROFILE_S simulated seconds and the trial loop's
1 s guard) runs in a child
process under `perf record --call-graph dwarf`, and every sample whose stack
passes through `Simulator::AdvanceTo` is given to the first owner found
walking from the sampled frame towards the root (allocator, libstdc++ and
unnamed libdrake frames are skipped, so they count for whoever called them;
a pydrake module's frame is bindings whatever its name):

    plant             MultibodyPlant, SAP, SceneGraph (geometry, contact)
    DiffIK            DifferentialInverseKinematics: its per-step
                      MathematicalProgram, OSQP solve, control-plant kinematics
    framework         drake::systems: events, caches, ports, dependency
                      tracking of the whole diagram
    Python            the interpreter and numpy: our LeafSystems' code
    bindings          pydrake's pybind11 modules: calls between C++ and
                      Python, value conversions

Linux only; needs `perf` and kernel.perf_event_paranoid <= 2 (the section
says so and skips otherwise). Shares are of sampled CPU time, which other
processes on a loaded machine do not inflate; microseconds per step divide
the sampled CPU by the simulated steps, so quote them with the calibration.
"""

import json
import re
import shutil
import subprocess
import sys
import tempfile
from collections import Counter
from pathlib import Path

TITLE = "Where a trial's CPU goes inside AdvanceTo (perf samples by owner)"
PROFILE_S = 10.0
QUICK_PROFILE_S = 4.0
SAMPLE_HZ = 199
OWNERS = ["plant", "DiffIK", "framework", "Python", "bindings", "other"]

_PLANT = re.compile(r"^drake::(multibody|geometry)::")
_DIFF_IK = re.compile(r"DifferentialInverseKinematics|drake::solvers|osqp|qdldl|symbolic::", re.I)
_PYTHON_DSO = re.compile(r"libpython|/numpy/|/scipy/")
_TEMPLATE_ARGS = re.compile(r"<[^<>]*>")
_FRAME = re.compile(r"\s*[0-9a-f]+ (.*) \((.*)\)$")


def owner(frames):
    """The owner of one sample: frames are (symbol, dso), the sampled one first.
    DiffIK owns its call tree up to a Python caller (its control plant's
    kinematics, not the controller output it pulls)."""
    names = [(_name(sym), dso) for sym, dso in frames]
    python = next((k for k, (_, dso) in enumerate(names) if _is_python(dso)), len(names))
    if any(_DIFF_IK.search(name) for name, _ in names[:python]):
        return "DiffIK"
    for name, dso in names:
        if _is_python(dso):
            return "bindings" if "/pydrake/" in dso else "Python"
        if _PLANT.search(name):
            return "plant"
        if name.startswith("drake::systems"):
            return "framework"
    return "other"


def _is_python(dso):
    """A frame of the interpreter, numpy or a pydrake module (not libdrake)."""
    return bool(_PYTHON_DSO.search(dso)) or ("/pydrake/" in dso and "libdrake" not in dso)


def _name(sym):
    """A C++ symbol without its template arguments, which name other owners' types."""
    while True:
        shorter = _TEMPLATE_ARGS.sub("", sym)
        if shorter == sym:
            return sym
        sym = shorter


def classify(script_text):
    """(Counter of owners, Counter of sampled symbols) over the samples of
    `perf script -F tid,ip,sym,dso` output whose stack passes through AdvanceTo."""
    owners, leaves = Counter(), Counter()
    for block in script_text.split("\n\n"):
        frames = [(m.group(1), m.group(2)) for m in map(_FRAME.match, block.splitlines()[1:]) if m]
        if not any("Simulator<double>::AdvanceTo" in sym for sym, _ in frames):
            continue
        who = owner(frames)
        owners[who] += 1
        leaves[f"{who}: {_short(frames[0][0], frames[0][1])}"] += 1
    return owners, leaves


def _short(sym, dso):
    if sym == "[unknown]":
        return f"[{Path(dso).name}]"
    return _name(sym)[:80]


def unavailable():
    """Why perf cannot sample here, or None."""
    if not sys.platform.startswith("linux"):
        return "perf sampling is Linux only"
    if shutil.which("perf") is None:
        return "`perf` is not installed (linux-perf / linux-tools)"
    try:
        level = int(Path("/proc/sys/kernel/perf_event_paranoid").read_text())
    except (OSError, ValueError):
        return None
    if level > 2:
        return (f"kernel.perf_event_paranoid is {level}; `sudo sysctl "
                "kernel.perf_event_paranoid=2` lets a user sample their own processes")
    return None


def _child(task, direction, seconds):
    """Run one trial cut after `seconds`; print its simulated time as JSON."""
    from screwlfd_drake.bench.trials import _experiment
    from screwlfd_drake.trial.diagram import build_diagram
    from screwlfd_drake.trial.run import advance_until_skill_ends, start_simulated_trial
    from screwlfd_drake.trial.skill_source import learn_experiment_skill

    e = _experiment(task, direction, quick=False)
    e.simulation.duration_s = min(e.simulation.duration_s, seconds)
    td = build_diagram(e, learn_experiment_skill(e))
    simulator, _, on_step = start_simulated_trial(td)
    advance_until_skill_ends(simulator, td.controller, e.simulation.duration_s, on_step)
    print(json.dumps({"sim_s": simulator.get_context().get_time()}))


def profile(task, direction, seconds):
    """(owners, leaves, simulated s) of one trial sampled by perf."""
    with tempfile.TemporaryDirectory() as tmp:
        data = Path(tmp) / "perf.data"
        child = subprocess.run(
            ["perf", "record", "-q", "-F", str(SAMPLE_HZ), "--call-graph", "dwarf,16384",
             "-o", str(data), "--", sys.executable, "-m", "screwlfd_drake.bench.native",
             task, direction, str(seconds)], capture_output=True, text=True)
        if child.returncode != 0:
            raise RuntimeError(f"perf record failed: {child.stderr.strip()[-300:] or child.returncode}")
        sim_s = json.loads(child.stdout.strip().splitlines()[-1])["sim_s"]
        # Without --no-inline, perf resolves inlined frames through addr2line:
        # 100x slower, and the owners come out the same.
        script = subprocess.run(["perf", "script", "-i", str(data), "-F", "tid,ip,sym,dso",
                                 "--no-inline"],
                                capture_output=True, text=True, check=True).stdout
    owners, leaves = classify(script)
    return owners, leaves, sim_s


def rows_of(label, owners, leaves, sim_s):
    total = sum(owners.values())
    if total == 0:
        return [(f"{label}: samples inside AdvanceTo", "none (the stacks did not unwind)")]
    per_step = 1e6 / SAMPLE_HZ / (sim_s * 1e3)
    rows = [(f"{label}: samples inside AdvanceTo",
             f"{total} ({total / SAMPLE_HZ:.1f} s of CPU for {sim_s:.1f} s simulated, "
             f"{total * per_step:.0f} us per 1 ms step)")]
    rows += [(f"{label}:   {who}", f"{100 * owners[who] / total:.1f} % "
              f"({owners[who] * per_step:.0f} us per step)") for who in OWNERS if owners[who]]
    top = ", ".join(f"{k} {100 * n / total:.1f} %" for k, n in leaves.most_common(5))
    return rows + [(f"{label}: most sampled frames", top)]


def run(quick=False):
    from screwlfd_drake.bench.trials import TASKS
    reason = unavailable()
    if reason:
        return [("perf breakdown", f"skipped: {reason}")]
    seconds = QUICK_PROFILE_S if quick else PROFILE_S
    rows = [("profile", f"each trial cut after {seconds:.0f} s (+1 s guard), {SAMPLE_HZ} Hz CPU-clock "
             "samples with DWARF stacks; owner = first of plant, DiffIK, framework, Python, "
             "bindings walking from the sampled frame to the root")]
    for task in (["peg"] if quick else TASKS):
        for direction in ("forward", "reverse"):
            try:
                rows += rows_of(f"{task} {direction}", *profile(task, direction, seconds))
            except (RuntimeError, subprocess.CalledProcessError, ValueError, IndexError) as e:
                # perf can be present and still refuse (a container's seccomp,
                # a kernel without the event): say so, as for a missing perf.
                return rows + [(f"{task} {direction}", f"skipped: {e}")]
    return rows


if __name__ == "__main__":
    _child(sys.argv[1], sys.argv[2], float(sys.argv[3]))
