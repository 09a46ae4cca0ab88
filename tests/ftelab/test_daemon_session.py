"""The daemon through an FTE's test session (issue 17), in-process (no socket, no real time): what
a reset keeps and discards, a snapshot recall puts everything back, the failures listing speaks
fire times, distances to go, jam positions and a history, a second arm is refused, notes, the
recording's channels and FTE columns, the session log, and the texts in FTE units."""

from __future__ import annotations

import csv
import math
import time
from pathlib import Path

import numpy as np
import pytest

from ftelab.daemon import handlers  # noqa: F401 - binds the handlers
from ftelab.daemon.app import Daemon
from ftelab.daemon.sources import EngineSource
from sim_core.scenario import Scenario

M_PER_FT = 0.3048  # exact (international foot)
MPS_PER_KT = 1852.0 / 3600.0  # exact (international nautical mile per hour)

WINDY = {
    "surface": {"from_deg": 270.0, "speed_kt": 20.0},
    "turbulence": {"intensity": "moderate", "spec": "8785c", "seed": 3},
}


class Client:
    """What :meth:`Daemon.execute` needs of a session."""

    role = "instructor"
    label = "test@here"


class CommandFailed(Exception):
    def __init__(self, code: str, message: str) -> None:
        super().__init__(f"{code}: {message}")
        self.code, self.message = code, message


class Desk:
    """A daemon on the light twin, and its commands as calls."""

    def __init__(self, tmp: Path, source: EngineSource | None = None) -> None:
        source = source if source is not None else EngineSource("c310", Scenario())
        self.daemon = Daemon(source, socket_path=tmp / "d.sock", record_dir=tmp / "rec")
        self.source = self.daemon.source
        assert isinstance(self.source, EngineSource)

    def __call__(self, _command: str, **args: object) -> dict:
        reply = self.daemon.execute(Client(), _command, args, 1)  # type: ignore[arg-type]
        if not reply["ok"]:
            err = reply["error"]
            raise CommandFailed(err["code"], err["message"])
        return reply["result"]

    def fly(self, seconds: float) -> None:
        left = round(seconds / self.daemon.source.dt)
        while left > 0:
            n = min(120, left)
            self.daemon._advance(n)
            left -= n

    def signals(self) -> dict[str, float]:
        s = self.daemon.source
        return dict(zip(s.signal_names, s.current().tolist()))

    def messages(self, kind: str | None = None) -> list[str]:
        return [str(e["message"]) for e in self.daemon.events.recent(2000) if kind is None or e["kind"] == kind]


def _disturb(desk: Desk) -> None:
    """Aft CG, a fuel imbalance, crosswind with turbulence and a gust, an engine failure armed
    20 s ahead and the elevator jammed: everything a reset may keep or discard."""
    desk("loading", fuel_kg={"left_tip": 20.0}, cg_x_mac=0.36, confirm=True)
    desk("weather", weather=WINDY)
    desk("gust", amplitude_mps=5.0, length_m=150.0, axis="w")
    desk("fail", id="engine.1", mode="flameout", after_s=20.0)
    desk("fail", id="elevator", mode="jam", position_rad=0.05)


def _state(desk: Desk) -> tuple[dict, dict, dict]:
    status = desk("status")
    return status["loading"], desk("weather_get"), desk("failures")


# ---------------------------------------------------------------- 1. reset
def test_reset_without_keeps_puts_the_scenario_back_and_says_what_it_discarded(desk: Desk) -> None:
    """Oracle: contract item 1 (today's behaviour without a keep): after a reset the loading,
    weather and failures are the scenario's as they were at the start (status, weather_get,
    failures), and the reply lists each part discarded with its FTE text."""
    loading0, weather0, failures0 = _state(desk)
    _disturb(desk)
    desk.fly(1.0)
    out = desk("reset")
    assert out["t_s"] == 0.0 and out["kept"] == []
    assert {d["what"] for d in out["discarded"]} == {"loading", "weather", "failures"}
    loading, weather, failures = _state(desk)
    assert loading["mass_kg"] == pytest.approx(loading0["mass_kg"]) and loading["cg_x_mac"] == pytest.approx(loading0["cg_x_mac"])
    assert weather["weather"] == weather0["weather"] and weather["gust"] is None
    assert failures["armed"] == failures0["armed"] == [] and failures["active"] == []
    assert desk.signals()["wind_e_mps"] == pytest.approx(0.0, abs=1e-9)
    assert desk.daemon.events.recent(1)[0]["data"]["changed"] == ["state", "loading", "weather", "failures"]
    event = desk.messages("command")[-1]
    assert event.startswith("reset to the initial condition; discarded loading:") and "weather:" in event and "failures:" in event
    assert desk("reset", preview=True)["discards"] == []  # nothing differs from the initial condition any more
    assert desk("reset")["discarded"] == [] and desk.messages("command")[-1].startswith(
        "reset to the initial condition (nothing to discard)"
    )


def test_preview_says_what_would_be_discarded_in_fte_units_and_changes_nothing(desk: Desk) -> None:
    """Oracle: contract item 1's preview: nothing changes (the status, weather and failures are as
    before, no command event), and each part that differs from the initial condition is listed
    with the text the contract gives (kg and % MAC, degrees and knots, the failures), only the
    parts a reset with those keeps would put back."""
    loading0, _, _ = _state(desk)
    _disturb(desk)
    before = _state(desk)
    n_events = len(desk.messages())
    out = desk("reset", preview=True)
    assert _state(desk) == before and len(desk.messages()) == n_events
    details = {d["what"]: d["detail"] for d in out["discards"]}
    mass = before[0]["mass_kg"]
    assert details["loading"] == (
        f"{mass:.0f} kg, CG 36.0 % MAC (initial {loading0['mass_kg']:.0f} kg, CG {loading0['cg_x_mac'] * 100:.1f} % MAC)"
    )
    assert details["weather"] == "sfc 270°/20 kt, moderate turbulence, gust in progress (initial: calm)"
    assert details["failures"] == "elevator jam active, engine.1 flameout armed (initial: none)"
    kept = desk("reset", preview=True, keep_loading=True, keep_failures=True)
    assert [d["what"] for d in kept["discards"]] == ["weather"]


@pytest.mark.parametrize("part", ["loading", "weather", "failures"])
def test_reset_keeps_what_the_instructor_chose_and_only_that(desk: Desk, part: str) -> None:
    """Oracle: contract item 1: with keep_<part> the daemon's state after the reset (status,
    weather_get, failures) still shows that part as it was before; the other parts are the
    scenario's; the reply and the command event say what was kept and discarded."""
    initial = _state(desk)
    _disturb(desk)
    desk.fly(2.0)
    before = _state(desk)
    out = desk("reset", **{f"keep_{part}": True})
    assert [k["what"] for k in out["kept"]] == [part]
    assert part not in {d["what"] for d in out["discarded"]}
    loading, weather, failures = _state(desk)
    if part == "loading":
        assert loading["cg_x_mac"] == pytest.approx(before[0]["cg_x_mac"], abs=1e-9)  # 36 % MAC, less 2 s of fuel burnt
        assert loading["cg_x_mac"] == pytest.approx(0.36, abs=1e-4)
        assert loading["fuel_kg"] == pytest.approx(before[0]["fuel_kg"]) and loading["mass_kg"] == pytest.approx(before[0]["mass_kg"])
        assert desk.signals()["cg_x_mac"] == pytest.approx(before[0]["cg_x_mac"], abs=1e-9)  # the aircraft flies it
    else:
        assert loading["cg_x_mac"] == pytest.approx(initial[0]["cg_x_mac"]) and loading["mass_kg"] == pytest.approx(initial[0]["mass_kg"])
    if part == "weather":
        assert weather["weather"] == before[1]["weather"] and weather["gust"] is not None
        s = desk.signals()  # the 20 kt westerly blows east at the aircraft: wind_e about +20 kt (plus turbulence)
        assert s["wind_e_mps"] / MPS_PER_KT == pytest.approx(20.0, abs=8.0)
    else:
        assert weather["weather"] == initial[1]["weather"] and weather["gust"] is None
    if part == "failures":
        assert [(f["id"], f["mode"]) for f in failures["active"]] == [("elevator", "jam")]
        assert failures["active"][0]["position_rad"] == pytest.approx(0.05)
        assert [(f["id"], f["fires_at_t_s"]) for f in failures["armed"]] == [("engine.1", pytest.approx(20.0))]
        desk.fly(0.5)
        assert desk.signals()["elevator_rad"] == pytest.approx(0.05, abs=1e-6)  # still jammed there after the reset
        kept = [h for h in desk("failures")["history"] if h["what"] in ("kept", "reset")]
        assert [(h["id"], h["what"], h["detail"]) for h in kept] == [("elevator", "kept", "elevator jam (at 2.9 deg) kept over the reset")]
    else:
        assert failures["armed"] == [] and failures["active"] == []
        assert {h["what"] for h in failures["history"] if h["t_s"] > 0} >= {"reset"}
    assert f"kept {part}:" in desk.messages("command")[-1]


def test_reset_refuses_what_a_source_cannot_reset(tmp_path: Path) -> None:
    """Oracle: contract (the replay source cannot reset): reset and its keeps are refused with
    ``unavailable`` before anything changes."""
    from ftelab.daemon.sources import ReplaySource

    rec = tmp_path / "r.csv"
    rec.write_text("t_s,alt_msl_m\n0,100\n0.5,101\n1,102\n")
    daemon = Daemon(ReplaySource(rec), socket_path=tmp_path / "d.sock", record_dir=tmp_path / "rec")
    reply = daemon.execute(Client(), "reset", {"keep_loading": True, "preview": True}, 1)  # type: ignore[arg-type]
    assert not reply["ok"] and reply["error"]["code"] == "unavailable"


# ---------------------------------------------------------------- 2. snapshot recall
def test_snapshot_recall_puts_back_loading_weather_and_failures(desk: Desk) -> None:
    """Oracle: contract item 2: a snapshot holds the whole state: after changing the loading, the
    weather (which also replaces the scenario's constant wind) and the failures, a recall gives
    back exactly what status, weather_get and failures showed at the save, and the signals of
    the saved moment; its reply says nothing was left out."""
    desk("loading", cg_x_mac=0.30, confirm=True)
    desk("weather", weather=WINDY)
    desk("fail", id="engine.2", mode="power_loss", percent=50.0, for_s=60.0)
    desk("fail", id="rudder", mode="jam", at_s=30.0)
    desk.fly(1.0)
    desk("snapshot_save", name="armed")
    saved = _state(desk)
    saved_signals = desk.signals()
    desk("loading", cg_x_mac=0.20, fuel_kg={"left_tip": 10.0}, confirm=True)
    desk("weather_preset", name="calm")
    desk("failure_clear_all")
    desk.fly(1.0)
    out = desk("snapshot_recall", name="armed")
    assert out["not_restored"] == []
    loading, weather, failures = _state(desk)
    assert loading == saved[0] and weather == saved[1]
    strip = lambda f: {k: f[k] for k in ("armed", "active", "t_s")}  # noqa: E731 - the history goes on
    assert strip(failures) == strip(saved[2])
    assert desk.signals() == pytest.approx(saved_signals)


# ---------------------------------------------------------------- 3. failures
def test_the_failures_listing_speaks_fire_times_distances_to_go_and_positions(desk: Desk) -> None:
    """Oracle: contract item 3, from the definitions: an ``after_s`` arm fires at arming time +
    delay; a crossing's ``to_go`` is threshold - now (signed) with ``now`` the signal itself; an
    active jam holds its ``position_rad``; one with ``for_s`` ends at start + duration; the
    trigger says the crossing in feet (2000 m = 6561.7 ft)."""
    desk.fly(1.0)
    t0 = desk("status")["t_s"]
    out = desk("fail", id="engine.1", mode="flameout", after_s=20.0, for_s=120.0)
    assert out["fires_at_t_s"] == pytest.approx(t0 + 20.0)
    crossing = desk("fail", id="elevator", mode="jam", position_rad=-0.04, signal="alt_msl_m", value=2000.0, sense="falling")
    assert crossing["fires_at_t_s"] is None
    random = desk("fail", id="pitot", mode="blocked", mtbf_s=600.0, seed=3)  # its time is drawn, not shown
    assert random["fires_at_t_s"] is None and "fires_in_s" not in next(e for e in random["armed"] if e["id"] == "pitot")
    desk("failure_disarm", uid=random["uid"])
    listing = desk("failures")
    engine, elevator = sorted(listing["armed"], key=lambda e: e["id"])[::-1]
    assert engine["fires_at_t_s"] == pytest.approx(t0 + 20.0) and engine["fires_in_s"] == pytest.approx(20.0)
    alt = desk.signals()["alt_msl_m"]
    assert elevator["watch"] == {
        "signal": "alt_msl_m", "now": pytest.approx(alt), "threshold": 2000.0, "direction": "falling", "to_go": pytest.approx(2000.0 - alt),
    }  # fmt: skip
    assert elevator["trigger"] == f"when altitude MSL falls below {2000.0 / M_PER_FT:.0f} ft"
    desk.fly(20.0)
    active = {e["id"]: e for e in desk("failures")["active"]}
    assert active["engine.1"]["since_s"] == pytest.approx(t0 + 20.0, abs=desk.source.dt)
    assert active["engine.1"]["ends_at_t_s"] == pytest.approx(t0 + 140.0, abs=desk.source.dt)
    desk("fail", id="aileron", mode="jam", position_rad=0.02)
    jam = {e["id"]: e for e in desk("failures")["active"]}["aileron"]
    assert jam["position_rad"] == pytest.approx(0.02)


def test_a_second_arm_is_refused_naming_the_first_unless_it_replaces_it(desk: Desk) -> None:
    """Oracle: contract item 3: the second arm on engine.1 is refused (bad_args) with the text the
    contract gives, and changes nothing; with replace = true the first is disarmed (history
    ``replaced``) and the second armed; the history keeps armed/fired/ended/cleared in order."""
    first = desk("fail", id="engine.1", mode="flameout", after_s=20.0)
    with pytest.raises(CommandFailed) as err:
        desk("fail", id="engine.1", mode="power_loss", percent=30.0, after_s=5.0)
    assert err.value.code == "bad_args"
    assert err.value.message == f"engine.1 is already armed (uid {first['uid']}, fires at t = 20.0 s): disarm it or send replace = true"
    assert [(e["uid"], e["mode"]) for e in desk("failures")["armed"]] == [(first["uid"], "flameout")]
    second = desk("fail", id="engine.1", mode="power_loss", percent=30.0, after_s=5.0, for_s=1.0, replace=True)
    assert [(e["uid"], e["mode"]) for e in second["armed"]] == [(second["uid"], "power_loss")]
    desk.fly(7.0)
    desk("fail", id="rudder", mode="float")
    desk("failure_clear", id="rudder")
    history = [(h["uid"], h["id"], h["what"]) for h in desk("failures")["history"]]
    u1, u2 = first["uid"], second["uid"]
    assert history == [
        (u1, "engine.1", "armed"), (u1, "engine.1", "replaced"), (u2, "engine.1", "armed"), (u2, "engine.1", "fired"),
        (u2, "engine.1", "ended"), (u2 + 1, "rudder", "armed"), (u2 + 1, "rudder", "fired"), (u2 + 1, "rudder", "cleared"),
    ]  # fmt: skip
    assert all(h["detail"] for h in desk("failures")["history"])


# ---------------------------------------------------------------- 4. notes
def test_a_note_is_an_event_at_the_sim_time_and_bad_notes_change_nothing(desk: Desk) -> None:
    """Oracle: contract item 4: the note's event has kind ``note`` and the text as its message, at
    the sim time the reply gives; an empty, over-long or unprintable text is refused naming the
    problem, with no event."""
    desk.fly(1.5)
    out = desk("note", text="  stall approach: buffet onset  ")
    note = desk.daemon.events.recent(1)[0]
    assert (
        note["kind"] == "note" and note["message"] == "stall approach: buffet onset" and note["t_s"] == out["t_s"] == desk.source.time_s()
    )
    n = len(desk.messages())
    for bad, why in (("", "non-empty"), ("x" * 501, "at most 500"), ("bell\x07", "do not print")):
        with pytest.raises(CommandFailed) as err:
            desk("note", text=bad)
        assert err.value.code == "bad_args" and why in err.value.message
    assert len(desk.messages()) == n
    assert desk("note", text="x" * 500)["t_s"] == desk.source.time_s()


# ---------------------------------------------------------------- 5. recording
def test_a_recording_of_chosen_channels_with_fte_columns_and_events(desk: Desk) -> None:
    """Oracle: contract item 5 and the unit definitions (1 ft = 0.3048 m, 1 kt = 1852/3600 m/s,
    1 fpm = 0.3048/60 m/s, 180/pi deg per rad): the CSV holds t_s and the channels asked for, then
    their FTE columns equal to the SI ones converted, then an event column holding the note in
    the row of its time; the reply and the status give the absolute path and the host."""
    import socket as _socket

    with pytest.raises(CommandFailed) as err:
        desk("record_start", path="bad", channels=["cas_mps", "cas_kt"])
    assert err.value.code == "bad_args" and "'cas_kt'" in err.value.message
    assert not (desk.daemon.recording.record_dir / "bad.csv").exists()
    out = desk("record_start", path="fte", channels=["alt_msl_m", "cas_mps", "theta_rad", "vs_mps", "mass_kg"], fte_units=True, events=True)
    path = Path(out["path"])
    assert path.is_absolute() and path == desk.daemon.recording.record_dir / "fte.csv" and out["host"] == _socket.gethostname()
    assert out["channels"] == ["t_s", "alt_msl_m", "cas_mps", "theta_rad", "vs_mps", "mass_kg"]
    status = desk("status")["recording"]
    assert status["path"] == str(path) and status["host"] == out["host"]
    desk("manoeuvre", control="elevator", shape="doublet", amplitude=-0.05, width_s=0.5)
    desk.fly(1.0)
    t_note = desk("note", text="doublet done, all good")["t_s"]
    desk.fly(1.0)
    desk("record_stop")
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert header == [
        "t_s",
        "alt_msl_m",
        "cas_mps",
        "theta_rad",
        "vs_mps",
        "mass_kg",
        "alt_msl_ft",
        "cas_kt",
        "theta_deg",
        "vs_fpm",
        "event",
    ]
    data = np.array([[float(x) for x in r[:-1]] for r in body])
    assert np.allclose(data[:, 6], data[:, 1] / M_PER_FT, rtol=1e-9)
    assert np.allclose(data[:, 7], data[:, 2] / MPS_PER_KT, rtol=1e-9)
    assert np.allclose(data[:, 8], np.degrees(data[:, 3]), rtol=1e-9, atol=1e-9)
    assert np.allclose(data[:, 9], data[:, 4] / (M_PER_FT / 60.0), rtol=1e-8, atol=1e-6)
    noted = [i for i, r in enumerate(body) if "note: doublet done; all good" in r[-1]]
    assert len(noted) == 1 and data[noted[0], 0] == pytest.approx(t_note, abs=1e-9)
    assert any("manoeuvre: elevator doublet -2.9 deg; width 0.5 s" in r[-1] for r in body)  # commas kept out of the CSV


# ---------------------------------------------------------------- 6. the session log
def test_the_session_log_is_written_line_by_line_in_fte_units(desk: Desk) -> None:
    """Oracle: contract item 6: the log is one file in the recordings directory named
    session-YYYYmmdd-HHMMSS.md, its path in status; each event's line is on disk (flushed) right
    after it happened, before the log is closed (what a kill -9 leaves); the header gives the
    aircraft, the loading and the weather; failures, manoeuvres, notes, resets appear once each,
    in FTE units; a command whose effect is its own event (fail) is not logged twice."""
    desk.daemon.open_session_log()
    log = desk.daemon.session_log
    assert log is not None
    path = Path(desk("status")["session_log"])
    assert path.parent == desk.daemon.recording.record_dir and path.name.startswith("session-") and path.suffix == ".md"
    desk("fail", id="elevator", mode="jam", signal="alt_msl_m", value=2429.0, sense="falling")
    desk("manoeuvre", control="rudder", shape="doublet", amplitude=math.radians(2.0), width_s=1.0)
    desk("note", text="rudder doublet flown")
    desk("reset", keep_loading=True)

    def written() -> str:
        t_end = time.monotonic() + 5.0
        while time.monotonic() < t_end:
            text = path.read_text()
            if "reset to the initial condition" in text:
                return text
            time.sleep(0.01)
        return path.read_text()

    text = written()  # the file is still open: what is there was flushed
    assert "# ftelab session test log" in text and "aircraft: c310" in text and "% MAC" in text and "## Weather at the start" in text
    assert text.count("elevator jam armed: when altitude MSL falls below 7969 ft") == 1
    assert "fail: id" not in text
    assert text.count("manoeuvre: rudder doublet 2.0 deg, width 1.0 s") == 1
    assert text.count("| note | rudder doublet flown |") == 1
    assert "kept loading:" in text


# ---------------------------------------------------------------- 7. attitude and stops
def test_the_daemon_flies_quaternions_by_default_through_the_vertical(tmp_path: Path) -> None:
    """Oracle: contract item 7 and the Euler singularity at theta = +/-90 deg: started pitching up
    through 86 deg at 1 rad/s, the Euler variant stops at 89.9 deg (status ``stopped``, its whole
    reason given) while the daemon's default (quaternions) flies on through 90 deg; snapshot,
    trim and reset work in that mode."""
    from sim_core.scenario import InitialCondition

    up = Scenario(initial=InitialCondition(
        trim=False, alt_m=3000.0, tas_mps=150.0, pitch_rad=math.radians(86.0), alpha_rad=0.05, rates_radps=(0.0, 1.0, 0.0), throttle=1.0,
    ))  # fmt: skip
    flown = {}
    for attitude in ("quaternion", "euler"):
        desk = Desk(tmp_path, EngineSource("f16", up, **({"attitude": "euler"} if attitude == "euler" else {})))  # type: ignore[arg-type]
        desk.fly(3.0)
        flown[attitude] = desk("status")
        if attitude == "quaternion":
            assert flown[attitude]["attitude"] == "quaternion" and desk.source.time_s() == pytest.approx(3.0)
            desk("snapshot_save", name="up")
            desk("snapshot_recall", name="up")
            assert desk.source.time_s() == pytest.approx(3.0)
            desk("trim", tas_mps=150.0, alt_m=3000.0)
            assert desk("reset")["t_s"] == 0.0
    assert flown["quaternion"]["state"] != "stopped" and flown["quaternion"]["stop_reason"] is None
    assert flown["euler"]["state"] == "stopped"
    reason = flown["euler"]["stop_reason"]  # the engine's whole message, down to the state it stopped in
    assert reason.startswith("run stopped at t = ") and "Euler angles are singular" in reason and "; state: " in reason


def test_a_stopped_run_says_its_whole_reason(desk: Desk) -> None:
    """Oracle: contract item 7: when the source stops, status and every frame carry the stop
    reason in full (however long), not cut."""
    from ftelab.daemon.sources import SourceStopped

    reason = "run stopped at t = 1.0000 s: " + "the state left the envelope; " * 20
    source = desk.source

    def stop(n: int) -> np.ndarray:
        raise SourceStopped(reason)

    desk.daemon._produce = stop
    desk.daemon._advance(1)
    assert desk("status")["stop_reason"] == reason and desk("status")["state"] == "stopped"
    assert desk.daemon._frame_header()["stop_reason"] == reason
    assert source.time_s() == 0.0


def test_the_euler_option_keeps_the_old_variant() -> None:
    """Oracle: contract item 7: ``ftelab daemon --attitude euler`` builds the engine with Euler
    angles (the parser's value reaches the source)."""
    import argparse

    from ftelab.daemon import cli

    root = argparse.ArgumentParser()
    cli.add_parser(root.add_subparsers())
    assert root.parse_args(["daemon"]).attitude == "quaternion"
    assert root.parse_args(["daemon", "--attitude", "euler"]).attitude == "euler"
    assert EngineSource("navion", Scenario(), attitude="euler").attitude == "euler"


def test_the_loading_alarm_follows_the_loading_a_reset_or_a_recall_puts_back(desk: Desk) -> None:
    """Oracle: issue 17 (screens must not stay stale after a reset or a recall): the
    ``loading_limits`` alarm is active exactly while the loading is outside the limits: a reset
    that keeps the illegal loading keeps it, a plain reset clears it, a recall of a snapshot
    taken with the illegal loading raises it again."""

    def alarmed() -> bool:
        return any(a["id"] == "loading_limits" for a in desk("status")["alarms"])

    desk("loading", cg_x_mac=0.60, confirm=True)  # far aft of any envelope
    assert alarmed()
    desk("snapshot_save", name="aft")
    desk("reset", keep_loading=True)
    assert alarmed()
    desk("reset")
    assert not alarmed()
    desk("snapshot_recall", name="aft")
    assert alarmed()


def test_a_reset_that_cannot_trim_at_the_kept_loading_is_refused_and_changes_nothing(desk: Desk) -> None:
    """Oracle: "bad input gets a clear error and changes nothing": at 150 % MAC no elevator trims
    the aircraft, so a reset keeping that loading is refused (trim_failed, saying it kept the
    loading) and the time, loading and failure history are as they were."""
    desk("loading", cg_x_mac=1.5, confirm=True)
    desk.fly(0.5)
    before = desk("status")
    with pytest.raises(CommandFailed) as err:
        desk("reset", keep_loading=True)
    assert err.value.code == "trim_failed" and err.value.message.startswith("reset keeping the loading: no trim")
    after = desk("status")
    assert (after["t_s"], after["loading"], after["failures"]) == (before["t_s"], before["loading"], before["failures"])
