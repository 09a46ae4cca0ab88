"""Client library for the ftelab daemon: asynchronous (:class:`AsyncClient`, used by the console)
and blocking (:class:`Client`, used by ``ftelab ctl`` and scripts).  Sockets only: no engine.

Both speak the protocol of ``docs/protocol.md`` through the codec of :mod:`ftelab.wire`.
"""

from __future__ import annotations

import asyncio
import collections
import itertools
import socket
import time
from collections.abc import AsyncIterator, Callable, Iterator
from pathlib import Path

from ftelab import wire
from ftelab.paths import default_socket
from ftelab.wire import Message


class ClientError(Exception):
    """Cannot talk to the daemon (not running, refused, protocol error)."""


class CommandError(ClientError):
    """The daemon refused a command: ``code`` (see docs/protocol.md) and ``message``."""

    def __init__(self, code: str, message: str) -> None:
        super().__init__(f"{code}: {message}")
        self.code = code
        self.message = message


def _hello(role: str, client: str, token: str | None) -> Message:
    msg: Message = {"type": "hello", "protocol": wire.PROTOCOL_VERSION, "role": role, "client": client}
    if token is not None:
        msg["token"] = token
    return msg


def _raise_for(reply: Message) -> Message:
    if reply.get("ok"):
        result = reply.get("result")
        return result if isinstance(result, dict) else {}
    err = reply.get("error", {})
    raise CommandError(err.get("code", "error"), err.get("message", "command refused"))


class Client:
    """A blocking client.  ``with Client.connect(role="instructor") as c: c.command("freeze")``."""

    def __init__(self, sock: socket.socket, *, timeout: float = 10.0) -> None:
        self._sock = sock
        self._sock.settimeout(timeout)
        self._decoder = wire.Decoder(wire.MAX_DAEMON_MESSAGE)
        self._pending: collections.deque[Message] = collections.deque()
        self._ids = itertools.count(1)
        self.welcome: Message = {}
        self.events: collections.deque[Message] = collections.deque(maxlen=1000)
        self.alarms: collections.deque[Message] = collections.deque(maxlen=1000)
        self.goodbye: str | None = None

    @classmethod
    def connect(cls, socket_path: str | Path | None = None, *, role: str = "observer", client: str = "ftelab-client",
                tcp: tuple[str, int] | None = None, token: str | None = None, timeout: float = 10.0) -> "Client":  # fmt: skip
        try:
            if tcp is not None:
                sock = socket.create_connection(tcp, timeout=timeout)
            else:
                path = Path(socket_path) if socket_path else default_socket()
                sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
                sock.settimeout(timeout)
                sock.connect(str(path))
        except (FileNotFoundError, ConnectionRefusedError) as exc:
            where = f"{tcp[0]}:{tcp[1]}" if tcp else str(socket_path or default_socket())
            raise ClientError(f"no ftelab daemon at {where} (start one with 'ftelab daemon'): {exc.strerror or exc}") from None
        except OSError as exc:
            raise ClientError(f"cannot connect to the daemon: {exc}") from None
        c = cls(sock, timeout=timeout)
        c._send(_hello(role, client, token))
        msg = c._next(lambda m: m["type"] in ("welcome", "error", "goodbye"))
        if msg["type"] != "welcome":
            c.close()
            raise ClientError(f"the daemon refused the connection: {msg.get('message') or msg.get('reason')}")
        c.welcome = msg
        return c

    # --- plumbing --------------------------------------------------------------------
    def _send(self, msg: Message) -> None:
        try:
            self._sock.sendall(wire.encode(msg))
        except OSError as exc:
            raise ClientError(f"connection to the daemon lost: {exc}") from None

    def _read(self) -> None:
        try:
            data = self._sock.recv(262144)
        except socket.timeout:
            raise ClientError("the daemon did not answer in time") from None
        except OSError as exc:
            raise ClientError(f"connection to the daemon lost: {exc}") from None
        if not data:
            raise ClientError(f"the daemon closed the connection{': ' + self.goodbye if self.goodbye else ''}")
        for item in self._decoder.feed(data):
            if isinstance(item, wire.WireError):
                raise ClientError(f"garbled message from the daemon: {item.message}")
            self._route(item)

    def _route(self, msg: Message) -> None:
        kind = msg.get("type")
        if kind == "event":
            self.events.append(msg)
        elif kind == "alarm":
            self.alarms.append(msg)
        elif kind == "goodbye":
            self.goodbye = str(msg.get("reason", ""))
        self._pending.append(msg)

    def _next(self, want: Callable[[Message], bool]) -> Message:
        while True:
            while self._pending:
                msg = self._pending.popleft()
                if want(msg):
                    return msg
            self._read()

    # --- API -------------------------------------------------------------------------
    def command(self, name: str, /, **args: object) -> Message:
        """Run a command; returns its result or raises :class:`CommandError`."""
        cid = next(self._ids)
        self._send({"type": "command", "id": cid, "name": name, "args": args})
        reply = self._next(lambda m: (m["type"] == "reply" and m.get("id") == cid) or m["type"] == "goodbye")
        if reply["type"] == "goodbye":
            raise ClientError(f"the daemon closed the connection: {reply.get('reason')}")
        return _raise_for(reply)

    def subscribe(
        self, *, frames_hz: float = 30.0, signals: list[str] | None = None, events: bool = False, alarms: bool = False
    ) -> Message:
        msg: Message = {"type": "subscribe", "frames_hz": frames_hz, "events": events, "alarms": alarms}
        if signals is not None:
            msg["signals"] = signals
        self._send(msg)
        reply = self._next(lambda m: m["type"] in ("subscribed", "error"))
        if reply["type"] == "error":
            raise CommandError(reply.get("code", "error"), reply.get("message", ""))
        return reply

    def frames(self, count: int | None = None) -> Iterator[Message]:
        """Frames as they arrive (after :meth:`subscribe`)."""
        n = 0
        while count is None or n < count:
            yield self._next(lambda m: m["type"] == "frame")
            n += 1

    def wait_for(self, predicate: Callable[[Message], bool], timeout: float = 5.0) -> Message:
        """The first frame satisfying ``predicate(frame)`` within ``timeout`` seconds."""
        t_end = time.monotonic() + timeout
        while time.monotonic() < t_end:
            f = self._next(lambda m: m["type"] == "frame")
            if predicate(f):
                return f
        raise ClientError("no frame matched in time")

    def ping(self) -> Message:
        self._send({"type": "ping", "id": 0})
        return self._next(lambda m: m["type"] == "pong")

    def close(self) -> None:
        try:
            self._sock.sendall(wire.encode({"type": "bye"}))
        except OSError:
            pass
        self._sock.close()

    def __enter__(self) -> "Client":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


class AsyncClient:
    """An asyncio client: frames coalesce (the latest wins); replies are matched by id."""

    def __init__(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        self._reader = reader
        self._writer = writer
        self._decoder = wire.Decoder(wire.MAX_DAEMON_MESSAGE)
        self._ids = itertools.count(1)
        self._waiting: dict[int, asyncio.Future[Message]] = {}
        self._frame: Message | None = None
        self._frame_event = asyncio.Event()
        self.events: asyncio.Queue[Message] = asyncio.Queue(maxsize=10000)
        self.welcome: Message = {}
        self.closed = asyncio.Event()
        self.close_reason = ""
        self._subscribed: asyncio.Future[Message] | None = None
        self._task: asyncio.Task[None] | None = None

    @classmethod
    async def connect(cls, socket_path: str | Path | None = None, *, role: str = "observer", client: str = "ftelab-async",
                      tcp: tuple[str, int] | None = None, token: str | None = None, timeout: float = 10.0) -> "AsyncClient":  # fmt: skip
        try:
            if tcp is not None:
                reader, writer = await asyncio.wait_for(asyncio.open_connection(*tcp), timeout)
            else:
                path = Path(socket_path) if socket_path else default_socket()
                reader, writer = await asyncio.wait_for(asyncio.open_unix_connection(str(path), limit=wire.MAX_DAEMON_MESSAGE), timeout)
        except (FileNotFoundError, ConnectionRefusedError, OSError, asyncio.TimeoutError) as exc:
            raise ClientError(f"no ftelab daemon reachable: {exc}") from None
        c = cls(reader, writer)
        welcome: asyncio.Future[Message] = asyncio.get_running_loop().create_future()
        c._welcome_future = welcome
        c._task = asyncio.create_task(c._read_loop())
        c._send(_hello(role, client, token))
        try:
            c.welcome = await asyncio.wait_for(welcome, timeout)
        except asyncio.TimeoutError:
            await c.close()
            raise ClientError("the daemon did not answer the hello") from None
        except ClientError:
            await c.close()
            raise
        return c

    _welcome_future: asyncio.Future[Message] | None = None

    def _send(self, msg: Message) -> None:
        if self.closed.is_set():
            raise ClientError(f"not connected ({self.close_reason})")
        self._writer.write(wire.encode(msg))

    async def _read_loop(self) -> None:
        try:
            while True:
                data = await self._reader.read(262144)
                if not data:
                    self.close_reason = self.close_reason or "the daemon closed the connection"
                    break
                for item in self._decoder.feed(data):
                    if isinstance(item, wire.WireError):
                        continue
                    self._route(item)
        except (ConnectionError, OSError) as exc:
            self.close_reason = f"connection lost: {exc}"
        finally:
            self.closed.set()
            self._frame_event.set()
            for fut in list(self._waiting.values()) + [f for f in (self._welcome_future, self._subscribed) if f]:
                if not fut.done():
                    fut.set_exception(ClientError(self.close_reason or "connection closed"))

    def _route(self, msg: Message) -> None:
        kind = msg.get("type")
        if kind == "frame":
            self._frame = msg
            self._frame_event.set()
        elif kind == "reply":
            cid = msg.get("id")
            fut = self._waiting.pop(cid, None) if isinstance(cid, int) else None
            if fut is not None and not fut.done():
                fut.set_result(msg)
        elif kind == "welcome" and self._welcome_future and not self._welcome_future.done():
            self._welcome_future.set_result(msg)
        elif kind == "subscribed" and self._subscribed and not self._subscribed.done():
            self._subscribed.set_result(msg)
        elif kind == "error" and self._welcome_future and not self._welcome_future.done():
            self._welcome_future.set_exception(ClientError(f"the daemon refused the connection: {msg.get('message')}"))
        elif kind == "goodbye":
            self.close_reason = f"daemon said goodbye: {msg.get('reason')}"
            if not self.events.full():
                self.events.put_nowait(msg)
        elif kind in ("event", "alarm", "error", "pong") and not self.events.full():
            self.events.put_nowait(msg)

    async def command(self, name: str, /, *, timeout: float = 30.0, **args: object) -> Message:
        cid = next(self._ids)
        fut: asyncio.Future[Message] = asyncio.get_running_loop().create_future()
        self._waiting[cid] = fut
        self._send({"type": "command", "id": cid, "name": name, "args": args})
        try:
            reply = await asyncio.wait_for(fut, timeout)
        finally:
            self._waiting.pop(cid, None)
        return _raise_for(reply)

    async def subscribe(
        self, *, frames_hz: float = 30.0, signals: list[str] | None = None, events: bool = True, alarms: bool = True
    ) -> Message:
        self._subscribed = asyncio.get_running_loop().create_future()
        msg: Message = {"type": "subscribe", "frames_hz": frames_hz, "events": events, "alarms": alarms}
        if signals is not None:
            msg["signals"] = signals
        self._send(msg)
        return await asyncio.wait_for(self._subscribed, 10.0)

    async def next_frame(self) -> Message:
        """The newest frame not yet seen (frames in between are skipped)."""
        self._frame_event.clear()
        await self._frame_event.wait()
        if self._frame is None or self.closed.is_set():
            raise ClientError(self.close_reason or "connection closed")
        return self._frame

    async def frames(self) -> AsyncIterator[Message]:
        while True:
            yield await self.next_frame()

    async def close(self) -> None:
        if not self.closed.is_set():
            try:
                self._writer.write(wire.encode({"type": "bye"}))
                await asyncio.wait_for(self._writer.drain(), 1.0)
            except (ConnectionError, OSError, asyncio.TimeoutError, RuntimeError):
                pass
        self._writer.close()
        if self._task is not None:
            self._task.cancel()
            try:
                await self._task
            except (asyncio.CancelledError, Exception):  # noqa: BLE001
                pass
