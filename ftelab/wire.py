"""The daemon's wire protocol: a pure (sans-I/O) codec and the message vocabulary.

Framing: every message is a msgpack map preceded by its length as a 4-byte big-endian unsigned
integer.  The length prefix lets a receiver refuse an oversized message before buffering it and
resynchronise after a malformed one.  Every map has a ``type`` key; the full specification (every
message, every field, every error code) is ``docs/protocol.md``.

* :func:`encode` turns a message (a dict) into bytes;
* :class:`Decoder` is fed bytes as they arrive and returns what they complete: decoded messages,
  or :class:`WireError` items for frames that were too large or not msgpack maps (the stream stays
  usable after either);
* :func:`check_client_message` validates a decoded message from a client.

No sockets here: the daemon (``ftelab.daemon``) and the client library (``ftelab.client``) do I/O.
"""

from __future__ import annotations

import math
import struct
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import msgpack

PROTOCOL_VERSION = 1
HEADER = struct.Struct(">I")
MAX_CLIENT_MESSAGE = 64 * 1024
"""Largest message a client may send (bytes, after the length prefix)."""
MAX_DAEMON_MESSAGE = 4 * 1024 * 1024
"""Largest message the daemon sends (the catalogue is the biggest)."""
MAX_DEPTH = 32
"""Deepest nesting of maps and lists a client message may have (the message itself is level 1;
the weather map, the deepest the commands take, needs 5).  Checked right after decoding, before
anything walks the message (a thousand levels would exhaust Python's recursion in a repr)."""
MAX_ID_LEN = 64
"""Longest string id of a command or a ping (characters)."""

Message = dict[str, Any]
"""A decoded message: a msgpack map whose fields (docs/protocol.md) a receiver checks before use."""

ROLES = ("observer", "instructor")
CLIENT_TYPES = ("hello", "subscribe", "command", "ping", "bye")
DAEMON_TYPES = ("welcome", "subscribed", "frame", "reply", "event", "alarm", "pong", "error", "goodbye")

# Error codes (replies and protocol errors); docs/protocol.md explains each.
BAD_MESSAGE = "bad_message"
TOO_LARGE = "too_large"
NOT_HELLO = "hello_first"
BAD_VERSION = "bad_version"
BAD_TOKEN = "bad_token"
UNKNOWN_COMMAND = "unknown_command"
BAD_ARGS = "bad_args"
FORBIDDEN = "forbidden"
RATE_LIMITED = "rate_limited"
OUT_OF_LIMITS = "out_of_limits"
NOT_FOUND = "not_found"
UNAVAILABLE = "unavailable"
SIM_ERROR = "sim_error"
TRIM_FAILED = "trim_failed"
INTERNAL = "internal"


@dataclass(frozen=True)
class WireError:
    """A malformed or refused message: what the receiver reports instead of a message."""

    code: str
    message: str


class ProtocolViolation(Exception):
    """A decoded message that does not follow the protocol (carries the error code)."""

    def __init__(self, code: str, message: str) -> None:
        super().__init__(message)
        self.code = code
        self.message = message


def _default(obj: object) -> object:
    # numpy scalars and arrays reach the encoder from the engine; send plain numbers and lists
    tolist = getattr(obj, "tolist", None)
    if callable(tolist):
        return tolist()
    raise TypeError(f"cannot encode {type(obj).__name__}")


def encode(message: Mapping[str, object]) -> bytes:
    """One framed message."""
    body: bytes = msgpack.packb(message, use_bin_type=True, default=_default)
    return HEADER.pack(len(body)) + body


class Decoder:
    """Incremental decoder: ``feed(data)`` returns the messages (dicts) and errors completed."""

    def __init__(self, max_message: int = MAX_CLIENT_MESSAGE) -> None:
        self.max_message = max_message
        self._buf = bytearray()
        self._skip = 0  # bytes of an oversized frame still to discard

    @property
    def buffered(self) -> int:
        return len(self._buf)

    def feed(self, data: bytes) -> list[Message | WireError]:
        out: list[Message | WireError] = []
        self._buf += data
        while True:
            if self._skip:
                n = min(self._skip, len(self._buf))
                del self._buf[:n]
                self._skip -= n
                if self._skip:
                    return out
            if len(self._buf) < HEADER.size:
                return out
            (length,) = HEADER.unpack_from(self._buf)
            if length > self.max_message:
                del self._buf[: HEADER.size]
                self._skip = length
                out.append(WireError(TOO_LARGE, f"message of {length} bytes exceeds the {self.max_message}-byte limit"))
                continue
            if len(self._buf) < HEADER.size + length:
                return out
            body = bytes(self._buf[HEADER.size : HEADER.size + length])
            del self._buf[: HEADER.size + length]
            out.append(_unpack(body))


def _unpack(body: bytes) -> Message | WireError:
    try:
        obj = msgpack.unpackb(body, raw=False, strict_map_key=True)
    except Exception as exc:  # msgpack raises several types for garbage: all are "not msgpack"
        return WireError(BAD_MESSAGE, f"not a msgpack message ({type(exc).__name__})")
    if not isinstance(obj, dict):
        return WireError(BAD_MESSAGE, f"a message must be a msgpack map, got {type(obj).__name__}")
    if not isinstance(obj.get("type"), str):
        return WireError(BAD_MESSAGE, "a message needs a string 'type'")
    return obj


def depth(obj: object, limit: int = MAX_DEPTH) -> int:
    """How deeply maps and lists nest in ``obj`` (a scalar is 0, ``{}`` is 1), counted without
    recursion and only up to ``limit + 1`` (deeper is not looked at)."""
    deepest = 0
    todo: list[tuple[object, int]] = [(obj, 1)]
    while todo:
        x, level = todo.pop()
        if not isinstance(x, (dict, list)):
            continue
        deepest = max(deepest, level)
        if level > limit:
            return deepest
        todo.extend((v, level + 1) for v in (x.values() if isinstance(x, dict) else x))
    return deepest


def is_id(v: object) -> bool:
    """A command's or a ping's id: an integer (not a bool) or a string of at most :data:`MAX_ID_LEN`."""
    return (isinstance(v, int) and not isinstance(v, bool)) or (isinstance(v, str) and len(v) <= MAX_ID_LEN)


def check_client_message(msg: Message) -> Message:
    """Validate a decoded client message; raises :class:`ProtocolViolation`.  Returns it."""
    kind = msg["type"]
    if depth(msg) > MAX_DEPTH:
        code = BAD_ARGS if kind == "command" and is_id(msg.get("id")) else BAD_MESSAGE
        raise ProtocolViolation(code, f"a {kind} message may nest maps and lists at most {MAX_DEPTH} levels deep")
    if kind not in CLIENT_TYPES:
        raise ProtocolViolation(BAD_MESSAGE, f"unknown message type {kind!r}; clients send {', '.join(CLIENT_TYPES)}")
    if kind == "hello":
        if not isinstance(msg.get("protocol"), int) or isinstance(msg.get("protocol"), bool):
            raise ProtocolViolation(BAD_MESSAGE, "hello needs an integer 'protocol'")
        if msg.get("role", "observer") not in ROLES:
            raise ProtocolViolation(BAD_MESSAGE, f"role must be one of {', '.join(ROLES)}")
        for key in ("client", "token"):
            if key in msg and not isinstance(msg[key], str):
                raise ProtocolViolation(BAD_MESSAGE, f"hello '{key}' must be a string")
    elif kind == "subscribe":
        hz = msg.get("frames_hz", 0.0)
        if isinstance(hz, bool) or not isinstance(hz, (int, float)) or not math.isfinite(hz) or not 0.0 <= hz <= 1000.0:
            raise ProtocolViolation(BAD_MESSAGE, "subscribe 'frames_hz' must be a number in 0..1000")
        sig = msg.get("signals")
        if sig is not None and (not isinstance(sig, list) or not all(isinstance(s, str) for s in sig)):
            raise ProtocolViolation(BAD_MESSAGE, "subscribe 'signals' must be a list of signal names (or absent for all)")
        for key in ("events", "alarms"):
            if key in msg and not isinstance(msg[key], bool):
                raise ProtocolViolation(BAD_MESSAGE, f"subscribe '{key}' must be true or false")
    elif kind == "command":
        if not is_id(msg.get("id")):
            raise ProtocolViolation(BAD_MESSAGE, f"a command needs an 'id': an integer or a string of at most {MAX_ID_LEN} characters")
        if not isinstance(msg.get("name"), str):
            raise ProtocolViolation(BAD_MESSAGE, "a command needs a string 'name'")
        if not isinstance(msg.get("args", {}), dict):
            raise ProtocolViolation(BAD_MESSAGE, "command 'args' must be a map")
    elif kind == "ping" and "id" in msg and not is_id(msg["id"]):
        raise ProtocolViolation(BAD_MESSAGE, f"ping 'id' must be an integer or a string of at most {MAX_ID_LEN} characters")
    return msg


CommandId = int | str
"""A command's id, echoed in its reply."""


def ok_reply(command_id: CommandId, result: Mapping[str, object] | None = None) -> dict[str, object]:
    return {"type": "reply", "id": command_id, "ok": True, "result": result or {}}


def error_reply(command_id: CommandId | None, code: str, message: str) -> dict[str, object]:
    return {"type": "reply", "id": command_id, "ok": False, "error": {"code": code, "message": message}}
