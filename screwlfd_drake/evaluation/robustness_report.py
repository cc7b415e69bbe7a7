"""The robustness part of a trials sweep with `conditions:`: robustness.md, robustness.png.

- Success k/n per condition x task x direction (every method and
  demonstration of the sweep pooled per cell, and named in the heading).
- Each trial's peak wrench against the limits the controller's safety hold
  (WrenchSafety) ran under, from the row's experiment: peak |F| /
  force_limit_N, peak sqrt(tx^2 + ty^2) / torque_limit_Nm, peak |tz| /
  tz_limit_Nm; a trial's ratio is the largest of the three. Rows without
  the two torque peaks (older rows) use peak |tau| for both, which can only
  overstate the ratio.
- Every trial whose ratio is above 1.1 and whose reason is not
  `wrench_limit` (the hold's end) is counted and listed.
The peaks are of the measured (tared, noisy) wrench the controller saw.
"""

import io

from screwlfd_drake.tasks import task_info

OVER = 1.1      # a limit passed by more than 10 %
HOLD_REASON = "wrench_limit"


def limit_ratios(row):
    """(force, bending torque, twist) peak / limit of a row, or None without limits."""
    limits = row.get("experiment", {}).get("controller", {}).get("limits")
    if not limits or "peak_force_N" not in row:
        return None
    tau = row.get("peak_torque_Nm", 0.0)
    return (row["peak_force_N"] / limits["force_limit_N"],
            row.get("peak_torque_xy_Nm", tau) / limits["torque_limit_Nm"],
            row.get("peak_tz_Nm", tau) / limits["tz_limit_Nm"])


def past_limit_without_hold(row):
    ratios = limit_ratios(row)
    return ratios is not None and max(ratios) > OVER and row.get("reason") != HOLD_REASON


def _sel(rows, condition, task, direction):
    return [r for r in rows if (r.get("condition"), r["task"], r["direction"])
            == (condition, task, direction)]


def robustness_files(rows, sweep, command):
    """{file name: (content, binary)}: robustness.md and robustness.png."""
    names = [c.name for c in sweep.conditions]
    groups = [(t, d) for t in sweep.tasks for d in sweep.directions]
    md = ["# Robustness", "",
          f"Produced by `{command}`: {len(rows)} trials; methods {', '.join(sweep.methods)}, "
          f"demonstrations {', '.join(sweep.demonstrations)}, pooled per cell.", "",
          "## Conditions", ""]
    for c in sweep.conditions:
        md.append(f"- **{c.name}**: station {c.station or 'as the task'}; fixture pose error "
                  f"x{c.fixture_error_scale:g}")
    md += ["", "## Success (successes / trials)", "",
           "| condition | " + " | ".join(f"{task_info(t).label} {d[:3]}" for t, d in groups)
           + " | total |", "|---|" + "---|" * (len(groups) + 1)]
    for name in names:
        cells_, ok_all, n_all = [], 0, 0
        for t, d in groups:
            sel = _sel(rows, name, t, d)
            ok = sum(bool(r["success"]) for r in sel)
            cells_.append(f"{ok}/{len(sel)}")
            ok_all, n_all = ok_all + ok, n_all + len(sel)
        md.append(f"| {name} | " + " | ".join(cells_) + f" | {ok_all}/{n_all} |")
    md += ["", "## Peak wrench / limit (largest over trials: force, bending torque, twist)", "",
           "| condition | " + " | ".join(f"{task_info(t).label} {d[:3]}" for t, d in groups)
           + " |", "|---|" + "---|" * len(groups)]
    for name in names:
        cells_ = []
        for t, d in groups:
            ratios = [x for x in (limit_ratios(r) for r in _sel(rows, name, t, d)) if x]
            cells_.append(" / ".join(f"{max(x[k] for x in ratios):.2f}" for k in range(3))
                          if ratios else "-")
        md.append(f"| {name} | " + " | ".join(cells_) + " |")
    over = [r for r in rows if past_limit_without_hold(r)]
    held = [r for r in rows if r.get("reason") == HOLD_REASON]
    md += ["", f"## Past a limit by more than {OVER - 1:.0%} without the hold: {len(over)} "
           f"of {len(rows)} trials", "",
           f"(The hold, reason `{HOLD_REASON}`, ended {len(held)} trial(s).)", ""]
    if over:
        md += ["| condition | method | task | direction | demo | seed | reason | F/limit | "
               "bend/limit | twist/limit |", "|---|---|---|---|---|---|---|---|---|---|"]
        for r in over:
            f, b, z = limit_ratios(r)
            md.append(f"| {r.get('condition')} | {r['method']} | {r['task']} | {r['direction']} | "
                      f"{r['demonstration']} | {r['seed']} | {r['reason']} | {f:.2f} | {b:.2f} | "
                      f"{z:.2f} |")
        md.append("")
    return {"robustness.md": ("\n".join(md), False),
            "robustness.png": (_plot(rows, names, groups), True)}


def _plot(rows, names, groups):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    fig, (top, bottom) = plt.subplots(2, 1, figsize=(max(7, 1.1 * len(groups) + 3), 7))
    x = np.arange(len(groups))
    width = 0.8 / max(1, len(names))
    labels = [f"{task_info(t).label}\n{d[:3]}" for t, d in groups]
    for k, name in enumerate(names):
        rates, ns = [], []
        for t, d in groups:
            sel = _sel(rows, name, t, d)
            rates.append(np.mean([bool(r["success"]) for r in sel]) if sel else 0.0)
            ns.append(len(sel))
        top.bar(x + k * width, rates, width, label=name)
        ratios = [(g, max(lr)) for g, (t, d) in enumerate(groups)
                  for lr in (limit_ratios(r) for r in _sel(rows, name, t, d)) if lr]
        if ratios:
            g, v = zip(*ratios)
            bottom.scatter(np.array(g) + k * width, v, s=14, label=name)
    for ax in (top, bottom):
        ax.set_xticks(x + 0.4 - width / 2)
        ax.set_xticklabels(labels, fontsize=8)
    top.set_ylim(0, 1.05)
    top.set_ylabel("success rate")
    top.legend(fontsize=7, ncol=max(1, len(names)))
    bottom.axhline(1.0, color="k", lw=0.8)
    bottom.axhline(OVER, color="r", lw=0.8, ls="--", label=f"limit +{OVER - 1:.0%}")
    bottom.set_ylabel("peak wrench / limit (per trial)")
    bottom.legend(fontsize=7, ncol=max(1, len(names)) + 1)
    fig.tight_layout()
    out = io.BytesIO()
    fig.savefig(out, format="png", dpi=110)
    plt.close(fig)
    return out.getvalue()
