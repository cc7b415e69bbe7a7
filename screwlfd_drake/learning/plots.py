"""The segmentation figure: position and orientation over time, segments coloured.

Like the paper's segmentation figure: the top panel the EE position (x, y, z),
the bottom one the orientation as a rotation vector relative to the first
sample; contact segments as coloured spans, ground-truth boundaries (if the
demonstration has them) as black dashed marks, the contact onset as a grey
line. Uses matplotlib's Agg backend (no display needed).
"""

import numpy as np

from screwlfd_drake import geometry
from screwlfd_drake.demonstrations.atomic_write import atomic_write


def plot_segmentation(demo, segments, path, title=None):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = demo.t
    R = demo.R_WE()
    rv = geometry.log_so3(np.swapaxes(R[0], -1, -2)[None] @ R)
    fig, axes = plt.subplots(2, 1, figsize=(10, 6), sharex=True)
    colors = plt.get_cmap("tab10").colors
    for ax, data, label, scale in ((axes[0], demo.p_WE - demo.p_WE[0], "position (mm)", 1e3),
                                   (axes[1], rv, "orientation (deg)", np.degrees(1.0))):
        for k, (a, b) in enumerate(segments):
            ax.axvspan(t[a], t[min(b, len(t)) - 1], color=colors[k % len(colors)], alpha=0.18,
                       lw=0)
        for j, name in enumerate("xyz"):
            ax.plot(t, data[:, j] * scale, lw=1.2, label=name)
        if segments:
            ax.axvline(t[segments[0][0]], color="0.4", lw=1.0)
        if demo.boundaries is not None:
            for b in demo.boundaries:
                ax.axvline(t[int(b)], color="k", ls="--", lw=0.9)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper left", fontsize=8, ncol=3)
    axes[1].set_xlabel("time (s)")
    if title:
        axes[0].set_title(title, fontsize=10)
    fig.tight_layout()
    suffix = str(path).rsplit(".", 1)[-1].lower() if "." in str(path) else "png"
    atomic_write(path, lambda f: fig.savefig(f, format=suffix, dpi=110), binary=True)
    plt.close(fig)
