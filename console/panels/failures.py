"""The Failures screen: the aircraft's failure catalogue grouped by system, the armed failures with
their countdown and the active ones, highlighted.

Everything comes from the daemon: the catalogue from the welcome, the armed and active lists from
the ``failures`` command, asked twice a second while this screen is shown and at once after each
command (whose reply carries the lists too).  Keys (``console.keys``): ``f`` fails the selected
item now in its first mode, ``F`` (or enter) opens the schedule dialog, ``u`` clears the selected
item, ``U`` clears everything after a y/n.
"""

from __future__ import annotations

from typing import Any

from rich.console import Group
from rich.table import Table
from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Horizontal, Vertical
from textual.widgets import DataTable, Static

from console.dialogs import ConfirmDialog
from console.host import Console, Reply
from console.panels.failure_dialog import SIGNALS, FailureItem, ScheduleDialog, crossing_signals, failure_items, param_display
from console.store import Store
from console.values import finite
from console.workers import start
from ftelab.client import ClientError, CommandError

POLL_S = 0.5
SYSTEMS = ("engines", "flight controls", "instruments")


def _t(v: float) -> str:
    """A time to 0.1 s, without trailing zeros: 120, 367.9."""
    return f"{round(v, 1):g}"


def trigger_text(e: dict[str, Any]) -> str:
    """When an armed failure starts and ends, in FTE units (from its ``fail`` arguments)."""
    if finite(e.get("at_s")) is not None:
        start = f"at t = {_t(e['at_s'])} s"
    elif finite(e.get("after_s")) is not None:
        start = f"after {_t(e['after_s'])} s"
    elif isinstance(e.get("signal"), str) and finite(e.get("value")) is not None:
        name, unit, factor = SIGNALS.get(e["signal"], (e["signal"], "SI", 1.0))
        verb = "falls below" if e.get("sense") == "falling" else "rises above"
        start = f"when {name} {verb} {e['value'] * factor:.5g} {unit}"
    elif finite(e.get("mtbf_s")) is not None:
        start = f"random, MTBF {e['mtbf_s']:g} s, seed {e.get('seed', 0)}"
    else:
        start = str(e.get("trigger") or "now")
    return start + end_text(e)


def end_text(e: dict[str, Any]) -> str:
    if finite(e.get("until_s")) is not None:
        return f", until t = {_t(e['until_s'])} s"
    if finite(e.get("for_s")) is not None:
        return f", for {_t(e['for_s'])} s"
    return ""


def mode_text(e: dict[str, Any], items: dict[str, FailureItem]) -> str:
    """``power loss 50 %``, ``jam -2.0 deg``: the mode and its parameters in FTE units."""
    mode = str(e.get("mode", "?"))
    item = items.get(str(e.get("id")))
    parts = [mode.replace("_", " ")]
    for p in item.modes.get(mode, ()) if item else ():
        v = finite(e.get(p["name"]))
        if v is not None:
            _, unit, factor = param_display(p)
            parts.append(f"{v * factor:+.3g}" if p["name"] == "direction" else f"{v * factor:.4g} {unit}".rstrip())
    return " ".join(parts)


class FailuresPanel(Horizontal):
    DEFAULT_CSS = """
    FailuresPanel { height: 1fr; }
    FailuresPanel #fail-left { width: 1fr; height: 1fr; }
    FailuresPanel #fail-title { height: auto; padding: 0 1; }
    FailuresPanel #failure-table { height: 1fr; }
    FailuresPanel #fail-right { width: 72; height: 1fr; padding: 0 1; }
    FailuresPanel #fail-active { height: auto; }
    FailuresPanel #fail-armed { height: auto; margin-top: 1; }
    """

    def __init__(self, store: Store, console: Console, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.store = store
        self.console = console
        self.items: dict[str, FailureItem] = {}
        self.listing: dict[str, list[dict[str, Any]]] = {"armed": [], "active": []}
        self._listing_t: float | None = None
        """Sim time the listing's countdowns refer to (they run on from it with the frames)."""
        self._built_for: tuple[str, ...] | None = None
        self.table: DataTable[str | Text] = DataTable(id="failure-table", cursor_type="row", zebra_stripes=True)
        self.heading = Static("", id="fail-title")
        self.active_box = Static("", id="fail-active")
        self.armed_box = Static("", id="fail-armed")

    def compose(self) -> ComposeResult:
        with Vertical(id="fail-left"):
            yield self.heading
            yield self.table
        with Vertical(id="fail-right"):
            yield self.active_box
            yield self.armed_box

    def on_mount(self) -> None:
        self.reload()
        self.set_interval(POLL_S, self._poll_tick)

    def focus_main(self) -> None:
        self.table.focus()

    # --- catalogue ------------------------------------------------------------------------
    def reload(self) -> None:
        """(Re)build the table from the catalogue (a new daemon or aircraft)."""
        items = failure_items(self.store.catalogue)
        self.items = {it.id: it for it in items}
        key = tuple(self.items)
        if key != self._built_for:
            self._built_for = key
            self.table.clear(columns=True)
            self.table.add_column("system", key="system")
            self.table.add_column("id", key="id")
            self.table.add_column("state", key="state", width=22)
            self.table.add_column("item", key="item")
            self.table.add_column("modes", key="modes")
            order = {s: i for i, s in enumerate(SYSTEMS)}
            last = None
            for it in sorted(items, key=lambda it: order.get(it.system, len(SYSTEMS))):
                system = Text(it.system, style="bold") if it.system != last else ""
                last = it.system
                self.table.add_row(system, it.id, "", it.label, ", ".join(m.replace("_", " ") for m in it.modes), key=it.id)
        cat = self.store.catalogue
        if not cat:
            self.heading.update(Text("Not connected to a daemon yet.", style="dim"))
        elif not items:
            self.heading.update(Text.assemble(("This source offers no failures ", "bold"), f"(source: {cat.get('source', '?')})."))
        else:
            self.heading.update(Text.assemble(("Failures this aircraft offers", "bold"), ("   ↑↓ select, enter schedules", "dim")))
        self._show_listing()

    @property
    def selected(self) -> FailureItem | None:
        if not self.items or self.table.row_count == 0:
            return None
        try:
            key = self.table.coordinate_to_cell_key(self.table.cursor_coordinate).row_key.value
        except Exception:  # noqa: BLE001 - no row under the cursor
            return None
        return self.items.get(str(key))

    # --- the daemon's lists ---------------------------------------------------------------
    def _poll_tick(self) -> None:
        if self.console.active_tab == "failures" and self.console.live and self.items:
            self.poll()

    def poll(self) -> None:
        start(self, self._poll, group="failures-poll")

    async def _poll(self) -> None:
        try:
            listing = await self.console.send("failures")
        except (CommandError, ClientError):
            return  # no link, or a source without failures: the lists stay as they were
        self.set_listing(listing)

    def set_listing(self, listing: Reply | None) -> None:
        if not isinstance(listing, dict):
            return
        self.listing = {k: [e for e in listing.get(k) or [] if isinstance(e, dict)] for k in ("armed", "active")}
        # the countdowns refer to the daemon's sim time of the reply (older daemons: the last frame)
        given = finite(listing.get("t_s"))
        self._listing_t = given if given is not None else finite((self.store.latest or {}).get("t_s"))
        self._show_listing()

    def _elapsed(self) -> float:
        now = finite((self.store.latest or {}).get("t_s"))
        return max(0.0, now - self._listing_t) if now is not None and self._listing_t is not None else 0.0

    def update_view(self) -> None:
        """Repaint the countdowns (the app's 10 Hz tick while this screen is shown)."""
        self._show_listing()

    def _show_listing(self) -> None:
        dt = self._elapsed()
        active, armed = self.listing["active"], self.listing["armed"]
        head = Text(f" ACTIVE ({len(active)}) ", style="bold white on red") if active else Text("Active: none", style="bold")
        if active:
            t = Table(expand=True, box=None, padding=(0, 1), show_edge=False)
            t.add_column("id", style="bold red", no_wrap=True)
            t.add_column("mode", style="red")
            t.add_column("since", no_wrap=True)
            t.add_column("ends in", justify="right", no_wrap=True)
            for e in active:
                ends = finite(e.get("ends_in_s"))
                since = finite(e.get("since_s"))
                t.add_row(
                    str(e.get("id")),
                    mode_text(e, self.items),
                    f"t={since:.1f} s" if since is not None else "?",
                    f"{max(0.0, ends - dt):.1f} s" if ends is not None else "—",
                )
            self.active_box.update(Group(head, t))
        else:
            self.active_box.update(head)
        head = Text(f" ARMED ({len(armed)}) ", style="bold black on yellow") if armed else Text("Armed: none", style="bold")
        if armed:
            a = Table(expand=True, box=None, padding=(0, 1), show_edge=False)
            a.add_column("#", justify="right", style="dim", no_wrap=True)
            a.add_column("id", style="bold yellow", no_wrap=True)
            a.add_column("mode")
            a.add_column("trigger")
            a.add_column("fires in", justify="right", no_wrap=True)
            for e in armed:
                fires = finite(e.get("fires_in_s"))
                a.add_row(
                    str(e.get("uid", "")),
                    str(e.get("id")),
                    mode_text(e, self.items),
                    trigger_text(e),
                    f"{max(0.0, fires - dt):.1f} s" if fires is not None else "on trigger",
                )
            self.armed_box.update(Group(head, a))
        else:
            self.armed_box.update(head)
        self._show_states()

    def _show_states(self) -> None:
        if not self.items or self.table.row_count == 0:
            return
        active = {str(e.get("id")): e for e in self.listing["active"]}
        armed: dict[str, int] = {}
        for e in self.listing["armed"]:
            armed[str(e.get("id"))] = armed.get(str(e.get("id")), 0) + 1
        for fid in self.items:
            if fid in active:
                cell = Text(f" FAILED {str(active[fid].get('mode', '')).replace('_', ' ')} ", style="bold white on red")
            elif fid in armed:
                cell = Text(f"armed ×{armed[fid]}", style="bold yellow")
            else:
                cell = Text("ok", style="dim")
            try:
                if str(self.table.get_cell(fid, "state")) != str(cell):
                    self.table.update_cell(fid, "state", cell)
            except Exception:  # noqa: BLE001 - the table is being rebuilt
                return

    # --- actions (keys of console.keys) -----------------------------------------------------
    def _item_or_say(self) -> FailureItem | None:
        it = self.selected
        if it is None:
            self.app.notify("No failure selected (this source may offer none).", severity="warning")
        return it

    def _after(self, result: Reply | None) -> None:
        if result is not None and "armed" in result:
            self.set_listing(result)
        else:
            self.poll()

    def action_fail_now(self) -> None:
        it = self._item_or_say()
        if it is None:
            return
        if it.needs_values(it.first_mode):
            self.action_schedule()
            return
        self.console.command(
            "fail", done=f"{it.id} {it.first_mode.replace('_', ' ')}: failed now", then=self._after, id=it.id, mode=it.first_mode
        )

    def action_schedule(self) -> None:
        it = self._item_or_say()
        if it is None:
            return
        now = finite((self.store.latest or {}).get("t_s")) or 0.0

        def arm(args: dict[str, Any] | None) -> None:
            if args:
                what = f"{args['id']} {args['mode'].replace('_', ' ')}: " + (
                    "failed now" + end_text(args) if trigger_text(args).startswith("now") else f"armed ({trigger_text(args)})"
                )
                self.console.command("fail", done=what, then=self._after, **args)

        self.app.push_screen(ScheduleDialog(it, crossing_signals(self.store.catalogue), now_s=now), arm)

    def on_data_table_row_selected(self, event: DataTable.RowSelected) -> None:
        event.stop()
        if self.console.check_action("panel", ("schedule",)):
            self.action_schedule()

    def action_clear(self) -> None:
        it = self._item_or_say()
        if it is None:
            return
        self.console.command("failure_clear", done=f"{it.id}: failure cleared", then=self._after, id=it.id)

    def action_clear_all(self) -> None:
        n_active, n_armed = len(self.listing["active"]), len(self.listing["armed"])

        def clear(yes: bool | None) -> None:
            if yes:
                self.console.command("failure_clear_all", done="Every failure cleared and disarmed", then=self._after)

        text = f"End every active failure ({n_active}) and disarm every armed one ({n_armed})?"
        self.app.push_screen(ConfirmDialog("Clear all failures", text, yes="Clear all", danger=True), clear)
