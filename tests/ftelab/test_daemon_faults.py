"""The daemon against faults of its own and hostile inputs: a command that fails changes nothing,
a fault of the physics tick freezes the simulation under an alarm instead of killing the loop."""

from __future__ import annotations

import asyncio
from collections.abc import Awaitable, Callable
from pathlib import Path

import numpy as np
import pytest

from ftelab.client import AsyncClient, CommandError
from ftelab.daemon import handlers  # noqa: F401 - binds the handlers
from ftelab.daemon.app import Daemon
from ftelab.daemon.sources import EngineSource
from sim_core.scenario import Scenario

pytestmark = pytest.mark.live  # a daemon serving on a socket, in real time


async def _until(what: str, ok: Callable[[], Awaitable[bool]], timeout: float = 10.0) -> None:
    t_end = asyncio.get_running_loop().time() + timeout
    while not await ok():
        if asyncio.get_running_loop().time() > t_end:
            raise AssertionError(f"timed out waiting for {what}")
        await asyncio.sleep(0.02)


def test_a_fault_of_the_physics_tick_freezes_under_an_alarm_until_a_reset(tmp_path: Path) -> None:
    """Oracle: the robustness contract (a fault never kills the loop silently): an exception in
    the physics tick raises the critical ``physics`` alarm, stops the simulation (status says
    so, the error is in the events) while the loop keeps ticking and publishing; a snapshot
    recall and a reset each bring it back and clear the alarm; stopping (what SIGTERM does)
    still exits 0 and removes the socket."""
    source = EngineSource("navion", Scenario())
    daemon = Daemon(source, socket_path=tmp_path / "d.sock", record_dir=tmp_path / "rec")
    real_advance = source.advance
    faults = {"left": 0}

    def advance(n: int) -> np.ndarray:
        if faults["left"]:
            faults["left"] -= 1
            raise OverflowError("math range error")
        return real_advance(n)

    source.advance = advance  # type: ignore[method-assign]
    daemon._produce = advance

    async def scenario() -> None:
        served = asyncio.create_task(daemon.serve())
        await _until("the socket", lambda: _true(daemon.socket_path.exists()))
        c = await AsyncClient.connect(daemon.socket_path, role="instructor")
        await c.subscribe(frames_hz=50.0, signals=["t_s"])
        await c.command("snapshot_save", name="good")

        async def status() -> dict:
            return await c.command("status")

        async def halted() -> bool:
            s = await status()
            return s["state"] == "stopped" and any(a["id"] == "physics" for a in s["alarms"])

        for bring_back in ({"name": "snapshot_recall", "args": {"name": "good"}}, {"name": "reset", "args": {}}):
            faults["left"] = 1
            await _until("the physics alarm", halted)
            s = await status()
            alarm = next(a for a in s["alarms"] if a["id"] == "physics")
            assert alarm["severity"] == "critical" and "OverflowError" in alarm["message"]
            events = (await c.command("events", count=50))["events"]
            assert any("OverflowError" in e["message"] and e["kind"] == "sim" for e in events)
            ticks, t_frozen = s["pacing"]["ticks"], s["t_s"]
            states = [(await c.next_frame())["state"] for _ in range(3)]  # one offered before the halt may still be on its way
            assert states[-1] == "stopped", states
            await _until("more ticks", lambda: _more(status, ticks))
            assert (await status())["t_s"] == t_frozen  # frozen: the physics does not run
            with pytest.raises(CommandError) as err:
                await c.command("run")
            assert err.value.code == "unavailable"
            await c.command(bring_back["name"], **bring_back["args"])  # type: ignore[arg-type]
            s = await status()
            assert s["state"] == "running" and not [a for a in s["alarms"] if a["id"] == "physics"]
            t0 = s["t_s"]
            await _until("time to move on", lambda: _later(status, t0))
        await c.close()
        daemon.request_stop("signal SIGTERM")
        assert await asyncio.wait_for(served, 10.0) == 0

    asyncio.run(scenario())
    assert not daemon.socket_path.exists()


async def _true(x: bool) -> bool:
    return x


async def _more(status: Callable[[], Awaitable[dict]], ticks: int) -> bool:
    return (await status())["pacing"]["ticks"] > ticks + 5


async def _later(status: Callable[[], Awaitable[dict]], t0: float) -> bool:
    return (await status())["t_s"] > t0 + 0.05


def test_a_command_that_fails_changes_nothing(tmp_path: Path) -> None:
    """Oracle: the command contract (a command that fails changes nothing): a handler that raises
    half-way (here the source's refresh after the storm was placed, as the OverflowError of a
    storm at 1e308 m did) is answered ``internal`` and the state is what it was before it: no
    storm, the physics still running."""
    source = EngineSource("navion", Scenario())
    daemon = Daemon(source, socket_path=tmp_path / "d.sock", record_dir=tmp_path / "rec")

    def broken_refresh() -> None:
        raise OverflowError("math range error")

    async def scenario() -> None:
        served = asyncio.create_task(daemon.serve())
        await _until("the socket", lambda: _true(daemon.socket_path.exists()))
        c = await AsyncClient.connect(daemon.socket_path, role="instructor")
        refresh = source.refresh
        source.refresh = broken_refresh  # type: ignore[method-assign]
        with pytest.raises(CommandError) as err:
            await c.command("storm", north_m=1000.0, east_m=0.0)
        source.refresh = refresh  # type: ignore[method-assign]
        assert err.value.code == "internal"
        got = await c.command("weather_get")
        assert got["storm"] is None
        t0 = (await c.command("status"))["t_s"]

        async def later() -> bool:
            s = await c.command("status")
            return s["state"] == "running" and s["t_s"] > t0 + 0.05

        await _until("time to move on", later)
        await c.close()
        daemon.request_stop("test over")
        assert await asyncio.wait_for(served, 10.0) == 0

    asyncio.run(scenario())


def test_the_hello_deadline_is_in_all_not_per_read(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Oracle: docs/protocol.md's hello deadline (here shortened from 10 s to 1 s): a client that
    trickles a byte of its hello every 0.3 s is dropped with a goodbye once the deadline has
    passed since it connected, not kept as long as it keeps trickling."""
    from ftelab import wire
    from ftelab.daemon import session

    monkeypatch.setattr(session, "HELLO_TIMEOUT_S", 1.0)
    daemon = Daemon(EngineSource("navion", Scenario()), socket_path=tmp_path / "d.sock", record_dir=tmp_path / "rec")

    async def scenario() -> float:
        served = asyncio.create_task(daemon.serve())
        await _until("the socket", lambda: _true(daemon.socket_path.exists()))
        loop = asyncio.get_running_loop()
        reader, writer = await asyncio.open_unix_connection(str(daemon.socket_path))
        t0 = loop.time()
        hello = wire.encode({"type": "hello", "protocol": 1})

        async def trickle() -> None:
            for i in range(len(hello) - 1):  # never the last byte
                writer.write(hello[i : i + 1])
                await asyncio.sleep(0.3)

        dribbling = asyncio.create_task(trickle())
        got = b""
        while chunk := await asyncio.wait_for(reader.read(65536), 10.0):
            got += chunk
        took = loop.time() - t0
        dribbling.cancel()
        writer.close()
        msgs = [m for m in wire.Decoder(wire.MAX_DAEMON_MESSAGE).feed(got) if isinstance(m, dict)]
        assert msgs and msgs[-1]["type"] == "goodbye" and "no hello" in msgs[-1]["reason"]
        daemon.request_stop("test over")
        assert await asyncio.wait_for(served, 10.0) == 0
        return took

    assert 0.9 < asyncio.run(scenario()) < 2.0


def test_the_tcp_token_is_compared_in_constant_time(monkeypatch: pytest.MonkeyPatch) -> None:
    """Oracle: the TCP token is a secret: it is compared with hmac.compare_digest (no early exit
    on the first differing byte); a missing or non-string token is refused."""
    import hmac

    from ftelab.daemon import session

    calls: list[tuple[bytes, bytes]] = []
    real = hmac.compare_digest

    def spy(a: bytes, b: bytes) -> bool:
        calls.append((a, b))
        return real(a, b)

    monkeypatch.setattr(session.hmac, "compare_digest", spy)
    assert session._token_ok("sesame", "sesame") and not session._token_ok("sesamf", "sesame")
    assert calls == [(b"sesame", b"sesame"), (b"sesamf", b"sesame")]
    assert not session._token_ok(None, "sesame") and not session._token_ok(1, "sesame") and not session._token_ok("x", None)


def test_a_tick_missed_while_frozen_is_counted() -> None:
    """Oracle: the pacing contract (ftelab/daemon/pacing.py): a tick that wakes more than a tick
    late is an overrun, frozen or running, and the ticks it did not wake for are counted."""
    from ftelab.daemon.pacing import Pacer

    p = Pacer(1.0 / 120.0)
    p.running = False
    p.anchor(0.0)
    p.steps_due(0.01, 0.0)  # the excused first tick after an anchor
    assert p.steps_due(8.32, 8.31) == 0
    assert p.stats.overruns == 1 and p.stats.missed_ticks == int(8.31 * 120)


def test_a_long_step_runs_in_slices_between_frames(tmp_path: Path) -> None:
    """Oracle: the run-control contract and the daemon's first rule (nothing blocks the loop): a
    step of 200 000 steps (1 667 s of flight, ~2 s of work) answers at once with the steps still
    pending, a 60 Hz observer keeps receiving frames (no gap over 0.5 s) while simulated time
    advances frozen, another step meanwhile is refused, and the step ends at exactly n dt."""
    source = EngineSource("navion", Scenario())
    daemon = Daemon(source, socket_path=tmp_path / "d.sock", record_dir=tmp_path / "rec")
    n = 200_000

    async def scenario() -> None:
        served = asyncio.create_task(daemon.serve())
        await _until("the socket", lambda: _true(daemon.socket_path.exists()))
        c = await AsyncClient.connect(daemon.socket_path, role="instructor")
        obs = await AsyncClient.connect(daemon.socket_path, role="observer")
        await obs.subscribe(frames_hz=60.0, signals=["t_s"])
        await c.command("freeze")
        t0 = (await c.command("status"))["t_s"]
        loop = asyncio.get_running_loop()
        sent = loop.time()
        reply = await c.command("step", n=n)
        assert loop.time() - sent < 0.5 and reply["pending_steps"] > 0
        with pytest.raises(CommandError) as err:
            await c.command("step", n=1)
        assert err.value.code == "unavailable" and "in progress" in err.value.message
        gaps: list[float] = []
        last: float | None = None
        seen: list[float] = []
        while (await c.command("status"))["pending_steps"] and len(seen) < 2000:
            f = await obs.next_frame()
            now = loop.time()
            if last is not None:  # between two frames (not from before the first)
                gaps.append(now - last)
            last = now
            seen.append(f["t_s"])
        # the 2 s of work in one piece left an 8 s gap; sliced, frames keep coming (0.5 s leaves
        # room for a loaded machine's scheduling)
        assert gaps and max(gaps) < 0.5, max(gaps, default=None)
        assert seen[-1] > seen[0] and (await obs.next_frame())["state"] == "frozen"
        s = await c.command("status")
        assert s["pending_steps"] == 0 and s["t_s"] == pytest.approx(t0 + n * source.dt, abs=1e-6)
        await c.close()
        await obs.close()
        daemon.request_stop("test over")
        assert await asyncio.wait_for(served, 10.0) == 0

    asyncio.run(scenario())


class _FlakyLive:
    """A source on its own clock (as X-Plane is) whose polls fail while ``failing`` is set."""

    kind = "fake"
    dt = 1.0 / 60.0
    signal_names = ("t_s",)
    reasons: dict[str, str] = {}

    def __init__(self) -> None:
        self.failing = False
        self.t = 0.0

    def poll(self) -> np.ndarray:
        if self.failing:
            raise ValueError("a packet the codec let through")
        self.t += self.dt
        return np.array([[self.t]])

    def current(self) -> np.ndarray:
        return np.array([self.t])

    def time_s(self) -> float:
        return self.t

    def describe(self) -> dict[str, object]:
        return {"source": self.kind, "dt_s": self.dt, "signals": [{"name": "t_s", "unit": "s", "meaning": ""}]}


def test_a_live_source_that_fails_is_polled_on_under_the_alarm(tmp_path: Path) -> None:
    """Oracle: the robustness contract for a source on its own clock (it cannot be reset): a poll
    that raises raises the critical physics alarm (once, the error in the events) and the
    daemon polls on; the first good poll clears the alarm and time moves again."""
    source = _FlakyLive()
    daemon = Daemon(source, socket_path=tmp_path / "d.sock", record_dir=tmp_path / "rec")  # type: ignore[arg-type]

    async def scenario() -> None:
        served = asyncio.create_task(daemon.serve())
        await _until("the socket", lambda: _true(daemon.socket_path.exists()))
        c = await AsyncClient.connect(daemon.socket_path, role="observer")

        async def alarmed() -> bool:
            return any(a["id"] == "physics" for a in (await c.command("status"))["alarms"])

        async def cleared() -> bool:
            s = await c.command("status")
            return not any(a["id"] == "physics" for a in s["alarms"]) and s["t_s"] > t0

        source.failing = True
        await _until("the physics alarm", alarmed)
        t0 = source.t
        events = (await c.command("events", count=50))["events"]
        assert sum("a packet the codec let through" in e["message"] for e in events if e["kind"] == "sim") == 1
        source.failing = False
        await _until("the alarm to clear", cleared)
        await c.close()
        daemon.request_stop("test over")
        assert await asyncio.wait_for(served, 10.0) == 0

    asyncio.run(scenario())
