"""Pieces shared by the console's forms (the Loading and Environment screens and the dialogs): a
text field that keeps the FTE's keys in order, a titled row of fields, a compact drop-down, the
text of a field, and whether the console is an observer's (read-only forms)."""

from __future__ import annotations

from textual import events
from textual.binding import Binding, BindingType
from textual.containers import Horizontal
from textual.dom import DOMNode
from textual.widget import Widget
from textual.widgets import Input, Label, Select


class FieldInput(Input):
    """A text field whose keys take effect in the order they were typed.

    Textual's Input inserts a character as its key arrives but runs a bound key (backspace,
    ctrl+u, enter, or a screen's key) only once the key has bubbled up to the app, after the keys
    queued behind it (Textual issue #6605): typed fast, or bunched by an SSH link, "ctrl+u 3"
    could give "".  Here a key bound on the field itself (its editing keys, enter) runs at once,
    on this field (the focus may have moved on meanwhile); the keys of the screen bubble up as usual
    (tab is run as the app receives it: :data:`FIELD_KEYS`)."""

    async def _on_key(self, event: events.Key) -> None:
        if event.is_printable:
            return  # Input's own handler, next in the MRO, inserts it
        for binding in self._bindings.key_to_bindings.get(event.key, ()):  # noqa: SLF001 - Input's own bindings
            if not binding.priority and await self.app.run_action(binding.action, self):
                event.stop()
                event.prevent_default()
                return


FIELD_KEYS: list[BindingType] = [
    Binding("tab", "app.focus_next", "Next field", show=False, priority=True),
    Binding("shift+tab", "app.focus_previous", "Previous field", show=False, priority=True),
]
"""Tab and shift+tab in a form or dialog, run as the app receives them (priority): the keys typed
behind a tab land in the next field, not in the one the tab leaves (a bound key bubbling up to
the app runs after the keys queued behind it, Textual #6605)."""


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
