#!/usr/bin/env python
"""Peak wrench of teacher demonstrations, one seed after another, and whether
the teacher's validation accepts each.

    PYTHONPATH=. python scripts/teacher_wrench_peaks.py TASK SEED [SEED ...] [--stiff]

Records each seed anew (nothing is cached or written) and prints a Markdown
table: peak |F|, bending |t_xy| (and when), |tz|, accepted or the rejection.
--stiff replays the screw teacher's script without the PoseScriptHand's give
in tilt, as before it had one.
"""

import sys

import numpy as np

from screwlfd_drake.teacher.demonstrate import record_demonstration
from screwlfd_drake.teacher.pose_script_hand import PoseScriptHand
from screwlfd_drake.teacher.validation import DemonstrationRejected


def main(argv):
    if "--stiff" in argv:
        argv = [a for a in argv if a != "--stiff"]
        PoseScriptHand.bend_limit_Nm = float("inf")
    task, seeds = argv[0], [int(s) for s in argv[1:]]
    print("| seed | peak \\|F\\| N | \\|t_xy\\| N m (at s) | \\|tz\\| N m | accepted |")
    print("| --- | --- | --- | --- | --- |")
    for seed in seeds:
        try:
            demo, _ = record_demonstration(task, seed)
            verdict = "yes"
        except DemonstrationRejected as e:
            verdict = "no: " + str(e).split("is rejected: ", 1)[1]
            demo, _ = record_demonstration(task, seed, validate=False)
        f = demo.force_norm()
        bend = np.linalg.norm(demo.torque_E[:, :2], axis=1)
        i = int(np.argmax(bend))
        print(f"| {seed} | {f.max():.2f} | {bend[i]:.2f} ({demo.t[i]:.2f}) | "
              f"{np.abs(demo.torque_E[:, 2]).max():.2f} | {verdict} |", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
