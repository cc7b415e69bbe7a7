"""The paper's execution figure of one trial: pose, wrench, progress and phase over time."""

import numpy as np

from screwlfd_drake.trial.result import TrialResult


def plot_trial(result: TrialResult, path, title=""):
    """The paper's execution figure: pose, wrench, progress and phase over time."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    log = result.log
    t = log["t"]
    fig, axes = plt.subplots(5, 1, figsize=(9, 11), sharex=True)
    p0 = log["p_WE"][0]
    for k, name in enumerate("xyz"):
        axes[0].plot(t, 1000 * (log["p_WE"][:, k] - p0[k]), label=name)
    axes[0].set_ylabel("position - start [mm]")
    # Unwrapped: a hand pointing down sits at roll = +-180 deg.
    rpy = np.degrees(np.unwrap(log["rpy_WE"], axis=0))
    for k, name in enumerate(["roll", "pitch", "yaw"]):
        axes[1].plot(t, rpy[:, k] - rpy[0, k], label=name)
    axes[1].set_ylabel("rpy - start [deg]")
    for k, name in enumerate(["fx", "fy", "fz"]):
        axes[2].plot(t, log["wrench_E"][:, 3 + k], label=name)
    axes[2].set_ylabel("force in E [N]")
    for k, name in enumerate(["tx", "ty", "tz"]):
        axes[3].plot(t, log["wrench_E"][:, k], label=name)
    axes[3].set_ylabel("torque in E [Nm]")
    ax = axes[4]
    ax.plot(t, log["theta"], color="k", label="progress theta")
    ax.set_ylabel("progress theta")
    ax2 = ax.twinx()
    ax2.step(t, log["mode"], where="post", color="tab:red", alpha=0.6, label="mode")
    ax2.set_yticks(range(len(result.mode_names)))
    ax2.set_yticklabels(result.mode_names, fontsize=7)
    ax.set_xlabel("time [s]")
    for a in axes[:4]:
        a.legend(loc="upper right", fontsize=8, ncol=3)
        a.grid(alpha=0.3)
    ax.grid(alpha=0.3)
    fig.suptitle(title or result.summary()[:110], fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
