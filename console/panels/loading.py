"""The Loading screen: payload per station, fuel per tank and a CG position, edited in a form.

Every edit asks the daemon for a preview (``loading`` with ``preview = true``: the daemon's mass
model is the only one), drawn on the CG envelope before anything is applied.  "Set loading"
applies it; a loading outside the profile's limits is refused by the daemon and needs an explicit
confirmation here.
"""

from __future__ import annotations

import functools
from typing import Any

from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical, VerticalScroll
from textual.timer import Timer
from textual.validation import Number
from textual.widgets import Button, Input, Label, Static

from console.dialogs import ConfirmDialog
from console.host import Console
from console.store import Store
from console.units import parse_number
from console.widgets.envelope import CgEnvelope
from console.workers import start
from ftelab.client import ClientError, CommandError
from sim_core.units import KG_PER_LB

LB_PER_KG = 1.0 / KG_PER_LB
PREVIEW_DELAY_S = 0.25
"""Wait this long after the last keystroke before asking the daemon for a preview."""


class LoadingPanel(Horizontal):
    """Its keys (``ctrl+s`` apply, ``ctrl+r`` revert) are in :mod:`console.keys`."""

    DEFAULT_CSS = """
    LoadingPanel #form { width: 56; height: 1fr; padding: 0 1; }
    LoadingPanel .row { height: 3; }
    LoadingPanel .row Label { width: 1fr; padding-top: 1; }
    LoadingPanel .row Input { width: 16; }
    LoadingPanel .section { text-style: bold; margin-top: 1; }
    LoadingPanel #right { width: 1fr; height: 1fr; }
    LoadingPanel CgEnvelope { height: 1fr; min-height: 8; }
    LoadingPanel #result { height: auto; min-height: 4; padding: 0 1; }
    LoadingPanel .buttons { height: 3; margin-top: 1; }
    LoadingPanel .buttons Button { margin-right: 1; }
    """

    def __init__(self, store: Store, console: Console, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.store = store
        self.console = console
        self._preview_timer: Timer | None = None
        self.last_preview: dict[str, Any] | None = None

    # --- form -----------------------------------------------------------------------------
    def compose(self) -> ComposeResult:
        cat = self.store.catalogue
        stations, tanks = cat.get("stations", []), cat.get("tanks", [])
        with VerticalScroll(id="form"):
            if not stations and not tanks:
                yield Label("This source has no stations or tanks (a replay cannot be loaded).")
                return
            yield Label("Payload per station (kg)", classes="section")
            for i, s in enumerate(stations):
                yield self._row(f"payload-{i}", s["name"], s["max_kg"], s.get("default_kg", 0.0))
            yield Label("Fuel per tank (kg)", classes="section")
            for i, t in enumerate(tanks):
                yield self._row(f"fuel-{i}", t["name"], t["capacity_kg"], t.get("default_kg", 0.0))
            yield Label("CG position (% MAC)", classes="section")
            with Horizontal(classes="row"):
                yield Label("move the CG to (blank: keep)")
                yield Input(placeholder="keep", type="number", id="cg", validators=[Number(minimum=-100.0, maximum=200.0)])
            with Horizontal(classes="buttons"):
                yield Button("Set loading (ctrl+s)", id="apply", variant="primary")
                yield Button("Current (ctrl+r)", id="refill")
        with Vertical(id="right"):
            yield CgEnvelope(self.store)
            yield Static("Edit a field to preview the mass and CG.", id="result")

    @staticmethod
    def _row(ident: str, name: str, max_kg: float, value: float) -> Horizontal:
        return Horizontal(
            Label(f"{name} (0..{max_kg:.0f})"),
            Input(f"{value:.1f}", type="number", id=ident, validators=[Number(minimum=0.0, maximum=max_kg)]),
            classes="row",
        )

    def fill(self, loading: dict[str, Any] | None) -> None:
        """Put the daemon's current loading (``status`` → ``loading``) in the form."""
        if not loading:
            return
        cat = self.store.catalogue
        for prefix, key, items in (("payload", "payload_kg", cat.get("stations", [])), ("fuel", "fuel_kg", cat.get("tanks", []))):
            for i, item in enumerate(items):
                kg = loading.get(key, {}).get(item["name"])
                if kg is not None:
                    for w in self.query(f"#{prefix}-{i}").results(Input):
                        w.value = f"{kg:.1f}"
        for w in self.query("#cg").results(Input):
            w.value = ""
        self._show(loading, applied=None)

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
        if self._preview_timer is not None:
            self._preview_timer.stop()
        self._preview_timer = self.set_timer(PREVIEW_DELAY_S, self.preview)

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
        if result is not None:
            self._show(result, applied=False)

    def action_apply(self) -> None:
        start(self, self._apply, group="loading-apply")

    async def _apply(self, confirm: bool = False) -> None:
        result = await self._send(confirm=confirm)
        if result is None:
            return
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
        try:
            status = await self.console.send("status")
        except (CommandError, ClientError) as exc:
            self._problem(str(exc))
            return
        self.fill(status.get("loading"))

    # --- result ---------------------------------------------------------------------------
    def _show(self, result: dict[str, Any], *, applied: bool | None) -> None:
        self.last_preview = result
        bad = result.get("violations") or []
        mass, cg = result.get("mass_kg"), result.get("cg_x_mac")
        for env in self.query(CgEnvelope):
            env.set_preview(mass, cg, not bad)
            env.update_view()
        head = {None: "Current loading", False: "Preview (not applied)", True: "Applied"}[applied]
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

    def _problem(self, text: str) -> None:
        for w in self.query("#result").results(Static):
            w.update(f"[red]{text}[/red]\nNothing was changed.")
