"""`screwlfd segment DEMO [--method ours] -o seg.json [--plot seg.png]`.

Writes `{"segments": [[start, end], ...]}`: sample indices (end exclusive)
over the whole demonstration, covering its contact phase. With ground-truth
boundaries in the demonstration, also prints boundary F1, VI and count error.
"""

import json

from screwlfd_drake.baselines.methods import METHODS, segmentation_method
from screwlfd_drake.demonstrations.atomic_write import atomic_write
from screwlfd_drake.demonstrations.demonstration import load_demonstration
from screwlfd_drake.evaluation.metrics import score_segmentation
from screwlfd_drake.learning.plots import plot_segmentation

def add_arguments(p):
    p.add_argument("demo", metavar="DEMO", help="demonstration file (.npz or .csv)")
    p.add_argument("--method", default="ours", choices=sorted(METHODS),
                   help="segmentation method (default: ours, the twist-direction method; "
                        "hgs, kts, awe: the paper's baselines)")
    p.add_argument("-o", "--output", required=True, metavar="JSON",
                   help="where to write the segments")
    p.add_argument("--plot", metavar="PNG", help="also draw the segmentation figure")


def run(args):

    demo = load_demonstration(args.demo)
    seg = segmentation_method(args.method)(demo)
    segments = [[int(a), int(b)] for a, b in seg.segments]
    text = json.dumps({"segments": segments}) + "\n"
    if args.plot:  # draw first: a plotting failure must not leave a half-done run

        plot_segmentation(demo, seg.segments, args.plot,
                          title=f"{args.demo}: {args.method}, {len(segments)} segment(s)")
    atomic_write(args.output, lambda f: f.write(text))
    onset, end = seg.contact
    print(f"{len(segments)} segment(s) in the contact phase {onset}..{end} "
          f"({demo.t[onset]:.2f}..{demo.t[end - 1]:.2f} s)")
    for a, b in segments:
        print(f"  [{a}, {b})  {demo.t[a]:.2f}..{demo.t[b - 1]:.2f} s")
    if demo.boundaries is not None and len(demo.boundaries):
        sc = score_segmentation(seg.segments, demo.boundaries, demo.t, seg.contact)
        f1 = ", ".join(f"F1@{k:g}s {v:.2f}" for k, v in sc.f1.items())
        print(f"against the ground truth: {f1}, VI {sc.vi:.2f}, count error {sc.count_error}")
    print(f"wrote {args.output}" + (f" and {args.plot}" if args.plot else ""))
    return 0
