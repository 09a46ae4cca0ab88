"""The basic-T instrument panel, drawn with text and braille dots.

Top row: airspeed tape | attitude indicator | altimeter tape; bottom row: turn coordinator |
heading | vertical speed; on the right a strip with the engines, flap, trims and a few numbers.
Every drawing is a pure function ``values (SI signals) -> Canvas`` of a given size in cells;
the widget only picks the layout from its size and paints the result.  Missing or NaN values
draw nothing and read "----"; nothing here raises on bad data.

The instruments themselves live in :mod:`~console.widgets.attitude`, :mod:`~console.widgets.tapes`
(airspeed, altitude, vertical speed), :mod:`~console.widgets.turn`, :mod:`~console.widgets.heading`
and :mod:`~console.widgets.systems`; this module lays them out and paints the panel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

from rich.text import Text

from console.braille import Mosaic
from console.values import Signals, finite
from console.widgets.attitude import attitude_canvas
from console.widgets.canvas_widget import CanvasWidget
from console.widgets.heading import heading_canvas
from console.widgets.systems import systems_canvas
from console.widgets.tapes import alt_canvas, asi_canvas, vsi_canvas
from console.widgets.turn import turn_canvas

__all__ = ["Box", "CanvasWidget", "InstrumentPanel", "draw_panel", "panel_canvas", "panel_layout"]


@dataclass(frozen=True)
class Box:
    col: int
    row: int
    width: int
    height: int


def panel_layout(width: int, height: int) -> dict[str, Box]:
    """Where each instrument goes: a basic T on the left, the systems strip on the right."""
    large = width >= 120 and height >= 30
    side = min(34 if large else 22, max(0, width - 56))
    main = width - side - (1 if side else 0)
    top = max(1, math.ceil(height * 0.62))
    bottom = height - top
    asi_w, alt_w = (14, 14) if large else (9, 10)
    asi_w, alt_w = min(asi_w, main // 4), min(alt_w, main // 4)
    att_w = max(1, main - asi_w - alt_w - 2)
    vsi_w = min(14 if large else 10, main // 4)
    tc_w = max(1, int((main - vsi_w - 2) * 0.45))
    hdg_w = max(1, main - vsi_w - tc_w - 2)
    boxes = {
        "asi": Box(0, 0, asi_w, top), "attitude": Box(asi_w + 1, 0, att_w, top), "alt": Box(asi_w + att_w + 2, 0, alt_w, top),
        "turn": Box(0, top, tc_w, bottom), "heading": Box(tc_w + 1, top, hdg_w, bottom), "vsi": Box(tc_w + hdg_w + 2, top, vsi_w, bottom),
    }  # fmt: skip
    if side:
        boxes["systems"] = Box(main + 1, 0, side, height)
    return {k: b for k, b in boxes.items() if b.width > 0 and b.height > 0}


COCKPIT_SIGNALS = {
    "cas_mps": "ias_ind_mps",
    "alt_msl_m": "alt_ind_m",
    "vs_mps": "vs_ind_mps",
    "phi_rad": "phi_ind_rad",
    "theta_rad": "theta_ind_rad",
    "psi_rad": "psi_ind_rad",
}
"""The flight instruments show what a pilot sees: the indicated signals, which an instrument
failure (pitot, static, attitude, heading) changes while the true state stays on the other screens.
A stream without them (an old recording) falls back to the true values."""


def cockpit_values(values: Signals) -> Signals:
    """``values`` with the true air data and attitude replaced by their indicated counterparts."""
    if not any(ind in values for ind in COCKPIT_SIGNALS.values()):
        return values
    out = dict(values)
    for true, ind in COCKPIT_SIGNALS.items():
        v = finite(values.get(ind))
        if v is not None:  # a source without indications (NaN) keeps the true value
            out[true] = v
    return out


def panel_canvas(values: Signals, catalogue: Mapping[str, Any], width: int, height: int) -> Mosaic:
    """The whole panel of ``width`` x ``height`` cells."""
    c = Mosaic(width, height)
    for name, b in panel_layout(width, height).items():
        if name == "asi":
            sub = asi_canvas(values, catalogue, b.width, b.height)
        elif name == "attitude":
            sub = attitude_canvas(values, b.width, b.height)
        elif name == "alt":
            sub = alt_canvas(values, b.width, b.height)
        elif name == "turn":
            sub = turn_canvas(values, b.width, b.height)
        elif name == "heading":
            sub = heading_canvas(values, b.width, b.height)
        elif name == "vsi":
            sub = vsi_canvas(values, b.width, b.height)
        else:
            sub = systems_canvas(values, catalogue, b.width, b.height)
        c.place(sub, b.col, b.row)
    return c


def draw_panel(values: Signals, catalogue: Mapping[str, Any], width: int, height: int) -> Text:
    """The panel as rich Text of exactly ``height`` lines of ``width`` cells."""
    return panel_canvas(values, catalogue, width, height).render()


class InstrumentPanel(CanvasWidget):
    """The basic-T panel."""

    def draw(self, width: int, height: int) -> Mosaic:
        return panel_canvas(cockpit_values(self.store.values), self.store.catalogue, width, height)
