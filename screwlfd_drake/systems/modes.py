"""Integer codes the controller systems exchange on their vector ports.

Drake vector ports carry floats; these enums name the values. `mode` and
`end_reason` are also what a trial log records. The values are written as
exact floats, so a reader compares them with `==`, not with a threshold.
"""

from enum import IntEnum


class Flag(IntEnum):
    """A 1-vector on/off port (enable, contact, done, abort, released)."""

    OFF = 0
    ON = 1


class ProgressMode(IntEnum):
    """ProgressAdmittance's `enable`: OFF and ON of a `Flag` are FROZEN and DRIVE."""

    FROZEN = 0          # theta held
    DRIVE = 1           # theta_dot = theta_dot_0 + v under the full load L
    UNLOAD = 2          # theta_dot = v under the axial load alone: backs off until it is gone


class SpiralStatus(IntEnum):
    """SpiralSearch's `status` output, read by the SkillSupervisor."""

    EXHAUSTED = -1      # the spiral passed max_radius_m
    SEARCHING = 0
    FOUND = 1


class SkillMode(IntEnum):
    START = 0
    FREE_SPACE = 1
    SPIRAL_SEARCH = 2
    PRIMITIVE = 3
    REGRASP_OPEN = 4
    REGRASP_ROTATE = 5
    REGRASP_CLOSE = 6
    RELEASED = 7
    REVERSE_DMP = 8
    DONE = 9
    SAFE_HOLD = 10
    TIMEOUT = 11
    UNLOAD = 12         # reverse: a stalled primitive backs off its axial load


TERMINAL_MODES = (SkillMode.DONE, SkillMode.SAFE_HOLD, SkillMode.TIMEOUT)


class EndReason(IntEnum):
    NONE = 0            # still running
    COMPLETED = 1       # forward: last primitive stalled; reverse: reverse DMP ended
    WRENCH_LIMIT = 2    # WrenchSafety aborted; the pose is held
    TIMEOUT = 3
    SEARCH_FAILED = 4   # the spiral reached its maximum radius
    NO_CONTACT = 5      # forward DMP ended without touching anything
    STALLED = 6         # reverse: last primitive stalled before release


class PoseSource(IntEnum):
    """Which pose drives X_WE_desired; the PoseSelector's input order."""

    HOLD = -1           # keep the last selected pose
    MEASURED = 0
    DMP = 1
    SPIRAL = 2
    PRIMITIVE = 3


class AdmittanceMode(IntEnum):
    RESET = -1          # drop the correction to zero
    FROZEN = 0          # keep the correction as it is
    ACTIVE = 1


class LimitReason(IntEnum):
    NONE = 0
    FORCE = 1           # |F| above force_limit_N
    TORQUE = 2          # torque perpendicular to the tool z axis above torque_limit_Nm
    TZ = 3              # |tz| above tz_limit_Nm


class EarlyStallFallback(IntEnum):
    """Where a first forward primitive that stalls early goes (controller/evidence.py)."""

    SPIRAL = 0          # one spiral search, then the primitive again
    NEXT = 1            # on to the next primitive, as any stall
    APPROACH = 2        # a translation along the tool's z axis (primitive index n), then on
