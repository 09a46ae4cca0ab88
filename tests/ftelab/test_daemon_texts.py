"""What the daemon says (issue 17, contract item 8): command events and alarms in FTE units, one
event per alarm, a pacing alarm raised once and cleared once; and ``ftelab ctl`` sending the new
arguments and commands (its command line is generated from the registry)."""

from __future__ import annotations

import argparse
import math

import numpy as np
import pytest

from ftelab import ctl
from ftelab.daemon.events import AlarmBoard, EventLog
from ftelab.daemon.pacing import Pacer
from ftelab.daemon.texts import command_text
from ftelab.daemon.watchdogs import PACING_CLEAR_S, LimitWatch, PacingWatch

KT = 1852.0 / 3600.0  # m/s per knot, exact


class Board:
    """An event log and an alarm board, recording what they deliver."""

    def __init__(self) -> None:
        self.t = 0.0
        self.events = EventLog(now_s=lambda: self.t, deliver=lambda e: None)
        self.alarms = AlarmBoard(self.events, now_s=lambda: self.t, deliver=lambda a: None)

    def said(self) -> list[tuple[str, str]]:
        return [(str(e["kind"]), str(e["message"])) for e in self.events.recent(100)]


def test_the_manoeuvre_event_speaks_degrees_and_seconds() -> None:
    """Oracle: the issue's example: amplitude 0.03491 rad is a 2.0 deg doublet (180/pi deg per
    rad); a stick or throttle amplitude is a fraction, not an angle."""
    text = command_text("manoeuvre", {"control": "rudder", "shape": "doublet", "amplitude": 0.0349066, "width_s": 1.0}, {})
    assert text == "manoeuvre: rudder doublet 2.0 deg, width 1.0 s"
    stick = command_text(
        "manoeuvre", {"control": "stick_pitch", "shape": "step", "amplitude": 0.2, "delay_s": 2.0}, {"starts_at_t_s": 12.0}
    )
    assert stick == "manoeuvre: stick_pitch step 0.20, width 1.0 s, starts at t = 12.0 s"


def test_other_commands_speak_fte_units() -> None:
    """Oracle: the unit definitions (1 ft = 0.3048 m, 1 kt = 1852/3600 m/s): a reposition to
    3048 m at 100 kt reads 10000 ft and 100.0 kt; a CG fraction reads % MAC; a crossing value is
    in the unit of its signal; a fuel map in kg."""
    assert command_text("reposition", {"alt_m": 3048.0, "tas_mps": 100 * KT}, {}) == "reposition: alt 10000 ft, tas 100.0 kt"
    assert (
        command_text("loading", {"cg_x_mac": 0.335, "fuel_kg": {"left_tip": 20.0}}, {}) == "loading: CG 33.5 % MAC, fuel left_tip 20.0 kg"
    )
    applied = {"mass_kg": 2086.6, "cg_x_mac": 0.36, "violations": ["CG 36.0 % MAC is aft of the 35.0 % MAC limit"]}
    assert command_text("loading", {"cg_x_mac": 0.36, "confirm": True}, applied) == (
        "loading: CG 36.0 % MAC: now 2087 kg, CG 36.0 % MAC (outside the limits, confirmed)"
    )
    fail = command_text("fail", {"id": "elevator", "mode": "jam", "signal": "alt_msl_m", "value": 2429.0}, {})
    assert fail == "fail: id elevator, mode jam, signal alt_msl_m, value 7969 ft"


class Limited:
    """A source at an angle of attack we set, with a 15 deg stall angle."""

    signal_names = ("cas_mps", "mach", "alpha_rad")

    def __init__(self) -> None:
        self.alpha = 0.0

    def current(self) -> np.ndarray:
        return np.array([50.0, 0.2, self.alpha])

    def limits(self) -> dict[str, float]:
        return {"vne_mps": 200 * KT, "mmo": 0.6, "stall_alpha_rad": math.radians(15.0)}


def test_a_limit_is_one_alarm_and_one_event_worded_at_its_boundary() -> None:
    """Oracle: issue 17 ("15.0 deg beyond the stall angle 15.0 deg" should not read that way;
    alarms logged once, not twice): crossing the stall angle by 0.04 deg raises the alarm with
    one event (kind ``limit``) that prints the two decimals the difference needs; staying beyond
    adds nothing; coming back clears it with one event."""
    b, src = Board(), Limited()
    watch = LimitWatch(src, b.alarms)  # type: ignore[arg-type]
    src.alpha = math.radians(15.04)
    for k in range(5):
        watch.check(1.0 + k)
    assert b.said() == [("limit", "alarm stall: angle of attack 15.04 deg, beyond the stall angle 15.0 deg")]
    src.alpha = math.radians(10.0)
    watch.check(10.0)
    assert b.said()[1:] == [("alarm", "alarm stall cleared")]


def test_the_pacing_alarm_is_raised_once_and_cleared_once() -> None:
    """Oracle: contract item 8 (no flood): a lone late tick raises nothing; a burst of overruns
    raises the alarm once however long it lasts; it clears once, after PACING_CLEAR_S without an
    overrun; a lone late tick after that raises nothing again."""
    b, pacer = Board(), Pacer(1.0 / 120.0)
    watch = PacingWatch(pacer, b.alarms)
    pacer.stats.overruns = 1
    watch.check(0.0)
    watch.check(1.0)
    assert b.said() == []
    for k in range(40):  # overruns every 0.25 s for 10 s
        pacer.stats.overruns += 1
        watch.check(2.0 + 0.25 * k)
    assert [m for _, m in b.said()] == [m for _, m in b.said() if m.startswith("alarm pacing:")] and len(b.said()) == 1
    watch.check(12.0 + PACING_CLEAR_S - 0.5)
    assert len(b.said()) == 1
    watch.check(12.0 + PACING_CLEAR_S + 0.5)
    assert b.said()[-1] == ("alarm", "alarm pacing cleared") and len(b.said()) == 2
    pacer.stats.overruns += 1
    watch.check(40.0)
    assert len(b.said()) == 2


def _ctl(*argv: str) -> tuple[str, dict[str, object]]:
    root = argparse.ArgumentParser(prog="ftelab")
    ctl.add_parser(root.add_subparsers(dest="command"))
    top = root.parse_args(["ctl", *argv])
    return ctl.request(ctl.parse(top.words, socket=top.socket, json_output=top.json))


@pytest.mark.parametrize(
    "argv,want",
    [
        (("reset",), ("reset", {})),
        (
            ("reset", "--keep-loading", "--keep-failures", "--preview"),
            ("reset", {"keep_loading": True, "keep_failures": True, "preview": True}),
        ),
        (("note", "buffet onset at 62 kt"), ("note", {"text": "buffet onset at 62 kt"})),
        (
            ("record", "start", "--channels", "alt_msl_m", "cas_mps", "--fte-units", "--events"),
            ("record_start", {"channels": ["alt_msl_m", "cas_mps"], "fte_units": True, "events": True}),
        ),
        (
            ("fail", "engine.1", "flameout", "after_s=20", "replace=true"),
            ("fail", {"id": "engine.1", "mode": "flameout", "after_s": 20.0, "replace": True}),
        ),
        (("fail", "engine.1", "flameout", "--replace"), ("fail", {"id": "engine.1", "mode": "flameout", "replace": True})),
    ],
)
def test_ctl_sends_the_new_arguments(argv: tuple[str, ...], want: tuple[str, dict[str, object]]) -> None:
    """Oracle: the registry (commands.py) and ctl's generation rules: each new argument and the
    note command are on ctl's command line as declared, and parse to the wire arguments."""
    assert _ctl(*argv) == want


def test_ctl_refuses_a_bool_that_is_not_one() -> None:
    """Oracle: ctl's usage errors (exit 2, naming the key): ``replace=maybe`` is not a bool."""
    with pytest.raises(ctl.Usage, match="replace wants true or false"):
        _ctl("fail", "engine.1", "flameout", "replace=maybe")


def test_ctl_says_a_reset_and_a_recording_in_words() -> None:
    """Oracle: the replies of docs/protocol.md: ctl's human output lists what a reset kept and
    discarded (or would discard) with the daemon's own texts, and a recording as host:path."""
    from ftelab.ctl import _human

    reset = {"t_s": 0.0, "kept": [{"what": "loading", "detail": "2087 kg, CG 33.0 % MAC"}], "discarded": []}
    assert _human("reset", reset) == "reset, t = 0.00 s\nkept loading: 2087 kg, CG 33.0 % MAC"
    assert _human("reset", {"discards": []}) == "nothing to discard"
    started = {"path": "/data/rec/a.csv", "host": "rig", "rate_hz": 120.0, "channels": ["t_s", "cas_mps"]}
    assert _human("record_start", started) == "recording to: rig:/data/rec/a.csv, 120 Hz, 2 channels"
