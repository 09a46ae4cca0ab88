"""The Events screen: everything that happened, each with its sim time and wall-clock time.

The texts are the daemon's (already in FTE units); the console adds only the times and the kind.
A long message wraps under itself, not under the times, so the times stay a column.  The list
follows the newest entry, at any size and after the log is rewritten in time order, unless the
FTE scrolled up to read: it stays where it was until the FTE scrolls back to the end.
"""

from __future__ import annotations

import contextlib
import math
import time
from collections import deque
from typing import Any

from rich.table import Table
from rich.text import Text
from textual.events import Resize
from textual.widgets import RichLog

KIND_STYLES = {
    "alarm": "bold red",
    "limit": "red",
    "command": "cyan",
    "link": "yellow",
    "sim": "magenta",
    "recording": "green",
    "lifecycle": "dim",
    "client": "dim",
    "input": "blue",
    "error": "bold red",
    "failure": "bold red",
    "weather": "blue",
    "gust": "blue",
    "storm": "blue",
    "note": "bold green",
}
T_WIDTH = 12
"""Room for ``t = 9999.9 s`` (later times widen the column)."""
KIND_WIDTH = 9
MAX_EVENTS = 5000
MAX_LINES = 20000
"""Rendered lines kept (a long event wraps over several)."""
SCROLLBAR = 2
MIN_WIDTH = 40


def event_cells(event: dict[str, Any]) -> tuple[str, str, str, str]:
    """(sim time, wall-clock time, kind, message): ``t = 44.9 s``, ``14:03:07``, ``command``, the
    daemon's text.  A time the event does not carry is blank, not a placeholder."""
    t, wall = event.get("t_s"), event.get("wall_s")
    sim = f"t = {t:.1f} s" if isinstance(t, (int, float)) and not isinstance(t, bool) and math.isfinite(t) else ""
    clock = ""
    if isinstance(wall, (int, float)) and not isinstance(wall, bool):
        with contextlib.suppress(ValueError, OverflowError, OSError):  # NaN, or out of the platform's range
            clock = time.strftime("%H:%M:%S", time.localtime(wall))
    return sim, clock, str(event.get("kind", "?")), str(event.get("message", ""))


def event_line(event: dict[str, Any]) -> Table:
    """One event as a row: ``  t = 44.9 s 14:03:07 command   freeze (by console)``, the kind
    coloured, the message wrapping in its own column."""
    sim, clock, kind, message = event_cells(event)
    row = Table.grid(padding=(0, 1))
    row.add_column(justify="right", no_wrap=True, min_width=T_WIDTH, style="bold")
    row.add_column(no_wrap=True, min_width=8, style="dim")
    row.add_column(no_wrap=True, min_width=KIND_WIDTH, style=KIND_STYLES.get(kind, ""))
    row.add_column(overflow="fold")
    row.add_row(sim, clock, kind, Text(message))
    return row


class EventLog(RichLog):
    DEFAULT_CSS = """
    EventLog { height: 1fr; }
    """

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(max_lines=MAX_LINES, wrap=True, markup=False, highlight=False, auto_scroll=False, id=id)
        self.follow = True
        """Whether the list keeps the newest entry in view (False once the FTE scrolled up)."""
        self.events: deque[dict[str, Any]] = deque(maxlen=MAX_EVENTS)
        """What is shown, to render it again at another width."""
        self._width = 0
        """The width the lines are rendered at (a log hidden behind another tab has none of its own)."""

    def focus_main(self) -> None:
        """The Events screen gives the log the focus: the arrows and page keys scroll it at once."""
        self.focus()

    def _render_width(self) -> int:
        """The shown width less the scrollbar's (kept free so a scrollbar never re-wraps a line)."""
        width = self.size.width or self._width + SCROLLBAR
        return max(MIN_WIDTH, width - SCROLLBAR)

    def watch_scroll_y(self, old_value: float, new_value: float) -> None:
        super().watch_scroll_y(old_value, new_value)
        if self.size.height > 0:  # shown: a hidden log's scroll range is meaningless
            self.follow = new_value >= self.max_scroll_y - 0.5

    def on_resize(self, event: Resize) -> None:
        """Shown (again) or resized: the lines at the new width, the newest entry back in view."""
        if event.size.width and self._render_width() != self._width:
            self._render_all()
        elif self.follow:
            self.scroll_end(animate=False, immediate=False, x_axis=False)

    def add(self, event: dict[str, Any]) -> None:
        self.events.append(event)
        self._width = self._width or self._render_width()
        self.write(event_line(event), width=self._width, scroll_end=False)
        if self.follow:
            self.scroll_end(animate=False, immediate=False, x_axis=False)

    def rewrite(self, events: list[dict[str, Any]]) -> None:
        """Show ``events`` from the start (after merging a backlog, or an event older than those
        shown): at the end if the list was following, else where the FTE was reading."""
        self.events.clear()
        self.events.extend(events)
        self._render_all()

    def _render_all(self) -> None:
        """Render every event again; a list that was not following keeps its distance from the
        end, so what the FTE reads stays in view when an older event is put in before it."""
        follow, from_end = self.follow, self.max_scroll_y - self.scroll_y
        self.clear()
        self._width = self._render_width()
        for e in self.events:
            self.write(event_line(e), width=self._width, scroll_end=False)
        self.follow = follow
        if follow:
            self.scroll_end(animate=False, immediate=False, x_axis=False)
        else:
            self.call_after_refresh(lambda: self.scroll_to(y=self.max_scroll_y - from_end, animate=False))
