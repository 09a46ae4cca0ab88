"""The tables of the Failures screen, sized from their content: the catalogue's columns (which fit,
in full or short words), the active and armed failures, and the history.

The catalogue is a DataTable whose columns are chosen here for the width the screen has (every
column at 160 columns; short mode names and fewer columns at 80, never a word cut to its first
letters).  The lists are Rich tables whose mode column never wraps or shrinks: the trigger and
the texts that may be long wrap instead.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

from rich.console import Group, RenderableType
from rich.table import Table
from rich.text import Text

from console.panels.failure_dialog import FailureItem
from console.panels.failure_texts import (
    SYSTEM_SHORT,
    WHAT_STYLES,
    Style,
    active_times,
    jam_fallback,
    mode_name,
    mode_text,
    pending_text,
    t_text,
    trigger_text,
)

CELL_PAD = 2
"""A DataTable cell's padding (one each side)."""
SCROLLBAR = 2
MAX_ARMED = 9
"""The most arms of one item the state column makes room for (``armed ×9``)."""
HISTORY_ROWS = 200


@dataclass(frozen=True)
class CatalogueLayout:
    """Which catalogue columns are shown and in which words (:func:`catalogue_layout`)."""

    style: Style
    columns: tuple[str, ...]

    def system(self, system: str) -> str:
        return SYSTEM_SHORT.get(system, system) if self.style == "short" else system

    def modes(self, item: FailureItem) -> str:
        return ", ".join(mode_name(m, self.style) for m in item.modes)

    def state(self, active_mode: str | None, n_armed: int) -> Text:
        """The state cell: ``FAILED jam`` (``FAILED`` only in the short style, the Active list
        has the rest), ``armed ×2``, ``ok``."""
        if active_mode is not None:
            words = "FAILED" if self.style == "short" else f"FAILED {mode_name(active_mode)}"
            return Text(f" {words} ", style="bold white on red")
        if n_armed:
            return Text(f"armed ×{n_armed}", style="bold yellow")
        return Text("ok", style="dim")

    def widths(self, items: Sequence[FailureItem]) -> dict[str, int]:
        """Each shown column's width: its longest text (header included), so none is cut."""
        cells: dict[str, list[str]] = {
            "system": ["system", *(self.system(it.system) for it in items)],
            "id": ["id", *(it.id for it in items)],
            "state": ["state", f"armed ×{MAX_ARMED}", *(self.state(m, 0).plain for it in items for m in it.modes)],
            "item": ["item", *(it.label for it in items)],
            "modes": ["modes", *(self.modes(it) for it in items)],
        }
        return {c: max(len(s) for s in cells[c]) for c in self.columns}

    def total(self, items: Sequence[FailureItem]) -> int:
        return sum(w + CELL_PAD for w in self.widths(items).values()) + SCROLLBAR


LAYOUTS = (
    CatalogueLayout("full", ("system", "id", "state", "item", "modes")),
    CatalogueLayout("short", ("system", "id", "state", "item", "modes")),
    CatalogueLayout("short", ("system", "id", "state", "modes")),
    CatalogueLayout("short", ("id", "state", "modes")),
)
"""From the most to the least said: the first that fits the width is taken."""


def catalogue_layout(items: Sequence[FailureItem], width: int) -> CatalogueLayout:
    """The first layout of :data:`LAYOUTS` whose columns fit ``width`` (the last one otherwise)."""
    return next((lay for lay in LAYOUTS if lay.total(items) <= width), LAYOUTS[-1])


def _table() -> Table:
    return Table(expand=True, box=None, padding=(0, 1), show_edge=False)


def active_table(
    active: Sequence[Mapping[str, Any]],
    items: Mapping[str, FailureItem],
    *,
    style: Style,
    listing_t: float | None,
    now: float | None,
    values: Mapping[str, float],
) -> RenderableType:
    head = Text(f" ACTIVE ({len(active)}) ", style="bold white on red") if active else Text("Active: none", style="bold")
    if not active:
        return head
    t = _table()
    t.add_column("id", style="bold red", no_wrap=True)
    t.add_column("mode", style="red", no_wrap=True)
    t.add_column("since", no_wrap=True)
    t.add_column("ends", ratio=1)
    for e in active:
        since, ends = active_times(e, listing_t=listing_t, now=now)
        t.add_row(str(e.get("id")), mode_text(jam_fallback(e, values), items, style), since, ends)
    return Group(head, t)


def armed_table(
    armed: Sequence[Mapping[str, Any]],
    items: Mapping[str, FailureItem],
    *,
    style: Style,
    listing_t: float | None,
    now: float | None,
    values: Mapping[str, float],
) -> RenderableType:
    head = Text(f" ARMED ({len(armed)}) ", style="bold black on yellow") if armed else Text("Armed: none", style="bold")
    if not armed:
        return head
    a = _table()
    a.add_column("#", justify="right", style="dim", no_wrap=True)
    a.add_column("id", style="bold yellow", no_wrap=True)
    a.add_column("mode", no_wrap=True)
    if style == "full":
        a.add_column("trigger", ratio=1)
        a.add_column("when it fires", ratio=1)
    else:  # narrow: the trigger above its state, each on a line of its own
        a.add_column("trigger, when it fires", ratio=1)
    for e in armed:
        trigger, pending = trigger_text(e), pending_text(e, listing_t=listing_t, now=now, values=values)
        texts = [trigger, pending] if style == "full" else [f"{trigger}\n{pending}"]
        a.add_row(str(e.get("uid", "")), str(e.get("id")), mode_text(e, items, style), *texts)
    return Group(head, a)


def history_table(history: Sequence[Mapping[str, Any]], *, style: Style, source: str) -> RenderableType:
    """Newest first (the top of the box is what happened last); ``source`` says whose it is."""
    head = Text.assemble(("History", "bold"), (f"  newest first, {source}", "dim"))
    if not history:
        return Group(head, Text("nothing armed, fired or cleared yet", style="dim"))
    h = _table()
    h.add_column("t", justify="right", no_wrap=True)
    h.add_column("what", no_wrap=True)
    if style == "full":
        h.add_column("#", justify="right", style="dim", no_wrap=True)
    h.add_column("id", style="bold", no_wrap=True)
    h.add_column("detail", ratio=1)
    for e in list(history)[::-1][:HISTORY_ROWS]:
        t = e.get("t_s")
        what = str(e.get("what"))
        row: list[str | Text] = [t_text(t) if isinstance(t, (int, float)) else "", Text(what, style=WHAT_STYLES.get(what, ""))]
        if style == "full":
            uid = e.get("uid")
            row.append(str(uid) if isinstance(uid, int) else "")
        detail = str(e.get("detail") or mode_name(str(e.get("mode", ""))))
        row += [str(e.get("id", "")), detail]
        h.add_row(*row)
    return Group(head, h)
