"""Every command of the daemon's registry, fuzzed with values its schema refuses.

Generated from :data:`ftelab.daemon.commands.REGISTRY`, so a command added later is fuzzed too:
for each argument, values of the wrong type, out of its range, NaN and infinities, huge numbers,
over-long strings and lists, and nesting a thousand levels deep; and an argument no command has.

Oracle: docs/protocol.md's contract for bad input: every one is refused with a clear error code
(never ``internal``), and changes nothing: with the simulation frozen, the status (time, loading,
failures, weather, recording, snapshots, controls) and the signals of the frames are the same
after all of them as before.  Afterwards the daemon still paces (sim time against wall time once
running) and a subscriber still gets frames.  ``pytest --long`` runs ten times the examples.
"""

from __future__ import annotations

import math
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import msgpack
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ftelab import wire
from ftelab.client import Client, CommandError
from ftelab.daemon.commands import REGISTRY
from ftelab.daemon.schema import MAX_NUMBERS, MAX_STRING, MAX_STRINGS, Arg
from tests.ftelab.daemon_helpers import DaemonProcess

pytestmark = pytest.mark.live  # a daemon in a subprocess, in real time

EXAMPLES = 1500
CHECK_EVERY = 25
"""The status is compared with the one before every this many refused calls."""
STATE_KEYS = ("state", "t_s", "time_scale", "recording", "snapshots", "controls_source", "loading", "failures", "weather")
"""The parts of ``status`` that a refused command must leave as they were (not the pacing, the
clients, the uptime or the pacing alarm, which move on their own)."""
REFUSED = {"bad_args", "bad_request", "bad_message", "too_large", "unknown_command", "unavailable", "forbidden", "not_found"}


def nested(depth: int, leaf: object = 1.0) -> object:
    v: object = leaf
    for i in range(depth):
        v = [v] if i % 2 else {"x": v}
    return v


INT = st.integers(min_value=-(2**63), max_value=2**63 - 1)
"""What msgpack can carry."""
NON_FINITE = st.sampled_from([math.nan, math.inf, -math.inf])
HUGE = st.sampled_from([1e308, -1e308, 2.0**1023, 2**63 - 1, -(2**63)])  # msgpack's widest integers
DEEP = st.integers(min_value=64, max_value=400).map(nested)
"""Nesting our own encoder can write; deeper is sent as raw bytes (:func:`deep_command`)."""
WRONG_SHAPE = st.one_of(st.lists(st.floats(), max_size=3), st.dictionaries(st.text(max_size=5), INT, max_size=3))
TEXT = st.text(max_size=12)


def deep_command(cid: int, name: str, arg: str, depth: int) -> bytes:
    """A framed command whose argument ``arg`` is ``depth`` one-element arrays deep, written byte
    by byte (msgpack's packer stops at 511 levels; a hostile client need not)."""
    pack = msgpack.packb
    deep = b"\x91" * depth + pack(1.0)
    body = (
        b"\x84" + pack("type") + pack("command") + pack("id") + pack(cid) + pack("name") + pack(name)
        + pack("args") + b"\x81" + pack(arg) + deep
    )  # fmt: skip
    return wire.HEADER.pack(len(body)) + body


def out_of_range(a: Arg) -> st.SearchStrategy[object]:
    parts: list[st.SearchStrategy[object]] = []
    if a.lo is not None:
        parts.append(st.floats(max_value=a.lo, exclude_max=True, allow_nan=False, allow_infinity=False).filter(lambda x: x < a.lo))  # type: ignore[operator]
    if a.hi is not None:
        parts.append(st.floats(min_value=a.hi, exclude_min=True, allow_nan=False, allow_infinity=False).filter(lambda x: x > a.hi))  # type: ignore[operator]
    return st.one_of(*parts) if parts else HUGE


def bad_values(a: Arg) -> st.SearchStrategy[object]:
    """Values the schema of ``a`` refuses."""
    common = st.one_of(DEEP, WRONG_SHAPE) if a.kind not in ("map", "numbers", "mass_map", "strings") else DEEP
    if a.kind == "number":
        return st.one_of(
            common, NON_FINITE, out_of_range(a), HUGE if a.lo is None or a.hi is None else out_of_range(a), TEXT, st.booleans()
        )
    if a.kind == "integer":
        lo = int(a.lo) if a.lo is not None else None
        hi = int(a.hi) if a.hi is not None else None
        beyond = [st.integers(min_value=-(2**63), max_value=lo - 1)] if lo is not None else []
        beyond += [st.integers(min_value=hi + 1, max_value=2**63 - 1)] if hi is not None else []
        return st.one_of(
            common, NON_FINITE, st.floats(allow_nan=False).filter(lambda x: x != int(x) if math.isfinite(x) else True), TEXT, *beyond
        )
    if a.kind == "string":
        wrong = [st.text(min_size=1, max_size=12).filter(lambda s: s not in a.choices)] if a.choices else []
        return st.one_of(common, INT, st.floats(), st.booleans(), st.just("x" * (a.max_chars + 1)), *wrong)
    if a.kind == "strings":
        return st.one_of(
            common, TEXT, INT, st.just([]), st.lists(st.one_of(INT, st.just(""), st.just("x" * (MAX_STRING + 1))), min_size=1, max_size=3),
            st.just(["t_s"] * (MAX_STRINGS + 1)),
        )  # fmt: skip
    if a.kind == "bool":
        return st.one_of(common, INT, TEXT, st.floats())
    if a.kind == "numbers":
        return st.one_of(
            common, TEXT, INT,
            st.lists(st.one_of(NON_FINITE, TEXT), min_size=1, max_size=4),
            st.lists(st.just(0.5), min_size=MAX_NUMBERS + 1, max_size=MAX_NUMBERS + 4),
        )  # fmt: skip
    if a.kind == "mass_map":
        return st.one_of(
            common, TEXT, st.lists(st.floats(), max_size=3),
            st.dictionaries(TEXT, st.one_of(NON_FINITE, HUGE, st.floats(max_value=-1e-3), TEXT), min_size=1, max_size=3),
        )  # fmt: skip
    # a map (the weather): whatever it holds is checked by the engine's own parser
    return st.one_of(common, TEXT, INT, st.lists(INT, max_size=3), st.dictionaries(st.just("no_such_key"), INT, min_size=1))


def bad_call(name: str) -> st.SearchStrategy[dict[str, object]]:
    """The arguments of one call of ``name`` that its schema refuses: one argument bad (the others
    left out), or an argument that the command does not have."""
    spec = REGISTRY[name]
    unknown = st.just({"no_such_argument": 1.0})
    if not spec.args:
        return unknown
    one_bad = st.sampled_from(spec.args).flatmap(lambda a: bad_values(a).map(lambda v: {a.name: v}))
    return st.one_of(unknown, one_bad)


CALLS = st.sampled_from(sorted(REGISTRY)).flatmap(lambda n: bad_call(n).map(lambda args: (n, args)))


def state_of(c: Client) -> dict[str, Any]:
    st_ = c.command("status")
    return {k: st_.get(k) for k in STATE_KEYS}


def one_frame(c: Client) -> dict[str, Any]:
    return next(iter(c.frames(1)))


@pytest.fixture(scope="module")
def daemon(tmp_path_factory: pytest.TempPathFactory) -> Iterator[DaemonProcess]:
    d = DaemonProcess(tmp_path_factory.mktemp("fuzz"), "navion", "--no-joystick").wait_ready()
    yield d
    d.stop()


class Pool:
    """Instructor clients taken in turn (the daemon limits each client's message rate)."""

    def __init__(self, socket: Path, n: int = 6) -> None:
        self.clients = [Client.connect(socket, role="instructor", client=f"fuzz-{i}") for i in range(n)]
        self.k = 0

    def next(self) -> Client:
        self.k += 1
        return self.clients[(self.k // 40) % len(self.clients)]

    def close(self) -> None:
        for c in self.clients:
            c.close()


def test_every_command_refuses_what_its_schema_refuses_and_changes_nothing(daemon: DaemonProcess, request: pytest.FixtureRequest) -> None:
    examples = EXAMPLES * (10 if request.config.getoption("--long") else 1)
    watcher = Client.connect(daemon.socket, client="fuzz-watcher")
    pool = Pool(daemon.socket)
    try:
        with Client.connect(daemon.socket, role="instructor", client="fuzz-setup") as c:
            c.command("freeze")
            before = state_of(c)
        watcher.subscribe(frames_hz=5.0)
        signals_before = one_frame(watcher)["signals"]
        seen: list[tuple[str, str]] = []
        recent: list[str] = []

        @settings(max_examples=examples, deadline=None, database=None, suppress_health_check=list(HealthCheck))
        @given(CALLS)
        def refused(call: tuple[str, dict[str, object]]) -> None:
            name, args = call
            c = pool.next()
            try:
                reply = c.command(name, **args)
            except CommandError as exc:
                assert exc.code in REFUSED, f"{name} {args!r:.300}: {exc.code}: {exc.message}"
                assert exc.message, f"{name}: a refusal without a message"
                seen.append((name, exc.code))
                recent.append(f"{name} {args!r:.120}")
                if len(recent) >= CHECK_EVERY:  # the culprit is among the last few calls
                    now = state_of(c)
                    assert now == before, (recent, {k: (before[k], now[k]) for k in STATE_KEYS if before[k] != now[k]})
                    recent.clear()
                return
            raise AssertionError(f"{name} {args!r:.300} was accepted: {reply!r:.300}")

        refused()
        # a thousand levels deep, in an argument of every command (or one it lacks)
        raw = pool.clients[0]
        for k, name in enumerate(sorted(REGISTRY)):
            spec = REGISTRY[name]
            arg = spec.args[0].name if spec.args else "no_such_argument"
            cid = 10_000_000 + k
            raw._sock.sendall(deep_command(cid, name, arg, 1000))  # noqa: SLF001 - bytes our encoder will not write
            # refused as a command (a reply with its id) or as a message (an error without one)
            reply = raw._next(lambda m, cid=cid: m.get("type") == "error" or (m.get("type") == "reply" and m.get("id") == cid))  # noqa: SLF001
            code = reply.get("code") if reply["type"] == "error" else (reply.get("error") or {}).get("code")
            assert reply.get("ok") is not True and code in REFUSED, (name, reply)
        with Client.connect(daemon.socket, role="instructor", client="fuzz-check") as c:
            after = state_of(c)
            assert after == before, {k: (before[k], after[k]) for k in STATE_KEYS if before[k] != after[k]}
            assert one_frame(watcher)["signals"] == signals_before  # frozen: the very same values
            assert len({n for n, _ in seen}) == len(REGISTRY), sorted(set(REGISTRY) - {n for n, _ in seen})
            # running again, the daemon paces (sim time keeps up with wall time) and a new
            # subscriber gets frames that move on
            c.command("run")
            t0, w0 = c.command("status")["t_s"], time.monotonic()
            with Client.connect(daemon.socket, client="fuzz-after") as fresh:
                fresh.subscribe(frames_hz=10.0)
                first = one_frame(fresh)["t_s"]
                time.sleep(2.0)
                t1, w1 = c.command("status")["t_s"], time.monotonic()
                assert (t1 - t0) / (w1 - w0) == pytest.approx(1.0, abs=0.15)
                assert max(f["t_s"] for f in fresh.frames(10)) > first
    finally:
        pool.close()
        watcher.close()
