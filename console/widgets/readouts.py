"""Numeric read-outs in FTE units: label, value, unit and a trend arrow, one per line (plain text:
cheap at 10 Hz)."""

from __future__ import annotations

import math

import numpy as np
from rich.text import Text
from textual.widget import Widget

from console.store import Store
from console.units import Q, Quantity

OBSERVER_READOUTS = (
    "alt_msl_m", "cas_mps", "tas_mps", "gs_mps", "mach", "vs_mps", "theta_rad", "gamma_rad", "phi_rad",
    "psi_rad", "track_rad", "alpha_rad", "beta_rad", "nz_g", "elevator_rad", "aileron_rad", "rudder_rad",
    "throttle_cmd", "fuel_kg", "cg_x_mac",
)  # fmt: skip
VALUE_W, UNIT_W = 8, 5
"""Value column (right-aligned) and unit column (``% MAC``); each after the label, then the arrow."""
ARROW_W = 2
TREND_S = 2.0
"""The trend is the least-squares slope of the last two seconds of history (20 samples at 10 Hz):
long enough to smooth turbulence, short enough to show a change within a breath."""
UP, DOWN, STEADY = "↑", "↓", "→"
TREND_EVERY_S = 0.5
"""The arrows are worked out again after this much history (the numbers repaint at 10 Hz; a
trend over two seconds does not change faster, and this keeps the read-outs cheap)."""


def trend_arrow(t: np.ndarray, si: np.ndarray, q: Quantity) -> str:
    """↑, ↓ or → from the slope of ``si`` (a signal's recent samples, SI) against ``t`` (s), in
    display units per second against the quantity's dead band; ``""`` with fewer than a second or
    five samples of finite history.  An angle is unwrapped first (heading through north is a
    steady turn, not a jump)."""
    ok = np.isfinite(si) & np.isfinite(t)
    if ok.sum() < 5 or t[ok][-1] - t[ok][0] < 1.0:
        return ""
    y = si[ok] * q.factor
    if q.wrap_lo is not None:
        y = np.unwrap(y, period=360.0)
    x = t[ok] - t[ok].mean()
    slope = float(np.dot(x, y - y.mean()) / np.dot(x, x))
    if not math.isfinite(slope) or abs(slope) <= q.dead_band:
        return STEADY
    return UP if slope > 0 else DOWN


class Readouts(Widget):
    DEFAULT_CSS = """
    Readouts { width: 30; height: 1fr; padding: 0 1; }
    """

    def __init__(self, store: Store, names: tuple[str, ...] = OBSERVER_READOUTS, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.store = store
        self.names = names
        self._arrows: dict[str, str] = {}
        self._arrows_at: tuple[float, int] = (float("nan"), 0)
        """(chart time, rows) the arrows were worked out for."""

    def arrows(self, names: tuple[str, ...]) -> dict[str, str]:
        """The trend arrow of each read-out (:func:`trend_arrow`), at most every TREND_EVERY_S."""
        now = self.store.chart_now
        at, rows = self._arrows_at
        if rows == len(names) and abs(now - at) < TREND_EVERY_S:
            return self._arrows
        recent = self.store.recent(list(names), TREND_S)
        self._arrows = {n: trend_arrow(recent.t, recent.cols[n], Q[n]) for n in names if n in recent.cols}
        self._arrows_at = (now, len(names))
        return self._arrows

    def render(self) -> Text:
        v = self.store.values
        width = max(1, self.size.width)
        label_w = max(3, width - VALUE_W - 1 - UNIT_W - ARROW_W)
        shown = self.names[: max(1, self.size.height)]
        arrows = self.arrows(shown)
        out = Text(no_wrap=True, overflow="crop")
        for i, name in enumerate(shown):
            q = Q[name]
            label = q.name if len(q.label) > label_w else q.label
            out.append(f"{label[:label_w]:<{label_w}}")
            out.append(f"{q.text(v.get(name)).strip():>{VALUE_W}}", "bold")
            out.append(f" {q.unit:<{UNIT_W}}"[: UNIT_W + 1], "dim")
            arrow = arrows.get(name, "")
            out.append(f" {arrow:<1}", "bold" if arrow in (UP, DOWN) else "dim")
            if i < len(shown) - 1:
                out.append("\n")
        return out
