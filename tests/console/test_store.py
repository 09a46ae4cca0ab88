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


def test_time_going_back_restarts_the_history_and_drops_later_marks() -> None:
    """Oracle: after a reset or a recall the simulated time goes back: the charts must not join the
    old and the new flight, and event marks after the new time no longer apply."""
    st = Store()
    st.set_catalogue(CATALOGUE, "instructor")
    for k in range(100):
        st.add_frame(frame(k / 10.0))
    st.add_event({"t_s": 2.0, "kind": "command", "data": {"command": "freeze"}})
    st.add_event({"t_s": 8.0, "kind": "command", "data": {"command": "manoeuvre"}})
    st.add_event({"t_s": 9.0, "kind": "command", "data": {"command": "snapshot_save"}})  # changes nothing: no mark
    assert [m[1] for m in st.markers] == ["freeze", "manoeuvre"]
    st.add_frame(frame(5.0))
    t, _ = st.history(["alt_msl_m"], 600.0, 1000)
    assert list(t) == [5.0]
    assert [m[1] for m in st.markers] == ["freeze"]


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
