"""The daemon with X-Plane, end to end on loopback: `ftelab xplane-fake` as a separate process,
`ftelab daemon --source xplane` (set-up 1) and `--visual xplane` (set-up 2) as others, driven
through the client library as the console and ftelab ctl drive them."""

from __future__ import annotations

import asyncio
import math
import time
from pathlib import Path

import pytest

from ftelab.client import Client, CommandError
from tests.ftelab.daemon_helpers import DaemonProcess, FakeXPlaneProcess
from xplane.fake import free_port

pytestmark = pytest.mark.live  # a daemon or the ftelab command in a subprocess, in real time


def _frame(c: Client) -> dict:
    c.subscribe(frames_hz=30.0)
    return next(c.frames(1))


def _until(c: Client, cond, timeout: float, what: str) -> dict:  # type: ignore[no-untyped-def]
    c.subscribe(frames_hz=30.0)
    t_end = time.monotonic() + timeout
    for f in c.frames():
        if cond(f):
            return f
        if time.monotonic() > t_end:
            raise AssertionError(
                f"timed out waiting for {what}; last frame signals: "
                f"{ {k: f['signals'].get(k) for k in ('r_radps', 'thrust_1_n', 'wind_e_mps')} } link {f.get('link')}"
            )
    raise AssertionError("no frames")


@pytest.fixture(scope="module")
def setup1(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    tmp = tmp_path_factory.mktemp("xp1")
    port = free_port()
    fake = FakeXPlaneProcess(tmp, 12, port)
    d = DaemonProcess(tmp, "--source", "xplane", "--host", "127.0.0.1", "--port", str(port), "--no-joystick").wait_ready()
    yield d, fake, tmp
    d.stop()
    fake.stop()


def test_xplane_state_arrives_in_our_names_with_the_link_in_the_header(setup1) -> None:  # type: ignore[no-untyped-def]
    """Oracle: docs/xplane.md set-up 1: the daemon's frames carry X-Plane's state in our signal
    names and SI (the fake flies the C310 at its 8000 ft cruise: 2438 m), and the header's link
    field says X-Plane 12 is up with replies at about the 60 Hz asked."""
    d, _, _ = setup1
    with d.client("observer") as c:
        assert c.welcome["catalogue"]["source"] == "xplane"
        assert {f["id"] for f in c.welcome["catalogue"]["failures"]} >= {"engine.1", "engine.2", "pitot"}
        # the rate is measured over a window of replies: on a loaded machine the fake (a process
        # of its own) can lag for a moment, so wait for the rate asked rather than take the first
        f = _until(c, lambda f: (f.get("link") or {}).get("rate_hz", 0) == pytest.approx(60.0, rel=0.25), 20.0, "the link's rate")
    s = f["signals"]
    assert f["source"] == "xplane" and f["link"]["version"] == 12 and f["link"]["state"] == "up"
    assert s["alt_msl_m"] == pytest.approx(2438.4, abs=30.0) and s["tas_mps"] > 50.0
    # north/east from where X-Plane's aircraft was when the daemon connected (it flies north)
    assert 0.0 < s["north_m"] < 95.0 * 60.0 and abs(s["east_m"]) < 5.0


def test_failure_weather_and_refusals_reach_xplane(setup1) -> None:  # type: ignore[no-untyped-def]
    """Oracle: asymmetric thrust: failing engine 1 through the daemon writes X-Plane's failure
    dataref, the fake's aircraft loses that engine's thrust and yaws left (r < 0); clearing gives it
    back; a crosswind preset lands as wind at the aircraft; what X-Plane cannot do (a gust, a
    runaway trim at a rate, freeze) is refused with the reason."""
    d, _, _ = setup1
    with d.client("instructor") as c:
        c.command("fail", id="engine.1", mode="flameout")
        f = _until(c, lambda f: f["signals"]["thrust_1_n"] == 0.0 and f["signals"]["r_radps"] < -0.01, 8.0, "engine 1 out and a left yaw")
        assert f["failures"] == ["engine.1"]
        ev = c.command("events", count=50)["events"]
        assert any(e["kind"] == "failure" and e["data"].get("what") == "failure_active" for e in ev)
        c.command("failure_clear", id="engine.1")
        _until(c, lambda f: f["signals"]["thrust_1_n"] > 100.0, 8.0, "engine 1's thrust back")
        c.command("weather_preset", name="crosswind_20kt")
        _until(c, lambda f: abs(f["signals"]["wind_e_mps"] - 10.29) < 0.2, 8.0, "the crosswind")
        with pytest.raises(CommandError, match="gust"):
            c.command("gust", amplitude_mps=3.0, length_m=40.0, axis="w")
        with pytest.raises(CommandError, match="cannot"):
            c.command("fail", id="rudder", mode="runaway_trim", rate_radps=0.01)
        with pytest.raises(CommandError, match="not available with the xplane source"):
            c.command("freeze")
        c.command("weather_preset", name="calm")


def test_xplane_goes_away_and_comes_back(setup1) -> None:  # type: ignore[no-untyped-def]
    """Oracle: docs/xplane.md: a silent X-Plane raises the xplane_link alarm and an event; when it
    comes back on the same port the link re-subscribes, the state flows again, the daemon's time
    goes on, and the active failures are written again (a restarted X-Plane forgot them)."""
    d, fake, tmp = setup1
    with d.client("instructor") as c:
        c.command("fail", id="engine.2", mode="flameout")
        _until(c, lambda f: f["signals"]["thrust_2_n"] == 0.0, 8.0, "engine 2 out")
        t_before = _frame(c)["t_s"]
    fake.stop()
    with d.client("instructor") as c:
        t_end = time.monotonic() + 8.0
        while "xplane_link" not in {a["id"] for a in c.command("status")["alarms"]}:
            assert time.monotonic() < t_end, "no stale alarm"
            time.sleep(0.2)
        again = FakeXPlaneProcess(tmp, 12, fake.port)
        try:
            t_end = time.monotonic() + 15.0
            while "xplane_link" in {a["id"] for a in c.command("status")["alarms"]}:
                assert time.monotonic() < t_end, "the link did not come back"
                time.sleep(0.2)
            # the daemon's time goes on from where it was, though X-Plane's clock restarted (the
            # first frame after the restart may still show the time it stopped at)
            f = _until(
                c,
                lambda f: (f.get("link") or {}).get("state") == "up" and f["signals"]["alt_msl_m"] > 1000.0 and f["t_s"] > t_before,
                8.0,
                "state again, the time moving on",
            )
            assert f["link"]["resubscribes"] >= 1
            # the new X-Plane knew nothing of the failure: the daemon wrote it again
            _until(c, lambda f: f["signals"]["thrust_2_n"] == 0.0 and f["signals"]["thrust_1_n"] > 100.0, 8.0, "engine 2 failed again")
            ev = " ".join(e["message"] for e in c.command("events", count=100)["events"])
            assert "stale" in ev and "written again" in ev
            c.command("failure_clear_all")
        finally:
            setup1[1].proc = again.proc  # the fixture stops the new one
            setup1[1]._log = again._log  # noqa: SLF001 - hand its log over too


@pytest.mark.parametrize("version", [10, 11])
def test_older_versions_fly_too(tmp_path: Path, version: int) -> None:
    """Oracle: docs/xplane.md: the same daemon works with X-Plane 10 and 11 (their own header
    quirks and dataref sets in the fake), detecting the version by itself."""
    port = free_port()
    fake = FakeXPlaneProcess(tmp_path, version, port)
    d = DaemonProcess(tmp_path, "--source", "xplane", "--host", "127.0.0.1", "--port", str(port), "--no-joystick").wait_ready()
    try:
        with d.client("observer") as c:
            f = _until(c, lambda f: math.isfinite(f["signals"]["alt_msl_m"]), 8.0, "state")
        assert f["link"]["version"] == version and f["signals"]["alt_msl_m"] == pytest.approx(2438.4, abs=30.0)
    finally:
        d.stop()
        fake.stop()


def test_visual_mode_streams_our_pose(tmp_path: Path) -> None:
    """Oracle: docs/xplane.md set-up 2: with --visual xplane the daemon flies our C310 and X-Plane
    (the fake) shows our position and attitude: a separate client reading the fake sees the
    daemon's latitude, longitude, altitude and heading (float32 precision over RREF)."""
    from xplane.link import XPlaneLink

    port = free_port()
    fake = FakeXPlaneProcess(tmp_path, 12, port)
    d = DaemonProcess(tmp_path, "c310", "--visual", "xplane", "--host", "127.0.0.1", "--port", str(port), "--no-joystick").wait_ready()
    try:
        with d.client("instructor") as c:
            c.command("freeze")  # a still pose to compare
            time.sleep(0.3)
            ours = _frame(c)["signals"]

        async def read() -> dict[str, float]:
            link = XPlaneLink(host="127.0.0.1", port=port, version=12, signals=("lat_deg", "lon_deg", "alt_msl_m", "psi_rad", "t_s"))
            await link.start(timeout_s=5.0)
            try:
                await asyncio.sleep(0.5)
                return dict(link.values)
            finally:
                await link.close()

        xp = asyncio.run(read())
        assert xp["lat_deg"] == pytest.approx(ours["lat_deg"], abs=2e-4)
        assert xp["lon_deg"] == pytest.approx(ours["lon_deg"], abs=2e-4)
        assert xp["alt_msl_m"] == pytest.approx(ours["alt_msl_m"], abs=1.0)
        assert math.cos(xp["psi_rad"] - ours["psi_rad"]) > math.cos(math.radians(0.5))
        with d.client("observer") as c:
            link = c.command("status")["link"]
        assert link["visual"] is True and link["pose_rate_hz"] == pytest.approx(60.0, rel=0.3)
    finally:
        d.stop()
        fake.stop()


def test_loading_goes_to_xplane_tank_by_tank(setup1) -> None:  # type: ignore[no-untyped-def]
    """Oracle: docs/xplane.md: the catalogue offers X-Plane's tanks (the fake's C310 has four, with
    their capacities from acf_tank_rat x acf_m_fuel_tot) and its payload; a loading of one tank
    writes that tank and leaves the others as they are (the fake's mass follows); more than a
    tank's capacity is refused naming the tank."""
    d, _, _ = setup1
    with d.client("instructor") as c:
        tanks = {t["name"]: t for t in c.welcome["catalogue"]["tanks"]}
        assert len(tanks) == 4 and all(t["capacity_kg"] > 0 for t in tanks.values())
        before = c.command("status")["loading"]["fuel_kg"]
        target = round(0.5 * tanks["tank1"]["capacity_kg"], 1)
        c.command("loading", fuel_kg={"tank1": target}, confirm=True)
        t_end = time.monotonic() + 8.0
        while True:
            now = c.command("status")["loading"]["fuel_kg"]
            if abs(now["tank1"] - target) < 0.5:
                break
            assert time.monotonic() < t_end, now
            time.sleep(0.2)
        for k in ("tank2", "tank3", "tank4"):
            assert now[k] == pytest.approx(before[k], abs=2.0)  # burning slowly, not emptied
        with pytest.raises(CommandError, match="tank2.*capacity"):
            c.command("loading", fuel_kg={"tank2": 10 * tanks["tank2"]["capacity_kg"]})
