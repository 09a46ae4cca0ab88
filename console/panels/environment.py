"""The Environment screen: the whole weather in one form, edited offline and applied at once.

The form starts from the daemon's weather (``weather_get``).  Edits are staged: the header of the
screen says "MODIFIED, not applied", and each edit asks the daemon for a preview (``weather`` with
``preview = true``) so that a problem shows before anything changes; ``ctrl+s`` sends the whole map
in one ``weather`` command, ``ctrl+r`` goes back to the daemon's weather.  Presets, a 1-cosine gust
and a storm cell are one key each (``console.keys``).  Everything the form knows about ranges and
choices comes from the daemon's weather catalogue.

The daemon's weather can change under the form (a reset, a recall, a preset, another console):
:meth:`EnvironmentPanel.on_daemon_changed` reads it again and refills the form, unless edits are
staged: those are kept, and the strip says that the daemon's weather changed and how to take it
(``ctrl+r``); "Now in the daemon" always shows the daemon's weather.
"""

from __future__ import annotations

import asyncio
import functools
import logging
from typing import Any, Iterator

from rich.text import Text
from textual.containers import Horizontal, Vertical
from textual.dom import DOMNode
from textual.timer import Timer
from textual.widgets import Button, Input, Select, Static

from console.dialogs import ChoiceDialog, ConfirmDialog, NameDialog
from console.forms import FIELD_KEYS, READ_ONLY_NOTE, read_only
from console.host import Console
from console.panels import weather_form as wf
from console.panels.environment_form import WeatherForm
from console.panels.weather_dialogs import GustDialog, StormDialog
from console.store import Store
from console.units import FT, parse_number
from console.values import finite, number
from console.workers import start
from ftelab.client import ClientError, CommandError
from sim_core.units import M_PER_NMI

log = logging.getLogger(__name__)

PREVIEW_DELAY_S = 0.3


class EnvironmentPanel(WeatherForm):
    BINDINGS = FIELD_KEYS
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

    def __init__(self, store: Store, console: Console, *, id: str | None = None) -> None:
        super().__init__(store, id=id)
        self.console = console
        self.daemon_weather: dict[str, Any] | None = None
        """The daemon's weather as last read or applied (SI mapping)."""
        self.extras: dict[str, Any] = {}
        """What else ``weather_get`` said (storm, gust, presets)."""
        self._filled: wf.FormValues | None = None
        self.check: tuple[str, str] = ("", "")
        """(``ok`` | ``error`` | ``busy`` | ``refused``, text): the last check of the staged form."""
        self.changed_meanwhile = ""
        """Why the daemon's weather changed under staged edits ('' when it did not)."""
        self._preview_timer: Timer | None = None
        self._filling = False
        self._sync = asyncio.Lock()
        """Held while an apply, a revert or a follow talks to the daemon: a change the daemon
        announces during an apply is read after the apply has filled the form."""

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

    async def fill(self, weather: dict[str, Any]) -> None:
        """Put the daemon's weather in the form; the staged edits are dropped."""
        self.daemon_weather = weather
        self.changed_meanwhile = ""
        if not self.offered or not self.query("#isa"):
            self._show_state()
            return
        vis_unit = self._val("vis-unit") or "km"
        fv = wf.form_from_weather(weather, vis_unit)
        self._filling = True
        try:
            await self.put_form(fv)
        finally:
            self._filling = False
        self._set_disabled(read_only(self.app))
        self._filled = self.read_form()
        self.check = ("", "")
        self._show_state()

    @property
    def modified(self) -> bool:
        """The form holds edits the daemon does not have (staged); not while the daemon's weather
        is being put in (its rows are being mounted)."""
        if self._filled is None or self._filling or not self.query("#isa"):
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
            shown = parse_number(self._val("vis"), "visibility")
            filled = parse_number(self._filled.visibility or "0", "visibility") if self._filled is not None else 0.0
        except ValueError:
            return  # not a number yet: the check of the form says so
        if old in wf.VIS_UNITS and new in wf.VIS_UNITS and old != new:
            factor = wf.VIS_UNITS[old] / wf.VIS_UNITS[new]
            self.query_one("#vis", Input).value = wf.fmt(shown * factor, 3)
            if self._filled is not None:
                self._filled.vis_unit = new
                self._filled.visibility = wf.fmt(filled * factor, 3)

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
        start(self, self._preview, group="weather-preview")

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
            await self.console.send("weather", weather=wmap, preview=True)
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
        elif self.changed_meanwhile:  # edited back to what the form was filled with: no longer the daemon's
            t.append(" OUT OF DATE ", "bold black on yellow")
            t.append("  the form shows the weather it was filled with", "yellow")
        else:
            t.append(" APPLIED ", "bold black on green")
            t.append(f"  as in the daemon: {wf.summary(self.daemon_weather)}")
            kind, text = self.check
            if kind == "refused" and text:
                t.append(f"\n{text}; nothing was changed", "bold red")
        if self.changed_meanwhile:
            t.append(f"\nthe daemon's weather changed ({self.changed_meanwhile}): ctrl+r to take it", "bold yellow")
            t.append(f"\nthe daemon has now: {wf.summary(self.daemon_weather)}", "yellow")
        if cat and self.offered and read_only(self.app):
            t.append(f"\n {READ_ONLY_NOTE} ", "bold black on cyan")
            t.append("  the form shows the daemon's weather", "cyan")
        self.state.update(t)
        for w in self.query("#env-current").results(Static):
            w.update(self._current_text())

    def _current_text(self) -> Text:
        t = Text(wf.summary(self.daemon_weather), no_wrap=False)
        storm = self.extras.get("storm")
        if isinstance(storm, dict):
            r = finite(storm.get("radius_m"))
            north, east = (number(storm.get(k), 0.0) / M_PER_NMI for k in ("north_m", "east_m"))
            t.append(
                f"\nstorm cell at north {north:.1f} nm, east {east:.1f} nm" + (f", radius {r * FT:.0f} ft" if r is not None else ""),
                "magenta",
            )
        gust = self.extras.get("gust")
        if isinstance(gust, dict):
            t.append(f"\ngust in progress on {gust.get('axis', '?')}", "magenta")
        return t

    # --- talking to the daemon --------------------------------------------------------------
    def refresh_from_daemon(self) -> None:
        start(self, self._refresh, group="weather-get")

    async def _refresh(self, *, force: bool = False, reason: str = "") -> dict[str, Any] | None:
        """Read the daemon's weather; put it in the form unless edits are staged (``force``: even
        then; ``reason``: what changed it, said in the strip when the edits stay)."""
        if not self.offered:
            return None
        async with self._sync:
            try:
                reply = await self.console.send("weather_get")
            except (CommandError, ClientError) as exc:
                if force:
                    self.app.notify(str(exc), title="weather_get", severity="error")
                else:
                    log.info("weather after %s: %s", reason or "a change", exc)
                return None
            w = wf.weather_of(reply)
            self.extras = {k: v for k, v in reply.items() if k != "weather"} if isinstance(reply, dict) else {}
            if w is not None:
                if force or (not self.modified and (w != self.daemon_weather or self._filled is None)):
                    await self.fill(w)
                elif self.modified and w != self.daemon_weather:
                    self.daemon_weather = w  # "Now in the daemon" shows it; the form keeps the edits
                    self.changed_meanwhile = reason or "changed"
            self._show_state()
            return reply

    def on_daemon_changed(self, reason: str) -> None:
        """The daemon's weather may have changed (``reason``: what did it, e.g. "reset by
        ftelab-console@…", or a weather event's message): follow it unless edits are staged."""
        start(self, functools.partial(self._refresh, reason=reason), group="weather-follow")

    def _refuse(self, text: str) -> None:
        self.check = ("refused", text)
        self._show_state()

    def action_apply(self) -> None:
        start(self, self._apply, group="weather-apply")

    async def _apply(self) -> None:
        async with self._sync:
            await self._apply_form()

    async def _apply_form(self) -> None:
        self._cancel_preview()  # the apply's own verdict (applied or refused) is the one shown
        if read_only(self.app):
            self._refuse(f"{READ_ONLY_NOTE}: the weather cannot be set from this console")
            return
        if self.daemon_weather is None or not self.offered:
            self.app.notify("No weather from the daemon yet: nothing to apply.", severity="warning")
            return
        try:
            wmap = wf.weather_from_form(self.read_form(), self.ranges)
        except ValueError as exc:
            self._refuse(str(exc))
            self.app.notify(f"{exc}. Nothing was sent.", title="Weather refused", severity="error", timeout=8)
            return
        errors: list[str] = []
        result = await self.console.try_command("weather", on_error=errors.append, weather=wmap)
        if result is None:
            self._refuse(f"the daemon refused it: {errors[0] if errors else 'no reply'}")
            return
        w = wf.weather_of(result)
        if w is not None:
            await self.fill(w)
        self.app.notify(f"Weather applied: {wf.summary(w)}")

    def action_revert(self) -> None:
        start(self, self._revert, group="weather-get")

    async def _revert(self) -> None:
        if await self._refresh(force=True) is not None:
            self.app.notify("The daemon's current weather is in the form")

    # --- rows --------------------------------------------------------------------------------
    def _focus_path(self) -> Iterator[DOMNode]:
        """The focused widget and its containers, up to this panel."""
        w: DOMNode | None = self.app.focused
        while w is not None and w is not self:
            yield w
            w = w.parent

    def _focused_row(self) -> Horizontal | None:
        rows = (w for w in self._focus_path() if isinstance(w, Horizontal) and (w.has_class("layer-row") or w.has_class("cloud-row")))
        return next(rows, None)

    def _in_clouds(self) -> bool:
        return any(w.id in ("clouds", "add-cloud") or (isinstance(w, Horizontal) and w.has_class("cloud-row")) for w in self._focus_path())

    def on_button_pressed(self, event: Button.Pressed) -> None:
        event.stop()
        if event.button.id in ("add-layer", "add-cloud"):
            start(self, functools.partial(self._add_row, clouds=event.button.id == "add-cloud"), group="weather-rows", exclusive=False)

    def action_add_row(self) -> None:
        start(self, self._add_row, group="weather-rows", exclusive=False)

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
        start(self, self._delete_row, group="weather-rows", exclusive=False)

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
        start(self, self._preset, group="weather-preset")

    async def _preset(self) -> None:
        names = [str(n) for n in self.store.catalogue.get("weather_presets") or [] if isinstance(n, str)]
        try:
            reply = await self.console.send("weather_get")
            names = sorted(set(names) | {str(n) for n in reply.get("presets") or [] if isinstance(n, str)})
        except (CommandError, ClientError):
            pass  # the catalogue's bundled names will do

        def chosen(name: str | None) -> None:
            if not name:
                return
            if self.modified:
                text = f"Apply the preset {name!r}? The staged edits of this form are dropped."
                self.app.push_screen(
                    ConfirmDialog("Apply a preset", text, yes="Apply preset"), lambda yes: self._apply_preset(name) if yes else None
                )
            else:
                self._apply_preset(name)

        self.app.push_screen(ChoiceDialog("Apply a weather preset", [(n, n) for n in names], empty="The daemon offers no presets."), chosen)

    def _apply_preset(self, name: str) -> None:

        async def then(result: dict[str, Any] | None) -> None:
            w = wf.weather_of(result)
            if w is not None:
                await self.fill(w)

        self.console.command("weather_preset", done=f"Weather preset {name!r} applied", then=then, name=name)

    def action_save_preset(self) -> None:
        title = "Save the daemon's weather now as a preset" + (" (the staged edits are not applied, so not saved)" if self.modified else "")

        def save(name: str | None) -> None:
            if name:
                self.console.command("weather_save", done=f"Weather preset {name!r} saved to {{path}}", name=name)

        self.app.push_screen(NameDialog(title, "my_weather", restrict=r"[A-Za-z0-9_\-]*"), save)

    def action_gust(self) -> None:

        def trigger(args: dict[str, Any] | None) -> None:
            if args:
                self.console.command(
                    "gust", done=f"1-cosine gust on {args['axis']}: {args['amplitude_mps']:.1f} m/s over {args['length_m']:.0f} m", **args
                )

        self.app.push_screen(GustDialog(), trigger)

    def action_storm(self) -> None:
        values = self.store.values

        def place(args: dict[str, Any] | None) -> None:
            if args:
                done = "Storm cell removed" if args.get("clear") else "Storm cell placed"
                self.console.command("storm", done=done, then=lambda _r: self.refresh_from_daemon(), **args)

        self.app.push_screen(StormDialog(finite(values.get("north_m")), finite(values.get("east_m"))), place)
