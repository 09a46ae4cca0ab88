"""What the screens' panels ask of the app that hosts them (:class:`console.app.ConsoleApp`):
daemon commands, sent and reported, and whether their screen is shown on a live link.

The panels receive the app as this protocol, so they depend on these few calls and not on the
app's module (which imports them)."""

from __future__ import annotations

from typing import Any, Callable, Protocol

Reply = dict[str, Any]
"""A daemon reply: a msgpack map (read its parts with :mod:`console.values`)."""
Then = Callable[[Reply | None], object]
"""Called with a command's reply (None when refused or not sent); it may return an awaitable."""


class Console(Protocol):
    @property
    def active_tab(self) -> str:
        """The id of the screen shown (:data:`console.keys.TABS`)."""
        ...

    @property
    def live(self) -> bool:
        """Whether the link to the daemon is up."""
        ...

    async def send(self, name: str, /, **args: Any) -> Reply:
        """Send a command and wait for the reply (raises CommandError / ClientError)."""
        ...

    def command(self, name: str, /, *, done: str | None = None, then: Then | None = None, **args: Any) -> None:
        """Send a command in the background; say what happened (``done``) or why it was refused."""
        ...

    async def try_command(
        self, name: str, /, *, done: str | None = None, on_error: Callable[[str], object] | None = None, **args: Any
    ) -> Reply | None:
        """Send a command and wait: the reply, or None once the refusal is shown (``on_error`` hears it too)."""
        ...

    def check_action(self, action: str, parameters: tuple[object, ...]) -> bool | None:
        """Whether a key's action runs now (True), is greyed (None) or belongs to another screen (False)."""
        ...
