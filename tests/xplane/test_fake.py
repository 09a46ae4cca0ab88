"""The fake X-Plane on its own, seen through a raw UDP client (the codec, itself checked against
real X-Plane datagrams in test_vectors.py, builds the requests and reads the replies): the
version's header quirks, RREF keyed per client with freq 0 unsubscribing, X-Plane's limits (148
requests a frame, 183 pairs a datagram, one reply a frame), DREF writability, the reverse
mappings of failures, weather and loading into its flight model, VEHX, RPOS, the beacon,
garbage, restart and silence, and the command line."""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import math
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import AsyncIterator
from typing import Any

import pytest

from sim_core.environment.turbulence import TurbulenceSpec
from sim_core.environment.weather import CloudLayer, WeatherSpec, weather_to_mapping
from sim_core.environment.wind import WindLayer, WindProfile
from sim_core.simulation import Simulation
from xplane import facts
from xplane.catalogue import load_catalogue
from xplane.codec import decode, encode
from xplane.fake import FakeXPlane, free_port
from xplane.messages import Becn, Dref, RposReply, RposRequest, RrefReply, RrefRequest, Vehx, f32

pytestmark = pytest.mark.live  # UDP sockets on loopback, in real time

VERSIONS = (10, 11, 12)
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


@pytest.fixture(scope="module")
def sim() -> Simulation:
    return Simulation("c310")


@contextlib.asynccontextmanager
async def running(sim: Simulation, version: int = 12, **kw: Any) -> AsyncIterator[FakeXPlane]:
    fake = FakeXPlane(version=version, port=0, sim=sim, **kw)
    await fake.start()
    try:
        yield fake
    finally:
        await fake.close()


class Client:
    """A bare UDP peer: sends what it is given, queues what it receives."""

    def __init__(self) -> None:
        self.q: asyncio.Queue[bytes] = asyncio.Queue()
        self.transport: Any = None

    async def open(self) -> Client:
        q = self.q

        class P(asyncio.DatagramProtocol):
            def datagram_received(self, data: bytes, addr: Any) -> None:
                q.put_nowait(data)

        self.transport, _ = await asyncio.get_running_loop().create_datagram_endpoint(P, local_addr=("127.0.0.1", 0))
        return self

    @property
    def addr(self) -> tuple[str, int]:
        return tuple(self.transport.get_extra_info("sockname")[:2])  # type: ignore[return-value]

    def send(self, data: bytes, port: int) -> None:
        self.transport.sendto(data, ("127.0.0.1", port))

    async def recv(self, timeout_s: float = 1.0) -> bytes | None:
        try:
            return await asyncio.wait_for(self.q.get(), timeout_s)
        except TimeoutError:
            return None

    def drain(self) -> list[bytes]:
        out = []
        while not self.q.empty():
            out.append(self.q.get_nowait())
        return out

    def close(self) -> None:
        self.transport.close()


@contextlib.asynccontextmanager
async def client() -> AsyncIterator[Client]:
    c = await Client().open()
    try:
        yield c
    finally:
        c.close()


def rref(freq: int, index: int, path: str) -> bytes:
    return encode(RrefRequest(freq_hz=freq, index=index, dataref=path))


def pairs(data: bytes) -> dict[int, float]:
    m = decode(data, direction="from_xplane")
    assert isinstance(m, RrefReply)
    return dict(m.values)


ELEVATION = "sim/flightmodel/position/elevation"


# ------------------------------------------------------------------------------------------ RREF
@pytest.mark.parametrize("version", VERSIONS)
async def test_rref_replies_carry_the_versions_header(sim: Simulation, version: int) -> None:
    """Oracle: facts.py header_byte.RREF.* (sourced: S4 commit 81fcd81 'RREFO' on XP10, 'RREF,'
    on XP11, the XP12.1.1 vector) and the note (values float32, the index sent back)."""
    async with running(sim, version) as fake, client() as c:
        c.send(rref(10, 7, ELEVATION), fake.port)
        data = await c.recv()
    assert data is not None and data[:5] == (b"RREFO" if version == 10 else b"RREF,")
    got = pairs(data)
    assert set(got) == {7} and got[7] == pytest.approx(sim.signals()["alt_msl_m"], abs=0.5)


async def test_subscriptions_are_per_client_and_freq_zero_ends_them(sim: Simulation) -> None:
    """Oracle: the note section 9 (keyed by client address and index; freq 0 deletes; a new path on
    a key replaces the old one): two clients with the same index get their own datarefs."""
    async with running(sim) as fake, client() as a, client() as b:
        a.send(rref(30, 1, ELEVATION), fake.port)
        b.send(rref(30, 1, "sim/flightmodel/weight/m_total"), fake.port)
        ra, rb = await a.recv(), await b.recv()
        assert ra is not None and rb is not None
        assert pairs(ra)[1] == pytest.approx(sim.signals()["alt_msl_m"], abs=0.5)
        assert pairs(rb)[1] == pytest.approx(sim.signals()["mass_kg"], abs=0.1)
        a.send(rref(30, 1, "sim/flightmodel/weight/m_total"), fake.port)  # same key, new path
        await asyncio.sleep(0.1)
        a.drain()
        ra = await a.recv()
        assert ra is not None and pairs(ra)[1] == pytest.approx(sim.signals()["mass_kg"], abs=0.1)
        a.send(rref(0, 1, "sim/flightmodel/weight/m_total"), fake.port)
        await asyncio.sleep(0.1)
        a.drain()
        assert await a.recv(0.2) is None
        assert await b.recv(0.2) is not None
        assert len(fake.subscriptions) == 1


async def test_unknown_dataref_is_answered_with_zero_or_not_at_all(sim: Simulation) -> None:
    """Oracle: fact rref_unknown_dataref (UNVERIFIED) names the two possibilities; the fake does
    each on request."""
    async with running(sim) as fake, client() as c:
        c.send(rref(20, 3, "sim/fake/nothing"), fake.port)
        data = await c.recv()
        assert data is not None and pairs(data) == {3: 0.0}
    async with running(sim, unknown_dataref="silent") as fake, client() as c:
        c.send(rref(20, 3, "sim/fake/nothing"), fake.port)
        assert await c.recv(0.3) is None


async def test_only_148_requests_are_taken_in_a_frame(sim: Simulation) -> None:
    """Oracle: the note section 1 / facts max_rref_requests_per_frame (X-Plane queues about 148
    RREF requests a frame): 200 at once leave 148 subscriptions and 52 dropped."""
    async with running(sim, frame_hz=2.0) as fake, client() as c:
        for i in range(200):  # straight into the fake: all within one frame
            fake.handle_datagram(rref(1, i, ELEVATION), c.addr)
        assert len(fake.subscriptions) == facts.fact("max_rref_requests_per_frame") == 148
        assert fake.dropped_requests == 52


async def test_a_reply_holds_at_most_183_pairs(sim: Simulation) -> None:
    """Oracle: the note section 1 / facts max_rref_pairs (183 pairs per datagram, a 1500-byte MTU):
    200 due values go out as 183 + 17 pairs."""
    async with running(sim, frame_hz=20.0) as fake, client() as c:
        for i in range(100):
            fake.handle_datagram(rref(20, i, f"sim/flightmodel/weight/m_fuel[{i % 4}]"), c.addr)
        await asyncio.sleep(0.06)  # the next frame takes the next 100
        for i in range(100, 200):
            fake.handle_datagram(rref(20, i, f"sim/flightmodel/weight/m_fuel[{i % 4}]"), c.addr)
        await asyncio.sleep(0.15)
        sizes = {len(d) for d in c.drain()}
    assert 5 + 8 * 183 in sizes and 5 + 8 * 17 in sizes and max(sizes) == 5 + 8 * 183


async def test_reply_rate_is_capped_by_the_rate_limit_and_the_frame(sim: Simulation) -> None:
    """Oracle: the note (RREF replies at most once a frame) and the fake's stated rate limit: 200 Hz
    asked of a 40 Hz-limited fake gives 40/s; of a 30 fps one 30/s (+/- 15 %, over 1 s)."""
    async with running(sim, rate_limit_hz=40.0) as a, running(sim, frame_hz=30.0) as b, client() as ca, client() as cb:
        ca.send(rref(200, 1, ELEVATION), a.port)
        cb.send(rref(200, 1, ELEVATION), b.port)
        await asyncio.sleep(0.1)
        ca.drain(), cb.drain()
        await asyncio.sleep(1.0)
        na, nb = len(ca.drain()), len(cb.drain())
    assert 34 <= na <= 46, na
    assert 25 <= nb <= 35, nb


# ------------------------------------------------------------------------------------------ DREF
@pytest.mark.parametrize("version", VERSIONS)
async def test_dref_applies_only_to_writable_datarefs(sim: Simulation, version: int) -> None:
    """Oracle: the catalogue's writable flags (DataRefs.txt y/n): m_total is read-only, the yoke
    ratio writable (and reaches the pilot input), an unknown dataref is ignored."""
    async with running(sim, version) as fake, client() as c:
        m_total = fake.store["sim/flightmodel/weight/m_total"]
        c.send(encode(Dref(value=5.0, dataref="sim/flightmodel/weight/m_total")), fake.port)
        c.send(encode(Dref(value=0.25, dataref="sim/cockpit2/controls/yoke_pitch_ratio")), fake.port)
        c.send(encode(Dref(value=1.0, dataref="sim/fake/nothing")), fake.port)
        await asyncio.sleep(0.1)
        assert fake.store["sim/flightmodel/weight/m_total"] == pytest.approx(m_total, abs=0.1)
        assert fake.sim.signals()["stick_pitch"] == 0.25
        assert "sim/fake/nothing" not in fake.store
        assert await c.recv(0.05) is None  # DREF is never answered
        assert fake.apply_write("sim/operation/failures/rel_engfla1", 6.7) and fake.store["sim/operation/failures/rel_engfla1"] == 6.0


@pytest.mark.parametrize("version", VERSIONS)
async def test_failure_datarefs_become_our_failures(sim: Simulation, version: int) -> None:
    """Oracle: the catalogue's failure mapping (xplane/datarefs/xpNN.toml), inverted: every failure
    the c310 offers and the version can carry out, written as its datarefs, becomes that failure
    (mode and parameters) in the fake's flight model, and its clear writes end it."""
    cat = load_catalogue(version)
    async with running(sim, version) as fake:
        defs = fake.sim.failure_defs
        tried = 0
        for (fid, mode), fm in cat.failures.items():
            ids = [f"engine.{n}" for n in (1, 2)] if fid == "engine.{n}" else [fid]
            for real in ids:
                if fm.unsupported is not None or real not in defs or mode not in defs[real].modes:
                    continue
                params: dict[str, float] = {p: v for p, (v, _) in fm.requires.items()}
                for direction in (1.0, -1.0) if fm.positive else (None,):
                    p = params | ({"direction": direction} if direction is not None else {})
                    for path, value in cat.failure_writes(real, mode, p):
                        assert fake.apply_write(path, value)
                    active = fake.sim.failures.active[real].spec
                    assert (active.mode, active.params) == (mode, p), (real, mode)
                    for path, value in cat.failure_writes(real, mode, p, clear=True):
                        fake.apply_write(path, value)
                    assert real not in fake.sim.failures.active
                    tried += 1
        assert tried >= (9 if version < 12 else 20)


def _weather(version: int) -> WeatherSpec:
    layers = [WindLayer(1500.0, math.radians(300.0), 20.0), WindLayer(4000.0, math.radians(320.0), 30.0)]
    if version == 12:
        layers.append(WindLayer(8000.0, math.radians(330.0), 45.0))  # XP12: 13 region levels
    return WeatherSpec(
        wind=WindProfile(layers=tuple(layers), surface=WindLayer(0.0, math.radians(270.0), 8.0)),
        turbulence=TurbulenceSpec(intensity="light"),
        isa_dev_k=5.0,
        qnh_pa=100500.0,
        visibility_m=8000.0,
        precipitation="moderate",
        clouds=(CloudLayer(900.0, 1500.0, "scattered"), CloudLayer(3000.0, 3600.0, "overcast")),
        thunderstorm=0 if version == 12 else 1,
    )


@pytest.mark.parametrize("version", VERSIONS)
async def test_weather_datarefs_become_our_weather(sim: Simulation, version: int) -> None:
    """Oracle: the catalogue's weather writes (the forward mapping, tested in test_catalogue.py)
    inverted: a weather written as XP10/11 layers or XP12 region arrays comes back as the same
    WeatherSpec in the fake's flight model (float32 and unit round trips aside)."""
    cat = load_catalogue(version)
    spec = _weather(version)
    async with running(sim, version) as fake:
        for path, value in cat.weather_writes(weather_to_mapping(spec), ground_msl_m=0.0):
            assert fake.apply_write(path, f32(value)), path
        await asyncio.sleep(0.05)  # applied at the next frame
        got = fake.sim.weather.spec
    assert got.wind.surface is not None and spec.wind.surface is not None
    assert got.wind.surface.speed_mps == pytest.approx(8.0, rel=1e-5) and got.wind.surface.from_rad == pytest.approx(
        math.radians(270.0), rel=1e-5
    )
    assert len(got.wind.layers) == len(spec.wind.layers)
    for a, b in zip(got.wind.layers, spec.wind.layers, strict=True):
        assert (a.alt_m, a.from_rad, a.speed_mps) == pytest.approx((b.alt_m, b.from_rad, b.speed_mps), rel=1e-5)
    assert got.turbulence.intensity == "light"
    assert got.isa_dev_k == pytest.approx(5.0, abs=1e-3) and got.qnh_pa == pytest.approx(100500.0, rel=1e-5)
    assert got.visibility_m == pytest.approx(8000.0, rel=1e-5) and got.precipitation == "moderate"
    assert [(c.base_m, c.tops_m, c.cover) for c in got.clouds] == [(c.base_m, c.tops_m, c.cover) for c in spec.clouds]
    assert got.thunderstorm == spec.thunderstorm


@pytest.mark.parametrize("version", VERSIONS)
async def test_loading_datarefs_change_mass_and_cg(sim: Simulation, version: int) -> None:
    """Oracle: mass balance (fuel and payload add their masses) and the definition of % MAC (an aft
    CG shift of d metres is d / MAC more aft); the payload spreads over the stations in proportion."""
    cat = load_catalogue(version)
    async with running(sim, version) as fake:
        s = fake.sim
        m0, fuel0 = s.signals()["mass_kg"], s.signals()["fuel_kg"]
        pay0 = s.current_loading()["payload_kg"]
        for path, value in cat.loading_writes(fuel_kg=[60.0, 50.0, 40.0, 30.0], payload_kg=sum(pay0.values()) * 1.5):
            assert fake.apply_write(path, value)
        assert list(s.current_loading()["fuel_kg"].values()) == pytest.approx([60.0, 50.0, 40.0, 30.0])
        pay = s.current_loading()["payload_kg"]
        assert all(pay[k] == pytest.approx(1.5 * v) for k, v in pay0.items())
        assert s.signals()["mass_kg"] == pytest.approx(m0 - fuel0 + 180.0 + 0.5 * sum(pay0.values()), abs=1e-6)
        cg0 = s.cg_x_mac
        for path, value in cat.loading_writes(cg_offset_m=0.1):
            fake.apply_write(path, value)
        assert s.cg_x_mac == pytest.approx(cg0 + 0.1 / s.profile.geometry.mac_m, abs=1e-9)
        if version == 12:
            fake.apply_write("sim/flightmodel2/misc/cg_offset_z_mac", 30.0)
            assert s.cg_x_mac == pytest.approx(0.30, abs=1e-9)


# ------------------------------------------------------------------------------- VEHX and RPOS
async def test_vehx_freezes_the_flight_model_and_places_the_aircraft(sim: Simulation) -> None:
    """Oracle: the note sections 2 and 8 (VEHX: p, lat, lon, ele m MSL, true psi, theta, phi;
    'turns off that plane's physics'); override_planepath[0] = 0 gives it back."""
    async with running(sim, 11) as fake, client() as c:
        c.send(
            encode(Vehx(aircraft=0, lat_deg=0.05, lon_deg=-0.03, ele_msl_m=1500.0, psi_true_deg=180.0, theta_deg=2.0, phi_deg=-5.0)),
            fake.port,
        )
        await asyncio.sleep(0.1)
        assert fake.visual
        t = fake.sim.time_s
        st = fake.store
        pos = "sim/flightmodel/position/"
        assert (st[pos + "latitude"], st[pos + "longitude"], st[pos + "elevation"]) == (0.05, -0.03, 1500.0)
        assert (st[pos + "true_psi"], st[pos + "true_theta"], st[pos + "true_phi"]) == (180.0, 2.0, -5.0)
        await asyncio.sleep(0.1)
        assert fake.sim.time_s == t and st[pos + "latitude"] == 0.05
        c.send(encode(Dref(value=0.0, dataref="sim/operation/override/override_planepath[0]")), fake.port)
        await asyncio.sleep(0.15)
        assert not fake.visual and fake.sim.time_s > t
        s = fake.sim.signals()
        assert s["alt_msl_m"] == pytest.approx(1500.0, abs=3.0) and s["lat_deg"] == pytest.approx(0.05, abs=1e-3)
        assert s["psi_rad"] == pytest.approx(math.pi, abs=0.05)


async def test_rpos_reply_puts_lon_before_lat(sim: Simulation) -> None:
    """Oracle: the note section 2 (RPOS reply: 'RPOS4', lon before lat, theta before psi, 69 bytes)."""
    async with running(sim, 11) as fake, client() as c:
        c.send(encode(RposRequest(rate_hz=10)), fake.port)
        data = await c.recv()
        assert data is not None and data[:5] == b"RPOS4" and len(data) == 69
        m = decode(data, direction="from_xplane")
        assert isinstance(m, RposReply)
        s = fake.sim.signals()
        assert m.lat_deg == pytest.approx(s["lat_deg"], abs=1e-4) and m.lon_deg == pytest.approx(s["lon_deg"], abs=1e-6)
        assert m.ele_msl_m == pytest.approx(s["alt_msl_m"], abs=0.5) and m.theta_deg == pytest.approx(
            math.degrees(s["theta_rad"]), abs=0.01
        )
        c.send(encode(RposRequest(rate_hz=0)), fake.port)


# --------------------------------------------------------------------------------- the beacon
@pytest.mark.parametrize("version", VERSIONS)
async def test_beacon_says_who_and_where(sim: Simulation, version: int) -> None:
    """Oracle: the note sections 2 and 9 (BECN 1.1 on XP10, 1.2 with the RakNet port 49010 from
    11.50; host 1 = X-Plane, role 1 = master; version xxyyzz; the receive port)."""
    bp = free_port()
    got: asyncio.Queue[bytes] = asyncio.Queue()

    class P(asyncio.DatagramProtocol):
        def datagram_received(self, data: bytes, addr: Any) -> None:
            got.put_nowait(data)

    tr, _ = await asyncio.get_running_loop().create_datagram_endpoint(P, local_addr=("127.0.0.1", bp))
    try:
        async with running(sim, version, beacon_port=bp, beacon_period_s=0.1) as fake:
            data = await asyncio.wait_for(got.get(), 2.0)
    finally:
        tr.close()
    m = decode(data, direction="from_xplane")
    assert isinstance(m, Becn) and data[:5] == b"BECN\0"
    assert (m.major, m.minor, m.host, m.role, m.port) == (1, 1 if version == 10 else 2, 1, 1, fake.port)
    assert m.version == {10: 105101, 11: 115501, 12: 120100}[version] and m.xplane_major == version
    assert m.raknet_port == (None if version == 10 else 49010)


# ------------------------------------------------------------------------ garbage and liveness
async def test_garbage_is_counted_and_ignored(sim: Simulation) -> None:
    """Oracle: docs/architecture.md (a malformed packet is logged and dropped, never fatal)."""
    junk = [b"", b"RR", b"RREF\0" + b"\0" * 10, b"DREF\0" + b"\xff" * 509, b"XXXX\0abc", os.urandom(600), b"VEHX\0" + b"\0" * 44]
    async with running(sim) as fake, client() as c:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as raw:  # asyncio does not send empty datagrams
            for d in junk:
                raw.sendto(d, ("127.0.0.1", fake.port))
        await asyncio.sleep(0.05)
        c.send(rref(20, 1, ELEVATION), fake.port)
        assert await c.recv() is not None
        assert fake.garbage == len(junk)


async def test_restart_forgets_subscriptions_and_pause_is_silent(sim: Simulation) -> None:
    """Oracle: the brief's test hooks: restart() = X-Plane restarting (subscriptions gone, its clock
    from 0), pause_replies(s) = silence for s seconds with the subscriptions kept."""
    async with running(sim) as fake, client() as c:
        c.send(rref(30, 1, "sim/time/total_running_time_sec"), fake.port)
        assert await c.recv() is not None
        fake.pause_replies(0.3)
        await asyncio.sleep(0.02)
        c.drain()
        t0 = time.monotonic()
        assert await c.recv(0.2) is None
        assert await c.recv(1.0) is not None and time.monotonic() - t0 >= 0.25
        fake.restart()
        await asyncio.sleep(0.05)
        c.drain()
        assert await c.recv(0.2) is None
        c.send(rref(30, 1, "sim/time/total_running_time_sec"), fake.port)
        data = await c.recv()
        assert data is not None and pairs(data)[1] < 0.5


# --------------------------------------------------------------------------------- command line
def test_cli_parses_and_exits_cleanly_on_sigterm() -> None:
    """Oracle: the issue (``ftelab xplane-fake --version 12``, a separate process) and docs/architecture.md
    (foreground, logs to stderr): it answers RREF with its version's header and exits 0 on SIGTERM."""
    from xplane import fake_cli

    parser = argparse.ArgumentParser(prog="ftelab")
    fake_cli.add_parser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["xplane-fake", "--version", "10", "--port", "0", "--beacon"])
    assert (args.xp_version, args.port, args.beacon, args.profile, args.handler) == (10, 0, True, "c310", fake_cli.cmd_xplane_fake)
    port = free_port()
    code = (
        "import argparse, sys; from xplane import fake_cli; p = argparse.ArgumentParser(); "
        "fake_cli.add_parser(p.add_subparsers()); a = p.parse_args(sys.argv[1:]); sys.exit(a.handler(a))"
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code, "xplane-fake", "--version", "10", "--port", str(port)], cwd=ROOT, stderr=subprocess.PIPE, text=True
    )
    try:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            s.settimeout(0.2)
            data = None
            t_end = time.monotonic() + 60.0
            while data is None and time.monotonic() < t_end and proc.poll() is None:
                s.sendto(rref(10, 1, ELEVATION), ("127.0.0.1", port))
                try:
                    data = s.recv(2048)
                except TimeoutError:
                    pass
        assert data is not None and data[:5] == b"RREFO"
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=20.0)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err
    assert "fake X-Plane 10 listening" in err and "stopping" in err
