"""The teacher's battery insertion (script.battery_script on a CompliantHand).

The person holds the cell tilted positive end up, reaches over the bed's
spring channel (with a miss they correct), lowers the cell until its
negative end touches the floor (the guarded touch: ground-truth contact
onset), then the three contact phases of the paper, each a ground-truth
segment: slide the end along the channel against the spring plate,
pushing it back by about 6 mm; tilt down about that end onto the bottom
surface (in two strokes, as the end slides down the plate), which pushes
the plate on to about 11 mm; a final translation of about 8 mm towards
the positive end seats the cell, and a short press
(`spring_compression_during_demo` measures the plate). The seat is longer
than the segmentation's 5 mm dwell cleanup (a seat of 3-4 mm, from a 6 mm
compression, was merged into the tilt). The hand yields to the contact
forces, so the pushes are commanded a couple of millimetres beyond where
the cell can go.
"""

import numpy as np

from screwlfd_drake.tasks.battery import BatteryTask
from screwlfd_drake.teacher import recorder
from screwlfd_drake.teacher.demonstrate import compliant_hand, demonstrate_with_script
from screwlfd_drake.teacher.script import battery_script


def demonstrate_battery(seed=0, html=None, config=None, validate=True):
    """One seeded battery demonstration: (Demonstration, DemoReport)."""
    return demonstrate_with_script("battery", battery_script, seed, html, config, validate)


def spring_compression_during_demo(seed=0, period_s=0.01):
    """(t, compression m) of the bed's spring while the seed's demonstration runs.

    The same diagram as `demonstrate_battery`, stepped in `period_s` strides
    to read the plate's joint, which the recorded demonstration does not carry.
    """
    task = BatteryTask()
    diagram, station, hand, integrator = recorder.build(
        task, compliant_hand(task, battery_script, seed), X_WO=task.default_object_pose())
    simulator = recorder.start(diagram, station, integrator)
    station.grasp.install(simulator)
    simulator.Initialize()
    context = simulator.get_mutable_context()
    plant_context = station.plant_context(context)
    phase = hand.GetOutputPort("phase")
    hand_context = hand.GetMyContextFromRoot(context)
    t, compression = [], []
    while phase.Eval(hand_context)[0] < len(hand.phases) and context.get_time() < 40.0:
        simulator.AdvanceTo(context.get_time() + period_s)
        t.append(context.get_time())
        compression.append(task.fixture.spring_compression(station.plant, plant_context))
    return np.array(t), np.array(compression)


if __name__ == "__main__":
    recorder.write_bundled("battery", demonstrate_battery)
