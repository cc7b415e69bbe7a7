"""StreamRelay: the loopback driver's wire, which a test can pause, delay or disorder."""

import math
from collections import deque
from dataclasses import dataclass

from pydrake.systems.framework import LeafSystem

MODES = ("pause", "delay", "rewind")


@dataclass
class StreamSwitch:
    """What happens to one channel's messages from `start_s` on, for `duration_s`.

    pause: messages sent in the window are lost (a pulled cable).
    delay: messages sent in the window arrive `delay_s` late, in order.
    rewind: at start_s the message sent `delay_s` earlier arrives once more.
    """

    channel: str
    start_s: float
    duration_s: float = math.inf
    mode: str = "pause"
    delay_s: float = 0.0

    def __post_init__(self):
        if self.mode not in MODES:
            raise ValueError(f"StreamSwitch mode must be one of {MODES}, got {self.mode!r}")

    def covers(self, t):
        return self.start_s <= t < self.start_s + self.duration_s


class StreamRelay(LeafSystem):
    """Forwards raw messages of `channels` from `source` to `target` LCM.

    @system
    name: StreamRelay
    @endsystem

    Every `period_s` it handles `source`'s messages (each stamped with the
    time it arrived), applies the switches and publishes what is due on
    `target` in arrival order. Its buffers are Python members, not context
    state: one simulator per relay, as for the in-process driver it serves.
    """

    def __init__(self, source, target, channels, switches=(), period_s=1e-3):
        super().__init__()
        self._source, self._target = source, target
        self._switches = list(switches)
        self._fired = set()
        self._now = 0.0
        self._queue = deque()                      # (due, channel, data), arrival order
        self._history = {c: deque(maxlen=2000) for c in channels}
        for channel in channels:
            source.Subscribe(channel, lambda data, c=channel: self._receive(c, data))
        self.DeclarePeriodicPublishEvent(period_s, 0.0, self._tick)

    def _receive(self, channel, data):
        t = self._now
        self._history[channel].append((t, data))
        active = [s for s in self._switches
                  if s.channel == channel and s.mode != "rewind" and s.covers(t)]
        if any(s.mode == "pause" for s in active):
            return
        due = t + max([s.delay_s for s in active], default=0.0)
        self._queue.append((due, channel, data))

    def _tick(self, context):
        t = self._now = context.get_time()
        self._source.HandleSubscriptions(0)
        while self._queue and self._queue[0][0] <= t + 1e-9:
            _, channel, data = self._queue.popleft()
            self._target.Publish(channel, data)
        for i, s in enumerate(self._switches):
            if s.mode == "rewind" and i not in self._fired and t >= s.start_s:
                self._fired.add(i)
                older = [d for (ta, d) in self._history[s.channel] if ta <= t - s.delay_s]
                if older:
                    self._target.Publish(s.channel, older[-1])
