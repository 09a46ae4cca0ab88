"""The Events screen: everything that happened, with the simulation time."""

from __future__ import annotations

import time
from typing import Any

from rich.text import Text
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
}


def event_line(event: dict[str, Any]) -> Text:
    """``t=   12.34 s  14:03:07  command  freeze (by console)`` with the kind coloured."""
    t = event.get("t_s")
    wall = event.get("wall_s")
    kind = str(event.get("kind", "?"))
    line = Text(no_wrap=False)
    line.append(f"t={t:9.2f} s " if isinstance(t, (int, float)) else "t=    --    ", "bold")
    line.append(time.strftime("%H:%M:%S ", time.localtime(wall)) if isinstance(wall, (int, float)) else "--:--:-- ", "dim")
    line.append(f"{kind:<9} ", KIND_STYLES.get(kind, ""))
    line.append(str(event.get("message", "")))
    return line


class EventLog(RichLog):
    DEFAULT_CSS = """
    EventLog { height: 1fr; }
    """

    def __init__(self, *, id: str | None = None) -> None:
        super().__init__(max_lines=5000, wrap=True, markup=False, highlight=False, id=id)

    def add(self, event: dict[str, Any]) -> None:
        self.write(event_line(event))

    def rewrite(self, events: list[dict[str, Any]]) -> None:
        """Show ``events`` from the start (after merging a backlog)."""
        self.clear()
        for e in events:
            self.add(e)
