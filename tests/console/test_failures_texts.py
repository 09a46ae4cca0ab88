"""The Failures screen's texts and column sizing (console.panels.failure_texts, failure_tables).

Oracle: strings derived by hand from the wire contract's SI values: 7 969 ft = 2428.9512 m,
8 120 ft = 2474.976 m (151 ft apart), 2.0 deg = 0.0349066 rad, 120 kt = 61.7333 m/s; fire times
t_s + fires_in_s; column widths counted from the longest cell.
"""

from __future__ import annotations

from console.panels.failure_dialog import FailureItem
from console.panels.failure_tables import CELL_PAD, SCROLLBAR, catalogue_layout
from console.panels.failure_texts import (
    active_times,
    amount,
    arm_summary,
    fires_text,
    history_from_events,
    history_from_listing,
    jam_fallback,
    mode_text,
    pending_text,
    trigger_text,
    watch_text,
)
from sim_core.units import M_PER_FT, MPS_PER_KT

DEG = 0.017453292519943295
PCT = {"name": "percent", "unit": "%", "min": 0, "max": 100, "required": True}
POS = {"name": "position_rad", "unit": "rad", "min": -0.4, "max": 0.4, "required": False}
RATE = {"name": "rate_radps", "unit": "rad/s", "min": -0.5, "max": 0.5, "required": True}
DIR = {"name": "direction", "unit": "1", "min": -1, "max": 1, "required": True}
ENGINE = FailureItem("engine.1", "engines", "engine 1 (IO-470)", {"flameout": (), "power_loss": (PCT,)})
ELEVATOR = FailureItem(
    "elevator",
    "flight controls",
    "elevator",
    {"jam": (POS,), "hardover": (DIR,), "float": (), "loss_of_effectiveness": (PCT,), "runaway_trim": (RATE,)},
)
ITEMS = {it.id: it for it in (ENGINE, ELEVATOR)}


def test_amounts_read_as_an_fte_writes_them() -> None:
    assert amount(7969.0, "ft") == "7 969 ft"
    assert amount(12345.4, "ft") == "12 345 ft"
    assert amount(-2.0, "deg") == "-2.0 deg"
    assert amount(120.04, "kt") == "120.0 kt"
    assert amount(-0.0, "deg") == "0.0 deg"  # never "-0.0"


def test_a_fire_time_from_the_daemon_and_its_countdown_from_the_frames() -> None:
    e = {"fires_in_s": 18.8, "fires_at_t_s": 44.9}
    assert fires_text(e, listing_t=26.1, now=26.1) == "fires in 18.8 s, at t = 44.9 s"
    assert fires_text(e, listing_t=26.1, now=40.0) == "fires in 4.9 s, at t = 44.9 s"
    assert fires_text(e, listing_t=26.1, now=50.0) == "fires in 0.0 s, at t = 44.9 s"  # due: never negative
    assert fires_text(e, listing_t=26.1, now=None) == "fires in 18.8 s, at t = 44.9 s"  # no frame yet: the listing's time


def test_an_older_daemon_without_fires_at_gets_it_from_the_listing_time() -> None:
    e = {"fires_in_s": 18.8}
    assert fires_text(e, listing_t=26.1, now=30.0) == "fires in 14.9 s, at t = 44.9 s"
    assert fires_text(e, listing_t=None, now=None) == "fires in 18.8 s"  # no time at all: the countdown alone
    # the daemon says it does not know (a crossing): nothing invented
    assert fires_text({"fires_at_t_s": None}, listing_t=26.1, now=30.0) is None


def test_a_crossing_shows_its_live_value_and_distance_to_go() -> None:
    """Falling below 7 969 ft from 8 120 ft: 151 ft to go (the contract's ``to_go`` is threshold -
    now = -151 ft, signed; the FTE reads the distance)."""
    thr, now = 7969 * M_PER_FT, 8120 * M_PER_FT
    e = {"signal": "alt_msl_m", "value": thr, "sense": "falling"}
    e["watch"] = {"signal": "alt_msl_m", "now": now, "threshold": thr, "direction": "falling", "to_go": thr - now}
    assert trigger_text(e) == "when altitude MSL falls below 7 969 ft"
    assert watch_text(e, {}) == "now 8 120 ft, 151 ft to go"  # no frame value: the daemon's
    assert watch_text(e, {"alt_msl_m": 8000 * M_PER_FT}) == "now 8 000 ft, 31 ft to go"  # between polls: the frame's
    assert watch_text(e, {"alt_msl_m": 7900 * M_PER_FT}) == "now 7 900 ft, below it by 69 ft: fires on the next fall through it"
    older = {"signal": "cas_mps", "value": 120 * MPS_PER_KT, "sense": "rising"}  # no watch: from the arming and the frame
    assert watch_text(older, {"cas_mps": 100 * MPS_PER_KT}) == "now 100.0 kt, 20.0 kt to go"
    assert watch_text(older, {}) is None
    assert pending_text(older, listing_t=1.0, now=1.0, values={}) == "waits for its trigger"


def test_modes_and_their_parameters_in_fte_units() -> None:
    assert mode_text({"id": "engine.1", "mode": "power_loss", "percent": 30.0}, ITEMS) == "power loss 30 %"
    assert mode_text({"id": "elevator", "mode": "jam", "position_rad": -2.0 * DEG}, ITEMS) == "jam at -2.0 deg"
    assert mode_text({"id": "elevator", "mode": "jam"}, ITEMS) == "jam"
    assert mode_text({"id": "elevator", "mode": "hardover", "direction": -1.0}, ITEMS) == "hardover to -limit"
    assert mode_text({"id": "elevator", "mode": "runaway_trim", "rate_radps": 0.5 * DEG}, ITEMS) == "runaway trim +0.50 deg/s"
    e = {"id": "elevator", "mode": "loss_of_effectiveness", "percent": 50.0}
    assert mode_text(e, ITEMS) == "loss of effectiveness 50 %" and mode_text(e, ITEMS, "short") == "eff. loss 50 %"


def test_an_active_jam_without_a_position_takes_the_surface_from_the_frame() -> None:
    e = {"id": "elevator", "mode": "jam"}
    assert mode_text(jam_fallback(e, {"elevator_rad": -2.0 * DEG}), ITEMS) == "jam at -2.0 deg"
    given = {**e, "position_rad": 1.0 * DEG}
    assert mode_text(jam_fallback(given, {"elevator_rad": -2.0 * DEG}), ITEMS) == "jam at 1.0 deg"  # the daemon's wins
    half = {"id": "elevator.left", "mode": "jam"}
    assert jam_fallback(half, {"elevator_rad": -2.0 * DEG}) == half  # a half has no signal of its own


def test_an_active_failure_says_since_when_and_when_it_ends() -> None:
    e = {"since_s": 26.1, "ends_at_t_s": 132.0, "ends_in_s": 105.9}
    assert active_times(e, listing_t=26.1, now=44.9) == ("t = 26.1 s", "in 87.1 s, at t = 132.0 s")
    older = {"since_s": 26.1, "ends_in_s": 105.9}
    assert active_times(older, listing_t=26.1, now=44.9) == ("t = 26.1 s", "in 87.1 s, at t = 132.0 s")
    assert active_times({"since_s": 26.1}, listing_t=26.1, now=44.9) == ("t = 26.1 s", "until cleared")


def test_the_replace_question_names_the_earlier_arm() -> None:
    assert arm_summary({"fires_at_t_s": 44.9}, listing_t=26.1, now=30.0) == "fires at t = 44.9 s"
    crossing = {"signal": "alt_msl_m", "value": 7969 * M_PER_FT, "sense": "falling", "fires_at_t_s": None}
    assert arm_summary(crossing, listing_t=26.1, now=30.0) == "when altitude MSL falls below 7 969 ft"


def test_the_history_is_the_daemons_or_built_from_the_failure_events() -> None:
    h = [{"t_s": 44.9, "uid": 3, "id": "engine.1", "mode": "flameout", "what": "fired", "detail": "x"}, "junk", {"t_s": 1}]
    assert history_from_listing({"history": h}) == [h[0]]
    assert history_from_listing({"armed": []}) is None  # an older daemon keeps none

    def ev(t: float, what: str, **failure: object) -> dict[str, object]:
        return {"t_s": t, "kind": "failure", "message": f"{what} at {t}", "data": {"what": what, "failure": failure}}

    flameout = {"id": "engine.1", "mode": "flameout", "after_s": 2.0, "for_s": 10.0}
    events = [
        ev(5.0, "failure_armed", **flameout),
        {"t_s": 6.0, "kind": "command", "message": "freeze", "data": {}},
        ev(7.0, "failure_active", **flameout),
        ev(17.0, "failure_cleared", **flameout),  # 7 + 10: its own end
        ev(20.0, "failure_active", id="pitot", mode="blocked"),
        ev(25.0, "failure_cleared", id="pitot", mode="blocked"),  # by the FTE
    ]
    rows = [(r["t_s"], r["what"], r["id"], r["detail"]) for r in history_from_events(events)]
    assert rows == [
        (5.0, "armed", "engine.1", "failure_armed at 5.0"),
        (7.0, "fired", "engine.1", "failure_active at 7.0"),
        (17.0, "ended", "engine.1", "failure_cleared at 17.0"),
        (20.0, "fired", "pitot", "failure_active at 20.0"),
        (25.0, "cleared", "pitot", "failure_cleared at 25.0"),
    ]


def test_the_catalogue_columns_fit_the_width_in_whole_words() -> None:
    """Widths counted by hand: system 15 ("flight controls"), id 8 ("engine.1"), state 30
    (" FAILED loss of effectiveness "), item 17 ("engine 1 (IO-470)"), modes 57 ("jam, hardover,
    float, loss of effectiveness, runaway trim"): 127 + 5 pads of 2 + the scrollbar's 2 = 139.
    Short: system 8 ("controls"), id 8, state 8 (" FAILED ", "armed ×9"), modes 45 ("jam, hardover,
    float, eff. loss, trim runaway"): 69 + 4 pads + 2 = 79; with the item (17 + 2) it would be 98."""
    items = [ENGINE, ELEVATOR]
    full = catalogue_layout(items, 160)
    assert full.style == "full" and full.columns == ("system", "id", "state", "item", "modes")
    assert full.widths(items) == {"system": 15, "id": 8, "state": 30, "item": 17, "modes": 57}
    assert full.total(items) == 127 + 5 * CELL_PAD + SCROLLBAR == 139
    assert catalogue_layout(items, 139) == full and catalogue_layout(items, 138) != full
    narrow = catalogue_layout(items, 80)
    assert narrow.style == "short" and narrow.columns == ("system", "id", "state", "modes")
    assert narrow.widths(items) == {"system": 8, "id": 8, "state": 8, "modes": 45} and narrow.total(items) == 79
    assert narrow.modes(ELEVATOR) == "jam, hardover, float, eff. loss, trim runaway"
    assert catalogue_layout(items, 40).columns == ("id", "state", "modes")  # the least it says
