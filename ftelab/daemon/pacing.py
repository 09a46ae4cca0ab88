"""Pacing: how many physics steps are due, and how well the loop keeps time.

The loop ticks at the physics rate of wall time (slower in slow motion); at each tick the steps
due are those that bring simulated time to ``anchor_sim + (now - anchor_wall) * scale``.  A tick
that wakes more than one tick late, or finds more steps due than it may catch up, is an
*overrun*: it is counted, the loop re-anchors (simulated time slips rather than racing to catch
up) and the figures are published in every frame.  Jitter is the lateness of each wake-up.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

MAX_CATCH_UP_TICKS = 4  # a late tick may run this many ticks' worth of steps before it counts as an overrun


@dataclass
class PacingStats:
    ticks: int = 0
    overruns: int = 0
    slipped_s: float = 0.0
    """Simulated time given up by re-anchoring after overruns."""
    missed_ticks: int = 0
    """Ticks the loop did not wake for at all (something held it for longer than a tick),
    running or frozen."""


class Pacer:
    """Run/freeze state, time scale, and the arithmetic of a paced loop."""

    def __init__(self, dt: float) -> None:
        self.dt = dt
        self.running = True
        self.scale = 1.0
        self.max_mode = False
        self.stats = PacingStats()
        self._lateness: deque[float] = deque(maxlen=4000)
        self._anchor_wall = 0.0
        self._anchor_steps = 0
        self._steps = 0
        self._excused = False

    # --- configuration -------------------------------------------------------------------
    @property
    def tick_s(self) -> float:
        """Wall time between ticks."""
        return self.dt / min(self.scale, 1.0)

    def set_scale(self, scale: float | None, now: float) -> None:
        """A time scale (1 = real time), or None for as fast as possible."""
        self.max_mode = scale is None
        if scale is not None:
            self.scale = scale
        self.anchor(now)

    def anchor(self, now: float) -> None:
        """Restart the wall-time reference (after a jump of the state or the clock).  The next
        tick is excused from overrun counting: the command that jumped the state (a trim takes
        tens of milliseconds) made it late, not the loop."""
        self._anchor_wall = now
        self._anchor_steps = self._steps
        self._excused = True

    # --- per tick -------------------------------------------------------------------------
    def steps_due(self, now: float, lateness: float) -> int:
        """Steps to run at this tick (records lateness and overruns)."""
        st = self.stats
        st.ticks += 1
        self._lateness.append(max(0.0, lateness))
        excused, self._excused = self._excused, False
        if excused:
            lateness = 0.0
        if lateness > self.tick_s:
            st.missed_ticks += math.floor(lateness / self.tick_s)
        if not self.running:  # frozen, a tick is still missed when the loop wakes late (a command held it)
            if lateness > self.tick_s:
                st.overruns += 1
            return 0
        target = self._anchor_steps + math.floor((now - self._anchor_wall) * self.scale / self.dt + 1e-9)
        due = target - self._steps
        limit = max(1, math.ceil(MAX_CATCH_UP_TICKS * self.tick_s * self.scale / self.dt))
        if excused:
            due = min(due, limit)
        if lateness > self.tick_s or due > limit:
            st.overruns += 1
            if due > limit:
                st.slipped_s += (due - limit) * self.dt
                due = limit
                self._anchor_wall = now
                self._anchor_steps = self._steps + due
        return max(0, due)

    def done(self, n: int) -> None:
        self._steps += n

    def jitter_ms(self) -> tuple[float, float]:
        """(p50, p99) of the wake-up lateness over the last few thousand ticks, ms."""
        if not self._lateness:
            return 0.0, 0.0
        xs = sorted(self._lateness)
        p50 = xs[len(xs) // 2]
        p99 = xs[min(len(xs) - 1, int(math.ceil(0.99 * len(xs))) - 1)]
        return 1e3 * p50, 1e3 * p99

    def summary(self) -> dict[str, float | int]:
        p50, p99 = self.jitter_ms()
        return {
            "ticks": self.stats.ticks,
            "overruns": self.stats.overruns,
            "slipped_s": self.stats.slipped_s,
            "missed_ticks": self.stats.missed_ticks,
            "jitter_p50_ms": p50,
            "jitter_p99_ms": p99,
        }
