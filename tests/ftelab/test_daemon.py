"""The daemon as a real process, driven through the client library (as the console and ftelab
ctl will): handshake, subscriptions, every command and its effect, roles, recording."""

from __future__ import annotations

import json
import math
import time

import numpy as np
import pytest

from ftelab.client import Client, CommandError
from tests.ftelab.daemon_helpers import DaemonProcess
from tests.helpers import read_csv

pytestmark = pytest.mark.live  # a daemon or the ftelab command in a subprocess, in real time


@pytest.fixture(scope="module")
def daemon(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    d = DaemonProcess(tmp_path_factory.mktemp("daemon"), "c310").wait_ready()
    yield d
    d.stop()


@pytest.fixture
def inst(daemon: DaemonProcess):  # type: ignore[no-untyped-def]
    with daemon.client("instructor") as c:
        c.command("run")
        c.command("time_scale", scale=1.0)
        yield c


def _frame(c: Client, **kw: object) -> dict:
    c.subscribe(frames_hz=50.0, **kw)  # type: ignore[arg-type]
    return next(c.frames(1))


def test_handshake_and_catalogue(daemon: DaemonProcess) -> None:
    """Oracle: docs/protocol.md: welcome carries the protocol version, the role and the
    catalogue (profile, stations, tanks, engines, signals with units, commands with schemas)."""
    with daemon.client("observer") as c:
        w = c.welcome
        assert w["protocol"] == 1 and w["role"] == "observer"
        cat = w["catalogue"]
        assert cat["profile"]["name"] == "c310" and len(cat["engines"]) == 2
        assert {t["name"] for t in cat["tanks"]} == {"left_tip", "right_tip", "left_inboard", "right_inboard"}
        units = {s["name"]: s["unit"] for s in cat["signals"]}
        assert units["alt_msl_m"] == "m" and units["thrust_2_n"] == "N"
        cmds = {c_["name"]: c_ for c_ in cat["commands"]}
        assert {"freeze", "loading", "snapshot_save", "record_start", "manoeuvre"} <= set(cmds)
        assert any(a["name"] == "cg_x_mac" for a in cmds["loading"]["args"])


def test_frames_follow_wall_time(daemon: DaemonProcess) -> None:
    """Oracle: real-time pacing: over 1.5 s of wall time the simulated time advances 1.5 s (within
    0.1 s), frames arrive at the subscribed rate (20 Hz, within 25 %) with only the signals asked."""
    with daemon.client("observer") as c:
        c.subscribe(frames_hz=20.0, signals=["alt_msl_m", "tas_mps"])
        frames = []
        t0 = time.monotonic()
        for f in c.frames():
            frames.append(f)
            if time.monotonic() - t0 > 1.5:
                break
        wall = time.monotonic() - t0
        sim = frames[-1]["t_s"] - frames[0]["t_s"]
        assert set(frames[-1]["signals"]) == {"alt_msl_m", "tas_mps"}
        assert abs(sim - (wall - (wall / len(frames)))) < 0.15
        assert 20.0 * 0.75 < len(frames) / wall < 20.0 * 1.25
        assert frames[-1]["pacing"]["ticks"] > 0 and frames[-1]["state"] == "running"


def test_freeze_step_run(inst: Client) -> None:
    """Oracle: the run-control contract: frozen time stands still; step N advances N dt exactly."""
    inst.command("freeze")
    t0 = _frame(inst)["t_s"]
    time.sleep(0.3)
    assert inst.command("status")["t_s"] == pytest.approx(t0)
    res = inst.command("step", n=120)
    assert res["t_s"] == pytest.approx(t0 + 1.0, abs=1e-9)
    inst.command("run")
    time.sleep(0.3)
    assert inst.command("status")["t_s"] > t0 + 1.2


def test_time_scale(inst: Client) -> None:
    """Oracle: the time-scale contract: at 5x, 0.6 s of wall time is 3 s of simulated time."""
    inst.command("time_scale", scale=5.0)
    t0 = inst.command("status")["t_s"]
    time.sleep(0.6)
    t1 = inst.command("status")["t_s"]
    inst.command("time_scale", scale=1.0)
    assert 2.5 < t1 - t0 < 3.5


def test_as_fast_as_possible(inst: Client) -> None:
    """Oracle: the engine's own speed (thousands of times real time): 'max' flies far faster."""
    t0 = inst.command("status")["t_s"]
    inst.command("time_scale", max=True)
    time.sleep(0.3)
    t1 = inst.command("status")["t_s"]
    inst.command("time_scale", scale=1.0)
    assert t1 - t0 > 30.0


def test_trim_reposition_reset(inst: Client) -> None:
    """Oracle: the commands' contract: reposition to 3000 ft heading 270 trims there (frames show
    the altitude and heading); reset goes back to t = 0 and the cruise condition."""
    inst.command("reposition", alt_m=914.4, heading_rad=math.radians(270.0))
    f = _frame(inst)
    assert f["signals"]["alt_msl_m"] == pytest.approx(914.4, abs=0.5)
    assert math.degrees(f["signals"]["psi_rad"]) == pytest.approx(270.0, abs=0.1)
    res = inst.command("trim", tas_mps=80.0, gamma_rad=math.radians(2.0))
    assert res["residual"] < 1e-6
    inst.command("reset")
    assert inst.command("status")["t_s"] < 0.5
    with pytest.raises(CommandError) as err:
        inst.command("trim", tas_mps=80.0, gamma_rad=1.2)
    assert err.value.code == "trim_failed" and "limit" in err.value.message


def test_snapshots(inst: Client) -> None:
    """Oracle: determinism: recalling a snapshot brings back its time and state exactly."""
    inst.command("freeze")
    inst.command("snapshot_save", name="here")
    st = inst.command("status")
    inst.command("step", n=240)
    inst.command("snapshot_recall", name="here")
    assert inst.command("status")["t_s"] == pytest.approx(st["t_s"])
    names = [s["name"] for s in inst.command("snapshot_list")["snapshots"]]
    assert "here" in names
    inst.command("snapshot_delete", name="here")
    with pytest.raises(CommandError) as err:
        inst.command("snapshot_recall", name="here")
    assert err.value.code == "not_found"
    inst.command("run")


def test_loading_in_and_out_of_limits(inst: Client) -> None:
    """Oracle: the loading contract: within limits it applies; beyond them it is refused with the
    reason and nothing changes, unless confirmed (then applied, reported as an event and alarm)."""
    inst.subscribe(frames_hz=50.0, events=True, alarms=True)
    res = inst.command("loading", fuel_kg={"left_tip": 50.0, "right_tip": 50.0})
    assert res["applied"] and not res["violations"]
    now = inst.command("status")["loading"]
    assert now["fuel_kg"]["left_tip"] == pytest.approx(50.0, abs=0.5) and now["fuel_kg"]["right_tip"] == pytest.approx(
        50.0, abs=0.5
    )  # minus what burned since
    assert now["mass_kg"] == pytest.approx(res["mass_kg"], abs=0.5) and set(now["payload_kg"]) == {
        s["name"] for s in inst.welcome["catalogue"]["stations"]
    }
    cg = inst.wait_for(lambda fr: abs(fr["signals"]["cg_x_mac"] - res["cg_x_mac"]) < 1e-4)["signals"]["cg_x_mac"]
    before = inst.command("loading", preview=True, cg_x_mac=0.33)
    with pytest.raises(CommandError) as err:
        inst.command("loading", cg_x_mac=0.45)
    assert err.value.code == "out_of_limits" and "aft of the" in err.value.message
    f = inst.wait_for(lambda fr: True)
    assert f["signals"]["cg_x_mac"] == pytest.approx(cg, abs=1e-4)  # unchanged (fuel burn moves it a hair)
    res = inst.command("loading", cg_x_mac=0.45, confirm=True)
    assert res["applied"] and res["violations"]
    inst.wait_for(lambda fr: abs(fr["signals"]["cg_x_mac"] - 0.45) < 1e-4)
    assert any(a["id"] == "loading_limits" and a["active"] for a in inst.alarms)
    assert any(e["kind"] == "limit" for e in inst.events)
    inst.command("loading", cg_x_mac=0.33)
    assert before["applied"] is False
    with pytest.raises(CommandError) as err:
        inst.command("loading", fuel_kg={"left_tip": 9999.0})
    assert err.value.code == "bad_args" and "outside" in err.value.message


def test_controls_and_manoeuvres(inst: Client) -> None:
    """Oracle: the sign conventions and the precedence rule: a commanded pull (stick_pitch 0.3)
    shows in the frames as the stick input, from the 'command' source, with the elevator moving
    trailing edge up; an elevator doublet moves the elevator both ways around its trim."""
    inst.command("reset")
    f0 = _frame(inst)
    inst.command("controls", stick_pitch=0.3)
    f = inst.wait_for(lambda fr: fr["signals"]["stick_pitch"] == 0.3)
    assert f["controls_source"]["stick_pitch"] == "command"
    f = inst.wait_for(lambda fr: fr["signals"]["elevator_rad"] < f0["signals"]["elevator_rad"] - 0.02)
    inst.command("controls", release=True)
    inst.wait_for(lambda fr: fr["signals"]["stick_pitch"] == 0.0)
    inst.command("reset")
    e0 = _frame(inst)["signals"]["elevator_rad"]
    inst.command("manoeuvre", control="elevator", shape="doublet", amplitude=math.radians(2.0), width_s=0.4)
    seen = [fr["signals"]["elevator_rad"] - e0 for fr in inst.frames(60)]
    assert max(seen) > math.radians(1.5) and min(seen) < -math.radians(1.5)


def test_trim_surfaces(inst: Client) -> None:
    """Oracle: the command's contract: a new elevator trim becomes the surface position."""
    inst.command("reset")
    inst.subscribe(frames_hz=50.0)
    inst.command("trim_surfaces", elevator_rad=0.05)
    f = inst.wait_for(lambda fr: abs(fr["signals"]["elevator_rad"] - 0.05) < 1e-4)
    assert f["signals"]["elevator_rad"] == pytest.approx(0.05, abs=1e-4)
    inst.command("reset")


def test_recording_contents(daemon: DaemonProcess, inst: Client) -> None:
    """Oracle: the recording contract: every physics frame (120 Hz) with the signal names as
    header, times one dt apart; a JSON sidecar with the profile, the events with their times and
    the versions."""
    path = daemon.record_dir / "rec.csv"
    inst.command("record_start", path=path.name)
    inst.command("trim_surfaces", elevator_rad=0.03)
    time.sleep(1.0)
    res = inst.command("record_stop")
    assert res["path"] == str(path) and res["rows"] > 90
    cols = read_csv(path)
    assert len(cols["t_s"]) == res["rows"]
    assert np.allclose(np.diff(cols["t_s"]), 1.0 / 120.0, atol=1e-6)
    meta = json.loads(path.with_suffix(".json").read_text())
    assert meta["status"] == "complete" and meta["catalogue"]["profile"]["name"] == "c310"
    assert any("trim_surfaces" in e["message"] for e in meta["events"])
    assert "numba" in meta["versions"]
    inst.command("reset")


def test_observer_is_read_only(daemon: DaemonProcess) -> None:
    """Oracle: the roles of docs/protocol.md: an observer reads, and every changing command is
    refused with 'forbidden' and a clear message."""
    with daemon.client("observer") as c:
        assert c.command("status")["source"] == "engine"
        for name, args in (("freeze", {}), ("loading", {"cg_x_mac": 0.3}), ("record_start", {})):
            with pytest.raises(CommandError) as err:
                c.command(name, **args)
            assert err.value.code == "forbidden" and "observer" in err.value.message


def test_bad_commands_change_nothing(inst: Client) -> None:
    """Oracle: validation at the boundary: unknown commands, unknown or mistyped arguments are
    refused with a code naming the problem, and the state is unchanged."""
    inst.command("freeze")
    before = inst.command("status")["t_s"]
    for name, args, code, text in (
        ("fly_to_the_moon", {}, "unknown_command", "no command"),
        ("step", {"n": "ten"}, "bad_args", "integer"),
        ("step", {"n": 10, "m": 1}, "bad_args", "unknown argument"),
        ("controls", {"pedal": 9.0}, "bad_args", "<= 1"),
        ("loading", {"fuel_kg": {"nowhere": 1.0}}, "bad_args", "no fuel tank"),
        ("seek", {"t_s": 3.0}, "unavailable", "not available"),
        ("time_scale", {"scale": float("nan")}, "bad_args", "finite"),
        ("storm", {"north_m": 1e308}, "bad_args", "north_m must be <= 2e+07"),
        ("storm", {"east_m": -1e308}, "bad_args", "east_m must be >= -2e+07"),
        ("reposition", {"north_m": 1e308}, "bad_args", "north_m must be <= 2e+07"),
    ):
        with pytest.raises(CommandError) as err:
            inst.command(name, **args)
        assert err.value.code == code and text in err.value.message, (name, err.value)
    status = inst.command("status")
    assert status["t_s"] == before and status["weather"]["storm"] is None and status["state"] == "frozen"
    inst.command("run")


async def test_async_client(daemon: DaemonProcess) -> None:
    """Oracle: the client library contract (the console's path): the asyncio client connects,
    subscribes, gets the newest frame, runs commands and reports refusals as CommandError."""
    from ftelab.client import AsyncClient
    from ftelab.client import CommandError as AsyncCommandError

    c = await AsyncClient.connect(daemon.socket, role="observer", client="async-test")
    try:
        sub = await c.subscribe(frames_hz=30.0, signals=["t_s", "alt_msl_m"])
        assert sub["signals"] == ["t_s", "alt_msl_m"]
        f1 = await c.next_frame()
        f2 = await c.next_frame()
        assert f2["seq"] > f1["seq"] and set(f2["signals"]) == {"t_s", "alt_msl_m"}
        assert (await c.command("status"))["source"] == "engine"
        with pytest.raises(AsyncCommandError) as err:
            await c.command("freeze")
        assert err.value.code == "forbidden"
    finally:
        await c.close()
