"""The console's store, units and key table, without a terminal."""

from __future__ import annotations

import math

import numpy as np
import pytest

from console.keys import KEYS, TABS
from console.store import SAMPLE_HZ, Store
from console.units import Q, show

CATALOGUE = {
    "signals": [{"name": "t_s"}, {"name": "alt_msl_m"}, {"name": "psi_rad"}],
    "stations": [{"name": "pilot", "max_kg": 100.0}, {"name": "bad"}, 7],
}


def frame(t: float, alt: float = 1000.0) -> dict:
    return {"t_s": t, "signals": {"t_s": t, "alt_msl_m": alt, "psi_rad": 0.0}}


def test_history_is_sampled_windowed_and_decimated() -> None:
    """Oracle: the store's contract: history at SAMPLE_HZ (10 Hz) whatever the frame rate; a window
    keeps the newest window_s seconds; decimation keeps at most max_points."""
    st = Store()
    st.set_catalogue(CATALOGUE, "instructor")
    for k in range(30 * 60):  # 60 s at 30 Hz
        st.add_frame(frame(k / 30.0, alt=float(k)))
    t, cols = st.history(["alt_msl_m"], 30.0, 10_000)
    assert len(t) == pytest.approx(30.0 * SAMPLE_HZ, abs=2)
    assert t[-1] - t[0] <= 30.0 and np.all(np.diff(t) > 0.099)
    assert cols["alt_msl_m"][-1] == t[-1] * 30.0  # the newest sample's own value
    t, _ = st.history(["alt_msl_m"], 600.0, 50)
    assert len(t) <= 61


def test_the_history_goes_on_across_a_reset_with_a_mark_at_the_jump() -> None:
    """Oracle: by hand.  10 s flown (samples at 0.0 .. 9.9 s), then a reset puts the simulated
    time back to 0 and 5 s more are flown.  The chart time goes on: the first sample after the
    reset is one sample period (0.1 s) after the last one before it (chart 10.0 s, sim 0.0 s); the
    offset is 10.0 s, so the last chart time is 14.9 s; nothing is lost; the reset command's event
    (here before the jump's frame) names the jump mark J1; marks before the jump stay where they were."""
    st = Store()
    st.set_catalogue(CATALOGUE, "instructor")
    for k in range(100):
        st.add_frame(frame(k / 10.0, alt=1000.0 + k))
    st.add_event({"t_s": 2.0, "kind": "command", "data": {"command": "freeze"}})
    st.add_event({"t_s": 8.0, "kind": "command", "data": {"command": "trim"}})
    st.add_event({"t_s": 9.0, "kind": "command", "data": {"command": "snapshot_save"}})  # changes nothing: no mark
    st.add_event({"t_s": 0.0, "kind": "command", "data": {"command": "reset"}})  # comes before the frame at t = 0
    for k in range(50):
        st.add_frame(frame(k / 10.0, alt=500.0))
    trace = st.between(["alt_msl_m"], -math.inf, math.inf)
    assert len(trace.t) == 150 and np.all(np.diff(trace.t) > 0.099)
    assert trace.t[100] == pytest.approx(10.0) and trace.sim_t[100] == 0.0 and trace.cols["alt_msl_m"][99] == 1099.0
    assert st.offset_s == pytest.approx(10.0) and st.chart_now == pytest.approx(14.9)
    assert [(m.label, m.text) for m in st.markers] == [("C1", "freeze"), ("C2", "trim"), ("J1", "reset")]
    assert st.markers[-1].chart_t == pytest.approx(10.0) and st.markers[1].chart_t == 8.0
    assert st.offset_s_at(9.0) == 0.0 and st.offset_s_at(12.0) == pytest.approx(10.0)
    assert len(st.recent(["alt_msl_m"], 600.0).t) == 50  # the trend looks only after the jump
    assert st.chart_oldest == 0.0


def test_a_recall_event_after_its_jump_names_it_and_later_marks_follow_the_offset() -> None:
    """Oracle: by hand.  Flown to 20 s, a snapshot taken at 5 s recalled: the frame at 5 s comes
    first (mark "time jump"), its command event just after renames it "recall".  An alarm at
    sim 6 s is then at chart 20.0 - 0.1 + ... : offset = 19.9 + 0.1 - 5 = 15, chart 21 s."""
    st = Store()
    st.set_catalogue(CATALOGUE, "instructor")
    for k in range(200):
        st.add_frame(frame(k / 10.0))
    st.add_frame(frame(5.0))
    assert st.markers[-1].text == "time jump"
    st.add_event({"t_s": 5.0, "kind": "command", "data": {"command": "snapshot_recall", "args": {"name": "a"}}})
    for k in range(51, 61):
        st.add_frame(frame(k / 10.0))
    st.add_event({"t_s": 6.0, "kind": "alarm", "message": "alarm stall: ...", "data": {"alarm": "stall", "severity": "warning"}})
    assert [(m.label, m.text) for m in st.markers] == [("J1", "recall"), ("A1", "alarm stall")]
    assert st.offset_s == pytest.approx(15.0) and st.markers[-1].chart_t == pytest.approx(21.0)


def test_a_manoeuvre_mark_lies_at_its_start_and_marks_stay_in_time_order() -> None:
    """Oracle: by hand: a doublet commanded at 1 s with a 5 s delay is marked at 6 s (M1), a trim
    commanded at 3 s (C1) comes before it; the pacing alarm is not marked."""
    st = Store()
    st.set_catalogue(CATALOGUE, "instructor")
    for k in range(40):
        st.add_frame(frame(k / 10.0))
    st.add_event(
        {
            "t_s": 1.0,
            "kind": "command",
            "data": {"command": "manoeuvre", "args": {"control": "elevator", "shape": "doublet", "amplitude": 0.0349, "delay_s": 5.0}},
        }
    )
    st.add_event({"t_s": 3.0, "kind": "command", "data": {"command": "trim"}})
    st.add_event({"t_s": 3.5, "kind": "alarm", "message": "alarm pacing: overrun", "data": {"alarm": "pacing", "severity": "warning"}})
    assert [(m.label, m.chart_t) for m in st.markers] == [("C1", 3.0), ("M1", 6.0)]


def test_the_backlog_before_the_first_frame_is_marked_and_one_from_before_a_jump_is_not() -> None:
    """Oracle: the console's connect sequence (console/app.py: the daemon's recent events are
    merged, perhaps before the first frame): with no frame yet every event is this flight's;
    once frames say t = 20 s, an event at 50 s belongs to a flight before a jump back: no mark."""
    fired = {"kind": "failure", "t_s": 50.8, "data": {"what": "failure_active", "failure": {"id": "engine.1"}}}
    st = Store()
    st.set_catalogue(CATALOGUE, "instructor")
    st.add_event(fired)
    assert [(m.label, m.text, m.chart_t) for m in st.markers] == [("F1", "engine.1 fired", 50.8)]
    st = Store()
    st.set_catalogue(CATALOGUE, "instructor")
    st.add_frame(frame(20.0))
    st.add_event(fired)
    assert not st.markers


def test_a_recall_from_the_backlog_names_no_jump() -> None:
    """Oracle: by hand: a console connecting at wall time 1000 s is sent a recall made at 900 s
    (more than LIVE_EVENT_S = 30 s before): the flight it sees has no jump, so no J mark, even
    3 s of flight later; a recall sent at 999 s that puts no time back is marked where it came."""
    st = Store(clock=lambda: 1000.0)
    st.set_catalogue(CATALOGUE, "instructor")
    st.add_frame(frame(100.0))
    st.add_event({"t_s": 36.0, "wall_s": 900.0, "kind": "command", "data": {"command": "snapshot_recall"}})
    for k in range(1, 50):
        st.add_frame(frame(100.0 + k / 10.0))
    assert not st.markers
    st.add_event({"t_s": 104.9, "wall_s": 999.0, "kind": "command", "data": {"command": "snapshot_recall"}})
    for k in range(50, 90):
        st.add_frame(frame(100.0 + k / 10.0))
    assert [(m.label, m.text, m.chart_t) for m in st.markers] == [("J1", "recall", pytest.approx(104.9))]


def test_garbage_is_ignored_or_shown_as_dashes() -> None:
    """Oracle: the bad-input rule: a malformed frame changes nothing; a non-number signal reads
    '----'; malformed catalogue entries are dropped, not crashed on."""
    st = Store()
    st.set_catalogue(CATALOGUE, "instructor")
    assert [s["name"] for s in st.catalogue["stations"]] == ["pilot"]
    assert st.add_frame(frame(1.0)) is True
    for bad in ({"t_s": "now", "signals": {}}, {"t_s": math.nan, "signals": {}}, {"t_s": 2.0, "signals": [1, 2]}, {}):
        assert st.add_frame(bad) is False
    assert st.latest is not None and st.latest["t_s"] == 1.0
    st.add_frame({"t_s": 3.0, "signals": {"alt_msl_m": "high", "psi_rad": True}})
    assert show("alt_msl_m", st.values).strip() == "----" and show("psi_rad", st.values).strip() == "----"
    st.add_event({"t_s": "later", "kind": "command", "data": 3})
    st.add_alarm({"severity": "critical"})
    assert not st.alarms


def test_units_are_the_ftes() -> None:
    """Oracle: the definitions of the foot (0.3048 m), the knot (1852 m/h) and the degree."""
    assert Q["alt_msl_m"].text(304.8).strip() == "1000"
    assert Q["cas_mps"].value(1852.0 / 3600.0 * 250.0) == pytest.approx(250.0)
    assert Q["vs_mps"].value(0.3048 * 1000.0 / 60.0) == pytest.approx(1000.0)
    assert Q["psi_rad"].text(-math.pi / 2).strip() == "270.0" and Q["psi_rad"].text(2 * math.pi - 1e-9).strip() == "0.0"
    assert Q["cg_x_mac"].unit == "% MAC" and Q["cg_x_mac"].value(0.25) == pytest.approx(25.0)


def test_every_screen_has_a_number_key_and_keys_are_unique() -> None:
    """Oracle: the issue: switch screens with number keys; every action has one key."""
    keys = [k.key for k in KEYS]
    assert len(keys) == len(set(keys))
    assert [k.key for k in KEYS[: len(TABS)]] == [str(i + 1) for i in range(len(TABS))]
    for k in KEYS:
        assert k.help and k.label


def test_commands_the_source_cannot_run_are_unavailable() -> None:
    """Oracle: docs/protocol.md: a command whose `needs` is not among the source's capabilities is
    refused by the daemon, so the console greys its key; an older daemon that lists no
    capabilities keeps every key."""
    from console.store import Store

    st = Store()
    st.set_catalogue(
        {
            "capabilities": ["failures"],
            "commands": [{"name": "freeze", "needs": "step"}, {"name": "fail", "needs": "failures"}, {"name": "status"}],
        },
        "instructor",
    )
    assert not st.command_available("freeze") and st.command_available("fail") and st.command_available("status")
    assert not st.command_available("nonexistent")
    st.set_catalogue({"commands": [{"name": "freeze", "needs": "step"}]}, "instructor")
    assert st.command_available("freeze")


def test_events_stay_in_wall_clock_order() -> None:
    """Oracle: the store's contract (the Events screen shows the log in time order): an event older
    than the newest (an alarm the daemon sends again on connect) goes in its place and says so;
    one without a wall-clock time counts as the newest; a full log drops its oldest."""
    st = Store()
    assert st.add_event({"wall_s": 10.0, "message": "a"}) and st.add_event({"wall_s": 30.0, "message": "c"})
    assert st.add_event({"wall_s": 20.0, "message": "b"}) is False
    assert st.add_event({"message": "no time"}) is True
    assert [e["message"] for e in st.events] == ["a", "b", "c", "no time"]
    assert st.add_event({"wall_s": 40.0, "message": "d"}) is True
    assert [e["message"] for e in st.events][-1] == "d"

    full = Store()
    full.events = type(st.events)(({"wall_s": float(k), "message": str(k)} for k in range(3)), maxlen=3)
    assert full.add_event({"wall_s": 1.5, "message": "1.5"}) is False
    assert [e["message"] for e in full.events] == ["1", "1.5", "2"]


def test_the_readers_of_the_daemons_numbers() -> None:
    """Oracle: console/values.py's contract: a real number is a float (NaN and infinities pass
    through ``number``), anything else (bools, strings, None) is not a number; ``finite`` keeps only
    finite floats and reads -0.0 as 0.0."""
    from console.values import finite, items, mapping, number, section

    assert number(3) == 3.0 and isinstance(number(3), float) and number(math.inf) == math.inf
    for bad in (True, "1.5", None, [1.0]):
        assert math.isnan(number(bad)) and number(bad, 7.0) == 7.0 and finite(bad) is None
    assert math.isnan(number(math.nan, 7.0))  # a NaN is a number: the default is for what is not one
    assert finite(math.nan) is None and finite(-math.inf) is None and finite(2) == 2.0
    assert str(finite(-0.0)) == "0.0"
    assert mapping([1]) == {} and mapping({"a": 1}) == {"a": 1}
    cat = {"limits": {"cg_envelope": {"mass_kg": [1.0, 2.0]}}, "engines": "two"}
    assert items(section(cat, "limits", "cg_envelope"), "mass_kg") == [1.0, 2.0]
    assert section(cat, "limits", "nothing") == {} and items(cat, "engines") == []


def test_typed_numbers_are_parsed_or_refused_by_name() -> None:
    """Oracle: the forms' contract (docs/console.md: a bad value is refused with a message naming
    the field, and nothing is sent): finite numbers only; a whole number may be written 7 or 7.0."""
    from console.units import parse_number, parse_whole

    assert parse_number(" 12.5 ", "QNH") == 12.5 and parse_whole("7.0", "seed") == 7 and parse_whole(" 3 ", "seed") == 3
    with pytest.raises(ValueError, match=r"^QNH: 'abc' is not a number$"):
        parse_number("abc", "QNH")
    with pytest.raises(ValueError, match=r"^Pilot: 'x' is not a mass in kg$"):
        parse_number("x", "Pilot", expected="a mass in kg")
    with pytest.raises(ValueError, match="must be finite"):
        parse_number("inf", "CG")
    for bad in ("7.5", "seven"):
        with pytest.raises(ValueError, match="seed: .* is not a whole number"):
            parse_whole(bad, "seed")
