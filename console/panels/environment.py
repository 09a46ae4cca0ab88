"""The Environment screen: the whole weather in one form, edited offline and applied at once.

The form starts from the daemon's weather (``weather_get``).  Edits are staged: the header of the
screen says "MODIFIED, not applied", and each edit asks the daemon for a preview (``weather`` with
``preview = true``) so that a problem shows before anything changes; ``ctrl+s`` sends the whole map
in one ``weather`` command, ``ctrl+r`` goes back to the daemon's weather.  Presets, a 1-cosine gust
and a storm cell are one key each (``console.keys``).  Everything the form knows about ranges and
choices comes from the daemon's weather catalogue.
"""

from __future__ import annotations

import math
from typing import Any, Awaitable, Callable

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.timer import Timer
from textual.widget import Widget
from textual.widgets import Button, Input, Label, Select, Static

from console.dialogs import ChoiceDialog, ConfirmDialog, NameDialog
from console.panels import weather_form as wf
from console.panels.weather_dialogs import GustDialog, StormDialog
from console.store import Store
from ftelab.client import ClientError, CommandError
from sim_core.units import P_SL, PA_PER_HPA

PREVIEW_DELAY_S = 0.3
Send = Callable[..., Awaitable[dict[str, Any]]]


class _Body(VerticalScroll, can_focus=False):
    """The form's scroll area: tab goes straight to the first field (the keys scroll it as they move)."""


def _select(options: list[tuple[str, str]], value: str, **kw: Any) -> Select[str]:
    """A compact drop-down without a blank entry, on ``value`` if it is offered (else the first)."""
    values = [v for _, v in options]
    return Select(options, value=value if value in values else values[0], allow_blank=False, compact=True, **kw)


def _options(values: tuple[Any, ...], labels: dict[str, str] | None = None) -> list[tuple[str, str]]:
    return [((labels or {}).get(str(v), str(v)), str(v)) for v in values]


class EnvironmentPanel(Vertical):
    DEFAULT_CSS = """
    EnvironmentPanel { height: 1fr; }
    EnvironmentPanel #env-state { height: auto; min-height: 2; padding: 0 1; background: $boost; }
    EnvironmentPanel #env-body { height: 1fr; }
    EnvironmentPanel #env-cols { height: auto; }
    EnvironmentPanel .env-col { width: 1fr; height: auto; padding: 0 1; }
    EnvironmentPanel .section { text-style: bold; margin-top: 1; }
    EnvironmentPanel .frow { height: 1; margin-bottom: 0; }
    EnvironmentPanel .frow > Label { width: 24; }
    EnvironmentPanel .frow Input { width: 12; }
    EnvironmentPanel .frow Select { width: 20; }
    EnvironmentPanel .frow .small { width: 9; margin-left: 1; }
    EnvironmentPanel .head { height: 1; color: $text-muted; }
    EnvironmentPanel .head Label { width: 12; }
    EnvironmentPanel Label.rownum { width: 4; color: $text-muted; }
    EnvironmentPanel #layers, EnvironmentPanel #clouds { height: auto; }
    EnvironmentPanel .hint { color: $text-muted; width: 1fr; height: auto; margin-top: 1; }
    EnvironmentPanel .layer-row, EnvironmentPanel .cloud-row { height: 1; }
    EnvironmentPanel .layer-row Input, EnvironmentPanel .cloud-row Input { width: 11; margin-right: 1; }
    EnvironmentPanel .cloud-row Select { width: 14; }
    EnvironmentPanel Button.add { margin-left: 4; min-width: 0; }
    """

    def __init__(self, store: Store, send: Send, **kw: object) -> None:
        super().__init__(**kw)  # type: ignore[arg-type]
        self.store = store
        self.send = send
        self.daemon_weather: dict[str, Any] | None = None
        """The daemon's weather as last read or applied (SI mapping)."""
        self.extras: dict[str, Any] = {}
        """What else ``weather_get`` said (storm, gust, presets)."""
        self._filled: wf.FormValues | None = None
        self.check: tuple[str, str] = ("", "")
        """(``ok`` | ``error`` | ``busy`` | ``refused``, text): the last check of the staged form."""
        self.changed_meanwhile = False
        self._preview_timer: Timer | None = None
        self._filling = False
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
                    yield self._row("from (deg true)", Input("", compact=True, id="surface-from", placeholder="none"))
                    yield self._row("speed (kt)", Input("", compact=True, id="surface-speed", placeholder="none"))
                    yield Label("Turbulence", classes="section")
                    yield self._row("intensity", _select(_options(intensities), "none", id="turb-intensity"))
                    yield self._row("W20 (kt)", Input("", compact=True, id="turb-w20"), kind="explicit")
                    poes = r.choices("turbulence.poe", wf.POES)
                    yield self._row(
                        "exceedance prob.",
                        _select([(f"{float(p):g}", f"{float(p):g}") for p in poes], "0.001", id="turb-poe"),
                        kind="explicit",
                    )
                    yield self._row(
                        "spec (scale lengths)",
                        _select(
                            _options(r.choices("turbulence.spec", wf.SPECS), {"8785c": "MIL-F-8785C", "1797": "MIL-HDBK-1797"}),
                            "8785c",
                            id="turb-spec",
                        ),
                    )
                    yield self._row("seed", Input("0", compact=True, id="turb-seed", type="integer"))
                    yield Label("Atmosphere", classes="section")
                    yield self._row("ISA deviation (K = °C)", Input("0", compact=True, id="isa"))
                    yield self._row("QNH (hPa)", Input(f"{P_SL / PA_PER_HPA:g}", compact=True, id="qnh"))
                    yield self._row(
                        "visibility",
                        Input("40", compact=True, id="vis"),
                        _select(_options(tuple(wf.VIS_UNITS)), "km", id="vis-unit", classes="small"),
                    )
                    yield self._row(
                        "precipitation",
                        _select(
                            _options(r.choices("precipitation", wf.PRECIPITATIONS)),
                            "none",
                            id="precip",
                        ),
                    )
                    yield self._row(
                        "precipitation type",
                        _select(
                            _options(r.choices("precipitation_type", wf.PRECIPITATION_TYPES)),
                            "rain",
                            id="precip-type",
                        ),
                    )
                    levels = [(f"{i} {name}", str(i)) for i, name in enumerate(wf.THUNDERSTORMS)]
                    yield self._row("thunderstorm", _select(levels, "0", id="thunder"))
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

    @staticmethod
    def _row(title: str, *fields: Widget, kind: str = "") -> Horizontal:
        return Horizontal(Label(title), *fields, classes=f"frow {'k-' + kind if kind else ''}")

    def _layer_row(self, row: wf.Row) -> Horizontal:
        return Horizontal(
            Label("", classes="rownum"),
            *(Input(v, compact=True, classes=c) for v, c in zip(row, ("alt", "from", "speed"))),
            classes="layer-row",
        )

    def _cloud_row(self, row: wf.Row) -> Horizontal:
        covers = self.ranges.choices("clouds[].cover", wf.COVERS)
        cover = row[2] if row[2] in covers else covers[0]
        return Horizontal(
            Label("", classes="rownum"),
            Input(row[0], compact=True, classes="base"),
            Input(row[1], compact=True, classes="tops"),
            _select(_options(covers), cover, classes="cover"),
            classes="cloud-row",
        )

    def on_mount(self) -> None:
        self._set_disabled(True)  # until the daemon's weather is in the form
        self._show_state()

    async def reload(self) -> None:
        """Rebuild for a new catalogue (another daemon or aircraft), then fill from the daemon."""
        await self.recompose()
        self._filled = None
        if self.daemon_weather is not None:
            await self.fill(self.daemon_weather)
        else:
            self._set_disabled(True)
        self._show_state()

    # --- the form <-> values ----------------------------------------------------------------
    def _val(self, ident: str) -> str:
        w = self.query_one(f"#{ident}")
        return str(w.value) if isinstance(w, (Input, Select)) else ""

    def read_form(self) -> wf.FormValues:
        v = self._val
        layers = [
            (r.query_one(".alt", Input).value, r.query_one(".from", Input).value, r.query_one(".speed", Input).value)
            for r in self.query(".layer-row").results(Horizontal)
        ]
        clouds = [
            (r.query_one(".base", Input).value, r.query_one(".tops", Input).value, str(r.query_one(".cover", Select).value))
            for r in self.query(".cloud-row").results(Horizontal)
        ]
        return wf.FormValues(
            surface_from=v("surface-from"),
            surface_speed=v("surface-speed"),
            layers=layers,
            intensity=v("turb-intensity"),
            spec=v("turb-spec"),
            seed=v("turb-seed"),
            w20=v("turb-w20"),
            poe=v("turb-poe"),
            isa=v("isa"),
            qnh=v("qnh"),
            visibility=v("vis"),
            vis_unit=v("vis-unit"),
            precipitation=v("precip"),
            precipitation_type=v("precip-type"),
            thunderstorm=v("thunder"),
            clouds=clouds,
        )

    async def fill(self, weather: dict[str, Any]) -> None:
        """Put the daemon's weather in the form; the staged edits are dropped."""
        self.daemon_weather = weather
        self.changed_meanwhile = False
        if not self.offered or not self.query("#isa"):
            self._show_state()
            return
        vis_unit = self._val("vis-unit") or "km"
        fv = wf.form_from_weather(weather, vis_unit)
        self._filling = True
        try:
            for ident, value in (
                ("surface-from", fv.surface_from), ("surface-speed", fv.surface_speed), ("turb-w20", fv.w20), ("turb-seed", fv.seed),
                ("isa", fv.isa), ("qnh", fv.qnh), ("vis", fv.visibility),
            ):  # fmt: skip
                self.query_one(f"#{ident}", Input).value = value
            for ident, value in (
                ("turb-intensity", fv.intensity), ("turb-spec", fv.spec), ("precip", fv.precipitation),
                ("precip-type", fv.precipitation_type), ("thunder", fv.thunderstorm),
            ):  # fmt: skip
                self._set_select(ident, value)
            if fv.poe:
                self._set_select("turb-poe", fv.poe)
            layers, clouds = self.query_one("#layers", Vertical), self.query_one("#clouds", Vertical)
            await layers.remove_children()
            await clouds.remove_children()
            await layers.mount_all([self._layer_row(r) for r in fv.layers])
            await clouds.mount_all([self._cloud_row(r) for r in fv.clouds])
        finally:
            self._filling = False
        self._renumber()
        self._show_explicit()
        self._set_disabled(self.store.role != "instructor")
        self._filled = self.read_form()
        self.check = ("", "")
        self._show_state()

    def _set_select(self, ident: str, value: str) -> None:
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

    @property
    def modified(self) -> bool:
        if self._filled is None or not self.query("#isa"):
            return False
        return self.read_form() != self._filled

    # --- staging: state line and previews ----------------------------------------------------
    def on_input_changed(self, event: Input.Changed) -> None:
        event.stop()
        self._edited()

    def on_select_changed(self, event: Select.Changed) -> None:
        event.stop()
        if event.select.id == "turb-intensity":
            self._show_explicit()
        if event.select.id == "vis-unit" and self._filled is not None:
            self._convert_visibility(event)
        self._edited()

    def _convert_visibility(self, event: Select.Changed) -> None:
        """A new visibility unit converts the value shown (the weather stays the same)."""
        old = self._filled.vis_unit if self._filled else "km"
        new = str(event.value)
        try:
            v = float(self._val("vis"))
        except ValueError:
            return
        if old in wf.VIS_UNITS and new in wf.VIS_UNITS and old != new:
            self.query_one("#vis", Input).value = wf.fmt(v * wf.VIS_UNITS[old] / wf.VIS_UNITS[new], 3)
            if self._filled is not None:
                self._filled.vis_unit = new
                self._filled.visibility = wf.fmt(float(self._filled.visibility or "0") * wf.VIS_UNITS[old] / wf.VIS_UNITS[new], 3)

    def _cancel_preview(self) -> None:
        """Drop a pending or running preview: its verdict would be about a form that a newer check
        (an apply, a refusal) has answered already."""
        if self._preview_timer is not None:
            self._preview_timer.stop()
            self._preview_timer = None
        self.workers.cancel_group(self, "weather-preview")

    def _edited(self) -> None:
        if self._filling:
            return
        self._cancel_preview()
        if self.modified:
            self.check = ("busy", "checking…")
            self._preview_timer = self.set_timer(PREVIEW_DELAY_S, self.preview)
        else:
            self.check = ("", "")
        self._show_state()

    def preview(self) -> None:
        self.run_worker(self._preview, group="weather-preview", exclusive=True, exit_on_error=False)

    async def _preview(self) -> None:
        if not self.modified:
            return
        try:
            wmap = wf.weather_from_form(self.read_form(), self.ranges)
        except ValueError as exc:
            self.check = ("error", str(exc))
            self._show_state()
            return
        try:
            await self.send("weather", weather=wmap, preview=True)
        except CommandError as exc:
            self.check = ("error", f"the daemon says: {exc.message}")
        except ClientError as exc:
            self.check = ("error", f"not checked: {exc}")
        else:
            self.check = ("ok", "the daemon accepts it")
        self._show_state()

    def _show_state(self) -> None:
        t = Text(no_wrap=False)
        cat = self.store.catalogue
        if not cat:
            t.append("Not connected to a daemon yet.", "dim")
        elif not self.offered:
            t.append("This source has no weather ", "bold")
            t.append(f"(source: {cat.get('source', '?')}).")
        elif self.daemon_weather is None:
            t.append("Waiting for the daemon's weather…", "dim")
        elif self.modified:
            t.append(" MODIFIED, not applied ", "bold black on yellow")
            t.append("  ctrl+s applies the whole weather, ctrl+r reverts", "yellow")
            kind, text = self.check
            style = {"ok": "green", "error": "bold red", "refused": "bold red", "busy": "dim"}.get(kind, "")
            if text:
                t.append("\n" + text + ("; nothing was changed" if kind == "refused" else ""), style)
        else:
            t.append(" APPLIED ", "bold black on green")
            t.append(f"  as in the daemon: {wf.summary(self.daemon_weather)}")
            kind, text = self.check
            if kind == "refused" and text:
                t.append(f"\n{text}; nothing was changed", "bold red")
            elif self.store.role != "instructor":
                t.append("\nread-only (observer)", "cyan")
        if self.changed_meanwhile:
            t.append("\nThe daemon's weather changed since the form was filled (ctrl+r shows it).", "bold yellow")
        self.state.update(t)
        for w in self.query("#env-current").results(Static):
            w.update(self._current_text())

    def _current_text(self) -> Text:
        t = Text(wf.summary(self.daemon_weather), no_wrap=False)
        storm = self.extras.get("storm")
        if isinstance(storm, dict):
            r = storm.get("radius_m")
            t.append(
                f"\nstorm cell at north {storm.get('north_m', 0.0):.0f} m, east {storm.get('east_m', 0.0):.0f} m"
                + (f", radius {r:.0f} m" if isinstance(r, (int, float)) else ""),
                "magenta",
            )
        gust = self.extras.get("gust")
        if isinstance(gust, dict):
            t.append(f"\ngust in progress on {gust.get('axis', '?')}", "magenta")
        return t

    # --- talking to the daemon --------------------------------------------------------------
    def refresh_from_daemon(self) -> None:
        self.run_worker(self._refresh, group="weather-get", exclusive=True, exit_on_error=False)

    async def _refresh(self, *, force: bool = False) -> dict[str, Any] | None:
        """Read the daemon's weather; put it in the form unless edits are staged (``force``: even then)."""
        if not self.offered:
            return None
        try:
            reply = await self.send("weather_get")
        except (CommandError, ClientError) as exc:
            if force:
                self.app.notify(str(exc), title="weather_get", severity="error")
            return None
        w = wf.weather_of(reply)
        self.extras = {k: v for k, v in reply.items() if k != "weather"} if isinstance(reply, dict) else {}
        if w is not None:
            if force or not self.modified:
                await self.fill(w)
            elif w != self.daemon_weather:
                self.changed_meanwhile = True
        self._show_state()
        return reply

    def on_weather_changed(self) -> None:
        """The daemon says the weather changed (an event): follow it unless edits are staged."""
        self.refresh_from_daemon()

    def _refuse(self, text: str) -> None:
        self.check = ("refused", text)
        self._show_state()

    def action_apply(self) -> None:
        self.run_worker(self._apply, group="weather-apply", exclusive=True, exit_on_error=False)

    async def _apply(self) -> None:
        self._cancel_preview()  # the apply's own verdict (applied or refused) is the one shown
        if self.daemon_weather is None or not self.offered:
            self.app.notify("No weather from the daemon yet: nothing to apply.", severity="warning")
            return
        try:
            wmap = wf.weather_from_form(self.read_form(), self.ranges)
        except ValueError as exc:
            self._refuse(str(exc))
            self.app.notify(f"{exc}. Nothing was sent.", title="Weather refused", severity="error", timeout=8)
            return
        app: Any = self.app
        errors: list[str] = []
        result = await app.try_command("weather", on_error=errors.append, weather=wmap)
        if result is None:
            self._refuse(f"the daemon refused it: {errors[0] if errors else 'no reply'}")
            return
        w = wf.weather_of(result)
        if w is not None:
            await self.fill(w)
        app.notify(f"Weather applied: {wf.summary(w)}")

    def action_revert(self) -> None:
        self.run_worker(self._revert, group="weather-get", exclusive=True, exit_on_error=False)

    async def _revert(self) -> None:
        if await self._refresh(force=True) is not None:
            self.app.notify("The daemon's current weather is in the form")

    # --- rows --------------------------------------------------------------------------------
    def _focused_row(self) -> Horizontal | None:
        w = self.app.focused
        while w is not None and w is not self:
            if isinstance(w, Horizontal) and (w.has_class("layer-row") or w.has_class("cloud-row")):
                return w
            w = w.parent  # type: ignore[assignment]
        return None

    def _in_clouds(self) -> bool:
        w = self.app.focused
        while w is not None and w is not self:
            if w.id in ("clouds", "add-cloud") or (isinstance(w, Horizontal) and w.has_class("cloud-row")):
                return True
            w = w.parent  # type: ignore[assignment]
        return False

    def on_button_pressed(self, event: Button.Pressed) -> None:
        event.stop()
        if event.button.id in ("add-layer", "add-cloud"):
            self.run_worker(self._add_row(clouds=event.button.id == "add-cloud"), group="weather-rows", exit_on_error=False)

    def action_add_row(self) -> None:
        self.run_worker(self._add_row(), group="weather-rows", exit_on_error=False)

    async def _add_row(self, *, clouds: bool | None = None) -> None:
        if not self.query("#layers"):
            return
        row = self._focused_row()
        clouds = self._in_clouds() if clouds is None else clouds
        box = self.query_one("#clouds" if clouds else "#layers", Vertical)
        limit = self.ranges.max_items("clouds[].base" if clouds else "layers[].alt", wf.MAX_CLOUDS if clouds else wf.MAX_LAYERS)
        if len(box.children) >= limit:
            self.app.notify(f"At most {limit} {'cloud' if clouds else 'wind'} layers.", severity="warning")
            return
        new = self._cloud_row(("", "", "")) if clouds else self._layer_row(("", "", ""))
        if row is not None and row.parent is box:
            await box.mount(new, after=row)
        else:
            await box.mount(new)
        self._renumber()
        new.query(Input).first().focus()
        self._edited()

    def action_delete_row(self) -> None:
        self.run_worker(self._delete_row(), group="weather-rows", exit_on_error=False)

    async def _delete_row(self) -> None:
        row = self._focused_row()
        if row is None:
            self.app.notify("Move to a wind or cloud layer first (tab), then ctrl+y deletes it.", severity="warning")
            return
        box = row.parent
        rows = list(box.children) if box is not None else []
        i = rows.index(row) if row in rows else 0
        await row.remove()
        self._renumber()
        rest = [r for r in rows if r is not row]
        if rest:
            rest[min(i, len(rest) - 1)].query(Input).first().focus()
        self._edited()

    # --- presets, gust, storm ------------------------------------------------------------------
    def action_preset(self) -> None:
        self.run_worker(self._preset, group="weather-preset", exclusive=True, exit_on_error=False)

    async def _preset(self) -> None:
        app: Any = self.app
        names = [str(n) for n in self.store.catalogue.get("weather_presets") or [] if isinstance(n, str)]
        try:
            reply = await self.send("weather_get")
            names = sorted(set(names) | {str(n) for n in reply.get("presets") or [] if isinstance(n, str)})
        except (CommandError, ClientError):
            pass  # the catalogue's bundled names will do

        def chosen(name: str | None) -> None:
            if not name:
                return
            if self.modified:
                text = f"Apply the preset {name!r}? The staged edits of this form are dropped."
                app.push_screen(
                    ConfirmDialog("Apply a preset", text, yes="Apply preset"), lambda yes: self._apply_preset(name) if yes else None
                )
            else:
                self._apply_preset(name)

        app.push_screen(ChoiceDialog("Apply a weather preset", [(n, n) for n in names], empty="The daemon offers no presets."), chosen)

    def _apply_preset(self, name: str) -> None:
        app: Any = self.app

        async def then(result: dict[str, Any] | None) -> None:
            w = wf.weather_of(result)
            if w is not None:
                await self.fill(w)

        app.command("weather_preset", done=f"Weather preset {name!r} applied", then=then, name=name)

    def action_save_preset(self) -> None:
        app: Any = self.app
        title = "Save the daemon's weather now as a preset" + (" (the staged edits are not applied, so not saved)" if self.modified else "")

        def save(name: str | None) -> None:
            if name:
                app.command("weather_save", done=f"Weather preset {name!r} saved to {{path}}", name=name)

        app.push_screen(NameDialog(title, "my_weather", restrict=r"[A-Za-z0-9_\-]*"), save)

    def action_gust(self) -> None:
        app: Any = self.app

        def trigger(args: dict[str, Any] | None) -> None:
            if args:
                app.command(
                    "gust", done=f"1-cosine gust on {args['axis']}: {args['amplitude_mps']:.1f} m/s over {args['length_m']:.0f} m", **args
                )

        app.push_screen(GustDialog(), trigger)

    def action_storm(self) -> None:
        app: Any = self.app
        values = self.store.values

        def place(args: dict[str, Any] | None) -> None:
            if args:
                done = "Storm cell removed" if args.get("clear") else "Storm cell placed"
                app.command("storm", done=done, then=lambda _r: self.refresh_from_daemon(), **args)

        north, east = values.get("north_m"), values.get("east_m")
        app.push_screen(
            StormDialog(
                north if isinstance(north, float) and math.isfinite(north) else None,
                east if isinstance(east, float) and math.isfinite(east) else None,
            ),
            place,
        )
