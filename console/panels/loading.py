"""The Loading screen: payload per station, fuel per tank and a CG position, edited in a form.

Every edit asks the daemon for a preview (``loading`` with ``preview = true``: the daemon's mass
model is the only one), drawn on the CG envelope before anything is applied.  "Set loading"
applies it; a loading outside the profile's limits is refused by the daemon and needs an explicit
confirmation here.

The strip above the form says whose loading it shows: the daemon's (as it is now), the FTE's
staged edits, or an observer's read-only view.  The daemon's loading can change under the form
(a reset, a recall, another console's loading): :meth:`LoadingPanel.on_daemon_changed` refills
the form then, unless edits are staged: those are kept, and the strip says that the daemon's
loading changed and how to take it (``ctrl+r``), so that it never calls "applied" a loading the
daemon no longer has.
"""

from __future__ import annotations

import asyncio
import functools
import logging
from typing import Any

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.timer import Timer
from textual.validation import Number
from textual.widgets import Button, Input, Label, Static

from console.dialogs import ConfirmDialog
from console.forms import FIELD_KEYS, READ_ONLY_NOTE, FieldInput, read_only
from console.host import Console
from console.store import Store
from console.units import parse_number
from console.values import finite, mapping
from console.widgets.envelope import CgEnvelope
from console.workers import start
from ftelab.client import ClientError, CommandError
from sim_core.units import KG_PER_LB

log = logging.getLogger(__name__)

LB_PER_KG = 1.0 / KG_PER_LB
PAYLOAD_TOLERANCE_KG = 0.05
FUEL_BURN_ALLOWANCE = 0.05
"""A tank may fall by this fraction of the fuel on board between two reads of the daemon's
loading (the engines burn it) before it counts as a change of the loading; any rise is one."""
CG_TOLERANCE_MAC = 0.005
"""The CG may move this much (a fraction of the MAC) as the fuel burns before it counts as moved."""
PREVIEW_DELAY_S = 0.25
"""Wait this long after the last keystroke before asking the daemon for a preview."""


class _Form(VerticalScroll, can_focus=False):
    """The form's scroll area: tab goes straight to the first field (the keys scroll it as they move)."""


class LoadingPanel(Vertical):
    """Its keys (``ctrl+s`` apply, ``ctrl+r`` revert) are in :mod:`console.keys`."""

    BINDINGS = FIELD_KEYS

    DEFAULT_CSS = """
    LoadingPanel { height: 1fr; }
    LoadingPanel #load-state { height: auto; padding: 0 1; background: $boost; }
    LoadingPanel #load-body { height: 1fr; }
    LoadingPanel #form { width: 56; height: 1fr; padding: 0 1; }
    LoadingPanel .row { height: 1; }
    LoadingPanel .row Label { width: 1fr; }
    LoadingPanel .row Input { width: 16; }
    LoadingPanel .section { text-style: bold; margin-top: 1; }
    LoadingPanel #right { width: 1fr; height: 1fr; }
    LoadingPanel CgEnvelope { height: 1fr; min-height: 8; }
    LoadingPanel #result { height: auto; min-height: 4; padding: 0 1; }
    LoadingPanel .buttons { height: 1; margin-top: 1; }
    LoadingPanel .buttons Button { margin-right: 1; }
    """

    def __init__(self, store: Store, console: Console, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.store = store
        self.console = console
        self._preview_timer: Timer | None = None
        self.last_preview: dict[str, Any] | None = None
        self.daemon_loading: dict[str, Any] | None = None
        """The daemon's loading as last read or applied (``status`` → ``loading``)."""
        self._composed: dict[str, str] = {}
        """The form's texts as built (the profile's default loading, no CG move)."""
        self._filled: dict[str, str] | None = None
        """The form's texts as last filled from the daemon or applied: edits differ from them."""
        self.applied = False
        """The daemon's loading in the form was set from this form (the strip says APPLIED)."""
        self.changed_meanwhile = ""
        """Why the daemon's loading changed under staged edits ('' when it did not)."""
        self._sync = asyncio.Lock()
        """Held while an apply, a refill or a follow talks to the daemon: a change the daemon
        announces during an apply is read after the apply has settled the form."""

    # --- form -----------------------------------------------------------------------------
    def compose(self) -> ComposeResult:
        cat = self.store.catalogue
        stations, tanks = cat.get("stations", []), cat.get("tanks", [])
        yield Static(self._state_text(), id="load-state")
        with Horizontal(id="load-body"):
            yield from self._body(stations, tanks)

    def _body(self, stations: list[Any], tanks: list[Any]) -> ComposeResult:
        ro = read_only(self.app)  # an observer sees the daemon's loading and cannot type into it
        self._composed = {"cg": ""}
        with _Form(id="form"):
            if not stations and not tanks:
                yield Label("This source has no stations or tanks (a replay cannot be loaded).")
                return
            yield Label("Payload per station (kg)", classes="section")
            for i, s in enumerate(stations):
                yield self._row(f"payload-{i}", s["name"], s["max_kg"], s.get("default_kg", 0.0), ro)
            yield Label("Fuel per tank (kg)", classes="section")
            for i, t in enumerate(tanks):
                yield self._row(f"fuel-{i}", t["name"], t["capacity_kg"], t.get("default_kg", 0.0), ro)
            yield Label("CG position (% MAC)", classes="section")
            with Horizontal(classes="row"):
                yield Label("move CG to (blank: keep)")
                yield FieldInput(
                    placeholder="keep",
                    type="number",
                    id="cg",
                    validators=[Number(minimum=-100.0, maximum=200.0)],
                    disabled=ro,
                    compact=True,
                )
            with Horizontal(classes="buttons"):
                yield Button("Set loading (ctrl+s)", id="apply", variant="primary", disabled=ro, compact=True)
                yield Button("Current (ctrl+r)", id="refill", compact=True)
        with Vertical(id="right"):
            yield CgEnvelope(self.store)
            yield Static("Edit a field to preview the mass and CG.", id="result")

    def _row(self, ident: str, name: str, max_kg: float, value: float, disabled: bool) -> Horizontal:
        self._composed[ident] = f"{value:.1f}"
        return Horizontal(
            Label(f"{name} (0..{max_kg:.0f})"),
            FieldInput(
                f"{value:.1f}", type="number", id=ident, validators=[Number(minimum=0.0, maximum=max_kg)], disabled=disabled, compact=True
            ),
            classes="row",
        )

    def fill(self, loading: dict[str, Any] | None, *, applied: bool = False) -> None:
        """Put the daemon's current loading (``status`` → ``loading``) in the form; the staged
        edits are dropped (``applied``: it is the loading this form has just set)."""
        if not loading:
            return
        self._cancel_preview()
        cat = self.store.catalogue
        for prefix, key, items in (("payload", "payload_kg", cat.get("stations", [])), ("fuel", "fuel_kg", cat.get("tanks", []))):
            for i, item in enumerate(items):
                kg = finite(mapping(loading.get(key)).get(item["name"]))
                if kg is not None:
                    for w in self.query(f"#{prefix}-{i}").results(Input):
                        w.value = f"{kg:.1f}"
        for w in self.query("#cg").results(Input):
            w.value = ""
        self.daemon_loading = loading
        self.applied = applied
        self.changed_meanwhile = ""
        self._filled = self._texts()
        self._show(loading, applied=True if applied else None)

    def _texts(self) -> dict[str, str]:
        return {w.id or "": w.value for w in self.query("#form Input").results(Input)}

    @property
    def modified(self) -> bool:
        """The form holds edits the daemon does not have (staged): it differs from the daemon's
        loading it was filled with (or, before that, from the profile's defaults it was built with)."""
        base = self._filled if self._filled is not None else self._composed
        return bool(base) and self._texts() != base

    def on_daemon_changed(self, reason: str) -> None:
        """The daemon's loading may have changed (``reason``: what did it, e.g. "reset by
        ftelab-console@…"): read it and refill the form, unless edits are staged."""
        start(self, functools.partial(self._follow, reason), group="loading-follow")

    async def _follow(self, reason: str) -> None:
        async with self._sync:
            try:
                status = await self.console.send("status")
            except (CommandError, ClientError) as exc:
                log.info("loading after %s: %s", reason, exc)
                return
            loading = mapping(status.get("loading"))
            if not loading:
                return
            if not self.modified:  # still the loading this form set (fuel burns), or another one
                self.fill(loading, applied=self.applied and not loading_changed(self.daemon_loading, loading))
                return
            if not loading_changed(self.daemon_loading, loading):
                return  # the edits stay staged against the loading they were made on (fuel burns)
            self.daemon_loading = loading
            self.changed_meanwhile = reason
            self._cancel_preview()
            self._drop_preview()
            self._show_state()
            self.preview()  # the staged edits checked again against the daemon's new state

    def arguments(self) -> dict[str, Any]:
        """The form as ``loading`` arguments; raises ValueError naming the bad field."""
        cat = self.store.catalogue
        args: dict[str, Any] = {}
        for prefix, key, items in (("payload", "payload_kg", cat.get("stations", [])), ("fuel", "fuel_kg", cat.get("tanks", []))):
            masses = {}
            for i, item in enumerate(items):
                kg = parse_number(self.query_one(f"#{prefix}-{i}", Input).value, item["name"], expected="a mass in kg")
                limit = item.get("max_kg", item.get("capacity_kg"))
                if not 0.0 <= kg <= limit:
                    raise ValueError(f"{item['name']}: {kg:g} kg is outside 0..{limit:g} kg")
                masses[item["name"]] = kg
            if masses:
                args[key] = masses
        cg = self.query_one("#cg", Input).value.strip()
        if cg:
            frac = parse_number(cg, "CG", expected="a % MAC value") / 100.0
            if not -1.0 <= frac <= 2.0:
                raise ValueError(f"CG: {cg} % MAC is outside -100..200")
            args["cg_x_mac"] = frac
        return args

    # --- preview and apply ----------------------------------------------------------------
    def on_input_changed(self, event: Input.Changed) -> None:
        event.stop()
        self._cancel_preview()
        if self.modified:
            self._preview_timer = self.set_timer(PREVIEW_DELAY_S, self.preview)
        elif self.daemon_loading is not None:  # edited back to the daemon's loading
            self._show(self.daemon_loading, applied=True if self.applied else None)
        self._show_state()

    def _cancel_preview(self) -> None:
        """Drop a pending or running preview: it would be about a form a fill has replaced."""
        if self._preview_timer is not None:
            self._preview_timer.stop()
            self._preview_timer = None
        self.workers.cancel_group(self, "loading-preview")

    def on_button_pressed(self, event: Button.Pressed) -> None:
        event.stop()
        if event.button.id == "apply":
            self.action_apply()
        elif event.button.id == "refill":
            self.action_refill()

    def preview(self) -> None:
        start(self, self._preview, group="loading-preview")

    async def _preview(self) -> None:
        result = await self._send(preview=True)
        if result is not None and self.modified:
            self._show(result, applied=False)

    def action_apply(self) -> None:
        start(self, self._apply, group="loading-apply")

    async def _apply(self, confirm: bool = False) -> None:
        if read_only(self.app):
            self._problem("observer: read-only, the loading cannot be set from this console")
            return
        async with self._sync:
            self._cancel_preview()
            result = await self._send(confirm=confirm)
            if result is None:
                return
            try:  # the daemon's loading per station and tank, as the form shows it
                now = mapping((await self.console.send("status")).get("loading"))
            except (CommandError, ClientError) as exc:
                log.info("loading after the apply: %s", exc)
                now = {}
            if now:
                self.fill(now, applied=True)
            else:  # the form is what the daemon took
                self.applied, self.changed_meanwhile, self._filled = True, "", self._texts()
                self._show(result, applied=True)
        self.app.notify(
            f"Loading set: {result['mass_kg']:.1f} kg, CG {result['cg_x_mac'] * 100:.2f} % MAC",
            severity="warning" if result.get("violations") else "information",
        )

    async def _send(self, *, preview: bool = False, confirm: bool = False) -> dict[str, Any] | None:
        """The form as a ``loading`` command (a preview, or an apply with or without the FTE's
        confirmation): the daemon's reply, or None once the problem is shown (a bad field, a
        refusal, no link).  An apply refused as out of the limits asks for the confirmation."""
        flags = {"preview": True} if preview else {"confirm": confirm}
        try:
            args = self.arguments()
            return await self.console.send("loading", **flags, **args)
        except CommandError as exc:
            if exc.code == "out_of_limits" and not (preview or confirm):
                text = f"{exc.message}\n\nApply this loading although it is outside the profile's limits?"
                self.app.push_screen(ConfirmDialog("Loading outside the limits", text, yes="Apply anyway", danger=True), self._confirmed)
            else:
                self._problem(str(exc))
        except (ValueError, ClientError) as exc:
            self._problem(str(exc))
        return None

    def _confirmed(self, yes: bool | None) -> None:
        if yes:
            start(self, functools.partial(self._apply, confirm=True), group="loading-apply")

    def action_refill(self) -> None:
        start(self, self._refill, group="loading-refill")

    action_revert = action_refill

    async def _refill(self) -> None:
        async with self._sync:
            try:
                status = await self.console.send("status")
            except (CommandError, ClientError) as exc:
                self._problem(str(exc))
                return
            self.fill(mapping(status.get("loading")) or None)

    # --- result ---------------------------------------------------------------------------
    def _show(self, result: dict[str, Any], *, applied: bool | None) -> None:
        """The result box (and, for a preview, its mark on the envelope): the daemon's loading
        (``applied`` None, or True when this form set it) or a preview of the staged edits (False).
        The daemon's own loading is the envelope's "now" mark, so it gets no preview mark that
        would stay behind when the daemon's loading changes."""
        self.last_preview = result
        bad = result.get("violations") or []
        mass, cg = result.get("mass_kg"), result.get("cg_x_mac")
        if applied is False:
            for env in self.query(CgEnvelope):
                env.set_preview(mass, cg, not bad)
                env.update_view()
        else:
            self._drop_preview()
        head = {None: "Current loading (as in the daemon)", False: "Preview (not applied)", True: "Applied (as in the daemon)"}[applied]
        lines = [f"[b]{head}[/b]"]
        if mass is not None and cg is not None:
            fuel = result.get("fuel_kg")  # the total in a loading reply, per tank in the status
            total = sum(fuel.values()) if isinstance(fuel, dict) else fuel
            lines.append(
                f"mass {mass:.1f} kg ({mass * LB_PER_KG:.0f} lb)   CG {cg * 100:.2f} % MAC"
                + (f"   fuel {total:.1f} kg" if total is not None else "")
            )
        lines += [f"[red]{v}[/red]" for v in bad] or ["[green]within the profile's limits[/green]"]
        for w in self.query("#result").results(Static):
            w.update("\n".join(lines))
        self._show_state()

    def _drop_preview(self) -> None:
        """No preview: the envelope's mark and the result box's numbers go (they would be stale)."""
        for env in self.query(CgEnvelope):
            env.set_preview(None, None, True)
            env.update_view()
        if self.changed_meanwhile:
            for w in self.query("#result").results(Static):
                w.update("[b]Preview dropped[/b]: the daemon's loading changed; checking the staged edits again…")

    def _problem(self, text: str) -> None:
        for w in self.query("#result").results(Static):
            w.update(f"[red]{text}[/red]\nNothing was changed.")

    # --- the strip ----------------------------------------------------------------------------
    def _show_state(self) -> None:
        for w in self.query("#load-state").results(Static):
            w.update(self._state_text())

    def _state_text(self) -> Text:
        """Whose loading the form shows, and what to do about it."""
        t = Text(no_wrap=False)
        if not self.store.catalogue:
            t.append("Not connected to a daemon yet.", "dim")
            return t
        now = self.daemon_loading
        summary = loading_summary(now) if now else "waiting for the daemon's loading…"
        if read_only(self.app):
            t.append(f" {READ_ONLY_NOTE} ", "bold black on cyan")
            t.append(f"  the daemon's loading: {summary}")
        elif self.modified:
            t.append(" MODIFIED, not applied ", "bold black on yellow")
            t.append("  ctrl+s applies, ctrl+r reverts", "yellow")
        elif now is None:
            t.append(summary, "dim")
        elif self.changed_meanwhile:  # edited back to what the form was filled with: no longer the daemon's
            t.append(" OUT OF DATE ", "bold black on yellow")
            t.append("  the form shows the loading it was filled with", "yellow")
        elif self.applied:
            t.append(" APPLIED ", "bold black on green")
            t.append(f"  as in the daemon: {summary}")
        else:
            t.append(" AS IN THE DAEMON ", "bold black on green")
            t.append(f"  {summary}")
        if self.changed_meanwhile:
            t.append(f"\nthe daemon's loading changed ({self.changed_meanwhile}): ctrl+r to take it", "bold yellow")
            if now:
                t.append(f"\nthe daemon has now: {summary}", "yellow")
        return t


def loading_summary(loading: dict[str, Any]) -> str:
    """A loading (``status`` → ``loading``, or a ``loading`` reply) in one line: mass, CG, fuel."""
    mass, cg = finite(loading.get("mass_kg")), finite(loading.get("cg_x_mac"))
    fuel = loading.get("fuel_kg")
    total = finite(sum(v for v in fuel.values() if isinstance(v, (int, float))) if isinstance(fuel, dict) else fuel)
    parts = [f"{mass:.0f} kg ({mass * LB_PER_KG:.0f} lb)" if mass is not None else "mass ----"]
    parts.append(f"CG {cg * 100:.1f} % MAC" if cg is not None else "CG ----")
    if total is not None:
        parts.append(f"fuel {total:.0f} kg")
    return ", ".join(parts)


def loading_changed(before: dict[str, Any] | None, now: dict[str, Any]) -> bool:
    """Whether the daemon's loading ``now`` is another loading than ``before`` (a reset, a recall,
    someone's ``loading``), not the same one with some fuel burnt: a payload differs, the CG moved,
    a tank holds more fuel, or less by more than the engines could have burnt."""
    if before is None:
        return True
    pay0, pay1 = mapping(before.get("payload_kg")), mapping(now.get("payload_kg"))
    if pay0.keys() != pay1.keys() or any(abs((finite(pay1[k]) or 0.0) - (finite(pay0[k]) or 0.0)) > PAYLOAD_TOLERANCE_KG for k in pay0):
        return True
    cg0, cg1 = finite(before.get("cg_x_mac")), finite(now.get("cg_x_mac"))
    if cg0 is not None and cg1 is not None and abs(cg1 - cg0) > CG_TOLERANCE_MAC:
        return True
    fuel0, fuel1 = mapping(before.get("fuel_kg")), mapping(now.get("fuel_kg"))
    total = sum(finite(v) or 0.0 for v in fuel0.values()) or 1.0
    for k in fuel0.keys() | fuel1.keys():
        was, is_ = finite(fuel0.get(k)) or 0.0, finite(fuel1.get(k)) or 0.0
        if is_ > was + PAYLOAD_TOLERANCE_KG or was - is_ > FUEL_BURN_ALLOWANCE * total:
            return True
    return False
