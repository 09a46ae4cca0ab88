"""The Observer screen: numeric read-outs beside the strip charts of the chosen channel groups."""

from __future__ import annotations

from textual.app import ComposeResult
from textual.containers import Horizontal, VerticalScroll

from console.store import Store
from console.widgets.readouts import Readouts
from console.widgets.strip import GROUP_BY_KEY, GROUPS, StripChart

WINDOWS_S: tuple[float, ...] = (30.0, 120.0, 600.0)
"""The strip-chart time windows an FTE picks from (30 s, 2 min, 10 min)."""
DEFAULT_GROUPS = ("alt", "speed", "pitch", "roll", "heading", "beta", "surfaces")
"""Every channel the observer screen promises: altitude, CAS/TAS/GS, pitch/gamma, roll,
heading/track, sideslip, the three surfaces."""
MIN_CHART_ROWS = 9
"""Below this a plotext chart is unreadable; the charts scroll instead."""


class ObserverPanel(Horizontal):
    DEFAULT_CSS = """
    ObserverPanel { height: 1fr; }
    ObserverPanel #charts { width: 1fr; height: 1fr; layout: grid; grid-size: 2; grid-rows: auto; grid-gutter: 0 1; }
    ObserverPanel StripChart { height: 12; }
    """

    def __init__(self, store: Store, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.store = store
        self.window_s = WINDOWS_S[1]
        self.groups: list[str] = list(DEFAULT_GROUPS)
        self.readouts = Readouts(self.store)
        self.charts = VerticalScroll(id="charts")
        """Held here: the app's timers may tick before this panel's children are mounted."""

    def compose(self) -> ComposeResult:
        yield self.readouts
        with self.charts:
            for key in self.groups:
                yield StripChart(self.store, GROUP_BY_KEY[key], window_s=self.window_s)

    # --- choices --------------------------------------------------------------------------
    def cycle_window(self) -> float:
        i = WINDOWS_S.index(self.window_s) if self.window_s in WINDOWS_S else 0
        self.window_s = WINDOWS_S[(i + 1) % len(WINDOWS_S)]
        for chart in self.query(StripChart):
            chart.window_s = self.window_s
        self.redraw_charts()
        return self.window_s

    async def set_groups(self, keys: list[str]) -> None:
        self.groups = [g.key for g in GROUPS if g.key in keys]
        charts = self.charts
        await charts.remove_children()
        await charts.mount_all(StripChart(self.store, GROUP_BY_KEY[k], window_s=self.window_s) for k in self.groups)
        self._fit_charts()
        self.redraw_charts()

    # --- drawing --------------------------------------------------------------------------
    def on_resize(self) -> None:
        self._fit_charts()

    def _fit_charts(self) -> None:
        """Share the height among the charts, each at least MIN_CHART_ROWS (then they scroll)."""
        charts = self.charts
        n = len(self.groups)
        if not n or charts.size.height <= 0:
            return
        cols = 1 if self.screen.has_class("-narrow") else 2
        rows = -(-n // cols)
        h = max(MIN_CHART_ROWS, charts.size.height // rows)
        for chart in self.query(StripChart):
            chart.styles.height = h

    def update_numbers(self) -> None:
        self.readouts.refresh()

    def redraw_charts(self) -> None:
        visible = self.charts.region
        for chart in self.charts.query(StripChart):
            if chart.region.overlaps(visible):  # charts scrolled out of view cost nothing
                chart.redraw()
