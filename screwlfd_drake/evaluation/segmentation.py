"""Segmentation evaluation: the paper's table "Segmentation performance on four tasks".

Every method (ours and the baselines HGS, KTS, AWE, registered in
`commands.segment.METHODS`) segments every demonstration; each
segmentation is scored against the demonstration's ground-truth boundaries
with `metrics.score_segmentation`: boundary F1 at 0.2, 0.5 and 0.8 s,
variation of information (nats) and segment count error. The table gives
mean +- std (population std) per method over all demonstrations, and per
task. For the screw task each grasped rotation is segmented on its own
before stitching, as `segment_demonstration` does for every method.

Demonstrations: teacher seed `seed` of the tasks peg, lock, battery, screw,
the bundled `data/{task}_{seed}.npz` where shipped, else the simulated
teacher's recording (teacher/cache.py: recorded on first use, then cached,
so held-out seeds are scored as the bundled ones); the task `synthetic` is `learning.synthetic.random_demonstration(seed)`
(used to choose the baselines' hyperparameters, never the bundled demos).
"""

import csv
import io
import time
from dataclasses import asdict, dataclass, fields

import numpy as np

from screwlfd_drake.errors import UserError
from screwlfd_drake.tasks import TASK_NAMES
from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.learning.synthetic import random_demonstration
from screwlfd_drake.baselines.methods import segmentation_method as method
from screwlfd_drake.evaluation.metrics import score_segmentation
from screwlfd_drake.baselines import segmentation_awe, segmentation_hgs, segmentation_kts

SYNTHETIC = "synthetic"
TOLERANCES_S = (0.2, 0.5, 0.8)
# column -> table header; the F1 columns are higher-better, the others lower-better.
COLUMNS = {"f1_0.2": "F1@.2", "f1_0.5": "F1@.5", "f1_0.8": "F1@.8", "vi": "VI",
           "count_error": "Cnt."}
HIGHER_BETTER = {"f1_0.2", "f1_0.5", "f1_0.8"}


@dataclass
class DemoScore:
    """Scores of one method on one demonstration (one CSV row)."""

    method: str
    task: str
    seed: int
    num_true: int
    num_predicted: int
    f1_02: float
    f1_05: float
    f1_08: float
    vi: float
    count_error: int
    seconds: float

    def metric(self, column):
        return {"f1_0.2": self.f1_02, "f1_0.5": self.f1_05, "f1_0.8": self.f1_08,
                "vi": self.vi, "count_error": self.count_error}[column]


def load_task_demo(task, seed):
    """The demonstration of `task` with `seed` (bundled, cached or recorded now; or synthetic)."""
    if task == SYNTHETIC:

        return random_demonstration(int(seed))[0]

    from screwlfd_drake.teacher.cache import teacher_demonstration_path

    path = teacher_demonstration_path(task, int(seed))
    return load_demonstration(path)


def method_function(name):
    """The segment_demonstration(demo) of a registered method."""

    return method(name)


def score_demo(segment_demonstration, demo, method="", task="", seed=-1):
    """DemoScore of one segmentation function on one demonstration with ground truth."""

    if demo.boundaries is None or not len(demo.boundaries):
        raise UserError(f"{task}_{seed}: the demonstration has no ground-truth boundaries")
    t0 = time.perf_counter()
    seg = segment_demonstration(demo)
    seconds = time.perf_counter() - t0
    sc = score_segmentation(seg.segments, demo.boundaries, demo.t, seg.contact, TOLERANCES_S)
    return DemoScore(method=method, task=task, seed=int(seed), num_true=len(demo.boundaries),
                     num_predicted=len(seg.segments), f1_02=sc.f1[0.2], f1_05=sc.f1[0.5],
                     f1_08=sc.f1[0.8], vi=sc.vi, count_error=sc.count_error, seconds=seconds)


def evaluate(methods, tasks, seeds, progress=None):
    """DemoScores of every method on every (task, seed) demonstration.

    methods: names registered in commands.segment.METHODS, or a dict
    name -> segment_demonstration(demo). progress(done, total, score) is
    called after each segmentation.
    """
    fns = methods if isinstance(methods, dict) else {m: method_function(m) for m in methods}
    demos = [(task, seed, load_task_demo(task, seed)) for task in tasks for seed in seeds]
    total = len(demos) * len(fns)
    out = []
    for task, seed, demo in demos:
        for name, fn in fns.items():
            out.append(score_demo(fn, demo, name, task, seed))
            if progress:
                progress(len(out), total, out[-1])
    return out


def summarize(scores, column, method, task=None):
    """(mean, std, count) of a column over a method's scores (of one task, or all)."""
    v = np.array([s.metric(column) for s in scores
                  if s.method == method and (task is None or s.task == task)], dtype=float)
    if not len(v):
        return float("nan"), float("nan"), 0
    return float(v.mean()), float(v.std()), len(v)


def _unique(seq):
    return list(dict.fromkeys(seq))


def _table(scores, task, methods):
    stats = {m: {c: summarize(scores, c, m, task) for c in COLUMNS} for m in methods}
    best = {}
    for c in COLUMNS:
        means = [stats[m][c][0] for m in methods]
        best[c] = max(means) if c in HIGHER_BETTER else min(means)
    lines = ["| Method | " + " | ".join(COLUMNS.values()) + " |",
             "|---|" + "---|" * len(COLUMNS)]
    for m in methods:
        cells = []
        for c in COLUMNS:
            mean, std, _ = stats[m][c]
            cell = f"{mean:.2f} ± {std:.2f}"
            cells.append(f"**{cell}**" if len(methods) > 1 and np.isclose(mean, best[c]) else cell)
        lines.append(f"| {m} | " + " | ".join(cells) + " |")
    return lines


def _provenance(scores):
    """'; seeds 0-4 bundled, 20-24 recorded by teacher VERSION' (empty if synthetic only)."""
    from screwlfd_drake.teacher.cache import is_bundled, teacher_version

    real = _unique((s.task, s.seed) for s in scores if s.task != SYNTHETIC)
    bundled = sorted({seed for task, seed in real if is_bundled(task, seed)})
    recorded = sorted({seed for task, seed in real if not is_bundled(task, seed)})
    parts = [f"seeds {_ranges(bundled)} bundled"] if bundled else []
    if recorded:
        versions = {}
        for task in _unique(task for task, seed in real if not is_bundled(task, seed)):
            versions.setdefault(teacher_version(task), []).append(task)
        named = (next(iter(versions)) if len(versions) == 1 else
                 ", ".join(f"{v} ({', '.join(tasks)})" for v, tasks in versions.items()))
        parts.append(f"seeds {_ranges(recorded)} recorded by the simulated teacher "
                     f"(version {named})")
    return "; " + ", ".join(parts) if parts else ""


def _ranges(seeds):
    """[0, 1, 2, 5] -> '0-2, 5'."""
    out, start = [], None
    for i, s in enumerate(seeds):
        if start is None:
            start = s
        if i + 1 == len(seeds) or seeds[i + 1] != s + 1:
            out.append(f"{start}" if start == s else f"{start}-{s}")
            start = None
    return ", ".join(out)


def markdown_report(scores, command=""):
    """The paper-style table over all demonstrations, then one per task."""
    methods = _unique(s.method for s in scores)
    tasks = _unique(s.task for s in scores)
    n_demos = len(_unique((s.task, s.seed) for s in scores))
    out = ["# Segmentation performance", ""]
    if command:
        out += [f"Produced by `{command}`.", ""]
    out += [f"{n_demos} demonstrations ({', '.join(tasks)}{_provenance(scores)}); mean ± std (population) per method. "
            "F1 at 0.2/0.5/0.8 s tolerance (higher is better), VI = variation of information "
            "in nats and Cnt. = |predicted - true segment count| (lower is better); best in bold.",
            "", "## All tasks", ""]
    out += _table(scores, None, methods)
    for task in tasks:
        k = len(_unique(s.seed for s in scores if s.task == task))
        out += ["", f"## {task} ({k} demonstrations)", ""] + _table(scores, task, methods)
    secs = {m: sum(s.seconds for s in scores if s.method == m) for m in methods}
    out += ["", "Segmentation time over all demonstrations: "
            + ", ".join(f"{m} {secs[m]:.1f} s" for m in methods) + ".", ""]
    return "\n".join(out)


def csv_text(scores):
    """One row per method x demonstration."""
    buf = io.StringIO()
    names = [f.name for f in fields(DemoScore)]
    w = csv.DictWriter(buf, fieldnames=names, lineterminator="\n")
    w.writeheader()
    for s in scores:
        row = asdict(s)
        for k in ("f1_02", "f1_05", "f1_08", "vi"):
            row[k] = f"{row[k]:.4f}"
        row["seconds"] = f"{row['seconds']:.3f}"
        w.writerow(row)
    return buf.getvalue()


def plot_f1(scores, f, column="f1_0.2"):
    """Boxplots of one metric per method, grouped by task, as PNG into file object f."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    methods = _unique(s.method for s in scores)
    tasks = _unique(s.task for s in scores)
    fig, ax = plt.subplots(figsize=(1.6 + 1.4 * len(tasks) * len(methods) / 2, 4.0))
    width = 0.8 / len(methods)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    rng = np.random.default_rng(0)  # jitter only, so that equal scores stay visible
    for i, m in enumerate(methods):
        color = colors[i % len(colors)]
        data = [[s.metric(column) for s in scores if s.method == m and s.task == t] for t in tasks]
        pos = np.arange(len(tasks)) + (i - (len(methods) - 1) / 2) * width
        ax.boxplot(data, positions=pos, widths=width * 0.85, manage_ticks=False,
                   showfliers=False, boxprops={"color": color}, whiskerprops={"color": color},
                   capprops={"color": color}, medianprops={"color": color, "linewidth": 2})
        for x, d in zip(pos, data):
            ax.plot(x + rng.uniform(-0.25, 0.25, len(d)) * width, d, "o", color=color,
                    alpha=0.7, markersize=4)
        ax.plot([], [], "o", color=color, label=m)
    ax.set_xticks(np.arange(len(tasks)), tasks)
    ax.set_ylabel(f"boundary F1 at {column[3:]} s" if column in HIGHER_BETTER else COLUMNS[column])
    ax.set_ylim(-0.05, 1.05) if column in HIGHER_BETTER else None
    ax.legend(ncol=len(methods), loc="lower center", bbox_to_anchor=(0.5, 1.0), frameon=False)
    fig.tight_layout()
    fig.savefig(f, format="png", dpi=120)
    plt.close(fig)


# The baselines' hyperparameters, searched once on the synthetic generator
# (never on the bundled demonstrations): name -> (parameter, candidates).
# A tolerance k is k mm in translation and k deg in rotation (the paper pairs
# 0.2 mm with 0.2 deg for small motions too). A grid whose best value was at
# its edge was extended until it was not (HGS: down to 0.025).
# `screwlfd evaluate experiments/segmentation_hyperparameters.yaml` (30 seeds, ~2 min) chose
# HGS 0.05, KTS 3, AWE 0.5: the defaults of HgsConfig, KtsConfig, AweConfig.
CANDIDATES = {
    "hgs": ("tolerance", (0.025, 0.05, 0.1, 0.25, 0.5, 1.0, 2.0, 4.0)),
    "kts": ("penalty", (0.1, 0.3, 1.0, 3.0, 10.0)),
    "awe": ("tolerance", (0.25, 0.5, 1.0, 2.0, 4.0)),
}


def baseline_with(name, value):
    """segment_demonstration(demo) of baseline `name` with its hyperparameter at `value`."""

    if name == "kts":
        params = segmentation_kts.KtsConfig(penalty=float(value))
        return lambda demo: segmentation_kts.segment_demonstration(demo, params=params)
    module, config = {"hgs": (segmentation_hgs, segmentation_hgs.HgsConfig),
                      "awe": (segmentation_awe, segmentation_awe.AweConfig)}[name]
    params = config(tolerance_translation_m=1e-3 * value, tolerance_rotation_deg=float(value))
    return lambda demo: module.segment_demonstration(demo, params=params)


def choose_hyperparameters(seeds=range(30), names=tuple(CANDIDATES), progress=None):
    """Per baseline, [(value, mean F1@0.5, mean VI)] on synthetic demos, and the chosen value.

    The choice: the highest mean F1@0.5 s (the middle tolerance), ties
    (within 0.01) broken by the lower mean VI.
    """
    out = {}
    for name in names:
        param, values = CANDIDATES[name]
        fns = {f"{name}:{param}={v:g}": baseline_with(name, v) for v in values}
        scores = evaluate(fns, [SYNTHETIC], list(seeds), progress)
        rows = [(v, summarize(scores, "f1_0.5", k)[0], summarize(scores, "vi", k)[0])
                for v, k in zip(values, fns)]
        top = max(r[1] for r in rows)
        chosen = min((r for r in rows if r[1] >= top - 0.01), key=lambda r: r[2])[0]
        out[name] = (param, rows, chosen)
    return out


def sensitivity(name, tasks=TASK_NAMES, seeds=range(5), progress=None):
    """Overall means of every column for each candidate value of a baseline, on bundled demos.

    For reading how much a table row depends on the hyperparameter; the
    table itself uses the value chosen on the synthetic demos.
    """
    param, values = CANDIDATES[name]
    fns = {f"{name} {param}={v:g}": baseline_with(name, v) for v in values}
    scores = evaluate(fns, list(tasks), list(seeds), progress)
    return _table(scores, None, list(fns))
