"""The key footer: Textual's :class:`~textual.widgets.Footer`, rebuilt only when the keys it shows
change.

Textual rebuilds its footer (one widget per key) whenever the bindings are refreshed, which it
does at every focus change: on the Environment screen (19 keys) one Tab through the form cost
0.25-0.34 s of CPU, most of it re-mounting identical footer keys.  Moving the focus between the
fields of a form does not change the keys shown, so here the footer is rebuilt only when what it
would show (key, action, label, enabled) differs from what it shows.

At 80 columns the footer cuts its keys at the right edge; the help key goes first, so that the
one key that lists all the others is always on screen.
"""

from __future__ import annotations

from textual.app import ComposeResult
from textual.screen import Screen
from textual.widgets import Footer
from textual.widgets._footer import FooterKey

FIRST = "help"
"""The action of the key shown first (it lists the others)."""


def shown_keys(screen: Screen[object]) -> tuple[tuple[str, str, str, bool, str], ...]:
    """What the footer shows for ``screen``: (key, action, label, enabled, tooltip) of each binding
    it displays, in order."""
    return tuple(
        (key, binding.action, binding.description, enabled, tooltip)
        for key, (_node, binding, enabled, tooltip) in screen.active_bindings.items()
        if binding.show
    )


class KeyFooter(Footer):
    """A :class:`~textual.widgets.Footer` that skips rebuilding when its keys are unchanged."""

    def __init__(self) -> None:
        super().__init__()
        self._shown: tuple[tuple[str, str, str, bool, str], ...] | None = None

    def bindings_changed(self, screen: Screen[object]) -> None:
        shown = shown_keys(screen)
        if shown == self._shown and self._bindings_ready:
            return
        if screen.app.app_focus and self.is_attached and screen is self.screen:
            self._shown = shown
        super().bindings_changed(screen)

    def compose(self) -> ComposeResult:
        keys = list(super().compose())
        yield from sorted(keys, key=lambda w: not (isinstance(w, FooterKey) and w.action == FIRST))  # stable: the rest keep their order
