"""Strip charts (plotext through textual-plotext) of channel groups over a time window, with the
events marked on the time axis."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from textual_plotext import PlotextPlot

from console.store import Store
from console.units import Q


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
)
GROUP_BY_KEY = {g.key: g for g in GROUPS}
COLORS = ("cyan", "orange", "green", "magenta")


def window_label(window_s: float) -> str:
    return f"{window_s:.0f} s" if window_s < 60 else f"{window_s / 60:.0f} min"


class StripChart(PlotextPlot):
    def __init__(self, store: Store, group: Group, *, window_s: float = 120.0) -> None:
        super().__init__()
        self.store = store
        self.group = group
        self.window_s = window_s

    def redraw(self) -> None:
        plt = self.plt
        plt.clear_data()
        t, cols = self.store.history(list(self.group.signals), self.window_s, max(20, self.size.width))
        plt.title(f"{self.group.title}, last {window_label(self.window_s)}")
        if t.size:
            t_rel = t - t[-1]
            lo, hi = math.inf, -math.inf
            for k, name in enumerate(self.group.signals):
                if name not in cols:
                    continue
                q = Q[name]
                y = cols[name] * q.factor
                ok = np.isfinite(y)
                if not ok.any():
                    continue
                if q.wrap360:  # no jump at north: unwrap, then show the newest value in 0..360
                    y[ok] = np.unwrap(y[ok], period=360.0)
                    y[ok] -= 360.0 * np.floor(y[ok][-1] / 360.0)
                lo, hi = min(lo, float(y[ok].min())), max(hi, float(y[ok].max()))
                plt.plot(
                    t_rel[ok].tolist(),
                    y[ok].tolist(),
                    label=q.label if len(self.group.signals) > 1 else None,
                    color=COLORS[k % len(COLORS)],
                    marker="braille",
                )
            if math.isfinite(lo):
                mid, half = 0.5 * (lo + hi), 0.5 * max(hi - lo, self.group.min_span)
                plt.ylim(mid - 1.05 * half, mid + 1.05 * half)
            for tm, _label in self.store.markers:  # events (commands, limits) on the time axis
                if t[-1] - self.window_s <= tm <= t[-1]:
                    plt.vline(tm - t[-1], "red")
            plt.xlim(-self.window_s, 0.0)
        plt.xlabel("s")
        self.refresh()
