"""The stamp of each tick of a stop, and the tick of a stamp (no rclpy: tested on its own).

Lockstep: simulated time, ``t0 + k`` ticks exactly. Realtime: the node clock's time when tick k's
sample was taken, so a stamp says when the reading was made, as a driver's does, and the gap to
any subscriber's receive time is the transport's alone. Answers carry their sample's stamp, so
the tick of a stamp is looked up exactly; a stamp the plant never sent (the ECU answering a tick
whose messages did not come, from its own count) maps to the nearest tick within half a period.

And the wall time a node's timeouts count (:class:`AwakeClock`): only while it was awake to
count, so that a host frozen for a second does not turn into a lost message.
"""

from __future__ import annotations

import bisect
import time
from collections.abc import Callable

#: Longest step :class:`AwakeClock` counts between two readings, s. Nodes read it at least every
#: 50 ms while they wait (the plant's spin slices, the ECU's 5 ms watch); a longer gap means the
#: process did not run: a loaded host, a throttled container, SIGSTOP.
AWAKE_STEP_S = 0.1


class AwakeClock:
    """Seconds of a monotonic clock counted only while this process ran: a gap between two
    readings longer than ``max_step_s`` counts as ``max_step_s``.

    A lockstep timeout waits for a peer, not for the host: when every process of the graph is
    frozen at once, the answer a node waits for comes after the freeze, and a timeout measured on
    the plain clock would already have passed when the node runs again (a miss, or a tick
    answered without its readings, and a result that depends on the machine's load). On this
    clock the freeze costs at most ``max_step_s`` of the timeout; a peer that is really gone is
    still found, the timeout running at the rate the node reads the clock."""

    def __init__(
        self, max_step_s: float = AWAKE_STEP_S, clock: Callable[[], float] = time.monotonic
    ) -> None:
        self.max_step_s, self._clock = max_step_s, clock
        self._last = clock()
        self._awake_s = 0.0

    def __call__(self) -> float:
        """Seconds counted so far."""
        now = self._clock()
        self._awake_s += min(max(now - self._last, 0.0), self.max_step_s)
        self._last = now
        return self._awake_s


class TickStamps:
    """Stamps of one stop's ticks, in ns."""

    def __init__(self, t0_ns: int, tick_ns: int, clock: Callable[[], int] | None = None) -> None:
        """``clock``: the node clock (ns) for realtime stamps; None for lockstep."""
        self.t0_ns, self.tick_ns, self._clock = t0_ns, tick_ns, clock
        self._stamps: list[int] = []  # realtime: the stamp of tick k at index k

    def stamp(self, tick: int) -> int:
        """The stamp of ``tick``: fixed the first time it is asked for (realtime: now)."""
        if self._clock is None:
            return self.t0_ns + tick * self.tick_ns
        while len(self._stamps) <= tick:
            now = self._clock()
            last = self._stamps[-1] if self._stamps else self.t0_ns - self.tick_ns
            self._stamps.append(max(now, last + 1))  # strictly increasing, whatever the clock
        return self._stamps[tick]

    def tick(self, stamp: int) -> int:
        """The tick whose stamp ``stamp`` is (or is nearest, within half a period; else the
        count of periods since t0, as in lockstep)."""
        if self._clock is None or not self._stamps:
            return (stamp - self.t0_ns) // self.tick_ns
        i = bisect.bisect_left(self._stamps, stamp)
        near = [j for j in (i - 1, i) if 0 <= j < len(self._stamps)]
        best = min(near, key=lambda j: abs(self._stamps[j] - stamp))
        if abs(self._stamps[best] - stamp) * 2 <= self.tick_ns:
            return best
        return best + round((stamp - self._stamps[best]) / self.tick_ns)
