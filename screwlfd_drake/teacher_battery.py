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

from screwlfd_drake.fixtures.battery import GEOMETRY
from screwlfd_drake.fixtures.stand_scenarios import X_FB_pivot
from screwlfd_drake.tasks.battery import START_TILT_DEG, BatteryTask, X_BE
from screwlfd_drake.teacher.script import CONTACT_N, Phase

# Where the top end edge is pushed, past the plate's rest: the plate meets
# the end face lower down (fixtures/battery.py), so it is pushed back less
# while the cell is tilted; the cell seated 3 mm, so the seat is ~8 mm.
COMPRESSION_M = 0.011
BEYOND_M = 0.002            # commanded past the target: the teacher's hand yields


def X_OE_cell(corner_x, corner_z, tilt, corner_y=0.0):
    """E holding the cell with its negative bottom edge at (corner_x, corner_y, corner_z)."""
    X = X_FB_pivot(corner_x, corner_z, tilt)
    X.set_translation(X.translation() + [0.0, corner_y, 0.0])
    return X @ X_BE()


def _corner_z(A, tilt):
    """Height of the negative bottom edge when E is at A with the given tilt."""
    return (A @ X_BE().inverse() @ np.array([GEOMETRY.cell_size[0] / 2, 0.0,
                                             -GEOMETRY.cell_size[2] / 2]))[2]


def battery_script(task, rng):
    g = GEOMETRY
    h = g.cell_size[2]
    a0 = np.deg2rad(START_TILT_DEG + rng.uniform(-2.0, 2.0))
    entry_x = rng.uniform(0.006, 0.012)
    # The negative edge stays above the 10 mm rim until the miss is corrected.
    height = rng.uniform(0.013, 0.018)
    miss = rng.normal(0.0, 0.0015, 2)
    plate = g.plate_rest_x + COMPRESSION_M + BEYOND_M
    mid = a0 / 2 + np.deg2rad(rng.uniform(-2.0, 2.0))
    speed = rng.uniform(0.008, 0.012)

    def at(x, tilt):
        return lambda A: X_OE_cell(x, _corner_z(A, tilt), tilt)

    def on_plate(tilt):
        return lambda A: X_OE_cell(plate - h * np.sin(tilt), _corner_z(A, tilt), tilt)

    return [
        Phase("approach", rng.uniform(1.8, 2.6),
              lambda A: X_OE_cell(entry_x + miss[0], height, a0, miss[1]),
              skew=rng.uniform(0.6, 0.9)),
        Phase("correct", rng.uniform(0.3, 0.5), lambda A: X_OE_cell(entry_x, height, a0),
              skew=rng.uniform(0.8, 1.2)),
        Phase("dwell", rng.uniform(0.2, 0.5)),
        Phase("touch", (height + 0.005) / speed, lambda A: X_OE_cell(entry_x, -0.005, a0),
              until_contact_N=CONTACT_N),
        Phase("slide", rng.uniform(1.4, 2.0), lambda A: X_OE_cell(
            plate - h * np.sin(a0), _corner_z(A, a0), a0), skew=rng.uniform(0.8, 1.3),
            press_N=rng.uniform(1.5, 2.5)),
        Phase("tilt", rng.uniform(0.8, 1.2), on_plate(mid), skew=rng.uniform(0.8, 1.2),
              segment_start=True),
        Phase("tilt_down", rng.uniform(0.8, 1.2), on_plate(0.0), skew=rng.uniform(0.8, 1.2)),
        Phase("seat", rng.uniform(1.0, 1.5), at(g.positive_wall_x + g.cell_size[0] - BEYOND_M, 0.0),
              skew=rng.uniform(0.8, 1.3), segment_start=True),
        Phase("press", rng.uniform(0.5, 0.8), press_N=rng.uniform(3.0, 4.0)),
    ]


def _register():
    from screwlfd_drake.tasks import TASKS
    from screwlfd_drake.teacher.script import SCRIPTS
    TASKS.setdefault("battery", BatteryTask)
    SCRIPTS.setdefault("battery", battery_script)


def demonstrate_battery(seed=0, unfinished=None, html=None):
    """One seeded battery demonstration: (Demonstration, DemoReport)."""
    from screwlfd_drake.teacher import record_demonstration
    _register()
    return record_demonstration("battery", seed, unfinished=unfinished, html=html)


def spring_compression_during_demo(seed=0, period_s=0.01):
    """(t, compression m) of the bed's spring while the seed's demonstration runs.

    The same diagram as `demonstrate_battery`, stepped in `period_s` strides
    to read the plate's joint, which the recorded demonstration does not carry.
    """
    from screwlfd_drake.station.sim_station import make_simulator
    from screwlfd_drake.teacher import build_teacher_diagram
    _register()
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
    from screwlfd_drake.fixtures.demo_recorder import write_bundled
    write_bundled("battery", bundle_run)
