"""Dialogs of the Environment screen: a 1-cosine gust and a storm cell (microburst).  Each returns
the daemon command's arguments in SI (``gust``, ``storm``); a bad value is refused in place."""

from __future__ import annotations

from typing import Any

from textual.app import ComposeResult
from textual.containers import Horizontal
from textual.widgets import Button, Input, Label, Select, Static

from console.dialogs import DialogFrame, SubmitDialog
from console.forms import FieldInput, drop_down, field_text, form_row
from console.units import parse_number
from console.values import finite
from sim_core.units import M_PER_FT, M_PER_NMI, MPS_PER_FPS, MPS_PER_KT

SPEED_UNITS = {"kt": MPS_PER_KT, "ft/s": MPS_PER_FPS, "m/s": 1.0}
LENGTH_UNITS = {"ft": M_PER_FT, "m": 1.0}
MAX_GUST_MPS = 50.0
GUST_LENGTH_M = (1.0, 2000.0)
STORM_RADIUS_M = (100.0, 10_000.0)
STORM_OUTFLOW_MPS = (0.0, 60.0)
STORM_AHEAD_M = (0.0, 100_000.0)


def gust_arguments(amplitude: str, amp_unit: str, length: str, len_unit: str, axis: str, shape: str) -> dict[str, Any]:
    """The ``gust`` arguments (SI) from the dialog's texts; ValueError names the bad field."""
    amp = parse_number(amplitude, "amplitude") * SPEED_UNITS[amp_unit]
    if amp == 0.0 or abs(amp) > MAX_GUST_MPS:
        raise ValueError(f"amplitude must be non-zero and at most {MAX_GUST_MPS / SPEED_UNITS[amp_unit]:.0f} {amp_unit} either way")
    length_m = parse_number(length, "length") * LENGTH_UNITS[len_unit]
    if not GUST_LENGTH_M[0] <= length_m <= GUST_LENGTH_M[1]:
        lo, hi = (x / LENGTH_UNITS[len_unit] for x in GUST_LENGTH_M)
        raise ValueError(f"length must be {lo:.4g}..{hi:.4g} {len_unit}")
    if axis not in ("u", "v", "w") or shape not in ("full", "hold"):
        raise ValueError("choose an axis (u, v, w) and a shape (full, hold)")
    return {"amplitude_mps": amp, "length_m": length_m, "axis": axis, "shape": shape}


def storm_arguments(where: str, ahead_nm: str, north_nm: str, east_nm: str, radius_ft: str, outflow_kt: str) -> dict[str, Any]:
    """The ``storm`` arguments (SI) from the dialog's texts; ValueError names the bad field."""
    if where == "clear":
        return {"clear": True}
    radius = parse_number(radius_ft, "radius") * M_PER_FT
    if not STORM_RADIUS_M[0] <= radius <= STORM_RADIUS_M[1]:
        raise ValueError(f"radius must be {STORM_RADIUS_M[0] / M_PER_FT:.0f}..{STORM_RADIUS_M[1] / M_PER_FT:.0f} ft")
    outflow = parse_number(outflow_kt, "peak outflow") * MPS_PER_KT
    if not STORM_OUTFLOW_MPS[0] <= outflow <= STORM_OUTFLOW_MPS[1]:
        raise ValueError(f"peak outflow must be 0..{STORM_OUTFLOW_MPS[1] / MPS_PER_KT:.0f} kt")
    args: dict[str, Any] = {"radius_m": radius, "u_max_mps": outflow}
    if where == "ahead":
        ahead = parse_number(ahead_nm, "distance ahead") * M_PER_NMI
        if not STORM_AHEAD_M[0] <= ahead <= STORM_AHEAD_M[1]:
            raise ValueError(f"distance ahead must be 0..{STORM_AHEAD_M[1] / M_PER_NMI:.0f} nm")
        args["ahead_m"] = ahead
    elif where == "position":
        args["north_m"] = parse_number(north_nm, "north") * M_PER_NMI
        args["east_m"] = parse_number(east_nm, "east") * M_PER_NMI
    else:
        raise ValueError(f"unknown placement {where!r}")
    return args


class _FormDialog(SubmitDialog):
    DEFAULT_CSS = """
    _FormDialog > DialogFrame { width: 64; }
    """

    def _value(self, ident: str) -> str:
        return field_text(self, ident)


class GustDialog(_FormDialog):
    """A MIL-F-8785C 1-cosine gust: amplitude, build-up length, body axis, shape."""

    def compose(self) -> ComposeResult:
        with DialogFrame():
            yield Label("1-cosine gust", classes="title")
            yield form_row(
                "Amplitude",
                FieldInput("15", compact=True, id="amplitude"),
                drop_down([(u, u) for u in SPEED_UNITS], "kt", id="amp-unit", classes="unit"),
            )
            yield form_row(
                "Build-up length",
                FieldInput("350", compact=True, id="length"),
                drop_down([(u, u) for u in LENGTH_UNITS], "ft", id="len-unit", classes="unit"),
            )
            axes = [("w: along body z (+ down)", "w"), ("v: along body y (+ right)", "v"), ("u: along body x (+ forward)", "u")]
            yield form_row("Axis", drop_down(axes, "w", id="axis"))
            yield form_row(
                "Shape",
                drop_down([("full: up and back down", "full"), ("hold: up, then hold", "hold")], "full", id="shape"),
            )
            yield Static("", id="error")
            yield Label(
                "Positive amplitude blows along the axis (w +: a downdraft).\nenter or ctrl+s triggers it now, escape cancels.",
                classes="hint",
            )
            yield self.buttons("Trigger")

    def on_mount(self) -> None:
        self.query_one("#amplitude", Input).focus()

    def arguments(self) -> dict[str, Any]:
        v = self._value
        return gust_arguments(v("amplitude"), v("amp-unit"), v("length"), v("len-unit"), v("axis"), v("shape"))


class StormDialog(_FormDialog):
    """An Oseguera-Bowles microburst ahead of the aircraft or at a position, or remove it."""

    def __init__(self, north_m: float | None, east_m: float | None) -> None:
        super().__init__()
        self._north = finite(north_m) or 0.0
        self._east = finite(east_m) or 0.0

    def compose(self) -> ComposeResult:
        with DialogFrame():
            yield Label("Storm cell (microburst)", classes="title")
            places = [
                ("ahead on the ground track", "ahead"),
                ("at a position (north, east)", "position"),
                ("remove the storm cell", "clear"),
            ]
            yield form_row("Where", drop_down(places, "ahead", id="where"))
            yield form_row("  distance ahead", FieldInput("2", compact=True, id="ahead"), Label("nm", classes="unit"), kind="ahead")
            yield form_row(
                "  north",
                FieldInput(f"{self._north / M_PER_NMI:.2f}", compact=True, id="north"),
                Label("nm", classes="unit"),
                kind="position",
            )
            yield form_row(
                "  east", FieldInput(f"{self._east / M_PER_NMI:.2f}", compact=True, id="east"), Label("nm", classes="unit"), kind="position"
            )
            yield form_row("Downdraft radius", FieldInput("3300", compact=True, id="radius"), Label("ft", classes="unit"), kind="size")
            yield form_row("Peak outflow", FieldInput("40", compact=True, id="outflow"), Label("kt", classes="unit"), kind="size")
            yield Static("", id="error")
            yield Label(
                f"The aircraft is at north {self._north / M_PER_NMI:.2f} nm, east "
                f"{self._east / M_PER_NMI:.2f} nm.\nenter or ctrl+s places it, escape cancels.",
                classes="hint",
            )
            yield self.buttons("Place")

    def on_mount(self) -> None:
        self._show()
        self.query_one("#where", Select).focus()

    def on_select_changed(self, event: Select.Changed) -> None:
        event.stop()
        self._show()

    def _show(self) -> None:
        where = self._value("where")
        for kind in ("ahead", "position"):
            for row in self.query(f".k-{kind}").results(Horizontal):
                row.display = where == kind
        for row in self.query(".k-size").results(Horizontal):
            row.display = where != "clear"
        self.query_one("#ok", Button).label = "Remove" if where == "clear" else "Place"

    def arguments(self) -> dict[str, Any]:
        v = self._value
        return storm_arguments(v("where"), v("ahead"), v("north"), v("east"), v("radius"), v("outflow"))
