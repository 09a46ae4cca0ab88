"""The Observer screen: numeric read-outs beside the strip charts of the chosen channels, with the
charts' state and the legend of their event marks under them.

The charts share one :class:`ChartView`: the Observer's own keys pause the picture, scroll it,
zoom and move a cursor (``console.keys``: the "strip charts" block), and ``end`` goes back to live.
"""

from __future__ import annotations

from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical, VerticalScroll

from console.store import Store
from console.units import quantity
from console.widgets.chart_bar import ChartBar
from console.widgets.chart_view import ChartView
from console.widgets.readouts import Readouts
from console.widgets.strip import GROUPS, SIGNAL_PREFIX, StripChart, group_for

WINDOWS_S: tuple[float, ...] = (30.0, 120.0, 600.0)
"""The strip-chart time windows ``w`` cycles through (30 s, 2 min, 10 min)."""
DEFAULT_GROUPS = ("alt", "speed", "pitch", "roll", "heading", "beta", "surfaces")
"""Every channel the observer screen promises: altitude, CAS/TAS/GS, pitch/gamma, roll,
heading/track, sideslip, the three surfaces."""
MIN_CHART_ROWS = 9
"""Below this a plotext chart is unreadable; the charts scroll instead."""


class ObserverPanel(Horizontal):
    DEFAULT_CSS = """
    ObserverPanel { height: 1fr; }
    ObserverPanel #chart-column { width: 1fr; height: 1fr; }
    ObserverPanel #charts { width: 1fr; height: 1fr; layout: grid; grid-size: 2; grid-rows: auto; grid-gutter: 0 1; }
    ObserverPanel StripChart { height: 12; }
    """

    def __init__(self, store: Store, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.store = store
        self.view = ChartView(window_s=WINDOWS_S[1])
        self.groups: list[str] = list(DEFAULT_GROUPS)
        self.readouts = Readouts(self.store)
        self.bar = ChartBar(self.store, self.view, id="chart-bar")
        self.charts = VerticalScroll(id="charts")
        """Held here: the app's timers may tick before this panel's children are mounted."""

    @property
    def window_s(self) -> float:
        return self.view.window_s

    def compose(self) -> ComposeResult:
        yield self.readouts
        with Vertical(id="chart-column"):
            with self.charts:
                yield from self._make_charts()
            yield self.bar

    def _make_charts(self) -> list[StripChart]:
        groups = (group_for(k) for k in self.groups)
        return [StripChart(self.store, g, self.view) for g in groups if g is not None]

    def plotted_signals(self) -> list[str]:
        """The signals the charts plot now, in their order, each once (a recording or an export of them)."""
        groups = (group_for(k) for k in self.groups)
        return list(dict.fromkeys(s for g in groups if g is not None for s in g.signals))

    # --- choices --------------------------------------------------------------------------
    def cycle_window(self) -> float:
        """The next longer of WINDOWS_S (after the longest, the shortest again; from a zoomed window,
        the next longer one)."""
        longer = [w for w in WINDOWS_S if w > self.view.window_s + 1e-9]
        self.view.set_window(longer[0] if longer else WINDOWS_S[0])
        self.redraw_charts()
        return self.view.window_s

    def channel_choices(self) -> list[tuple[str, str]]:
        """(key, text) of every channel the charts can plot: the fixed groups, then each signal of
        the catalogue that has an FTE unit (``signal:p_radps``: "p  Roll rate (deg/s)")."""
        out = [(g.key, g.title) for g in GROUPS]
        for name in self.store.signals:
            q = quantity(name)
            if q is not None:
                out.append((SIGNAL_PREFIX + name, f"{name}: {q.label} ({q.unit or '-'})"))
        return out

    async def set_groups(self, keys: list[str]) -> None:
        """Plot these channels: the groups in their usual order, then the single signals in the
        catalogue's (engine 1 before engine 2, whatever order they were ticked in)."""
        fixed = [g.key for g in GROUPS if g.key in keys]
        order = {SIGNAL_PREFIX + n: i for i, n in enumerate(self.store.signals)}
        singles = sorted((k for k in keys if k not in fixed and group_for(k) is not None), key=lambda k: order.get(k, len(order)))
        self.groups = fixed + singles
        charts = self.charts
        await charts.remove_children()
        await charts.mount_all(self._make_charts())
        self._fit_charts()
        self.redraw_charts()

    # --- the strip-chart keys (console.keys) ------------------------------------------------
    def _after_key(self) -> None:
        self.redraw_charts()

    def action_chart_pause(self) -> None:
        self.view.toggle_pause(self.store.chart_now)
        self._after_key()

    def action_chart_live(self) -> None:
        self.view.go_live()
        self._after_key()

    def action_chart_back(self) -> None:
        self.view.scroll(-1, self.store.chart_now, oldest=self.store.chart_oldest)
        self._after_key()

    def action_chart_forward(self) -> None:
        self.view.scroll(+1, self.store.chart_now, oldest=self.store.chart_oldest)
        self._after_key()

    def action_chart_zoom_in(self) -> None:
        self.view.zoom(-1, self.store.chart_now, oldest=self.store.chart_oldest)
        self._after_key()

    def action_chart_zoom_out(self) -> None:
        self.view.zoom(+1, self.store.chart_now, oldest=self.store.chart_oldest)
        self._after_key()

    def action_cursor_back(self) -> None:
        self.view.move_cursor(-1, self.store.chart_now, oldest=self.store.chart_oldest)
        self._after_key()

    def action_cursor_forward(self) -> None:
        self.view.move_cursor(+1, self.store.chart_now, oldest=self.store.chart_oldest)
        self._after_key()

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
        self.bar.update_view()
