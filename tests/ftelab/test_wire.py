"""The wire codec (sans-I/O): framing, round trips, garbage."""

from __future__ import annotations

import msgpack
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from ftelab import wire

values = st.recursive(
    st.none() | st.booleans() | st.integers(-(2**62), 2**62) | st.floats(allow_nan=False) | st.text(max_size=20),
    lambda children: st.lists(children, max_size=5) | st.dictionaries(st.text(max_size=10), children, max_size=5),
    max_leaves=30,
)


@settings(max_examples=300, deadline=None)
@given(body=st.dictionaries(st.text(max_size=10), values, max_size=8), cuts=st.lists(st.integers(0, 400), max_size=6))
def test_round_trip_in_any_pieces(body: dict, cuts: list[int]) -> None:
    """Oracle: the framing definition: a message encoded and fed back in arbitrary pieces decodes
    to itself (or, lacking a string type, to a bad_message error), and nothing is left over."""
    msg = dict(body, type="frame")
    data = wire.encode(msg) * 2
    dec = wire.Decoder(wire.MAX_DAEMON_MESSAGE)
    out = []
    last = 0
    for c in sorted(set(min(c, len(data)) for c in cuts)) + [len(data)]:
        out += dec.feed(data[last:c])
        last = c
    assert out == [msg, msg] and dec.buffered == 0


@settings(max_examples=500, deadline=None)
@given(junk=st.binary(max_size=200))
def test_garbage_yields_errors_not_exceptions(junk: bytes) -> None:
    """Oracle: the codec contract: any byte string produces messages or WireError items, never
    an exception; a valid message after a complete garbage frame still decodes."""
    dec = wire.Decoder()
    items = dec.feed(wire.HEADER.pack(len(junk)) + junk)
    assert len(items) == 1
    assert isinstance(items[0], (dict, wire.WireError))
    good = {"type": "ping", "id": 3}
    assert dec.feed(wire.encode(good)) == [good]


def test_oversized_frames_are_skipped() -> None:
    """Oracle: the size limit: an oversized frame is reported from its length alone and skipped
    even when it arrives in pieces; the stream resynchronises on the next frame."""
    dec = wire.Decoder(max_message=100)
    big = wire.HEADER.pack(1000) + b"z" * 1000
    items = dec.feed(big[:50]) + dec.feed(big[50:]) + dec.feed(wire.encode({"type": "bye"}))
    assert isinstance(items[0], wire.WireError) and items[0].code == "too_large"
    assert items[1:] == [{"type": "bye"}]


@pytest.mark.parametrize(
    "msg, text",
    [
        ({"type": "hello"}, "integer 'protocol'"),
        ({"type": "hello", "protocol": 1, "role": "admin"}, "role must be one of"),
        ({"type": "subscribe", "frames_hz": -1}, "0..1000"),
        ({"type": "subscribe", "signals": "alt"}, "list of signal names"),
        ({"type": "command", "name": "freeze"}, "needs an 'id'"),
        ({"type": "command", "id": True, "name": "freeze"}, "needs an 'id': an integer or a string"),
        ({"type": "command", "id": "x" * 65, "name": "freeze"}, "at most 64 characters"),
        ({"type": "command", "id": 1.5, "name": "freeze"}, "needs an 'id'"),
        ({"type": "ping", "id": True}, "ping 'id' must be"),
        ({"type": "command", "id": 1, "name": "x", "args": [1]}, "'args' must be a map"),
        ({"type": "shout"}, "unknown message type"),
    ],
)
def test_client_message_validation(msg: dict, text: str) -> None:
    """Oracle: docs/protocol.md's message definitions."""
    with pytest.raises(wire.ProtocolViolation, match=text):
        wire.check_client_message(msg)


def test_ids_are_integers_or_short_strings() -> None:
    """Oracle: docs/protocol.md's command: an id is an int or a string of at most 64 characters."""
    for ok in (0, -3, 2**40, "a", "x" * 64):
        assert wire.check_client_message({"type": "command", "id": ok, "name": "status"})["id"] == ok


@pytest.mark.parametrize("levels", [33, 900, 1000])
def test_deep_nesting_is_refused_at_the_door(levels: int) -> None:
    """Oracle: docs/protocol.md's nesting limit (32 levels): a command nested deeper, however deep
    (a thousand levels once ran into Python's recursion limit in a repr), decodes and is refused
    bad_args naming the limit, without recursion; other messages bad_message; 32 levels pass."""
    nested: object = 0
    for _ in range(levels - 2):
        nested = [nested]
    cmd = {"type": "command", "id": 1, "name": "weather", "args": {"weather": nested}}
    for item in wire.Decoder().feed(wire.encode(cmd)):
        if isinstance(item, wire.WireError):  # msgpack's own stack limit (1024 levels) refuses it first
            assert levels > 1000 and item.code == "bad_message"
            continue
        with pytest.raises(wire.ProtocolViolation, match="at most 32 levels") as err:
            wire.check_client_message(item)
        assert err.value.code == "bad_args"
    with pytest.raises(wire.ProtocolViolation) as err:
        wire.check_client_message({"type": "subscribe", "signals": nested})
    assert err.value.code == "bad_message"
    ok: object = 0
    for _ in range(30):
        ok = [ok]
    assert wire.depth({"type": "command", "args": {"x": ok}}) == 32
    wire.check_client_message({"type": "command", "id": 1, "name": "x", "args": {"x": ok}})


def test_numpy_values_are_sent_as_numbers() -> None:
    """Oracle: msgpack has no numpy types: arrays and scalars go as lists and numbers."""
    import numpy as np

    msg = {"type": "frame", "a": np.float64(1.5), "b": np.arange(3)}
    assert msgpack.unpackb(wire.encode(msg)[4:]) == {"type": "frame", "a": 1.5, "b": [0, 1, 2]}
