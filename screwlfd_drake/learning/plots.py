"""The segmentation figure: position and orientation over time, segments coloured.

Like the paper's segmentation figure: the top panel the EE position
p_WE - p_WE(0), mm; the bottom one the orientation as the rotation vector of
R_WE(0)^T R_WE(t) (the rotation from the first sample, in the start frame),
deg. Found contact segments are coloured spans numbered from 1, the contact
onset a grey line, ground-truth boundaries (if the demonstration has them)
black dashed lines; one legend names every mark. Matplotlib's Agg backend
(no display needed).
"""

import textwrap

import numpy as np

from screwlfd_drake import geometry
from screwlfd_drake.demonstrations.atomic_write import atomic_write


def plot_segmentation(demo, segments, path, title=None):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    t = demo.t
    R = demo.R_WE()
    rv = geometry.log_so3(np.swapaxes(R[0], -1, -2)[None] @ R)
    fig, axes = plt.subplots(2, 1, figsize=(10, 6.4), sharex=True)
    colors = plt.get_cmap("tab10").colors
    span_colors = colors[3:] + colors[:3]   # not the x/y/z line colours
    panels = ((axes[0], demo.p_WE - demo.p_WE[0], "position - start (mm)", 1e3, "xyz"),
              (axes[1], rv, "rotation from start (deg)\nrotation vector of "
               r"$R_{WE}(0)^T R_{WE}(t)$", np.degrees(1.0), ("rx", "ry", "rz")))
    for ax, data, label, scale, names in panels:
        for k, (a, b) in enumerate(segments):
            ax.axvspan(t[a], t[min(b, len(t)) - 1], color=span_colors[k % len(span_colors)],
                       alpha=0.18, lw=0)
        for j, name in enumerate(names):
            ax.plot(t, data[:, j] * scale, lw=1.2, color=colors[j], label=name)
        if segments:
            ax.axvline(t[segments[0][0]], color="0.4", lw=1.0)
        if demo.boundaries is not None:
            for b in demo.boundaries:
                ax.axvline(t[int(b)], color="k", ls="--", lw=0.9)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper left", fontsize=8, ncol=3)
    marks = [Patch(color=span_colors[k % len(span_colors)], alpha=0.35,
                   label=f"segment {k + 1} (found)") for k in range(len(segments))]
    if segments:
        marks.append(Line2D([], [], color="0.4", lw=1.0, label="contact onset (found)"))
    if demo.boundaries is not None and len(demo.boundaries):
        marks.append(Line2D([], [], color="k", ls="--", lw=0.9,
                            label="segment start (ground truth)"))
    if marks:
        fig.legend(handles=marks, loc="upper center", bbox_to_anchor=(0.5, 0.955),
                   ncol=min(len(marks), 5), fontsize=8, frameon=False)
    axes[1].set_xlabel("time (s)")
    if title:
        fig.suptitle(textwrap.fill(title, 110), fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.935 if marks else 0.97))
    suffix = str(path).rsplit(".", 1)[-1].lower() if "." in str(path) else "png"
    atomic_write(path, lambda f: fig.savefig(f, format=suffix, dpi=110), binary=True)
    plt.close(fig)
