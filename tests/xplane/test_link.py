"""The asyncio X-Plane link against the fake X-Plane on loopback, for X-Plane 10, 11 and 12:
subscriptions at the asked rate, SI values, version detection, beacon discovery, confirmed
writes of failures, weather and loading that change the fake's flight, the link going stale and
coming back, visual mode, garbage, and RREF batching within X-Plane's per-frame limit.

No fixed ports: the fake binds port 0 and the link is given the port.  One Simulation (the fake's
flight model) per module, reset by each fake's start."""

from __future__ import annotations

import asyncio
import contextlib
import math
import os
import socket
import time
from collections.abc import AsyncIterator, Callable
from typing import Any

import pytest

from sim_core.environment.weather import WeatherSpec, weather_to_mapping
from sim_core.environment.wind import WindLayer, WindProfile
from sim_core.simulation import Simulation
from xplane.catalogue import load_catalogue
from xplane.errors import XPlaneError
from xplane.fake import FakeXPlane, free_port
from xplane.link import XPlaneLink

pytestmark = pytest.mark.live  # UDP sockets on loopback, in real time

VERSIONS = (10, 11, 12)
M_PER_FT = 0.3048  # exact (international foot)
MPS_PER_KT = 1852.0 / 3600.0  # exact (international nautical mile)
PA_PER_INHG = 3386.389  # NIST SP 811 B.8 (inch of mercury, 32 degF)


@pytest.fixture(scope="module")
def sim() -> Simulation:
    return Simulation("c310")


@contextlib.asynccontextmanager
async def running(sim: Simulation, version: int, **kw: Any) -> AsyncIterator[FakeXPlane]:
    fake = FakeXPlane(version=version, port=kw.pop("port", 0), sim=sim, **kw)
    await fake.start()
    try:
        yield fake
    finally:
        await fake.close()


@contextlib.asynccontextmanager
async def linked(fake: FakeXPlane, **kw: Any) -> AsyncIterator[XPlaneLink]:
    kw.setdefault("version", "auto")
    kw.setdefault("n_engines", 2)
    link = XPlaneLink(host="127.0.0.1", port=fake.port, **kw)
    await link.start(timeout_s=5.0)
    try:
        await until(lambda: link.stats()["state"] == "up", what="the link to come up")
        yield link
    finally:
        await link.close()


async def until(cond: Callable[[], bool], *, timeout_s: float = 3.0, what: str = "the condition") -> None:
    t_end = time.monotonic() + timeout_s
    while not cond():
        if time.monotonic() > t_end:
            raise AssertionError(f"timed out after {timeout_s:g} s waiting for {what}")
        await asyncio.sleep(0.01)


def angle_diff(a: float, b: float) -> float:
    return (a - b + math.pi) % (2.0 * math.pi) - math.pi


# ------------------------------------------------------------------------------- subscriptions
@pytest.mark.parametrize("version", VERSIONS)
async def test_state_arrives_at_the_asked_rate(sim: Simulation, version: int) -> None:
    """Oracle: the request itself (RREF at 30 Hz) and the note section 2 (replies at the asked
    rate): over 1 s the fake sends 30 reply datagrams +/- 20 %, the link measures the same rate
    and no loss, and every signal of the catalogue for a twin arrives."""
    async with running(sim, version) as fake, linked(fake, rate_hz=30.0) as link:
        n0 = fake.replies_sent
        await asyncio.sleep(1.0)
        sent = fake.replies_sent - n0
        st = link.stats()
    assert 24 <= sent <= 36, sent
    assert 24.0 <= st["rate_hz"] <= 36.0, st
    assert st["loss_pct"] < 20.0 and st["garbage"] == 0 and st["version"] == version
    assert st["last_packet_age_s"] < 0.2
    expected = {r.signal for r in load_catalogue(version).subscriptions(2)}
    assert expected <= set(link.values)


@pytest.mark.parametrize("version", VERSIONS)
async def test_values_arrive_in_si(sim: Simulation, version: int) -> None:
    """Oracle: independent unit constants (ft = 0.3048 m, kt = 1852/3600 m/s, inHg = 3386.389 Pa
    (NIST SP 811), degC + 273.15) applied to the fake's store in X-Plane's units, and the fake's
    own flight model in SI (steady cruise: it changes little between a reply and the check)."""
    async with running(sim, version) as fake, linked(fake, rate_hz=60.0) as link:
        await asyncio.sleep(0.2)
        v, s, st = link.values, fake.sim.signals(), fake.store
        assert v["alt_ind_m"] == pytest.approx(st["sim/cockpit2/gauges/indicators/altitude_ft_pilot"] * M_PER_FT, abs=0.05)
        assert v["alt_ind_m"] == pytest.approx(s["alt_ind_m"], abs=0.5)
        assert v["alt_msl_m"] == pytest.approx(s["alt_msl_m"], abs=0.5)
        assert v["cas_mps"] == pytest.approx(st["sim/flightmodel/position/indicated_airspeed"] * MPS_PER_KT, abs=0.01)
        assert v["cas_mps"] == pytest.approx(s["cas_mps"], abs=0.2)
        assert abs(angle_diff(v["psi_rad"], s["psi_rad"])) < 2e-3
        assert v["theta_rad"] == pytest.approx(math.radians(st["sim/flightmodel/position/true_theta"]), abs=1e-5)
        assert v["temp_k"] == pytest.approx(s["temp_k"], abs=0.01)
        if version == 12:
            assert v["pressure_pa"] == pytest.approx(st["sim/weather/aircraft/barometer_current_pas"], rel=1e-6)
        else:
            assert v["pressure_pa"] == pytest.approx(st["sim/weather/barometer_current_inhg"] * PA_PER_INHG, rel=1e-5)
        assert v["pressure_pa"] == pytest.approx(s["pressure_pa"], rel=1e-4)
        assert v["thrust_1_n"] == pytest.approx(s["thrust_1_n"], rel=1e-3) and v["thrust_1_n"] > 100.0
        assert v["n_engines"] == 2.0
        assert ("cg_x_mac" in v) == (version == 12)  # only XP12 publishes the CG in % MAC
        assert v["cg_x_mac"] == pytest.approx(s["cg_x_mac"], abs=1e-5) if version == 12 else True


async def test_derived_signals(sim: Simulation) -> None:
    """Oracle: the definitions (EAS = TAS sqrt(rho / 1.225), q = rho V^2 / 2, track = atan2(v_e,
    v_n)) checked against the fake's flight model; north/east from lat/lon about the origin
    (the same WGS-84 tangent plane as sim_core) against its north_m/east_m."""
    async with running(sim, 12) as fake, linked(fake, rate_hz=60.0, origin_lat_lon_deg=(0.0, 0.0)) as link:
        await asyncio.sleep(0.5)
        v, s = link.values, fake.sim.signals()
    assert v["eas_mps"] == pytest.approx(s["eas_mps"], rel=2e-3)
    assert v["qbar_pa"] == pytest.approx(s["qbar_pa"], rel=4e-3)
    assert abs(angle_diff(v["track_rad"], s["track_rad"])) < 5e-3
    assert abs(v["gamma_rad"] - s["gamma_rad"]) < 5e-3
    assert v["north_m"] == pytest.approx(s["north_m"], abs=10.0) and s["north_m"] > 20.0  # 95 m/s x a reply's age
    assert v["east_m"] == pytest.approx(s["east_m"], abs=1.0)


# ------------------------------------------------------------------------------ finding X-Plane
@pytest.mark.parametrize("version", VERSIONS)
async def test_version_detected_from_the_rref_replies(sim: Simulation, version: int) -> None:
    """Oracle: the note section 4 and facts.py: 'RREFO' replies are XP10; XP11/12 answer
    sim/version/xplane_internal_version (115501 / 120100)."""
    async with running(sim, version) as fake:
        link = XPlaneLink(host="127.0.0.1", port=fake.port, version="auto", signals=("t_s",))
        await link.start(timeout_s=3.0)
        try:
            assert link.version == version and link.catalogue is not None and link.catalogue.version == version
        finally:
            await link.close()


@pytest.mark.parametrize("version", VERSIONS)
async def test_beacon_discovery_finds_the_fake_and_its_version(sim: Simulation, version: int) -> None:
    """Oracle: the note section 2 (BECN: version xxyyzz, the receive port; the sender's address):
    the link, given only a unicast beacon port, finds the fake's address, port and version."""
    bp = free_port()
    async with running(sim, version, beacon_port=bp, beacon_period_s=0.1) as fake:
        link = XPlaneLink(beacon_port=bp, signals=("t_s", "alt_msl_m"))
        await link.start(timeout_s=3.0)
        try:
            assert (link.host, link.port, link.version) == ("127.0.0.1", fake.port, version)
            await until(lambda: "alt_msl_m" in link.values, what="a value")
        finally:
            await link.close()


def _multicast_loops_here() -> bool:
    """Whether this host delivers a multicast datagram back to itself (containers may not)."""
    group, port = "239.255.1.1", free_port()
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        rx.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        rx.bind(("", port))
        rx.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, socket.inet_aton(group) + socket.inet_aton("0.0.0.0"))
        rx.settimeout(0.3)
        tx.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
        tx.sendto(b"probe", (group, port))
        return rx.recv(16) == b"probe"
    except OSError:
        return False
    finally:
        rx.close()
        tx.close()


async def test_multicast_beacon_discovery(sim: Simulation) -> None:
    """Oracle: the note section 2 (X-Plane 11 multicasts BECN to 239.255.1.1:49707; the client
    takes the address and port from it): the fake's multicast beacon finds it."""
    if not _multicast_loops_here():
        pytest.skip("this host does not loop multicast back to itself")
    async with running(sim, 11, host="0.0.0.0", beacon_multicast=True, beacon_period_s=0.1) as fake:
        link = XPlaneLink(version=11, signals=("t_s",))
        await link.start(timeout_s=3.0)
        try:
            assert (link.port, link.version) == (fake.port, 11)
            await until(lambda: "t_s" in link.values, what="a value")
        finally:
            await link.close()


async def test_no_beacon_is_a_clear_error() -> None:
    """Oracle: docs/architecture.md (a clear error, never silence): no X-Plane on the beacon port."""
    link = XPlaneLink(beacon_port=free_port())
    with pytest.raises(XPlaneError, match="no X-Plane beacon"):
        await link.start(timeout_s=0.3)


# ---------------------------------------------------------------------------------------- writes
@pytest.mark.parametrize("version", VERSIONS)
async def test_engine_failure_lands_and_the_aircraft_yaws(sim: Simulation, version: int) -> None:
    """Oracle: the catalogue (engine.1 flameout = rel_engfla0 = 6) and first principles: with the
    left engine dead the right engine's thrust yaws the twin's nose left (r < 0, heading falls)."""
    cat = load_catalogue(version)
    async with running(sim, version) as fake, linked(fake, rate_hz=60.0) as link:
        await until(lambda: link.values.get("thrust_1_n", 0.0) > 100.0, what="engine 1 thrust")
        psi0 = link.values["psi_rad"]
        await link.write(cat.failure_writes("engine.1", "flameout", {}))
        assert fake.store["sim/operation/failures/rel_engfla0"] == 6.0
        assert fake.sim.failures.active["engine.1"].spec.mode == "flameout"
        await until(lambda: link.values["thrust_1_n"] == 0.0, timeout_s=1.0, what="engine 1 thrust to vanish")
        r_min = 0.0
        t_end = time.monotonic() + 1.0
        while time.monotonic() < t_end:
            r_min = min(r_min, link.values["r_radps"])
            await asyncio.sleep(0.02)
        assert r_min < -0.03, r_min
        assert angle_diff(link.values["psi_rad"], psi0) < -0.01
        assert link.values["thrust_2_n"] > 100.0
        await link.write(cat.failure_writes("engine.1", "flameout", {}, clear=True))
        assert "engine.1" not in fake.sim.failures.active


@pytest.mark.parametrize("version", VERSIONS)
async def test_weather_write_changes_the_wind(sim: Simulation, version: int) -> None:
    """Oracle: first principles: a 20 m/s wind from 270 deg true at the aircraft's height moves
    the air east: wind_e = +20 m/s, wind_n = 0.  XP10/11 take it in sim/weather/* (kt), XP12 in
    the sim/weather/region/* arrays (m/s)."""
    cat = load_catalogue(version)
    spec = WeatherSpec(
        wind=WindProfile(layers=(WindLayer(2000.0, math.radians(270.0), 20.0), WindLayer(3000.0, math.radians(270.0), 20.0)))
    )
    writes = cat.weather_writes(weather_to_mapping(spec), ground_msl_m=0.0)
    async with running(sim, version) as fake, linked(fake, rate_hz=60.0) as link:
        await link.write(writes, timeout_s=1.0)
        await until(lambda: abs(link.values["wind_e_mps"] - 20.0) < 0.01, timeout_s=1.0, what="the new wind")
        assert abs(link.values["wind_n_mps"]) < 1e-3
        speed = cat.weather.wind["wind_speed"].dataref
        assert speed.startswith("sim/weather/region/") == (version == 12)
        assert fake.store[speed][0] == pytest.approx(20.0 if version == 12 else 20.0 / MPS_PER_KT, rel=1e-6)
        assert fake.sim.weather.spec.wind.layers[0].speed_mps == pytest.approx(20.0, rel=1e-6)


@pytest.mark.parametrize("version", VERSIONS)
async def test_loading_write_changes_the_mass(sim: Simulation, version: int) -> None:
    """Oracle: mass balance: the new mass is the old one minus the fuel on board plus the fuel
    written per tank, plus the payload change."""
    cat = load_catalogue(version)
    async with running(sim, version) as fake, linked(fake, rate_hz=60.0) as link:
        await until(lambda: "mass_kg" in link.values)
        m0, fuel0 = link.values["mass_kg"], link.values["fuel_kg"]
        payload0 = sum(fake.sim.current_loading()["payload_kg"].values())
        await link.write(cat.loading_writes(fuel_kg=[50.0, 50.0, 30.0, 30.0], payload_kg=payload0 + 100.0))
        expected = m0 - fuel0 + 160.0 + 100.0
        await until(lambda: abs(link.values["mass_kg"] - expected) < 0.5, timeout_s=1.0, what="the new mass")
        assert link.values["fuel_kg"] == pytest.approx(160.0, abs=0.1)
        assert fake.sim.signals()["mass_kg"] == pytest.approx(expected, abs=0.5)


@pytest.mark.parametrize("version", VERSIONS)
async def test_confirm_names_the_datarefs_that_did_not_land(sim: Simulation, version: int) -> None:
    """Oracle: the note section 1 (no acknowledgements: read back with RREF) and section 5
    (m_total is read-only): a write to a read-only or unknown dataref raises an XPlaneError naming
    it (the fake answers unknown datarefs with 0.0); a good write beside it does not appear."""
    async with running(sim, version) as fake, linked(fake, rate_hz=30.0) as link:
        with pytest.raises(XPlaneError, match="m_total") as err:
            await link.write([("sim/flightmodel/weight/m_total", 1234.0), ("sim/cockpit2/controls/yoke_pitch_ratio", 0.0)], timeout_s=0.3)
        assert "yoke_pitch_ratio" not in str(err.value) and "1 of 2" in str(err.value)
        with pytest.raises(XPlaneError, match="sim/fake/no_such_dataref"):
            await link.write([("sim/fake/no_such_dataref", 3.0)], timeout_s=0.3)
        await link.write([("sim/fake/no_such_dataref", 3.0)], confirm=False)  # no confirmation, no error
        assert "sim/fake/no_such_dataref" not in fake.store


async def test_confirm_when_x_plane_does_not_answer_unknown_datarefs(sim: Simulation) -> None:
    """Oracle: fact rref_unknown_dataref (UNVERIFIED: X-Plane may answer an unknown dataref with
    nothing): the confirmation then says there was no reply."""
    async with running(sim, 11, unknown_dataref="silent") as fake, linked(fake, rate_hz=30.0) as link:
        with pytest.raises(XPlaneError, match="sim/fake/nothing = 1: no reply"):
            await link.write([("sim/fake/nothing", 1.0)], timeout_s=0.3)


# ----------------------------------------------------------------------------------- liveness
async def test_link_goes_stale_and_comes_back(sim: Simulation) -> None:
    """Oracle: the issue (stale after a timeout, an alarm, re-subscribe after X-Plane restarts):
    silence -> a 'stale' event, replies again -> 'link up'; a restart (X-Plane forgets every
    subscription, its clock starts again) -> stale, re-subscribed, values flow again."""
    events: list[str] = []
    async with running(sim, 12) as fake, linked(fake, rate_hz=30.0, stale_after_s=0.4, on_event=lambda k, t: events.append(t)) as link:
        fake.pause_replies(0.8)
        await until(lambda: link.stats()["state"] == "stale", what="stale")
        assert any("silent for 0.4 s: link stale" in e for e in events)
        await until(lambda: link.stats()["state"] == "up", what="back up")
        assert "link up" in events[-1] and "back" in events[-1]
        fake.restart()
        assert not fake.subscriptions
        # the stale spell can be shorter than a poll of the state on a loaded machine: count events
        await until(lambda: sum("link stale" in e for e in events) >= 2, timeout_s=6.0, what="stale after the restart")
        await until(lambda: link.stats()["state"] == "up" and link.values["t_s"] < 2.0, what="re-subscribed")
        assert len(fake.subscriptions) >= len(load_catalogue(12).subscriptions(2))
        assert link.stats()["resubscribes"] >= 2


@pytest.mark.parametrize("version", (10, 11))
async def test_x_plane_closed_and_started_again(sim: Simulation, version: int) -> None:
    """Oracle: the issue: X-Plane disappears (its socket closes: the link's sends bounce) and a new
    X-Plane comes up on the same port: the link goes stale and is re-subscribed to the new one."""
    events: list[str] = []
    fake = FakeXPlane(version=version, port=0, sim=sim)
    await fake.start()
    port = fake.port
    async with linked(fake, rate_hz=30.0, stale_after_s=0.3, on_event=lambda k, t: events.append(t)) as link:
        await fake.close()
        await until(lambda: any("link stale" in e for e in events), what="stale")
        await asyncio.sleep(0.4)  # a while of sending into a closed port
        async with running(sim, version, port=port) as again:
            await until(lambda: link.stats()["state"] == "up", what="the link to the new X-Plane")
            await until(lambda: len(again.subscriptions) >= 50, what="the subscriptions")
            assert any("stale" in e for e in events) and "back" in events[-1]


async def test_garbage_to_both_sides_does_not_break_them(sim: Simulation) -> None:
    """Oracle: docs/architecture.md (a malformed packet is logged and dropped, never fatal): random bytes,
    truncated and mistyped datagrams sent to the fake and to the link are counted and ignored;
    values keep flowing."""
    rnd = [os.urandom(n) for n in (0, 1, 4, 5, 9, 413, 1500)] + [b"RREF\0" + b"\1" * 7, b"DREF\0" + b"x" * 20, b"BECN\0\2", b"VEHX\0" * 3]
    async with running(sim, 11) as fake, linked(fake, rate_hz=60.0) as link:
        with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
            for data in rnd:
                s.sendto(data, ("127.0.0.1", fake.port))
                s.sendto(data, ("127.0.0.1", link.local_port))
        t0 = link.values["t_s"]
        await asyncio.sleep(0.3)
        assert fake.garbage >= len(rnd) - 1 and link.stats()["garbage"] >= len(rnd) - 1
        assert link.stats()["state"] == "up" and link.values["t_s"] > t0 + 0.2


# ------------------------------------------------------------------------------------ batching
async def test_rref_requests_go_in_batches_within_the_frame_limit(sim: Simulation) -> None:
    """Oracle: the note section 1 (X-Plane takes only ~148 RREF requests a frame; send them in
    batches): against a fake that takes 20 a frame, batches of 15 50 ms apart lose nothing; one
    burst loses some, and the link re-requests the silent indexes until every value arrives."""
    n = len(load_catalogue(12).subscriptions(2))
    async with running(sim, 12, requests_per_frame=20) as fake:
        async with linked(fake, rate_hz=30.0, rref_batch=(15, 0.05)) as link:
            await until(lambda: len(link.values) >= n, what="every value")
            assert fake.dropped_requests == 0 and link.stats()["resubscribes"] == 0
        async with linked(fake, rate_hz=30.0, rref_batch=(100, 0.1), stale_after_s=0.3) as link:
            await until(lambda: len(link.values) >= n, timeout_s=5.0, what="every value after re-requests")
            assert fake.dropped_requests > 0 and link.stats()["resubscribes"] >= 1


# --------------------------------------------------------------------------------- visual mode
@pytest.mark.parametrize("version", VERSIONS)
async def test_visual_mode_streams_the_pose_and_restores_physics(sim: Simulation, version: int) -> None:
    """Oracle: the note sections 5.1 and 8 (override_planepath[0] = 1 turns the flight model off;
    VEHX places the aircraft: lat, lon, elevation m MSL, true heading, pitch, roll in degrees) and
    the catalogue's surface dataref (degrees): X-Plane reports the pose we send, its physics stops,
    and after stop_visual it flies again from there."""
    cat = load_catalogue(version)
    pose = {"lat_deg": 0.01, "lon_deg": 0.02, "elev_msl_m": 3000.0, "psi_deg": 90.0, "theta_deg": 5.0, "phi_deg": 10.0}
    async with running(sim, version) as fake, linked(fake, rate_hz=60.0) as link:
        link.start_visual()
        for _ in range(10):
            link.send_pose(**pose, surfaces={"elevator_rad": -0.05})
            await asyncio.sleep(0.02)
        await until(lambda: abs(link.values["alt_msl_m"] - 3000.0) < 1e-3, timeout_s=1.0, what="the pose")
        t_sim = fake.sim.time_s
        v = link.values
        assert v["lat_deg"] == pytest.approx(0.01, abs=1e-7) and v["lon_deg"] == pytest.approx(0.02, abs=1e-7)
        assert v["psi_rad"] == pytest.approx(math.pi / 2, abs=1e-6) and v["theta_rad"] == pytest.approx(math.radians(5.0), abs=1e-6)
        assert v["phi_rad"] == pytest.approx(math.radians(10.0), abs=1e-6)
        assert fake.visual and fake.store[cat.aux["override_planepath"].dataref][0] == 1.0
        assert v["elevator_rad"] == pytest.approx(-0.05, abs=1e-6)
        await asyncio.sleep(0.2)
        assert fake.sim.time_s == t_sim  # the flight model is off
        link.stop_visual()
        await until(lambda: not fake.visual, timeout_s=1.0, what="physics back")
        await asyncio.sleep(0.3)
        assert fake.sim.time_s > t_sim + 0.2
        s = fake.sim.signals()
        assert s["alt_msl_m"] == pytest.approx(3000.0, abs=5.0) and s["lat_deg"] == pytest.approx(0.01, abs=1e-3)
        assert abs(angle_diff(s["psi_rad"], math.pi / 2)) < 0.05


async def test_close_unsubscribes_and_gives_physics_back(sim: Simulation) -> None:
    """Oracle: the issue (unsubscribe on exit, rate 0; restore X-Plane's physics when the link
    closes) and pyXPUDPServer #7 in the note (subscriptions left behind pile up)."""
    async with running(sim, 12) as fake:
        link = XPlaneLink(host="127.0.0.1", port=fake.port, version=12, n_engines=2)
        await link.start()
        await until(lambda: link.stats()["state"] == "up")
        link.start_visual()
        addr = ("127.0.0.1", link.local_port)
        await until(lambda: fake.visual, what="visual mode")
        assert any(a == addr for a, _ in fake.subscriptions)
        await link.close()
        await until(lambda: not any(a == addr for a, _ in fake.subscriptions), timeout_s=1.0, what="the unsubscriptions")
        assert not fake.visual
        with pytest.raises(XPlaneError, match="not started"):
            await link.write([("sim/cockpit2/controls/yoke_pitch_ratio", 0.0)])
