"""The daemon's lifecycle and its robustness against bad clients, as real processes."""

from __future__ import annotations

import json
import os
import signal
import socket
import struct
import subprocess
import sys
import time
from pathlib import Path

import msgpack
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ftelab import wire
from ftelab.client import Client, ClientError, CommandError
from tests.ftelab.daemon_helpers import DaemonProcess
from tests.helpers import ROOT, read_csv

pytestmark = pytest.mark.live  # a daemon or the ftelab command in a subprocess, in real time


@pytest.fixture(scope="module")
def daemon(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    d = DaemonProcess(tmp_path_factory.mktemp("robust"), "navion").wait_ready()
    yield d
    d.stop()


def _raw(d: DaemonProcess) -> socket.socket:
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.settimeout(5.0)
    s.connect(str(d.socket))
    return s


def _read_msgs(s: socket.socket, want: int = 1, timeout: float = 5.0) -> list[dict]:
    dec = wire.Decoder(wire.MAX_DAEMON_MESSAGE)
    out: list[dict] = []
    t_end = time.monotonic() + timeout
    while len(out) < want and time.monotonic() < t_end:
        try:
            data = s.recv(65536)
        except socket.timeout:
            break
        if not data:
            break
        out += [m for m in dec.feed(data) if isinstance(m, dict)]
    return out


def _alive(d: DaemonProcess) -> float:
    with d.client("observer") as c:
        return c.command("status")["t_s"]


def test_garbage_gets_errors_and_the_daemon_stays_up(daemon: DaemonProcess) -> None:
    """Oracle: the robustness contract: malformed msgpack, a non-map, a map without type, an
    unknown type, commands before hello, wrong field types: each answered by an error naming it;
    the connection stays usable and the daemon keeps flying."""
    s = _raw(daemon)
    s.sendall(wire.HEADER.pack(3) + b"\xc1\xc1\xc1")
    s.sendall(wire.encode({"type": "command", "id": 1, "name": "freeze", "args": {}}))  # before hello
    assert [m["code"] for m in _read_msgs(s, 2)] == ["bad_message", "hello_first"]
    s.sendall(wire.encode({"type": "hello", "protocol": 1, "role": "instructor"}))
    assert _read_msgs(s, 1)[0]["type"] == "welcome"
    s.sendall(wire.HEADER.pack(len(msgpack.packb([1, 2]))) + msgpack.packb([1, 2]))
    s.sendall(wire.encode({"no": "type"}))
    s.sendall(wire.encode({"type": "teleport"}))
    s.sendall(wire.encode({"type": "command", "id": True, "name": "freeze"}))
    s.sendall(wire.encode({"type": "command", "id": 7, "name": "step", "args": {"n": [1]}}))
    msgs = _read_msgs(s, 5)
    assert [m.get("code") or m["error"]["code"] for m in msgs] == ["bad_message"] * 4 + ["bad_args"]
    assert msgs[3]["type"] == "error" and "id" not in msgs[3]  # id true is not an id: not echoed
    s.sendall(wire.encode({"type": "command", "id": 8, "name": "status", "args": {}}))
    assert _read_msgs(s, 1)[0]["ok"] is True
    s.close()
    t0 = _alive(daemon)
    time.sleep(0.2)
    assert _alive(daemon) > t0


def test_deep_nesting_is_bad_args_and_one_log_line(daemon: DaemonProcess) -> None:
    """Oracle: docs/protocol.md's nesting limit: a command whose arguments nest 900 or 1000 levels
    deep is answered bad_args naming the limit (32 levels), not internal; a hundred of them add
    a few rate-limited log lines, no traceback; the connection and the daemon carry on."""
    s = _raw(daemon)
    s.sendall(wire.encode({"type": "hello", "protocol": 1, "role": "instructor"}))
    assert _read_msgs(s, 1)[0]["type"] == "welcome"
    log_before = daemon.text()
    for levels in (900, 1000):
        nested: object = 0
        for _ in range(levels):
            nested = [nested]
        s.sendall(wire.encode({"type": "command", "id": levels, "name": "weather", "args": {"weather": nested}}))
        (reply,) = _read_msgs(s, 1)
        assert reply["id"] == levels and reply["error"]["code"] == "bad_args" and "32 levels" in reply["error"]["message"]
    s.sendall(b"".join(wire.encode({"type": "command", "id": i, "name": "weather", "args": {"weather": nested}}) for i in range(100)))
    s.sendall(wire.encode({"type": "command", "id": "last", "name": "status"}))
    replies = _read_msgs(s, 101)
    assert [r["error"]["code"] for r in replies[:100]] == ["bad_args"] * 100 and replies[100]["id"] == "last" and replies[100]["ok"]
    added = daemon.text()[len(log_before) :]
    assert "Traceback" not in added and "RecursionError" not in added
    assert 1 <= added.count("refused a message") <= 5
    s.close()
    _alive(daemon)


def test_over_the_rate_limit_every_message_is_answered(daemon: DaemonProcess) -> None:
    """Oracle: docs/protocol.md's rate limit (200/s, bursts of 400): beyond it a command gets
    rate_limited, and so do a ping and a subscribe (an error naming it, with the ping's id):
    every message gets an answer."""
    s = _raw(daemon)
    s.sendall(wire.encode({"type": "hello", "protocol": 1}))
    assert _read_msgs(s, 1)[0]["type"] == "welcome"
    burst = [wire.encode({"type": "ping", "id": i}) for i in range(500)]
    s.sendall(b"".join(burst) + wire.encode({"type": "subscribe", "frames_hz": 0.0}))
    msgs = [m for m in _read_msgs(s, 501) if m["type"] != "frame"]
    assert len(msgs) == 501
    limited = [m for m in msgs if m.get("code") == "rate_limited"]
    assert limited and msgs[-1]["code"] == "rate_limited" and "subscribe" in msgs[-1]["message"]
    assert {m["id"] for m in msgs if m["type"] == "pong"} | {m["id"] for m in limited[:-1]} == set(range(500))
    s.close()


def test_huge_message_is_refused(daemon: DaemonProcess) -> None:
    """Oracle: the size limit (64 KiB): a bigger message is refused by its length prefix (before
    it is read) and that connection is closed; others are unaffected."""
    s = _raw(daemon)
    s.sendall(wire.encode({"type": "hello", "protocol": 1}))
    _read_msgs(s, 1)
    s.sendall(struct.pack(">I", 10_000_000) + b"x" * 1000)
    msgs = _read_msgs(s, 2)
    assert msgs[0]["code"] == "too_large" and msgs[-1]["type"] == "goodbye"
    s.close()
    _alive(daemon)


def test_disconnect_mid_message(daemon: DaemonProcess) -> None:
    """Oracle: robustness: half a message then a hang-up leaves the daemon running."""
    s = _raw(daemon)
    s.sendall(wire.encode({"type": "hello", "protocol": 1})[:5])
    s.close()
    s = _raw(daemon)
    s.sendall(wire.encode({"type": "hello", "protocol": 1}) + wire.encode({"type": "command", "id": 1, "name": "status"})[:9])
    s.close()
    _alive(daemon)


def test_wrong_protocol_version(daemon: DaemonProcess) -> None:
    """Oracle: the versioned handshake: another protocol version is refused with bad_version."""
    s = _raw(daemon)
    s.sendall(wire.encode({"type": "hello", "protocol": 99}))
    msgs = _read_msgs(s, 2)
    assert msgs[0]["code"] == "bad_version" and msgs[1]["type"] == "goodbye"
    s.close()


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow])
@given(junk=st.lists(st.binary(min_size=0, max_size=300), min_size=1, max_size=5))
def test_random_bytes_never_hurt(daemon: DaemonProcess, junk: list[bytes]) -> None:
    """Oracle: robustness (property): whatever bytes a client sends after hello, the daemon
    answers the next status command of another client."""
    s = _raw(daemon)
    try:
        s.sendall(wire.encode({"type": "hello", "protocol": 1, "role": "instructor"}))
        for chunk in junk:
            s.sendall(chunk)
    except OSError:
        pass
    finally:
        s.close()
    _alive(daemon)


def test_stuck_client_does_not_slow_the_others(daemon: DaemonProcess) -> None:
    """Oracle: the slow-client contract: a client that subscribes at 500 Hz and never reads is
    not allowed to stall the loop: the others keep receiving frames in real time and, once its
    socket buffer is full, its frames are dropped (counted), not queued."""
    s = _raw(daemon)
    s.sendall(wire.encode({"type": "hello", "protocol": 1, "client": "stuck"}))
    s.sendall(wire.encode({"type": "subscribe", "frames_hz": 500.0}))
    with daemon.client("observer") as c:
        c.subscribe(frames_hz=20.0, signals=["t_s"])
        frames = list(c.frames(30))
        span = frames[-1]["t_s"] - frames[0]["t_s"]
        assert 1.2 < span < 1.8
        clients = c.command("status")["clients"]
    stuck = [x for x in clients if x["name"].startswith("stuck")]
    assert stuck and stuck[0]["frames_dropped"] > 10
    s.close()


def test_tcp_needs_the_token(tmp_path: Path) -> None:
    """Oracle: docs/protocol.md: the optional TCP listener is on loopback only and refuses a
    hello without the token."""
    port = _free_port()
    d = DaemonProcess(
        tmp_path,
        "nesc_brick",
        "--scenario",
        str(ROOT / "tests/check_cases/nesc_case02.toml"),
        "--tcp-port",
        str(port),
        "--tcp-token",
        "sesame",
    ).wait_ready()
    try:
        with pytest.raises(ClientError, match="token"):
            Client.connect(tcp=("127.0.0.1", port))
        with Client.connect(tcp=("127.0.0.1", port), token="sesame") as c:
            assert c.command("status")["source"] == "engine"
        assert (d.socket.parent / "tcp-token").read_text().strip() == "sesame"
        assert oct(os.lstat(d.socket.parent / "tcp-token").st_mode & 0o777) == "0o600"
    finally:
        assert d.stop() == 0


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_sigterm_flushes_tells_clients_and_cleans_up(tmp_path: Path) -> None:
    """Oracle: the lifecycle contract: on SIGTERM the recording is completed (sidecar status
    'complete'), connected clients get a goodbye, the socket is removed and the exit status is 0."""
    d = DaemonProcess(tmp_path, "c310").wait_ready()
    rec = d.record_dir / "term.csv"
    c = d.client("instructor")
    c.command("record_start", path=rec.name)
    time.sleep(0.5)
    assert d.stop(signal.SIGTERM) == 0
    with pytest.raises(ClientError):
        while True:
            c._read()
    assert c.goodbye and "SIGTERM" in c.goodbye
    assert not d.socket.exists()
    meta = json.loads(rec.with_suffix(".json").read_text())
    assert meta["status"] == "complete" and meta["rows"] == len(read_csv(rec)["t_s"]) > 30


def test_kill_9_loses_at_most_a_second(tmp_path: Path) -> None:
    """Oracle: the recording contract: after kill -9 the CSV holds everything up to at most one
    second before the kill (rows are flushed four times a second)."""
    d = DaemonProcess(tmp_path, "c310").wait_ready()
    rec = d.record_dir / "kill.csv"
    with d.client("instructor") as c:
        c.command("record_start", path=rec.name)
        t_start = c.command("status")["t_s"]
        time.sleep(2.0)
        t_kill = c.command("status")["t_s"]
    d.proc.kill()
    d.proc.wait()
    t = read_csv(rec)["t_s"]
    assert t[0] == pytest.approx(t_start, abs=0.05)
    assert t[-1] > t_kill - 1.0
    d.stop()


def test_stale_socket_is_replaced_and_a_second_daemon_refused(tmp_path: Path) -> None:
    """Oracle: the lifecycle contract: a socket file left by a dead daemon is removed at start;
    a second daemon on a live socket refuses to start, saying why, and exits non-zero."""
    stale = tmp_path / "d.sock"
    s = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    s.bind(str(stale))
    s.close()  # bound, never listening: what a crashed daemon leaves
    assert stale.exists()
    d = DaemonProcess(tmp_path, "navion").wait_ready()
    try:
        env = dict(os.environ, FTELAB_SOCKET=str(d.socket))
        second = subprocess.run(
            [sys.executable, "-m", "ftelab", "daemon", "navion"], env=env, capture_output=True, text=True, timeout=120, cwd=ROOT
        )
        assert second.returncode == 1 and "another ftelab daemon is running" in second.stderr
        _alive(d)
        assert oct(os.stat(d.socket).st_mode & 0o777) == "0o600"
        assert oct(os.stat(d.socket.parent).st_mode & 0o777) == "0o700"
    finally:
        d.stop()


def test_replay_serves_a_recording(tmp_path: Path) -> None:
    """Oracle: the replay contract: the same protocol serves the recorded values (as recorded),
    with freeze, seek and time scale; commands that would change the aircraft are unavailable."""
    src = DaemonProcess(tmp_path, "navion", name="src").wait_ready()
    rec = src.record_dir / "flight.csv"
    with src.client("instructor") as c:
        c.command("record_start", path=rec.name)
        time.sleep(1.5)
        c.command("record_stop")
    src.stop()
    cols = read_csv(rec)
    d = DaemonProcess(tmp_path, "--replay", str(rec), name="replay").wait_ready()
    try:
        with d.client("instructor") as c:
            assert c.welcome["catalogue"]["source"] == "replay"
            c.command("freeze")
            got = c.command("seek", t_s=float(cols["t_s"][50]))
            assert got["t_s"] == pytest.approx(cols["t_s"][50])
            c.subscribe(frames_hz=50.0, signals=["t_s", "alt_msl_m"])
            f = next(c.frames(1))
            assert f["signals"]["alt_msl_m"] == pytest.approx(cols["alt_msl_m"][50])
            with pytest.raises(CommandError) as err:
                c.command("loading", cg_x_mac=0.3)
            assert err.value.code == "unavailable"
            c.command("run")
            time.sleep(0.3)
            assert c.command("status")["t_s"] > cols["t_s"][50] + 0.1
    finally:
        d.stop()


def test_shutdown_command(tmp_path: Path) -> None:
    """Oracle: the lifecycle contract, by command: the daemon stops cleanly, exit status 0."""
    d = DaemonProcess(tmp_path, "navion").wait_ready()
    with d.client("instructor") as c:
        c.command("shutdown")
    assert d.proc.wait(10) == 0 and not d.socket.exists()
    d.stop()
