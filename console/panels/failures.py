"""The Failures screen: the aircraft's failure catalogue grouped by system, the active failures,
the armed ones with their countdown (or a crossing's distance to go), and the history of what was
armed, fired, ended, cleared, disarmed and replaced, with the sim times.

Everything comes from the daemon: the catalogue from the welcome, the lists and the history from
the ``failures`` command, asked twice a second while this screen is shown and at once after each
command (whose reply carries the lists too); between two answers the countdowns and the watched
values move on with the frames (:mod:`console.panels.failure_texts`).  Keys (``console.keys``):
``f`` fails the selected item now in its first mode, ``F`` (or enter) opens the schedule dialog,
``u`` clears the selected item, ``U`` clears everything after a y/n.  Arming an item that is
already armed asks first whether to replace the earlier arm (the daemon refuses a second one).
"""

from __future__ import annotations

import functools
from typing import Any

from rich.text import Text
from textual.app import ComposeResult
from textual.containers import Vertical, VerticalScroll
from textual.events import Resize
from textual.widgets import DataTable, Static

from console.dialogs import ConfirmDialog
from console.host import Console, Reply
from console.panels.failure_dialog import FailureItem, ScheduleDialog, crossing_signals, failure_items
from console.panels.failure_tables import CatalogueLayout, active_table, armed_table, catalogue_layout, history_table
from console.panels.failure_texts import arm_summary, end_text, fires_at, history_from_events, history_from_listing, trigger_text
from console.store import Store
from console.values import finite
from console.workers import start
from ftelab.client import ClientError, CommandError

POLL_S = 0.5
SYSTEMS = ("engines", "flight controls", "instruments")
LISTS = ("armed", "active")
FALLBACK_SOURCE = "the failure events this console saw"
"""Whose history it is when the daemon keeps none."""


class FailuresPanel(Vertical):
    DEFAULT_CSS = """
    FailuresPanel { height: 1fr; layout: vertical; }
    FailuresPanel #fail-left { height: auto; max-height: 50%; }
    FailuresPanel #fail-title { height: auto; padding: 0 1; }
    FailuresPanel #failure-table { height: auto; max-height: 24; }
    FailuresPanel #fail-lists { height: 1fr; padding: 0 1; }
    FailuresPanel #fail-active { height: auto; }
    FailuresPanel #fail-armed { height: auto; margin-top: 1; }
    FailuresPanel #fail-history { height: auto; margin-top: 1; }
    .-narrow FailuresPanel #failure-table { height: 1fr; max-height: 100%; }
    .-narrow FailuresPanel #fail-lists { height: 2fr; }
    .-narrow FailuresPanel #fail-armed, .-narrow FailuresPanel #fail-history { margin-top: 0; }
    """

    def __init__(self, store: Store, console: Console, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.store = store
        self.console = console
        self.items: dict[str, FailureItem] = {}
        self.listing: dict[str, list[dict[str, Any]]] = {k: [] for k in LISTS}
        self.history: list[dict[str, Any]] | None = None
        """The daemon's history of the failures (None: it keeps none; the events seen stand in)."""
        self._listing_t: float | None = None
        """Sim time the listing's countdowns refer to (they run on from it with the frames)."""
        self._built_for: tuple[tuple[str, ...], CatalogueLayout] | None = None
        self._history_shown: tuple[str, str, int, str] | None = None
        self.cat_layout: CatalogueLayout = catalogue_layout([], 160)
        self.table: DataTable[str | Text] = DataTable(id="failure-table", cursor_type="row", zebra_stripes=True)
        self.heading = Static("", id="fail-title")
        self.active_box = Static("", id="fail-active")
        self.armed_box = Static("", id="fail-armed")
        self.history_box = Static("", id="fail-history")

    def compose(self) -> ComposeResult:
        with Vertical(id="fail-left"):
            yield self.heading
            yield self.table
        with VerticalScroll(id="fail-lists"):
            yield self.active_box
            yield self.armed_box
            yield self.history_box

    def on_mount(self) -> None:
        self.reload()
        self.set_interval(POLL_S, self._poll_tick)

    def on_resize(self, event: Resize) -> None:
        self.reload()  # the columns that fit the new width (rebuilt only if they change)

    def focus_main(self) -> None:
        self.table.focus()

    # --- catalogue ------------------------------------------------------------------------
    def reload(self) -> None:
        """(Re)build the table from the catalogue (a new daemon or aircraft, or a width that
        takes other columns)."""
        items = failure_items(self.store.catalogue)
        self.items = {it.id: it for it in items}
        width = self.size.width or self.app.size.width
        self.cat_layout = catalogue_layout(items, width)
        key = (tuple(self.items), self.cat_layout)
        if key != self._built_for:
            self._built_for = key
            self._build_table(items)
        cat = self.store.catalogue
        if not cat:
            self.heading.update(Text("Not connected to a daemon yet.", style="dim"))
        elif not items:
            self.heading.update(Text.assemble(("This source offers no failures ", "bold"), f"(source: {cat.get('source', '?')})."))
        else:
            self.heading.update(Text.assemble(("Failures this aircraft offers", "bold"), ("   ↑↓ select, enter schedules", "dim")))
        self._show_listing()

    def _build_table(self, items: list[FailureItem]) -> None:
        lay = self.cat_layout
        row = self.table.cursor_row
        self.table.clear(columns=True)
        for col, width in lay.widths(items).items():
            self.table.add_column(col, key=col, width=width)
        order = {s: i for i, s in enumerate(SYSTEMS)}
        last = None
        for it in sorted(items, key=lambda it: order.get(it.system, len(SYSTEMS))):
            cells: dict[str, str | Text] = {
                "system": Text(lay.system(it.system), style="bold") if it.system != last else "",
                "id": it.id,
                "state": "",
                "item": it.label,
                "modes": lay.modes(it),
            }
            last = it.system
            self.table.add_row(*(cells[c] for c in lay.columns), key=it.id)
        if items:
            self.table.move_cursor(row=min(row, len(items) - 1))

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
        self.listing = {k: [e for e in listing.get(k) or [] if isinstance(e, dict)] for k in LISTS}
        self.history = history_from_listing(listing)
        # the countdowns refer to the daemon's sim time of the reply (older daemons: the last frame)
        given = finite(listing.get("t_s"))
        self._listing_t = given if given is not None else self._now()
        self._show_listing()

    def _now(self) -> float | None:
        return finite((self.store.latest or {}).get("t_s"))

    def update_view(self) -> None:
        """Repaint the countdowns (the app's tick while this screen is shown)."""
        self._show_listing()

    def _show_listing(self) -> None:
        style, now, values = self.cat_layout.style, self._now(), self.store.values
        t0 = self._listing_t
        self.active_box.update(active_table(self.listing["active"], self.items, style=style, listing_t=t0, now=now, values=values))
        self.armed_box.update(armed_table(self.listing["armed"], self.items, style=style, listing_t=t0, now=now, values=values))
        history, source = (
            (self.history, "from the daemon") if self.history is not None else (history_from_events(self.store.events), FALLBACK_SOURCE)
        )
        key = (style, source, len(history), str(history[-1]) if history else "")
        if key != self._history_shown:  # the history changes seldom: no repaint at every tick
            self._history_shown = key
            self.history_box.update(history_table(history, style=style, source=source))
        self._show_states()

    def _show_states(self) -> None:
        if not self.items or self.table.row_count == 0:
            return
        active = {str(e.get("id")): str(e.get("mode", "")) for e in self.listing["active"]}
        armed: dict[str, int] = {}
        for e in self.listing["armed"]:
            armed[str(e.get("id"))] = armed.get(str(e.get("id")), 0) + 1
        for fid in self.items:
            cell = self.cat_layout.state(active.get(fid), armed.get(fid, 0))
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
        self.arm({"id": it.id, "mode": it.first_mode})

    def action_schedule(self) -> None:
        it = self._item_or_say()
        if it is None:
            return

        def arm(args: dict[str, Any] | None) -> None:
            if args:
                self.arm(args)

        self.app.push_screen(ScheduleDialog(it, crossing_signals(self.store.catalogue), sim_time=self._now), arm)

    def arm(self, args: dict[str, Any]) -> None:
        """Send ``fail`` with ``args``; an item already armed asks first whether to replace it."""
        if self._existing(args["id"]):
            self._ask_replace(args)
        else:
            start(self, functools.partial(self._send_fail, args), group=f"fail-{args['id']}", exclusive=False)

    def _existing(self, fid: str) -> list[dict[str, Any]]:
        return [e for e in self.listing["armed"] if str(e.get("id")) == fid]

    def _ask_replace(self, args: dict[str, Any]) -> None:
        fid = args["id"]
        arms = "; ".join(arm_summary(e, listing_t=self._listing_t, now=self._now()) for e in self._existing(fid))

        def answer(yes: bool | None) -> None:
            if yes:
                start(self, functools.partial(self._send_fail, args, replace=True), group=f"fail-{fid}", exclusive=False)

        self.app.push_screen(ConfirmDialog("Already armed", f"{fid} is already armed ({arms}). Replace it?", yes="Replace"), answer)

    def _replace_argument(self) -> bool:
        """Whether the daemon takes ``replace`` on ``fail`` (its command list says; one that does
        not list its commands is taken at the contract's word)."""
        for c in self.store.catalogue.get("commands") or []:
            if c.get("name") == "fail":
                return any(isinstance(a, dict) and a.get("name") == "replace" for a in c.get("args") or [])
        return True

    async def _send_fail(self, args: dict[str, Any], *, replace: bool = False) -> None:
        """Arm; on a refusal, look whether the item turned out to be armed already (another
        console armed it since the last listing): then ask about replacing it."""
        if replace and not self._replace_argument():  # an older daemon: disarm the earlier arms first
            for e in self._existing(args["id"]):
                if isinstance(e.get("uid"), int):
                    await self.console.try_command("failure_disarm", uid=e["uid"])
            replace = False
        refused: list[str] = []
        sent = {**args, "replace": True} if replace else args
        result = await self.console.try_command("fail", on_error=refused.append, **sent)
        if result is None:
            await self._poll()
            if refused and not replace and self._existing(args["id"]):
                self._ask_replace(args)
            return
        self._after(result)
        self.app.notify(self._armed_text(args, result))

    def _armed_text(self, args: dict[str, Any], result: Reply) -> str:
        what = f"{args['id']} {args['mode'].replace('_', ' ')}: "
        trigger = trigger_text(args)
        if trigger.startswith("now"):
            return what + "failed now" + end_text(args)
        at = finite(result.get("fires_at_t_s"))
        if at is None:  # an older daemon: the listing's entry of this uid
            entry = next((e for e in self.listing["armed"] if e.get("uid") == result.get("uid")), None)
            at = fires_at(entry, self._listing_t) if entry else None
        fires = f", fires at t = {at:.1f} s" if at is not None else ""
        return what + f"armed ({trigger}){fires}"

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
