"""The schedule dialog of the Failures screen: mode, its parameters in FTE units, a trigger and an
end, turned into the daemon's ``fail`` arguments (SI).  A bad value is refused in place with a
message and nothing is sent.

The failure catalogue (``catalogue["failures"]``, one entry per failable item with its modes and
their parameters in SI) and the crossing signals (``catalogue["failure_triggers"]``) come from
the daemon; this module only converts units and checks ranges.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Callable

from textual.app import ComposeResult
from textual.binding import Binding
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.widget import Widget
from textual.widgets import Input, Label, Select, Static

from console.dialogs import CANCEL, SubmitDialog
from console.forms import FieldInput, drop_down, form_row
from console.units import DEG, FT, KT, parse_number, parse_whole

PARAM_UNITS: dict[str, tuple[str, float]] = {"rad": ("deg", DEG), "rad/s": ("deg/s", DEG), "%": ("%", 1.0), "1": ("", 1.0)}
"""SI unit of a mode parameter -> (FTE unit, factor: display = SI * factor)."""
PARAM_TITLES = {"percent": "lost", "position": "lever (0..1)", "position_rad": "position", "direction": "direction", "rate_radps": "rate"}

SIGNALS: dict[str, tuple[str, str, float]] = {
    "alt_msl_m": ("altitude MSL", "ft", FT),
    "alt_agl_m": ("height AGL", "ft", FT),
    "cas_mps": ("CAS", "kt", KT),
    "tas_mps": ("TAS", "kt", KT),
    "alpha_rad": ("alpha", "deg", DEG),
    "t_s": ("sim time", "s", 1.0),
}
"""Crossing-trigger signal -> (what the FTE reads, unit, factor: display = SI * factor)."""
DEFAULT_SIGNALS = ("alt_msl_m", "alt_agl_m", "cas_mps", "tas_mps", "alpha_rad")

STARTS = (
    ("now", "now"),
    ("at", "at a sim time"),
    ("after", "after a delay"),
    ("crossing", "when a signal crosses"),
    ("random", "at random (MTBF)"),
)
ENDS = (("none", "no end (until cleared)"), ("until", "until a sim time"), ("for", "for a duration"))
MAX_TIME_S = 1e7
NOW_REFRESH_S = 0.2
"""How often the dialog's "t now" follows the frames."""
SEED_MAX = 2**31


@dataclass(frozen=True)
class FailureItem:
    """One failable item of the catalogue, cleaned."""

    id: str
    system: str
    label: str
    modes: dict[str, tuple[dict[str, Any], ...]]

    @property
    def first_mode(self) -> str:
        return next(iter(self.modes))

    def needs_values(self, mode: str) -> bool:
        return any(p.get("required") for p in self.modes.get(mode, ()))


def failure_items(catalogue: dict[str, Any]) -> list[FailureItem]:
    """The catalogue's failures as items (entries without an id or modes are left out)."""
    out = []
    for e in catalogue.get("failures") or []:
        if not isinstance(e, dict) or not isinstance(e.get("id"), str) or not isinstance(e.get("modes"), dict) or not e["modes"]:
            continue
        modes = {
            str(m): tuple(p for p in (ps if isinstance(ps, list) else []) if isinstance(p, dict) and isinstance(p.get("name"), str))
            for m, ps in e["modes"].items()
        }
        out.append(FailureItem(e["id"], str(e.get("system", "other")), str(e.get("label", e["id"])), modes))
    return out


def crossing_signals(catalogue: dict[str, Any]) -> list[str]:
    trig = catalogue.get("failure_triggers")
    names = trig.get("signals") if isinstance(trig, dict) else None
    names = [n for n in (names if isinstance(names, list) else DEFAULT_SIGNALS) if isinstance(n, str)]
    return [n for n in names if n != "t_s"] or list(DEFAULT_SIGNALS)  # a sim time is the "at" trigger


def param_display(p: dict[str, Any]) -> tuple[str, str, float]:
    """(title, FTE unit, factor) of a mode parameter."""
    unit, factor = PARAM_UNITS.get(str(p.get("unit", "")), (str(p.get("unit", "")), 1.0))
    return PARAM_TITLES.get(p["name"], p["name"]), unit, factor


def param_range(p: dict[str, Any]) -> tuple[float, float]:
    """The parameter's range in FTE units (infinite where the catalogue gives none)."""
    _, _, f = param_display(p)
    lo, hi = p.get("min"), p.get("max")
    lo = lo * f if isinstance(lo, (int, float)) else -math.inf
    hi = hi * f if isinstance(hi, (int, float)) else math.inf
    return (min(lo, hi), max(lo, hi))


def now_hint(now_s: float) -> str:
    return f"t now = {now_s:.1f} s.  enter or ctrl+s arms, escape cancels; tab moves."


def _time(text: str, what: str) -> float:
    v = parse_number(text, what)
    if not 0.0 <= v <= MAX_TIME_S:
        raise ValueError(f"{what} must be 0..{MAX_TIME_S:g} s, got {v:g}")
    return v


def schedule_arguments(
    item: FailureItem, mode: str, values: dict[str, str], *, start: str, end: str, fields: dict[str, str], now_s: float
) -> dict[str, Any]:
    """The ``fail`` arguments (SI) from the dialog's texts (FTE units); raises ValueError naming the
    bad field.  ``values``: parameter name -> text (blank: its default); ``fields``: ``at``,
    ``after``, ``signal``, ``value``, ``sense``, ``mtbf``, ``seed``, ``until``, ``for``."""
    if mode not in item.modes:
        raise ValueError(f"{item.id} has no mode {mode!r}")
    args: dict[str, Any] = {"id": item.id, "mode": mode}
    for p in item.modes[mode]:
        title, unit, factor = param_display(p)
        text = values.get(p["name"], "").strip()
        if not text:
            if p.get("required"):
                raise ValueError(f"{title}: needs a value" + (f" ({unit})" if unit else ""))
            continue
        v = parse_number(text, title)
        lo, hi = param_range(p)
        if p["name"] == "direction":
            if v not in (-1.0, 1.0):
                raise ValueError("direction must be +1 (to the positive travel limit) or -1")
        elif not lo - 1e-9 <= v <= hi + 1e-9:
            raise ValueError(f"{title} must be {lo:.4g}..{hi:.4g} {unit}".rstrip() + f", got {v:g}")
        args[p["name"]] = v / factor
    at_s = None
    if start == "at":
        at_s = args["at_s"] = _time(fields.get("at", ""), "start time")
    elif start == "after":
        args["after_s"] = _time(fields.get("after", ""), "delay")
    elif start == "crossing":
        signal = fields.get("signal", "")
        if signal not in SIGNALS:
            raise ValueError(f"choose the signal that triggers it (not {signal!r})")
        name, unit, factor = SIGNALS[signal]
        value = parse_number(fields.get("value", ""), f"{name} value ({unit})")
        args.update(signal=signal, value=value / factor, sense=fields.get("sense") or "rising")
        if args["sense"] not in ("rising", "falling"):
            raise ValueError("sense must be rising or falling")
    elif start == "random":
        mtbf = parse_number(fields.get("mtbf", ""), "MTBF")
        if not 1.0 <= mtbf <= 1e9:
            raise ValueError(f"MTBF must be 1..1e9 s, got {mtbf:g}")
        seed = parse_whole(fields.get("seed", "").strip() or "0", "seed")
        if not 0 <= seed <= SEED_MAX:
            raise ValueError(f"seed must be a whole number 0..{SEED_MAX}")
        args.update(mtbf_s=mtbf, seed=seed)
    elif start != "now":
        raise ValueError(f"unknown start {start!r}")
    if end == "until":
        until = _time(fields.get("until", ""), "end time")
        if until <= now_s:
            raise ValueError(f"end time {until:g} s is already past (t = {now_s:.1f} s)")
        if at_s is not None and until <= at_s:
            raise ValueError(f"end time {until:g} s must be after the start time {at_s:g} s")
        args["until_s"] = until
    elif end == "for":
        dur = _time(fields.get("for", ""), "duration")
        if dur <= 0.0:
            raise ValueError("duration must be more than 0 s")
        args["for_s"] = dur
    elif end != "none":
        raise ValueError(f"unknown end {end!r}")
    return args


class ScheduleDialog(SubmitDialog):
    """Mode, parameters, trigger and end for one item; returns the ``fail`` arguments (SI)."""

    BINDINGS = [*CANCEL, Binding("ctrl+s", "ok", "Arm", show=False)]
    DEFAULT_CSS = """
    ScheduleDialog > Vertical { width: 74; }
    ScheduleDialog VerticalScroll { height: auto; max-height: 14; }
    ScheduleDialog .frow { height: 1; }
    ScheduleDialog .frow Label { width: 26; }
    ScheduleDialog .frow Input { width: 1fr; }
    ScheduleDialog .frow Select { width: 1fr; }
    ScheduleDialog .frow Label.unit { width: 8; padding-left: 1; color: $text-muted; }
    ScheduleDialog #error { color: $error; height: auto; }
    ScheduleDialog .buttons Button { margin-right: 2; }
    """

    def __init__(
        self, item: FailureItem, signals: list[str], *, mode: str | None = None, sim_time: Callable[[], float | None] = lambda: None
    ) -> None:
        """``sim_time``: the sim time of the newest frame (None before the first), read while the
        dialog is open so "t now" and the end-time check follow the flight."""
        super().__init__()
        self.item = item
        self.signals = [s for s in signals if s in SIGNALS] or list(DEFAULT_SIGNALS)
        self.mode = mode if mode in item.modes else item.first_mode
        self.sim_time = sim_time
        self.now_s = sim_time() or 0.0

    # --- layout ---------------------------------------------------------------------------
    def compose(self) -> ComposeResult:
        it = self.item
        with Vertical():
            yield Label(f"Fail {it.label} ({it.id})", classes="title")
            with VerticalScroll():
                yield self._row(
                    "Mode",
                    drop_down([(m.replace("_", " "), m) for m in it.modes], self.mode, id="mode"),
                )
                for m, params in it.modes.items():
                    for p in params:
                        yield self._param_row(m, p)
                yield self._row("Start", drop_down([(t, k) for k, t in STARTS], "now", id="start"))
                yield self._row("  at sim time", FieldInput(f"{math.ceil(self.now_s + 10.0):.0f}", compact=True, id="at"), "s", kind="at")
                yield self._row("  after a delay of", FieldInput("10", compact=True, id="after"), "s", kind="after")
                sig = self.signals[0] if self.signals else "alt_msl_m"
                yield self._row(
                    "  signal",
                    drop_down([(f"{SIGNALS[s][0]} ({SIGNALS[s][1]})", s) for s in self.signals], sig, id="signal"),
                    kind="crossing",
                )
                yield self._row(
                    "  crosses the value", FieldInput("", compact=True, id="value"), SIGNALS[sig][1], kind="crossing", unit_id="value-unit"
                )
                yield self._row(
                    "  while it is",
                    drop_down([("rising", "rising"), ("falling", "falling")], "rising", id="sense"),
                    kind="crossing",
                )
                yield self._row("  MTBF", FieldInput("600", compact=True, id="mtbf"), "s", kind="random")
                yield self._row("  seed", FieldInput("0", compact=True, id="seed"), kind="random")
                yield self._row("End", drop_down([(t, k) for k, t in ENDS], "none", id="end"))
                yield self._row("  until sim time", FieldInput("", compact=True, id="until"), "s", kind="until")
                yield self._row("  for", FieldInput("30", compact=True, id="for"), "s", kind="for")
            yield Static("", id="error")
            yield Label(now_hint(self.now_s), classes="hint", id="now")
            yield self.buttons("Arm", variant="error")

    @staticmethod
    def _row(title: str, field: Widget, unit: str = "", *, kind: str = "", unit_id: str | None = None) -> Horizontal:
        return form_row(title, field, Label(unit, classes="unit", id=unit_id), kind=kind)

    def _param_row(self, mode: str, p: dict[str, Any]) -> Horizontal:
        title, unit, factor = param_display(p)
        lo, hi = param_range(p)
        if p["name"] == "direction":
            field: Widget = drop_down(
                [("+1: to the positive limit", "1"), ("-1: to the negative limit", "-1")], "1", id=f"p-{mode}-{p['name']}"
            )
        else:
            hint = f"{lo:.4g}..{hi:.4g}" + ("" if p.get("required") else ", blank: where it is")
            field = FieldInput("", placeholder=hint, compact=True, id=f"p-{mode}-{p['name']}")
        row = Horizontal(Label(f"  {title}"), field, Label(unit, classes="unit"), classes=f"frow param m-{mode}")
        return row

    def on_mount(self) -> None:
        self._show_rows()
        self.query_one("#mode", Select).focus()
        self.set_interval(NOW_REFRESH_S, self._show_now)

    def _show_now(self) -> None:
        """Only the hint's label changes: the fields are never touched while the FTE types."""
        now = self.sim_time()
        if now is not None and now != self.now_s:
            self.now_s = now
            self.query_one("#now", Label).update(now_hint(now))

    def on_select_changed(self, event: Select.Changed) -> None:
        event.stop()
        if event.select.id == "mode":
            self.mode = str(event.value)
        elif event.select.id == "signal" and event.value in SIGNALS:
            self.query_one("#value-unit", Label).update(SIGNALS[str(event.value)][1])
        self._show_rows()

    def _show_rows(self) -> None:
        start = str(self.query_one("#start", Select).value)
        end = str(self.query_one("#end", Select).value)
        for row in self.query(".param").results(Horizontal):
            row.display = row.has_class(f"m-{self.mode}")
        for kind in ("at", "after", "crossing", "random"):
            for row in self.query(f".k-{kind}").results(Horizontal):
                row.display = start == kind
        for kind in ("until", "for"):
            for row in self.query(f".k-{kind}").results(Horizontal):
                row.display = end == kind

    # --- answer ---------------------------------------------------------------------------
    def arguments(self) -> dict[str, Any]:
        def text(ident: str) -> str:
            return self.query_one(f"#{ident}", Input).value

        values = {}
        for p in self.item.modes[self.mode]:
            w = self.query_one(f"#p-{self.mode}-{p['name']}")
            values[p["name"]] = str(w.value) if isinstance(w, Select) else text(f"p-{self.mode}-{p['name']}")
        fields = {k: text(k) for k in ("at", "after", "value", "mtbf", "seed", "until", "for")}
        fields["signal"] = str(self.query_one("#signal", Select).value)
        fields["sense"] = str(self.query_one("#sense", Select).value)
        return schedule_arguments(
            self.item,
            self.mode,
            values,
            start=str(self.query_one("#start", Select).value),
            end=str(self.query_one("#end", Select).value),
            fields=fields,
            now_s=self.now_s,
        )
