"""The execution figure of one trial, read like the paper's: modes, pose, wrench, progress.

Panels, top to bottom, on one time axis:
  mode band      coloured spans named by the supervisor mode; the last span
                 (past the log's end) is how the skill ended: DONE, TIMEOUT, ...
  position       p_WE - p_WE(0), mm
  orientation    roll/pitch/yaw - start, deg (unwrapped)
  force          f_E components and |f|, N, with the force limit
  torque         tau_E components, |tau_xy| and |tau_z|, Nm, with their limits
  translation    progress of each translation primitive, mm
  rotation       progress of each screw primitive, deg
Each progress panel draws every primitive's demonstrated theta_end as a
labelled dashed line: a curve above its line went past the demonstration.
Progress of a primitive split by regrasps is summed over the grasps.
"""

import textwrap

import numpy as np

from screwlfd_drake.demonstrations.atomic_write import atomic_write
from screwlfd_drake.systems.modes import SkillMode
from screwlfd_drake.trial.result import TrialResult
from screwlfd_drake.display.units import UNIT, primitive_label, progress_text, shown

_MODE_COLORS = {
    "START": "#a0a0a0", "FREE_SPACE": "#e0e0e0", "SPIRAL_SEARCH": "#fff09a",
    "REGRASP_OPEN": "#dadaeb", "REGRASP_ROTATE": "#bcbddc", "REGRASP_CLOSE": "#9e9ac8",
    "RELEASED": "#f4cae4", "REVERSE_DMP": "#e0e0e0",
    "DONE": "#238b45", "SAFE_HOLD": "#de2d26", "TIMEOUT": "#de2d26",
}
_PRIMITIVE_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:purple", "tab:brown")
_PRIMITIVE_MODE = int(SkillMode.PRIMITIVE)
# A limit further above the data than this factor is noted, not drawn.
_LIMIT_VISIBLE = 2.5


def _runs(mask):
    """(start, end) index pairs of the True runs of a boolean array, end exclusive."""
    edges = np.diff(np.concatenate([[0], mask.astype(int), [0]]))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)))


def mode_spans(result: TrialResult):
    """[(t0, t1, name)] over the log, one per run of a mode; a PRIMITIVE run
    is named by its primitive ('PRIMITIVE 1')."""
    t, mode, index = result.log["t"], result.log["mode"], result.log["primitive_index"]
    if len(t) == 0:
        return []
    key = np.where(mode == _PRIMITIVE_MODE, 100 + index, mode)
    change = np.flatnonzero(np.diff(key)) + 1
    starts = np.concatenate([[0], change])
    ends = np.concatenate([change, [len(t)]])
    names = result.mode_names

    def name(a):
        if mode[a] == _PRIMITIVE_MODE:
            return f"PRIMITIVE {int(index[a]) + 1}"
        return names[int(mode[a])]
    return [(t[a], t[min(b, len(t) - 1)], name(a)) for a, b in zip(starts, ends)]


def end_label(result: TrialResult):
    """How the skill ended, as a mode name: DONE when it completed."""
    return "DONE" if result.reason.startswith("completed") else result.reason.upper()


def primitive_progress(log, k):
    """Primitive k's progress over time (|theta| summed over its grasps), NaN elsewhere."""
    out = np.full(len(log["t"]), np.nan)
    in_k = (log["mode"] == _PRIMITIVE_MODE) & (log["primitive_index"] == k)
    offset = 0.0
    for a, b in _runs(in_k):
        out[a:b] = offset + np.abs(log["theta"][a:b])
        offset += float(np.max(np.abs(log["theta"][a:b])))
    return out


def _draw_mode_band(ax, result, t_end, tail):
    spans = mode_spans(result) + [(t_end, t_end + tail, end_label(result))]
    seen = {}
    for t0, t1, name in spans:
        if name.startswith("PRIMITIVE "):
            k = int(name.split()[1]) - 1
            h = ax.axvspan(t0, t1, color=_PRIMITIVE_COLORS[k % len(_PRIMITIVE_COLORS)],
                           alpha=0.45, lw=0)
        else:
            h = ax.axvspan(t0, t1, color=_MODE_COLORS.get(name, "#dddddd"), lw=0)
        seen.setdefault(name, h)
        if t1 - t0 > 0.05 * (t_end + tail):
            ax.text((t0 + t1) / 2, 0.5, name.replace("_", " ").lower(), ha="center",
                    va="center", fontsize=7.5, transform=ax.get_xaxis_transform())
    ax.set_yticks([])
    ax.set_ylabel("mode", rotation=0, ha="right", va="center")
    ax.legend(list(seen.values()), [n.replace("_", " ").lower() for n in seen],
              loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=min(len(seen), 6),
              fontsize=7.5, frameon=False, handlelength=1.2)


def _limit(ax, value, data_max, label, color="tab:red"):
    """A dashed limit line, or a note in the legend if it is far off the data."""
    if value <= _LIMIT_VISIBLE * max(data_max, 1e-9):
        ax.axhline(value, color=color, ls="--", lw=1.0, label=label)
    else:
        ax.plot([], [], color=color, ls="--", lw=1.0, label=f"{label} (above)")


def _draw_progress(ax, result, kind, colors):
    log = result.log
    t_end = log["t"][-1]
    kinds = result.primitive_kinds
    for k, (reached, demo) in enumerate(zip(result.theta_reached, result.theta_demonstrated)):
        if kinds[k] != kind:
            continue
        color = colors[k % len(colors)]
        ax.plot(log["t"], shown(kind, primitive_progress(log, k)), color=color, lw=1.6,
                label=f"{primitive_label(k)}: reached {progress_text(kind, reached)}")
        ax.axhline(shown(kind, demo), color=color, ls="--", lw=1.0)
        ax.text(t_end, shown(kind, demo), f"{primitive_label(k)} demonstrated end "
                f"{progress_text(kind, demo)} ", color=color, fontsize=7.5, ha="right",
                va="bottom")
    name = "translation" if kind == "translation" else "rotation"
    ax.set_ylabel(f"{name}\nprogress [{UNIT[kind]}]")
    ax.set_ylim(bottom=0)


def plot_trial(result: TrialResult, path, title=""):
    """Writes the trial figure (format by the suffix, default png) atomically."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    log = result.log
    t = log["t"]
    kinds = result.primitive_kinds or []
    progress_kinds = [k for k in ("translation", "screw") if k in kinds]
    ratios = [0.35, 1, 1, 1, 1] + [1] * len(progress_kinds)
    fig, axes = plt.subplots(len(ratios), 1, figsize=(9, 2.0 + 1.75 * (len(ratios) - 1)),
                             sharex=True, gridspec_kw={"height_ratios": ratios})
    t_end = float(t[-1]) if len(t) else 0.0
    tail = 0.06 * max(t_end, 1.0)
    _draw_mode_band(axes[0], result, t_end, tail)

    p0 = log["p_WE"][0]
    for k, name in enumerate("xyz"):
        axes[1].plot(t, 1000 * (log["p_WE"][:, k] - p0[k]), label=name)
    axes[1].set_ylabel("position\n- start [mm]")
    # Unwrapped: a hand pointing down sits at roll = +-180 deg.
    rpy = np.degrees(np.unwrap(log["rpy_WE"], axis=0))
    for k, name in enumerate(["roll", "pitch", "yaw"]):
        axes[2].plot(t, rpy[:, k] - rpy[0, k], label=name)
    axes[2].set_ylabel("orientation\n- start [deg]")

    w = log["wrench_E"]
    limits = result.wrench_limits
    f_norm = np.linalg.norm(w[:, 3:], axis=1)
    for k, name in enumerate(["fx", "fy", "fz"]):
        axes[3].plot(t, w[:, 3 + k], lw=0.9, label=name)
    axes[3].plot(t, f_norm, color="k", lw=1.0, label="|f|")
    if "force_limit_N" in limits:
        _limit(axes[3], limits["force_limit_N"], f_norm.max(initial=0),
               f"|f| limit {limits['force_limit_N']:g} N")
    axes[3].set_ylabel("force in E [N]")
    t_xy = np.linalg.norm(w[:, :2], axis=1)
    for k, name in enumerate(["tx", "ty", "tz"]):
        axes[4].plot(t, w[:, k], lw=0.9, label=name)
    axes[4].plot(t, t_xy, color="k", lw=1.0, label="|t_xy|")
    top = max(t_xy.max(initial=0), np.abs(w[:, 2]).max(initial=0))
    if "torque_limit_Nm" in limits:
        _limit(axes[4], limits["torque_limit_Nm"], top,
               f"|t_xy| limit {limits['torque_limit_Nm']:g} Nm")
        _limit(axes[4], limits["tz_limit_Nm"], top,
               f"|tz| limit {limits['tz_limit_Nm']:g} Nm", color="tab:purple")
    axes[4].set_ylabel("torque in E [Nm]")

    for ax, kind in zip(axes[5:], progress_kinds):
        _draw_progress(ax, result, kind, _PRIMITIVE_COLORS)

    # Mode changes as faint lines through every panel, to read the others by.
    changes = [s[0] for s in mode_spans(result)[1:]] + [t_end]
    for ax in axes[1:]:
        for tc in changes:
            ax.axvline(tc, color="0.6", lw=0.6, ls=":")
        ax.grid(alpha=0.3)
        ax.legend(loc="upper left", fontsize=7.5, ncol=4, framealpha=0.85)
    axes[-1].set_xlabel("time [s]")
    axes[-1].set_xlim(0, t_end + tail)
    heading = textwrap.fill(title, 95) if title else ""
    details = textwrap.fill(result.summary(), 115)
    fig.suptitle(f"{heading}\n{details}" if heading else details, fontsize=8.5)
    fig.align_ylabels(axes)
    fig.tight_layout()
    suffix = str(path).rsplit(".", 1)[-1].lower() if "." in str(path) else "png"
    atomic_write(path, lambda f: fig.savefig(f, format=suffix, dpi=110), binary=True)
    plt.close(fig)
