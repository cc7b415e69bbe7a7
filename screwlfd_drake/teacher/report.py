"""What every teacher returns beside its Demonstration: one DemoReport.

`finish(task, recording, seed)` turns a recorder.Recording into
(Demonstration, DemoReport), after validation.check unless told not to.
"""

from dataclasses import dataclass, field

from screwlfd_drake.teacher import validation


@dataclass
class DemoReport:
    success: bool            # the task's forward success check at the end
    peak_force_N: float
    onset_force_N: float     # |F| at the ground-truth contact onset
    duration_s: float
    wall_time_s: float
    # The recording's station and context, to read the plant's end state.
    station: object = field(default=None, repr=False, compare=False)
    root_context: object = field(default=None, repr=False, compare=False)

    @property
    def real_time_factor(self):
        return self.duration_s / self.wall_time_s

    @property
    def plant_context(self):
        return self.station.plant.GetMyContextFromRoot(self.root_context)

    def summary(self):
        return (f"onset at {self.onset_force_N:.1f} N, peak {self.peak_force_N:.1f} N, "
                f"simulated at {self.real_time_factor:.2f}x real time")


def finish(task, recording, seed, validate=True):
    """(Demonstration, DemoReport) of a recording; validated unless told not to."""
    success = task.forward_success(recording.station.plant, recording.plant_context)
    if validate:
        validation.check(task, recording, success, seed)
    demo = recording.demo
    f = demo.force_norm()
    return demo, DemoReport(success, float(f.max()), float(f[demo.contact_onset]),
                            float(demo.t[-1]), recording.wall_time_s, recording.station,
                            recording.root_context)
