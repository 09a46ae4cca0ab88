"""The Environment screen's form without its behaviour: the widgets of the whole weather (surface
wind, turbulence, atmosphere, wind and cloud layers), built from the daemon's weather catalogue,
and the form's values read from them (:meth:`WeatherForm.read_form`) and put into them
(:meth:`WeatherForm.put_form`) as :class:`~console.panels.weather_form.FormValues`.

:class:`~console.panels.environment.EnvironmentPanel` adds the staging, the previews, applying and
the rows' keys."""

from __future__ import annotations

import dataclasses
from typing import Any

from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.widgets import Button, Input, Label, Select, Static

from console.forms import FieldInput, drop_down, field_text, form_row
from console.panels import weather_form as wf
from console.store import Store
from sim_core.units import P_SL, PA_PER_HPA

INPUTS = {
    "surface-from": "surface_from", "surface-speed": "surface_speed", "turb-w20": "w20", "turb-seed": "seed",
    "isa": "isa", "qnh": "qnh", "vis": "visibility",
}  # fmt: skip
"""The form's text fields: widget id -> field of :class:`~console.panels.weather_form.FormValues`."""
SELECTS = {
    "turb-intensity": "intensity", "turb-spec": "spec", "turb-poe": "poe", "vis-unit": "vis_unit",
    "precip": "precipitation", "precip-type": "precipitation_type", "thunder": "thunderstorm",
}  # fmt: skip
"""The form's drop-downs, likewise."""
SPEC_TITLES = {"8785c": "MIL-F-8785C", "1797": "MIL-HDBK-1797"}
"""The documents whose turbulence scale lengths the ``spec`` choices name."""


class _Body(VerticalScroll, can_focus=False):
    """The form's scroll area: tab goes straight to the first field (the keys scroll it as they move)."""


def _options(values: tuple[Any, ...], labels: dict[str, str] | None = None) -> list[tuple[str, str]]:
    return [((labels or {}).get(str(v), str(v)), str(v)) for v in values]


class WeatherForm(Vertical):
    """The form's widgets and values; ``state`` is the line above the form (the panel fills it)."""

    def __init__(self, store: Store, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.store = store
        self.state = Static("", id="env-state")

    # --- layout ---------------------------------------------------------------------------
    @property
    def ranges(self) -> wf.Ranges:
        return wf.Ranges(self.store.catalogue.get("weather"))

    @property
    def offered(self) -> bool:
        return bool(self.store.catalogue.get("weather"))

    def compose(self) -> ComposeResult:
        yield self.state
        if not self.offered:
            return
        r = self.ranges
        intensities = (*r.choices("turbulence.intensity", wf.INTENSITIES), wf.EXPLICIT)
        with _Body(id="env-body"):
            with Horizontal(id="env-cols"):
                with Vertical(classes="env-col"):
                    yield Label("Surface wind (at 20 ft AGL)", classes="section")
                    yield form_row("from (deg true)", FieldInput("", compact=True, id="surface-from", placeholder="none"))
                    yield form_row("speed (kt)", FieldInput("", compact=True, id="surface-speed", placeholder="none"))
                    yield Label("Turbulence", classes="section")
                    yield form_row("intensity", drop_down(_options(intensities), "none", id="turb-intensity"))
                    yield form_row("W20 (kt)", FieldInput("", compact=True, id="turb-w20"), kind="explicit")
                    poes = r.choices("turbulence.poe", wf.POES)
                    yield form_row(
                        "exceedance prob.",
                        drop_down([(f"{float(p):g}", f"{float(p):g}") for p in poes], "0.001", id="turb-poe"),
                        kind="explicit",
                    )
                    yield self._drop_down(
                        "spec (scale lengths)", "turb-spec", "turbulence.spec", defaults=wf.SPECS, value="8785c", labels=SPEC_TITLES
                    )
                    yield form_row("seed", FieldInput("0", compact=True, id="turb-seed", type="integer"))
                    yield Label("Atmosphere", classes="section")
                    yield form_row("ISA deviation (K = °C)", FieldInput("0", compact=True, id="isa"))
                    yield form_row("QNH (hPa)", FieldInput(f"{P_SL / PA_PER_HPA:g}", compact=True, id="qnh"))
                    yield form_row(
                        "visibility",
                        FieldInput("40", compact=True, id="vis"),
                        drop_down(_options(tuple(wf.VIS_UNITS)), "km", id="vis-unit", classes="small"),
                    )
                    yield self._drop_down("precipitation", "precip", "precipitation", defaults=wf.PRECIPITATIONS, value="none")
                    yield self._drop_down(
                        "precipitation type", "precip-type", "precipitation_type", defaults=wf.PRECIPITATION_TYPES, value="rain"
                    )
                    levels = [(f"{i} {name}", str(i)) for i, name in enumerate(wf.THUNDERSTORMS)]
                    yield form_row("thunderstorm", drop_down(levels, "0", id="thunder"))
                with Vertical(classes="env-col"):
                    yield Label(f"Wind layers (MSL, increasing; at most {r.max_items('layers[].alt', wf.MAX_LAYERS)})", classes="section")
                    yield Horizontal(
                        Label("#", classes="rownum"), Label("altitude ft"), Label("from deg"), Label("speed kt"), classes="head"
                    )
                    yield Vertical(id="layers")
                    yield Button("+ add a wind layer (ctrl+n)", compact=True, id="add-layer", classes="add")
                    yield Label(f"Cloud layers (MSL; at most {r.max_items('clouds[].base', wf.MAX_CLOUDS)})", classes="section")
                    yield Horizontal(Label("#", classes="rownum"), Label("base ft"), Label("tops ft"), Label("cover"), classes="head")
                    yield Vertical(id="clouds")
                    yield Button("+ add a cloud layer", compact=True, id="add-cloud", classes="add")
                    yield Label("Now in the daemon", classes="section")
                    yield Static("", id="env-current")
                    yield Label(
                        "ctrl+n adds a layer below the focused one, ctrl+y deletes it.\n"
                        "Blank rows are ignored.  esc leaves a field; then p preset, P save, g gust, b storm.",
                        classes="hint",
                    )

    def _drop_down(
        self, title: str, ident: str, name: str, *, defaults: tuple[Any, ...], value: str, labels: dict[str, str] | None = None
    ) -> Horizontal:
        """A row with a drop-down of the weather catalogue's choices for ``name`` (``defaults`` where it names none)."""
        return form_row(title, drop_down(_options(self.ranges.choices(name, defaults), labels), value, id=ident))

    def _layer_row(self, row: wf.Row) -> Horizontal:
        return Horizontal(
            Label("", classes="rownum"),
            *(FieldInput(v, compact=True, classes=c) for v, c in zip(row, ("alt", "from", "speed"))),
            classes="layer-row",
        )

    def _cloud_row(self, row: wf.Row) -> Horizontal:
        covers = self.ranges.choices("clouds[].cover", wf.COVERS)
        cover = row[2] if row[2] in covers else covers[0]
        return Horizontal(
            Label("", classes="rownum"),
            FieldInput(row[0], compact=True, classes="base"),
            FieldInput(row[1], compact=True, classes="tops"),
            drop_down(_options(covers), cover, classes="cover"),
            classes="cloud-row",
        )

    # --- the form <-> values ----------------------------------------------------------------
    def _val(self, ident: str) -> str:
        return field_text(self, ident)

    def read_form(self) -> wf.FormValues:
        layers = [
            (r.query_one(".alt", Input).value, r.query_one(".from", Input).value, r.query_one(".speed", Input).value)
            for r in self.query(".layer-row").results(Horizontal)
        ]
        clouds = [
            (r.query_one(".base", Input).value, r.query_one(".tops", Input).value, str(r.query_one(".cover", Select).value))
            for r in self.query(".cloud-row").results(Horizontal)
        ]
        texts = {field: self._val(ident) for ident, field in (*INPUTS.items(), *SELECTS.items())}
        return wf.FormValues(layers=layers, clouds=clouds, **texts)

    async def put_form(self, fv: wf.FormValues) -> None:
        """Show ``fv`` in the form: its texts and choices (a choice not offered keeps the shown one), and its rows."""
        texts = dataclasses.asdict(fv)
        for ident, field in INPUTS.items():
            self.query_one(f"#{ident}", Input).value = texts[field]
        for ident, field in SELECTS.items():
            self._set_select(ident, texts[field])
        layers, clouds = self.query_one("#layers", Vertical), self.query_one("#clouds", Vertical)
        await layers.remove_children()
        await clouds.remove_children()
        await layers.mount_all([self._layer_row(r) for r in fv.layers])
        await clouds.mount_all([self._cloud_row(r) for r in fv.clouds])
        self._renumber()
        self._show_explicit()

    def _set_select(self, ident: str, value: str) -> None:
        """Choose ``value`` if the drop-down offers it (a blank probability of exceedance keeps the shown one)."""
        sel = self.query_one(f"#{ident}", Select)
        if any(v == value for _, v in sel._options):  # noqa: SLF001 - Select offers no public lookup
            sel.value = value

    def _set_disabled(self, disabled: bool) -> None:
        for w in self.query("#env-body Input, #env-body Select, #env-body Button"):
            w.disabled = disabled

    def _renumber(self) -> None:
        for box in ("layers", "clouds"):
            rows = list(self.query(f"#{box} > Horizontal").results(Horizontal))
            for i, row in enumerate(rows, 1):
                row.query_one(".rownum", Label).update(f"{i:>2}")

    def _show_explicit(self) -> None:
        explicit = self._val("turb-intensity") == wf.EXPLICIT
        for row in self.query(".k-explicit").results(Horizontal):
            row.display = explicit
