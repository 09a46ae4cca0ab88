"""Strip charts (plotext through textual-plotext) of channel groups over the shown stretch of
the history (:class:`~console.widgets.chart_view.ChartView`), with round y ticks, angles on a
wrap-aware scale, the events marked (M1, F1 ...), min/max over the window in the title and, while
paused, a cursor with each channel's value in the x label."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from textual_plotext import PlotextPlot

from console.store import Store, Trace
from console.units import Quantity, quantity
from console.widgets.chart_marks import PlacedMark
from console.widgets.chart_scale import angle_scale, tick_labels, ticks, whole_turn_ticks
from console.widgets.chart_view import ChartView, window_label

__all__ = ["GROUPS", "GROUP_BY_KEY", "Group", "StripChart", "group_for", "window_label"]


@dataclass(frozen=True)
class Group:
    key: str
    title: str
    signals: tuple[str, ...]
    min_span: float
    """Smallest y range drawn (display units), so that a steady signal's last digits are not
    magnified into a wiggle."""


GROUPS: tuple[Group, ...] = (
    Group("alt", "Altitude (ft)", ("alt_msl_m",), 200.0),
    Group("speed", "Airspeed / ground speed (kt)", ("cas_mps", "tas_mps", "gs_mps"), 20.0),
    Group("pitch", "Pitch, flight path (deg)", ("theta_rad", "gamma_rad"), 4.0),
    Group("roll", "Roll (deg)", ("phi_rad",), 10.0),
    Group("heading", "Heading, track (deg)", ("psi_rad", "track_rad"), 10.0),
    Group("beta", "Sideslip, alpha (deg)", ("beta_rad", "alpha_rad"), 4.0),
    Group("surfaces", "Aileron, elevator, rudder (deg)", ("aileron_rad", "elevator_rad", "rudder_rad"), 4.0),
    Group("vs", "Vertical speed (fpm)", ("vs_mps",), 1000.0),
    Group("nz", "Load factor nz (g)", ("nz_g",), 1.0),
    Group("rates", "Body rates p, q, r (deg/s)", ("p_radps", "q_radps", "r_radps"), 10.0),
    Group("ias_tas", "Indicated (CAS) against true airspeed (kt)", ("cas_mps", "tas_mps"), 20.0),
)
GROUP_BY_KEY = {g.key: g for g in GROUPS}
SIGNAL_PREFIX = "signal:"
"""A channel key naming one signal of the catalogue (``signal:thrust_1_n``) rather than a group."""
COLORS = ("cyan", "orange", "green", "magenta")
MARK_COLORS = {"M": "cyan", "F": "red", "C": "white", "A": "red", "J": "magenta"}
CURSOR_COLOR = "yellow"
PLOT_FRAME_ROWS = 6
"""Rows of a chart that are not its plot: title, two borders, the x ticks' two rows, the x label."""
MIN_SPAN_DEAD_BANDS = 20.0
"""A single signal's smallest y range: twenty trend dead bands (200 ft-ish for altitude)."""


def group_for(key: str) -> Group | None:
    """The group of a channel key: a fixed group, or one signal of the catalogue in its FTE unit."""
    if key in GROUP_BY_KEY:
        return GROUP_BY_KEY[key]
    if key.startswith(SIGNAL_PREFIX):
        q = quantity(key[len(SIGNAL_PREFIX) :])
        if q is not None:
            span = max(q.dead_band * MIN_SPAN_DEAD_BANDS, 10.0 ** (1 - q.decimals))
            return Group(key, f"{q.label} ({q.unit})" if q.unit else q.label, (q.signal,), span)
    return None


def _runs(y: np.ndarray, breaks: np.ndarray) -> list[slice]:
    """The stretches of finite ``y`` that do not cross a break (``breaks[i]``: a new run starts at i)."""
    ok = np.isfinite(y)
    start = ok & (~np.concatenate(([False], ok[:-1])) | breaks)
    begins = np.flatnonzero(start)
    out = []
    for b in begins:
        stop = b + 1
        while stop < len(y) and ok[stop] and not breaks[stop]:
            stop += 1
        out.append(slice(b, stop))
    return out


def _fmt(q: Quantity, v: float) -> str:
    if not math.isfinite(v):
        return "----"
    v = round(v, q.decimals) + 0.0  # rounded first: -0.001 reads 0.00, not -0.00; a heading of -0.01 reads 0.0, not 360.0
    if q.wrap_lo is not None:
        v = (v - q.wrap_lo) % 360.0 + q.wrap_lo
    return f"{v:.{q.decimals}f}"


def _fit_title(title: str, parts: list[str], width: int) -> str:
    """The title and the min..max parts in ``width`` characters: whole if it fits, else the parts
    with the unit alone (``CAS 250..252  TAS 262..265 (kt)``: the channel names say what it is),
    else the title with as many parts as fit."""
    full = "  ".join([title, *parts])
    unit = title[title.rfind(" (") :] if title.endswith(")") and " (" in title else ""
    if len(full) <= width or not parts:
        return full[:width]
    if len(parts) > 1 and len("  ".join(parts) + unit) <= width:
        return "  ".join(parts) + unit
    while parts and len("  ".join([title, *parts])) > width:
        parts = parts[:-1]
    return "  ".join([title, *parts])[:width]


class StripChart(PlotextPlot):
    def __init__(self, store: Store, group: Group, view: ChartView) -> None:
        super().__init__()
        self.store = store
        self.group = group
        self.view = view
        self.quantities = [q for q in (quantity(n) for n in group.signals) if q is not None]
        self._drawn: tuple[object, ...] | None = None
        self.readout = ""
        """The cursor's read-out as drawn (``t 35.2 s: CAS 250.1 ...``), empty while live."""

    def on_resize(self) -> None:
        """Drawn again at the new size: the y ticks are chosen for the height (a chart drawn
        before the layout settled would keep the ticks of its first height until the next redraw)."""
        if self.store.chart_now > -math.inf:
            self.redraw()

    def redraw(self) -> None:
        now = self.store.chart_now
        t0, t1 = self.view.span(now)
        key = (
            t0,
            t1,
            self.view.cursor,
            self.view.window_s,
            self.size,
            len(self.store.markers),
            self.store.markers[-1] if self.store.markers else None,
        )
        if not self.view.live and key == self._drawn:
            return  # paused: the picture is frozen, and drawing it again costs a plotext render
        self._drawn = key
        full = self.store.between([q.signal for q in self.quantities], t0, t1)
        trace = full.decimated(max(20, self.size.width))  # a point per cell: plotext joins them with lines
        plt = self.plt
        plt.clear_data()
        ref = self.view.ref(now)
        if trace.t.size:
            self._draw(full, trace, ref)
        else:
            plt.title(self.group.title)
            plt.xlabel("s")
        plt.xlim(t0 - ref, t1 - ref)
        xt = ticks(t0 - ref, t1 - ref, target=max(2, self.size.width // 12))
        plt.xticks(xt, tick_labels(xt))
        self.refresh()

    def _display(self, trace: Trace) -> list[np.ndarray]:
        return [
            trace.cols[q.signal] * q.factor + q.offset if q.signal in trace.cols else np.full(len(trace.t), np.nan) for q in self.quantities
        ]

    def _draw(self, full: Trace, trace: Trace, ref: float) -> None:
        p = self.plt
        wrap_lo = self.quantities[0].wrap_lo if self.quantities and all(q.wrap_lo is not None for q in self.quantities) else None
        ys, full_ys = self._display(trace), self._display(full)
        continuous = True
        if wrap_lo is not None:
            scale = angle_scale(ys, wrap_lo=wrap_lo)
            ys, continuous = scale.series, scale.continuous
            full_ys = angle_scale(full_ys, wrap_lo=wrap_lo).series
        jumps = [m.chart_t for m in self.store.markers if m.label.startswith("J") and trace.t[0] < m.chart_t <= trace.t[-1]]
        breaks = np.zeros(len(trace.t), dtype=bool)
        for tj in jumps:  # the flights before and after a reset or recall are not joined
            breaks[np.searchsorted(trace.t, tj)] = True
        x = trace.t - ref
        lo, hi = math.inf, -math.inf
        for k, (q, y) in enumerate(zip(self.quantities, ys)):
            label = q.label if len(self.quantities) > 1 else None
            for run in _runs(y, breaks):
                p.plot(x[run].tolist(), y[run].tolist(), label=label, color=COLORS[k % len(COLORS)], marker="braille")
                label = None
            ok = y[np.isfinite(y)]
            if ok.size:
                lo, hi = min(lo, float(ok.min())), max(hi, float(ok.max()))
        if not continuous and wrap_lo is not None:
            lo, hi = wrap_lo, wrap_lo + 360.0
            yt = whole_turn_ticks(wrap_lo)
            p.yticks(yt, tick_labels(yt))
        elif math.isfinite(lo):
            mid, half = 0.5 * (lo + hi), 0.5 * max(hi - lo, self.group.min_span)
            lo, hi = mid - 1.05 * half, mid + 1.05 * half
            yt = ticks(lo, hi, target=max(3, self.size.height - PLOT_FRAME_ROWS))
            p.yticks(yt, tick_labels(yt, wrap_lo=wrap_lo))
        if math.isfinite(lo):
            p.ylim(lo, hi)
            self._marks(ref, hi)
        p.title(self._title(full_ys, whole_turn=not continuous))
        self.readout = self._cursor(full, full_ys, ref)
        p.xlabel(self.readout or "s")

    def _marks(self, ref: float, top: float) -> None:
        """The event marks in the window: a line each, and its label (M1, F2) at the top where it
        does not run into a newer one's (the legend under the charts lists them all)."""
        t0, t1 = self.view.span(self.store.chart_now)
        per_col = (t1 - t0) / max(1, self.size.width - 8)  # seconds per character of the plot, about
        taken = math.inf
        for m in reversed(marks_in(self.store, t0, t1)):
            color = MARK_COLORS[m.label[0]]
            self.plt.vline(m.chart_t - ref, color)
            if m.chart_t + (len(m.label) + 1) * per_col <= taken:
                self.plt.text(m.label, m.chart_t - ref, top, color=color, alignment="left")
                taken = m.chart_t

    def _title(self, full_ys: list[np.ndarray], *, whole_turn: bool = False) -> str:
        """The group's title and each channel's min..max over the window (FTE units; an angle's
        unwrapped, so a heading through north reads 350.0..10.0; one that went all the way round
        reads ``full turn``)."""
        parts = []
        for q, y in zip(self.quantities, full_ys):
            ok = y[np.isfinite(y)]
            if ok.size:
                rng = f"{_fmt(q, float(ok.min()))}..{_fmt(q, float(ok.max()))}"
                if whole_turn and float(np.ptp(np.unwrap(ok, period=360.0))) >= 360.0:  # drawn wrapped: unwrap to see the turn
                    rng = "full turn"
                parts.append(f"{q.name} {rng}" if len(self.quantities) > 1 else f"min..max {rng}")
        width = max(8, self.size.width - 6)  # plotext drops a title wider than its plot
        return _fit_title(self.group.title, parts, width)

    def _cursor(self, full: Trace, full_ys: list[np.ndarray], ref: float) -> str:
        """While paused: the cursor line and the value of each channel at it (the nearest sample)."""
        cursor = self.view.cursor
        if cursor is None or not full.t.size:
            return ""
        i = int(np.clip(np.searchsorted(full.t, cursor), 0, len(full.t) - 1))
        if i > 0 and abs(full.t[i - 1] - cursor) < abs(full.t[i] - cursor):
            i -= 1
        self.plt.vline(cursor - ref, CURSOR_COLOR)
        values = "  ".join(f"{q.name} {_fmt(q, float(y[i]))}" for q, y in zip(self.quantities, full_ys))
        return f"t {full.sim_t[i]:.1f} s ({cursor - ref:+.1f} s): {values}"


def marks_in(store: Store, t0: float, t1: float) -> list[PlacedMark]:
    """The marks with chart time in [t0, t1] (the legend lists them)."""
    return [m for m in store.markers if t0 <= m.chart_t <= t1]
