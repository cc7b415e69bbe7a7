"""The teacher's battery insertion, as a script for the station's TeacherHand.

The person holds the cell tilted positive end up, reaches over the bed's
spring channel (with a miss they correct), lowers the cell until its
negative end touches the floor (the guarded touch: ground-truth contact
onset), then the three contact phases of the paper, each a ground-truth
segment: slide the end along the channel against the spring plate,
pushing it back by about 6 mm; tilt down about that end onto the bottom
surface (in two strokes, as the end slides down the plate), which pushes
the plate on to about 11 mm; a final translation of about 8 mm towards
the positive end seats the cell, and a short press (seed 0, measured with
`spring_compression_during_demo`). The seat is longer
than the segmentation's 5 mm dwell cleanup (a seat of 3-4 mm, from a 6 mm
compression, was merged into the tilt). The TeacherHand yields to the contact forces, so the pushes are
commanded a couple of millimetres beyond where the cell can go.

`demonstrate_battery` records it through the station's teacher
(screwlfd_drake.teacher.record_demonstration), registering the task and
script there if the registries do not have them yet.
"""

import numpy as np

from screwlfd_drake.tasks.battery import BatteryTask
from screwlfd_drake.teacher.demonstrate import record_demonstration
from screwlfd_drake.station.sim_station import make_simulator
from screwlfd_drake.teacher.demonstrate import build_teacher_diagram

def demonstrate_battery(seed=0, unfinished=None, html=None):
    """One seeded battery demonstration: (Demonstration, DemoReport)."""
    return record_demonstration("battery", seed, unfinished=unfinished, html=html)


def spring_compression_during_demo(seed=0, period_s=0.01):
    """(t, compression m) of the bed's spring while the seed's demonstration runs.

    The same diagram as `demonstrate_battery`, stepped in `period_s` strides
    to read the plate's joint, which the recorded demonstration does not carry.
    """
    task = BatteryTask()
    diagram, station, teacher, _ = build_teacher_diagram(task, seed)
    simulator = make_simulator(diagram, station)
    context = simulator.get_mutable_context()
    station.diff_ik.SetPositions(station.diff_ik.GetMyMutableContextFromRoot(context), station.q0)
    plant_context = station.plant_context(context)
    phase = teacher.GetOutputPort("phase")
    teacher_context = teacher.GetMyContextFromRoot(context)
    t, compression = [], []
    while phase.Eval(teacher_context)[0] < len(teacher.phases) and context.get_time() < 40.0:
        simulator.AdvanceTo(context.get_time() + period_s)
        t.append(context.get_time())
        compression.append(task.fixture.spring_compression(station.plant, plant_context))
    return np.array(t), np.array(compression)


def bundle_run(seed):
    """(demo, success, summary) for fixtures.demo_recorder.write_bundled."""
    demo, report = demonstrate_battery(seed)
    return demo, report.success, (f"onset at {report.onset_force_N:.1f} N, peak "
                                  f"{report.peak_force_N:.1f} N, simulated at "
                                  f"{report.real_time_factor:.2f}x real time")


if __name__ == "__main__":
    from screwlfd_drake.teacher.recorder import write_bundled
    write_bundled("battery", bundle_run)
