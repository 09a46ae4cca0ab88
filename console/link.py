"""The console's link to the daemon: connect, subscribe, forward, and reconnect for ever.

The link runs as an asyncio worker of the app; it only posts messages (:mod:`console.messages`),
and commands go through :meth:`SimLink.command`.  Anything the daemon sends that the console does
not expect is ignored; a lost connection is reported and retried every second.
"""

from __future__ import annotations

import asyncio
import logging
from pathlib import Path
from typing import Any, Callable, Protocol

from textual.message import Message

from console.messages import DaemonMessage, FrameArrived, LinkDown, LinkUp
from ftelab.client import AsyncClient, ClientError

log = logging.getLogger(__name__)

FRAME_HZ = 30.0
RETRY_S = 1.0


class Link(Protocol):
    """What the app needs of its link: :class:`SimLink`, or a recorded stream in the tests."""

    @property
    def connected(self) -> bool: ...

    async def run(self) -> None:
        """Post the daemon's messages to the app until cancelled."""
        ...

    async def command(self, name: str, /, **args: Any) -> dict[str, Any]:
        """Run a command; raises ftelab.client.CommandError or ClientError."""
        ...


class SimLink:
    def __init__(self, socket_path: Path | None, *, role: str, post: Callable[[Message], object]) -> None:
        self.socket_path = socket_path
        self.role = role
        self._post = post
        self.client: AsyncClient | None = None
        self.connected = False
        self.attempts = 0

    async def run(self) -> None:
        """Connect and forward until cancelled."""
        while True:
            try:
                self.client = await AsyncClient.connect(self.socket_path, role=self.role, client="ftelab-console", timeout=5.0)
            except (ClientError, OSError, asyncio.TimeoutError, ValueError) as exc:
                self.attempts += 1
                self._post(LinkDown(str(exc) or type(exc).__name__, self.attempts))
                await asyncio.sleep(RETRY_S)
                continue
            self.attempts = 0
            self.connected = True
            self._post(LinkUp(self.client.welcome))
            try:
                await self.client.subscribe(frames_hz=FRAME_HZ, events=True, alarms=True)
                await asyncio.gather(self._frames(self.client), self._events(self.client))
            except (ClientError, ConnectionError, OSError, asyncio.TimeoutError) as exc:
                reason = str(exc)
            except Exception as exc:  # noqa: BLE001 - a bug here must not end the link for good
                log.exception("link to the daemon failed")
                reason = f"console link error: {exc!r}"
            else:
                reason = self.client.close_reason or "connection closed"
            self.connected = False
            try:
                await self.client.close()
            except Exception:  # noqa: BLE001 - it is gone already
                pass
            self.client = None
            self.attempts += 1
            self._post(LinkDown(reason, self.attempts))
            await asyncio.sleep(RETRY_S)

    async def _frames(self, c: AsyncClient) -> None:
        while not c.closed.is_set():
            frame = await c.next_frame()
            if isinstance(frame, dict) and isinstance(frame.get("signals"), dict):
                self._post(FrameArrived(frame))

    async def _events(self, c: AsyncClient) -> None:
        while not c.closed.is_set():
            get = asyncio.create_task(c.events.get())
            closed = asyncio.create_task(c.closed.wait())
            done, pending = await asyncio.wait({get, closed}, return_when=asyncio.FIRST_COMPLETED)
            for p in pending:
                p.cancel()
            if get in done:
                msg = get.result()
                if isinstance(msg, dict):
                    self._post(DaemonMessage(msg))
        raise ClientError(c.close_reason or "connection closed")

    async def command(self, name: str, /, **args: Any) -> dict[str, Any]:
        """Run a command; raises ftelab.client.CommandError or ClientError."""
        if self.client is None or not self.connected:
            raise ClientError("not connected to the daemon")
        return await self.client.command(name, **args)
