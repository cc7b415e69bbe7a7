import math

import pytest

from screwlfd_drake.controller.config import RegraspConfig, SupervisorConfig
from screwlfd_drake.systems.modes import (
    AdmittanceMode, EarlyStallFallback, EndReason, PoseSource, ProgressMode, SkillMode,
    SpiralStatus)
from screwlfd_drake.systems.skill_supervisor import SkillSupervisor
from tests.systems.helpers import advance_ticks, simulator_for, value

FLAGS = ("contact", "spiral_status", "progress_done", "released", "abort", "dmp_done", "rotation",
         "theta_measured")


class Harness:
    def __init__(self, direction="forward", n=2, align=False, regrasp=RegraspConfig(),
                 config=SupervisorConfig(), free_space=True, early_stall_theta=None,
                 fallback=EarlyStallFallback.SPIRAL, unload=(), probe_from=None, bounds=None):
        self.system = SkillSupervisor(direction, n, align, regrasp, config, free_space=free_space,
                                      early_stall_theta=early_stall_theta,
                                      early_stall_fallback=fallback, unload=unload,
                                      probe_from=probe_from, bounds=bounds)
        self.simulator, self.context = simulator_for(self.system)
        for name in FLAGS:
            self.set(name, 0.0)

    def set(self, name, v):
        self.system.GetInputPort(name).FixValue(self.context, [v])

    def out(self, name):
        return value(self.system, self.context, name)

    def tick(self, n=1):
        advance_ticks(self.simulator, n)

    def pulse(self, name, v=1.0):
        """Raise a flag for one tick (a latched flag is cleared by the new epoch)."""
        self.set(name, v)
        self.tick()
        self.set(name, 0.0)

    def mode(self):
        return SkillMode(int(self.out("mode")))


def test_forward_sequence_with_handover_of_the_pose_source():
    h = Harness("forward", n=2)
    h.tick()
    assert h.mode() == SkillMode.FREE_SPACE
    assert h.out("dmp_enable") == 1.0
    assert h.out("pose_source") == PoseSource.MEASURED  # handover: the DMP latches this pose
    h.tick()
    assert h.out("pose_source") == PoseSource.DMP
    h.tick(50)
    h.pulse("contact")
    assert h.mode() == SkillMode.PRIMITIVE
    assert (h.out("primitive_index"), h.out("primitive_epoch")) == (0, 1)
    assert h.out("dmp_enable") == 0.0 and h.out("progress_enable") == 1.0
    assert h.out("pose_source") == PoseSource.DMP
    h.tick()
    assert h.out("pose_source") == PoseSource.PRIMITIVE
    h.tick(10)
    h.pulse("progress_done")
    assert (h.out("primitive_index"), h.out("primitive_epoch")) == (1, 2)
    h.tick(10)
    h.pulse("progress_done")
    assert h.mode() == SkillMode.DONE
    assert h.out("end_reason") == EndReason.COMPLETED
    h.tick()
    assert h.out("pose_source") == PoseSource.HOLD
    assert h.out("probe_enable") == 0.0


def test_blocked_approach_runs_the_spiral_search_first():
    h = Harness("forward", n=1, align=True)
    h.tick(3)
    h.pulse("contact")
    assert h.mode() == SkillMode.SPIRAL_SEARCH
    assert h.out("spiral_enable") == 1.0
    h.tick(2)
    assert h.out("pose_source") == PoseSource.SPIRAL
    assert h.out("admittance_mode") == AdmittanceMode.ACTIVE  # the search keeps its press
    h.pulse("spiral_status", SpiralStatus.FOUND)
    assert h.mode() == SkillMode.PRIMITIVE
    # The primitive starts from the current pose: the press's correction restarts at zero.
    assert h.out("admittance_mode") == AdmittanceMode.RESET
    h.tick()
    assert h.out("admittance_mode") == AdmittanceMode.ACTIVE


def test_exhausted_spiral_ends_the_skill():
    h = Harness("forward", n=1, align=True)
    h.tick(3)
    h.pulse("contact")
    h.tick(2)
    h.pulse("spiral_status", SpiralStatus.EXHAUSTED)
    assert h.mode() == SkillMode.DONE
    assert h.out("end_reason") == EndReason.SEARCH_FAILED


def test_reverse_sequence_release_then_reverse_dmp():
    h = Harness("reverse", n=2)
    h.tick()
    assert h.mode() == SkillMode.PRIMITIVE
    assert h.out("probe_enable") == 1.0 and h.out("dmp_enable") == 0.0
    h.tick(5)
    h.pulse("released")
    assert (h.mode(), h.out("primitive_index")) == (SkillMode.PRIMITIVE, 1)
    h.tick(5)
    h.pulse("released")
    assert h.mode() == SkillMode.RELEASED
    h.tick(2)
    assert h.mode() == SkillMode.REVERSE_DMP
    assert h.out("dmp_enable") == 1.0
    h.tick(2)
    assert h.out("pose_source") == PoseSource.DMP
    h.pulse("dmp_done")
    assert h.mode() == SkillMode.DONE
    assert h.out("end_reason") == EndReason.COMPLETED


def test_reverse_stall_on_an_early_primitive_moves_on_and_on_the_last_fails():
    h = Harness("reverse", n=2, config=SupervisorConfig(unload_after_stall=False))
    h.tick(3)
    h.pulse("progress_done")
    assert h.out("primitive_index") == 1
    h.tick(3)
    h.pulse("progress_done")
    assert h.mode() == SkillMode.DONE
    assert h.out("end_reason") == EndReason.STALLED


def test_reverse_stall_on_an_early_primitive_unloads_it_first():
    h = Harness("reverse", n=2, unload=[0])
    h.tick(3)
    epoch = h.out("primitive_epoch")
    h.pulse("progress_done")
    # The same primitive in a new epoch, progress backing off, no probing.
    assert h.mode() == SkillMode.UNLOAD
    assert (h.out("primitive_index"), h.out("primitive_epoch")) == (0, epoch + 1)
    assert h.out("progress_enable") == ProgressMode.UNLOAD
    assert h.out("probe_enable") == 0.0
    assert h.out("admittance_mode") == AdmittanceMode.ACTIVE   # the same primitive: no reset
    h.tick(3)
    assert h.out("pose_source") == PoseSource.PRIMITIVE
    h.pulse("progress_done")                # unloaded: on to the next, from the measured pose
    assert h.mode() == SkillMode.PRIMITIVE
    assert h.out("primitive_index") == 1 and h.out("progress_enable") == ProgressMode.DRIVE
    assert h.out("admittance_mode") == AdmittanceMode.RESET
    h.tick(3)
    h.pulse("progress_done")                # the last one stalled: no unload, it failed
    assert h.mode() == SkillMode.DONE
    assert h.out("end_reason") == EndReason.STALLED


def test_a_stalled_primitive_not_listed_goes_on_at_once():
    h = Harness("reverse", n=3, unload=[1])   # the controller lists the rotations
    h.tick(3)
    h.pulse("progress_done")
    assert h.mode() == SkillMode.PRIMITIVE and h.out("primitive_index") == 1
    h.tick(3)
    h.pulse("progress_done")
    assert h.mode() == SkillMode.UNLOAD and h.out("primitive_index") == 1


def test_unload_goes_on_after_its_timeout():
    h = Harness("reverse", n=2, config=SupervisorConfig(unload_timeout_s=0.01), unload=[0])
    h.tick(3)
    h.pulse("progress_done")
    assert h.mode() == SkillMode.UNLOAD
    h.tick(12)
    assert h.mode() == SkillMode.PRIMITIVE and h.out("primitive_index") == 1


def test_a_forward_stall_never_unloads():
    h = Harness("forward", n=2, free_space=False, unload=[0])
    h.tick(3)
    h.pulse("progress_done")
    assert h.mode() == SkillMode.PRIMITIVE and h.out("primitive_index") == 1


@pytest.mark.parametrize("start_mode_ticks", [1, 60])
def test_abort_from_any_mode_holds_and_latches(start_mode_ticks):
    h = Harness("forward", n=1)
    h.tick(start_mode_ticks)
    h.pulse("abort")
    assert h.mode() == SkillMode.SAFE_HOLD
    assert h.out("admittance_mode") == AdmittanceMode.FROZEN
    assert h.out("end_reason") == EndReason.WRENCH_LIMIT
    h.pulse("contact")
    h.tick(100)
    assert h.mode() == SkillMode.SAFE_HOLD
    assert h.out("pose_source") == PoseSource.HOLD


def test_timeout():
    h = Harness("forward", n=1, config=SupervisorConfig(timeout_s=0.05))
    h.tick(49)
    assert h.mode() == SkillMode.FREE_SPACE
    h.tick(2)
    assert h.mode() == SkillMode.TIMEOUT
    assert h.out("end_reason") == EndReason.TIMEOUT


def test_dmp_ending_without_contact():
    h = Harness("forward", n=1, config=SupervisorConfig(no_contact_grace_s=0.2))
    h.tick(3)
    h.set("dmp_done", 1.0)
    h.tick(200)
    assert h.mode() == SkillMode.FREE_SPACE
    h.tick(2)
    assert h.mode() == SkillMode.DONE
    assert h.out("end_reason") == EndReason.NO_CONTACT


def test_regrasp_opens_rewinds_closes_and_restarts_the_primitive():
    rg = RegraspConfig(enabled=True, rotate_speed_rad_s=1.0, open_duration_s=0.1, close_duration_s=0.1)
    h = Harness("forward", n=1, regrasp=rg)
    h.tick(2)
    h.pulse("contact")
    h.tick(2)
    epoch = h.out("primitive_epoch")
    h.set("rotation", math.radians(91.0))
    h.tick()
    assert h.mode() == SkillMode.REGRASP_OPEN
    assert h.out("hand.command") == 0.0 and h.out("progress_enable") == 0.0
    h.set("rotation", 0.0)
    h.tick(101)
    assert h.mode() == SkillMode.REGRASP_ROTATE
    h.tick(500)
    assert h.out("rewind_angle") == pytest.approx(0.499, abs=1.5e-3)
    assert h.out("hand.command") == 0.0
    ticks = 500
    while h.mode() != SkillMode.REGRASP_CLOSE and ticks < 3000:
        h.tick()
        ticks += 1
    assert 1570 <= ticks <= 1572  # pi / 2 at 1 rad/s
    assert h.out("hand.command") == 1.0
    assert h.out("rewind_angle") == pytest.approx(math.pi / 2)
    ticks = 0
    while h.mode() != SkillMode.PRIMITIVE and ticks < 200:
        h.tick()
        ticks += 1
    assert 100 <= ticks <= 101  # close_duration_s = 0.1 s
    assert h.out("primitive_epoch") == epoch + 1 and h.out("primitive_index") == 0
    assert h.out("rewind_angle") == pytest.approx(math.pi / 2)  # handover tick
    h.tick()
    assert h.out("rewind_angle") == 0.0


def test_without_free_space_forward_starts_in_contact_and_reverse_ends_at_release():
    h = Harness("forward", n=1, free_space=False)
    h.tick()
    assert h.mode() == SkillMode.PRIMITIVE
    h = Harness("reverse", n=1, free_space=False)
    h.tick(3)
    h.pulse("released")
    assert h.mode() == SkillMode.RELEASED
    h.tick(2)
    assert h.mode() == SkillMode.DONE
    assert h.out("end_reason") == EndReason.COMPLETED


def test_early_stall_of_the_first_primitive_runs_one_spiral_search():
    h = Harness("forward", n=1, early_stall_theta=0.005)
    h.tick(3)
    h.pulse("contact")
    h.tick(2)
    h.set("theta_measured", 0.001)
    h.pulse("progress_done")
    assert h.mode() == SkillMode.SPIRAL_SEARCH
    h.tick(2)
    h.pulse("spiral_status", SpiralStatus.FOUND)
    assert (h.mode(), h.out("primitive_index")) == (SkillMode.PRIMITIVE, 0)
    h.tick(2)
    h.pulse("progress_done")  # stalls early again: searched once, so it ends
    assert h.mode() == SkillMode.DONE
    assert h.out("end_reason") == EndReason.COMPLETED


def _stall_first_early(h):
    """Contact, then the first primitive stalls at 1 mm of a 5 mm early threshold."""
    h.tick(3)
    h.pulse("contact")
    h.tick(2)
    assert (h.mode(), h.out("primitive_index")) == (SkillMode.PRIMITIVE, 0)
    h.set("theta_measured", 0.001)
    h.pulse("progress_done")
    h.set("theta_measured", 0.0)


def test_early_stall_with_the_next_fallback_goes_on_to_the_next_primitive():
    h = Harness("forward", n=2, early_stall_theta=0.005, fallback=EarlyStallFallback.NEXT)
    _stall_first_early(h)
    assert (h.mode(), h.out("primitive_index")) == (SkillMode.PRIMITIVE, 1)
    assert h.out("spiral_enable") == 0.0
    h.tick(2)
    h.pulse("progress_done")
    assert (h.mode(), h.out("end_reason")) == (SkillMode.DONE, EndReason.COMPLETED)


@pytest.mark.parametrize("n", [1, 3])
def test_early_stall_with_the_approach_fallback_runs_primitive_n_then_goes_on(n):
    h = Harness("forward", n=n, early_stall_theta=0.005, fallback=EarlyStallFallback.APPROACH)
    _stall_first_early(h)
    # The approach translation is the generator's extra primitive, index n;
    # it starts from the measured pose (a different primitive): admittance reset.
    assert (h.mode(), h.out("primitive_index")) == (SkillMode.PRIMITIVE, n)
    assert h.out("admittance_mode") == AdmittanceMode.RESET
    assert h.out("spiral_enable") == 0.0
    h.tick(2)
    h.set("theta_measured", 0.0)  # it stalls at once too: no second fallback
    h.pulse("progress_done")
    if n == 1:
        assert (h.mode(), h.out("end_reason")) == (SkillMode.DONE, EndReason.COMPLETED)
        return
    assert (h.mode(), h.out("primitive_index")) == (SkillMode.PRIMITIVE, 1)
    for k in range(2, n):
        h.tick(2)
        h.pulse("progress_done")
        assert h.out("primitive_index") == k
    h.tick(2)
    h.pulse("progress_done")
    assert (h.mode(), h.out("end_reason")) == (SkillMode.DONE, EndReason.COMPLETED)


def test_the_fallbacks_leave_a_stall_past_the_threshold_alone():
    for fallback in EarlyStallFallback:
        h = Harness("forward", n=2, early_stall_theta=0.005, fallback=fallback)
        h.tick(3)
        h.pulse("contact")
        h.tick(2)
        h.set("theta_measured", 0.02)
        h.pulse("progress_done")
        assert (h.mode(), h.out("primitive_index")) == (SkillMode.PRIMITIVE, 1)


def test_a_stall_past_the_early_threshold_ends_normally():
    h = Harness("forward", n=1, early_stall_theta=0.005)
    h.tick(3)
    h.pulse("contact")
    h.tick(2)
    h.set("theta_measured", 0.02)
    h.pulse("progress_done")
    assert h.mode() == SkillMode.DONE


def test_the_handover_to_the_next_primitive_resets_the_admittance_for_one_tick():
    # Each primitive starts from the current pose: the push that stalled the
    # last one must not load the next, so the correction restarts at zero.
    h = Harness("forward", n=2)
    h.tick(50)
    h.pulse("contact")
    assert h.out("admittance_mode") == AdmittanceMode.ACTIVE  # the first primitive keeps it
    h.tick(10)
    h.pulse("progress_done")
    assert h.out("primitive_index") == 1
    assert h.out("admittance_mode") == AdmittanceMode.RESET
    h.tick()
    assert h.out("admittance_mode") == AdmittanceMode.ACTIVE


def test_a_regrasp_restart_of_the_same_primitive_keeps_the_admittance():
    h = Harness("forward", n=1, regrasp=RegraspConfig(enabled=True))
    h.tick(50)
    h.pulse("contact")
    h.tick(5)
    h.set("rotation", 10.0)
    modes = []
    for _ in range(5000):
        h.tick()
        h.set("rotation", 0.0)
        modes.append(h.out("admittance_mode"))
        if h.mode() == SkillMode.PRIMITIVE:
            break
    assert h.mode() == SkillMode.PRIMITIVE
    assert AdmittanceMode.RESET not in modes


def test_a_reversed_primitive_is_probed_only_once_it_has_undone_its_demonstrated_motion():
    h = Harness("reverse", n=2, probe_from={0: 0.02, 1: 0.3})
    h.tick()
    assert h.mode() == SkillMode.PRIMITIVE and h.out("probe_enable") == 0.0
    h.set("theta_measured", -0.0199)      # |theta| counts
    h.tick(3)
    assert h.out("probe_enable") == 0.0
    h.set("theta_measured", -0.0201)
    h.tick()
    assert h.out("probe_enable") == 1.0 and h.mode() == SkillMode.PRIMITIVE
    h.pulse("released")
    # The next primitive starts unprobed, whatever theta the last one left.
    assert (h.mode(), h.out("primitive_index"), h.out("probe_enable")) == (SkillMode.PRIMITIVE, 1, 0.0)
    h.set("theta_measured", 0.0)
    h.tick(2)
    assert h.out("probe_enable") == 0.0
    h.set("theta_measured", 0.31)
    h.tick()
    assert h.out("probe_enable") == 1.0


def test_a_primitive_without_a_length_is_probed_from_its_start():
    h = Harness("reverse", n=2, probe_from={1: 0.3})
    h.tick()
    assert h.out("probe_enable") == 1.0
    h = Harness("forward", n=2, free_space=False, probe_from={0: 0.0})
    h.tick(3)
    assert h.out("probe_enable") == 0.0


def test_a_bounded_reversed_primitive_ends_as_released_at_its_bound():
    h = Harness("reverse", n=3, bounds={1: 0.5})
    h.tick(2)
    h.set("theta_measured", 9.0)          # the first primitive is not bounded
    h.tick(3)
    assert h.out("primitive_index") == 0
    h.pulse("released")
    h.set("theta_measured", 0.0)
    h.tick(2)
    assert h.out("primitive_index") == 1
    h.set("theta_measured", -0.49)
    h.tick(3)
    assert h.out("primitive_index") == 1
    h.set("theta_measured", -0.51)
    h.tick()
    assert (h.mode(), h.out("primitive_index")) == (SkillMode.PRIMITIVE, 2)
