"""What stretch of the history the strip charts show: live (the last window, moving on), or
paused (a frozen picture the FTE scrolls, zooms and reads with a cursor while the flight goes on).

Pure state on the store's chart time (:attr:`console.store.Store.chart_now`); one view is shared
by all the charts of the Observer screen so that they stay aligned in time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from console.store import HISTORY_S

ZOOMS_S: tuple[float, ...] = (10.0, 20.0, 30.0, 60.0, 120.0, 300.0, 600.0)
"""The windows zoom steps through (10 s to the whole 10-minute history)."""
SCROLL_FRACTION = 0.25
"""One scroll step: a quarter of the window (what is on screen stays in view, moved over)."""
CURSOR_STEPS = 50
"""The cursor moves a fiftieth of the window per press (about a character at 160 columns)."""


def window_label(window_s: float) -> str:
    return f"{window_s:.0f} s" if window_s < 60 else f"{window_s / 60:g} min"


@dataclass
class ChartView:
    window_s: float = 120.0
    paused_at: float | None = None
    """Chart time at which the picture was frozen (None: live)."""
    end: float = 0.0
    """While paused: the chart time at the right edge."""
    cursor: float | None = None
    """While paused: the cursor's chart time."""

    @property
    def live(self) -> bool:
        return self.paused_at is None

    def ref(self, now: float) -> float:
        """The time the x axis counts from (0 s): now when live, the moment of the pause when
        paused (so that the frozen picture's labels do not move on)."""
        return now if self.paused_at is None else self.paused_at

    def span(self, now: float) -> tuple[float, float]:
        """(t0, t1) chart time shown."""
        end = now if self.paused_at is None else self.end
        return end - self.window_s, end

    # --- the keys ---------------------------------------------------------------------------
    def pause(self, now: float) -> None:
        """Freeze the picture at ``now``; the cursor starts at its right edge (the newest values)."""
        if self.paused_at is None and math.isfinite(now):
            self.paused_at = self.end = self.cursor = now

    def go_live(self) -> None:
        self.paused_at = self.cursor = None

    def toggle_pause(self, now: float) -> None:
        if self.live:
            self.pause(now)
        else:
            self.go_live()

    def scroll(self, direction: int, now: float, *, oldest: float = -math.inf) -> None:
        """Back (-1) or forward (+1) a quarter window, pausing first; never past the newest data
        nor before the oldest (``oldest``: chart time of the oldest sample).  The cursor moves
        with the picture."""
        self.pause(now)
        if self.paused_at is None:
            return
        end = self._clamp_end(self.end + direction * SCROLL_FRACTION * self.window_s, now, oldest)
        if self.cursor is not None:
            self.cursor += end - self.end
        self.end = end

    def zoom(self, direction: int, now: float, *, oldest: float = -math.inf) -> None:
        """A shorter (-1) or longer (+1) window from :data:`ZOOMS_S`.  Paused, the cursor keeps its
        place on the screen (its fraction of the window): the FTE zooms on what the cursor is on."""
        shorter = [w for w in ZOOMS_S if w < self.window_s - 1e-9]
        longer = [w for w in ZOOMS_S if w > self.window_s + 1e-9]
        new = (shorter[-1] if shorter else ZOOMS_S[0]) if direction < 0 else (longer[0] if longer else ZOOMS_S[-1])
        if self.paused_at is not None and self.cursor is not None:
            self.end = self._clamp_end(self.cursor + (self.end - self.cursor) * new / self.window_s, now, oldest, window=new)
            self.cursor = min(max(self.cursor, self.end - new, oldest), self.end)
        self.window_s = new

    def set_window(self, window_s: float) -> None:
        self.window_s = window_s
        if self.cursor is not None:
            self.cursor = min(max(self.cursor, self.end - window_s), self.end)

    def move_cursor(self, direction: int, now: float, *, oldest: float = -math.inf) -> None:
        """The cursor back (-1) or forward (+1) a fiftieth of the window, pausing first; at an
        edge the picture scrolls along with it; it stops at the oldest and the newest sample."""
        self.pause(now)
        if self.cursor is None:
            return
        self.cursor += direction * self.window_s / CURSOR_STEPS
        if self.cursor > self.end:
            self.end = self._clamp_end(self.cursor, now, oldest)
        elif self.cursor < self.end - self.window_s:
            self.end = self._clamp_end(self.cursor + self.window_s, now, oldest)
        self.cursor = min(max(self.cursor, self.end - self.window_s, oldest), self.end, now)

    def _clamp_end(self, end: float, now: float, oldest: float, *, window: float | None = None) -> float:
        """The right edge within the history: not past ``now``, nor so far back that the window
        starts before the oldest sample (or before the 10 minutes kept)."""
        first = max(oldest, now - HISTORY_S)
        return min(now, max(end, first + (window or self.window_s)))
