"""The stamp of each tick of a stop, and the tick of a stamp (no rclpy: tested on its own).

Lockstep: simulated time, ``t0 + k`` ticks exactly. Realtime: the node clock's time when tick k's
sample was taken, so a stamp says when the reading was made, as a driver's does, and the gap to
any subscriber's receive time is the transport's alone. Answers carry their sample's stamp, so
the tick of a stamp is looked up exactly; a stamp the plant never sent (the ECU answering a tick
whose messages did not come, from its own count) maps to the nearest tick within half a period.
"""

from __future__ import annotations

import bisect
from collections.abc import Callable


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
