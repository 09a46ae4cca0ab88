"""Pieces shared by the console's forms (the Environment screen and the dialogs): a titled row of
fields, a compact drop-down, and the text of a field."""

from __future__ import annotations

from textual.containers import Horizontal
from textual.dom import DOMNode
from textual.widget import Widget
from textual.widgets import Input, Label, Select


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
