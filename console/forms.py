"""Pieces shared by the console's forms (the Loading and Environment screens and the dialogs): a
text field that keeps the FTE's keys in order, a titled row of fields, a compact drop-down, the
text of a field, and whether the console is an observer's (read-only forms)."""

from __future__ import annotations

from textual import events
from textual.containers import Horizontal
from textual.dom import DOMNode
from textual.widget import Widget
from textual.widgets import Input, Label, Select


class FieldInput(Input):
    """A text field whose keys take effect in the order they were typed.

    Textual's Input inserts a character as its key arrives but runs a bound key (backspace,
    ctrl+u, enter, or a screen's key) only once the key has bubbled up to the app, after the keys
    queued behind it (Textual issue #6605): typed fast, or bunched by an SSH link, "ctrl+u 3"
    could give "" and "tab 3" a 3 in the field before.  Here a key the field does not insert runs
    its binding at once, as the app would have run it (the same chain, from this field up)."""

    async def _on_key(self, event: events.Key) -> None:
        if event.is_printable:
            return  # Input's own handler, next in the MRO, inserts it
        if await self.app._check_bindings(event.key):  # noqa: SLF001 - the app's binding lookup, run in order
            event.stop()
            event.prevent_default()


def drop_down(options: list[tuple[str, str]], value: str, *, id: str | None = None, classes: str | None = None) -> Select[str]:
    """A compact drop-down of (label, value) ``options`` without a blank entry, on ``value`` if it
    is offered (else the first)."""
    values = [v for _, v in options]
    return Select(options, value=value if value in values else values[0], allow_blank=False, compact=True, id=id, classes=classes)


def form_row(title: str, *fields: Widget, kind: str = "") -> Horizontal:
    """A one-line row: the title, then the fields; ``kind`` classes it ``k-<kind>`` (rows shown or
    hidden together)."""
    return Horizontal(Label(title), *fields, classes=f"frow {'k-' + kind if kind else ''}")


def field_text(node: DOMNode, ident: str) -> str:
    """What the field ``#ident`` under ``node`` holds: an Input's text, a drop-down's value ('' for
    another widget)."""
    w = node.query_one(f"#{ident}")
    return str(w.value) if isinstance(w, (Input, Select)) else ""


READ_ONLY_NOTE = "observer: read-only"
"""What a form or dialog of an observer's console says about itself (its fields take no edits)."""


def read_only(app: object) -> bool:
    """Whether the console ``app`` is an observer's (the role the daemon granted, in its store):
    then its forms and dialogs show values and take no edits, since nothing they would send can
    change the flight."""
    store = getattr(app, "store", None)
    return getattr(store, "role", "instructor") != "instructor"
