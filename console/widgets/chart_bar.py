"""The line under the strip charts: live or paused (and where the cursor is), then the legend of
the event marks in the window (M1 elevator doublet +2.0 deg at 5.0 s ...)."""

from __future__ import annotations

from rich.text import Text
from textual.widget import Widget

from console.store import Store
from console.widgets.chart_marks import PlacedMark
from console.widgets.chart_view import ChartView, window_label

LEGEND_LINES = 2
"""At most this many lines of legend (the newest marks first go)."""
MARK_STYLES = {"M": "cyan", "F": "red", "C": "bold", "A": "red", "J": "magenta"}


def state_text(view: ChartView, store: Store) -> str:
    """``LIVE, last 2 min ...`` or ``PAUSED at t 40.1 s, 2 min window, cursor -4.9 s`` (the charts'
    x labels say the cursor's sample time and values)."""
    if view.live:
        return f"LIVE, last {window_label(view.window_s)}   h pause  [ ] scroll  z/Z zoom  < > cursor"
    ref = view.paused_at if view.paused_at is not None else store.chart_now
    sim_ref = ref - store.offset_s_at(ref)
    back = ref - view.end
    where = f", ends {back:.0f} s before the pause" if back > 0.05 else ""
    cursor = ""
    if view.cursor is not None:
        cursor = f", cursor {view.cursor - ref:+.1f} s"
    return f"PAUSED at t {sim_ref:.1f} s, {window_label(view.window_s)} window{where}{cursor}   end live  [ ] scroll  < > cursor"


def legend_items(marks: list[PlacedMark]) -> list[str]:
    """``M1 elevator doublet +2.0 deg @ 5.0 s``, one per mark, oldest first."""
    return [f"{m.label} {m.text} @ {m.sim_t:.1f} s" for m in marks]


class ChartBar(Widget):
    DEFAULT_CSS = """
    ChartBar { height: auto; max-height: 3; padding: 0 1; }
    """

    def __init__(self, store: Store, view: ChartView, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.store = store
        self.view = view
        self._lines = 1

    def update_view(self) -> None:
        """Repaint; lay the screen out again only when the legend gains or loses a line."""
        lines = len(self.render().plain.splitlines())
        self.refresh(layout=lines != self._lines)
        self._lines = lines

    def render(self) -> Text:
        out = Text(no_wrap=True, overflow="ellipsis")
        width = max(10, self.size.width - 2)
        state = state_text(self.view, self.store)
        out.append(state if len(state) <= width else state[: width - 1] + "…", "bold" if not self.view.live else "dim")
        t0, t1 = self.view.span(self.store.chart_now)
        marks = [m for m in self.store.markers if t0 <= m.chart_t <= t1]
        lines: list[list[PlacedMark]] = [[]]
        used = 0
        for m, item in reversed(list(zip(marks, legend_items(marks)))):  # the newest first
            if used + len(item) + 2 > width and lines[-1]:
                if len(lines) == LEGEND_LINES:
                    break
                lines.append([])
                used = 0
            lines[-1].insert(0, m)
            used += len(item) + 2
        for line in reversed(lines):
            if not line:
                continue
            out.append("\n")
            for k, (m, item) in enumerate(zip(line, legend_items(line))):
                out.append(("  " if k else "") + item[:width], MARK_STYLES.get(m.label[0], ""))
        return out
