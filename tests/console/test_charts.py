"""The strip charts' pure parts: ticks, the wrap-aware angle scale, mark labels, the view's
arithmetic behind the keys, trend arrows and the FTE units of the signals the charts can plot."""

from __future__ import annotations

import math

import numpy as np
import pytest

from console.units import SHORT_W, Q, quantity
from console.widgets.chart_marks import mark_for
from console.widgets.chart_scale import angle_scale, nice_step, tick_labels, ticks, whole_turn_ticks
from console.widgets.chart_view import ChartView
from console.widgets.readouts import DOWN, STEADY, UP, trend_arrow
from console.widgets.strip import group_for


# --- ticks ----------------------------------------------------------------------------------
def test_ticks_are_round_and_evenly_spaced() -> None:
    """Oracle: by hand.  The issue's altitude axis 7966.2..8106.2 (span 140) in at most 5 parts:
    140 / 5 = 28, the next 1-2-2.5-5 step is 50, so 8000, 8050, 8100 (not 8106.2, 8071.2 ...)."""
    assert nice_step(140.0, 5) == 50.0
    assert ticks(7966.2, 8106.2, target=5) == [8000.0, 8050.0, 8100.0]
    assert ticks(-3.3, 2.1, target=4) == [-2.0, 0.0, 2.0]  # 5.4 / 4 = 1.35 -> 2
    assert ticks(0.0, 10.0, target=4) == [0.0, 2.5, 5.0, 7.5, 10.0]  # 10 / 4 = 2.5 exactly
    assert nice_step(0.9, 3) == 0.5 and nice_step(0.031, 5) == 0.01  # 0.3 -> 0.5; 0.0062 -> 0.01
    assert tick_labels([0.0, 2.5, 5.0]) == ["0.0", "2.5", "5.0"]  # 2.5 steps need a decimal
    assert tick_labels([8000.0, 8050.0, 8100.0]) == ["8000", "8050", "8100"]
    assert tick_labels([0.04, 0.06]) == ["0.04", "0.06"]


def test_tick_labels_of_an_unwrapped_angle_read_the_true_angle() -> None:
    """Oracle: heading is taken modulo 360 into 0..360 and roll into -180..180 (by hand)."""
    assert tick_labels([350.0, 355.0, 360.0, 365.0, 370.0], wrap_lo=0.0) == ["350", "355", "0", "5", "10"]
    assert tick_labels([170.0, 180.0, 190.0], wrap_lo=-180.0) == ["170", "-180", "-170"]
    assert whole_turn_ticks(0.0) == [0.0, 90.0, 180.0, 270.0, 360.0]
    assert tick_labels(whole_turn_ticks(-180.0)) == ["-180", "-90", "0", "90", "180"]


# --- the angle scale --------------------------------------------------------------------------
def test_heading_through_north_is_one_continuous_line() -> None:
    """Oracle: a steady right turn through north, 357..3 deg at 1 deg a sample: the drawn trace
    steps by +1 everywhere (no 360 jump: the issue's ``369.0 ... -9.3``) and its centre (360) is
    put back in 0..360 (at 0), so the values drawn are -3..3."""
    heading = np.array([357.0, 358.0, 359.0, 0.0, 1.0, 2.0, 3.0])
    scale = angle_scale([heading], wrap_lo=0.0)
    assert scale.continuous
    np.testing.assert_allclose(scale.series[0], [-3.0, -2.0, -1.0, 0.0, 1.0, 2.0, 3.0])


def test_roll_through_inverted_and_two_channels_share_the_scale() -> None:
    """Oracle: by hand.  Roll 178, 179, -180, -179 is a roll right through inverted: 178..181,
    centre 179.5 already in -180..180.  Heading 359 with a track of 1 (2 deg of drift): the track
    is brought within half a turn of the heading (361), both drawn about 0: -1 and +1."""
    roll = angle_scale([np.array([178.0, 179.0, -180.0, -179.0])], wrap_lo=-180.0)
    np.testing.assert_allclose(roll.series[0], [178.0, 179.0, 180.0, 181.0])
    both = angle_scale([np.array([359.0, 359.0]), np.array([1.0, 1.0])], wrap_lo=0.0)
    np.testing.assert_allclose(both.series[0], [-1.0, -1.0])
    np.testing.assert_allclose(both.series[1], [1.0, 1.0])


def test_a_whole_turn_is_drawn_on_the_fixed_turn_broken_at_the_wrap() -> None:
    """Oracle: two full turns at 30 deg a sample spread over 720 deg unwrapped (more than the
    300 deg limit): the values are drawn in 0..360 as they are, with a gap (NaN) where each
    crosses north (330 -> 0), and NaNs stay NaN."""
    heading = np.array([(30.0 * k) % 360.0 for k in range(25)])
    heading[5] = np.nan
    scale = angle_scale([heading], wrap_lo=0.0)
    assert not scale.continuous
    drawn = scale.series[0]
    assert np.isnan(drawn[5]) and np.isnan(drawn[12]) and np.isnan(drawn[24])  # 0 after 330: breaks
    ok = drawn[np.isfinite(drawn)]
    assert ok.min() >= 0.0 and ok.max() < 360.0 and drawn[11] == 330.0


# --- marks ----------------------------------------------------------------------------------
def _command(command: str, t: float = 10.0, **args: object) -> dict[str, object]:
    return {"kind": "command", "t_s": t, "message": f"{command} applied", "data": {"command": command, "args": args}}


def test_marks_are_named_by_type_and_what_happened() -> None:
    """Oracle: the daemon's event maps (ftelab/daemon/app.py: a command's data has command and
    args; a failure's ``what`` and ``failure``; an alarm's ``alarm`` and ``severity``).  A
    doublet commanded at t = 10 s with a 5 s delay starts at 15 s: its mark is there."""
    m = mark_for(_command("manoeuvre", control="rudder", shape="doublet", amplitude=math.radians(2.0), delay_s=5.0))
    assert m is not None and (m.type, m.sim_t, m.text) == ("M", 15.0, "rudder doublet +2.0 deg")
    fired = {"kind": "failure", "t_s": 44.9, "data": {"what": "failure_active", "failure": {"id": "engine.1", "mode": "flameout"}}}
    m = mark_for(fired)
    assert m is not None and (m.type, m.sim_t, m.text) == ("F", 44.9, "engine.1 fired")
    m = mark_for({"kind": "alarm", "t_s": 3.0, "message": "alarm stall: ...", "data": {"alarm": "stall", "severity": "warning"}})
    assert m is not None and (m.type, m.text) == ("A", "alarm stall")
    m = mark_for(_command("fail", id="engine.1", mode="flameout"))
    assert m is not None and (m.type, m.text) == ("C", "fail engine.1")


def test_no_mark_for_pacing_for_bookkeeping_or_for_the_consoles_copy_of_an_alarm() -> None:
    """Oracle: the issue: pacing alarms stay off the plots; commands that change nothing (a
    snapshot, a recording, a note) get no mark; the console's own copy of an alarm message
    (``<id> raised: ...``, no data) would mark the alarm twice; armed failures have not fired."""
    pacing = {"kind": "alarm", "t_s": 1.0, "message": "alarm pacing: frame overrun", "data": {"alarm": "pacing", "severity": "warning"}}
    copy = {"kind": "alarm", "t_s": 1.0, "message": "stall raised: alpha beyond the stall angle"}
    own_copy_of_pacing = {"kind": "alarm", "t_s": 1.0, "message": "pacing raised: frame overrun"}
    overrun = {"kind": "limit", "t_s": 1.0, "message": "frame overrun: the loop fell behind"}
    armed = {"kind": "failure", "t_s": 1.0, "data": {"what": "failure_armed", "failure": {"id": "engine.1"}}}
    for event in (pacing, copy, own_copy_of_pacing, overrun, armed, _command("snapshot_save"), _command("note"), _command("reset")):
        assert mark_for(event) is None, event


# --- the view (pause, scroll, zoom, cursor) ------------------------------------------------
def test_pause_scroll_zoom_and_cursor_arithmetic() -> None:
    """Oracle: by hand, a 120 s window paused at chart time 300 s: a scroll is a quarter window
    (30 s); zooming in from 120 s gives 60 s and keeps the cursor's place in the window (the
    cursor at the right edge stays there); a cursor step is a fiftieth (60 / 50 = 1.2 s); the
    picture never scrolls past the newest data."""
    v = ChartView(window_s=120.0)
    assert v.span(300.0) == (180.0, 300.0) and v.live
    v.scroll(-1, 300.0)  # pauses first
    assert not v.live and v.paused_at == 300.0 and v.span(310.0) == (150.0, 270.0) and v.cursor == 270.0
    v.zoom(-1, 310.0)
    assert v.window_s == 60.0 and v.span(310.0) == (210.0, 270.0) and v.cursor == 270.0
    v.move_cursor(-1, 310.0)
    assert v.cursor == pytest.approx(268.8)
    v.scroll(+1, 310.0)
    v.scroll(+1, 310.0)
    v.scroll(+1, 310.0)
    assert v.span(310.0) == (250.0, 310.0)  # 270 + 15 + 15 + 15 would be 315: clamped at the newest
    assert v.ref(999.0) == 300.0  # the frozen picture's x labels count from the pause
    v.zoom(+1, 310.0)
    v.go_live()
    assert v.live and v.cursor is None and v.window_s == 120.0 and v.span(400.0) == (280.0, 400.0)


def test_the_cursor_drags_the_picture_at_its_edge() -> None:
    """Oracle: by hand: a 10 s window paused at 100 s, the cursor at 100; fifty steps back (0.2 s
    each) bring it to 90 (the left edge); one more moves the picture 0.2 s back with it."""
    v = ChartView(window_s=10.0)
    v.pause(100.0)
    for _ in range(51):
        v.move_cursor(-1, 100.0)
    assert v.cursor == pytest.approx(89.8) and v.span(100.0)[0] == pytest.approx(89.8)


# --- trend arrows -----------------------------------------------------------------------------
def test_trend_arrows_follow_the_slope_beyond_a_dead_band() -> None:
    """Oracle: by hand.  Two seconds at 10 Hz: a climb at 600 fpm (10 ft/s) is up; at 60 fpm
    (1 ft/s, under the 5 ft/s band) steady; a heading turning left through north (1, 0.5, 0, 359.5
    ...: -5 deg/s, not a +360 jump) is down; +-3 ft of noise around a level altitude is steady."""
    t = np.arange(21) * 0.1
    ft = 0.3048
    assert trend_arrow(t, 1000.0 + 10.0 * t * ft, Q["alt_msl_m"]) == UP
    assert trend_arrow(t, 1000.0 + 1.0 * t * ft, Q["alt_msl_m"]) == STEADY
    psi = np.radians((1.0 - 5.0 * t) % 360.0)
    assert trend_arrow(t, psi, Q["psi_rad"]) == DOWN
    noise = np.random.default_rng(1).uniform(-3.0, 3.0, t.size) * ft
    assert trend_arrow(t, 1000.0 + noise, Q["alt_msl_m"]) == STEADY
    assert trend_arrow(t[:4], t[:4], Q["alt_msl_m"]) == ""  # too little history: no arrow


# --- units of any signal ------------------------------------------------------------------------
def test_any_signal_has_an_fte_unit_and_a_label_that_fits() -> None:
    """Oracle: the definitions: 1 lbf = 0.45359237 kg x 9.80665 m/s^2 = 4.4482216152605 N; 0 degC =
    273.15 K; 1 psf = 47.880258980 Pa.  Every read-out label fits the 7 columns of 80x24."""
    thrust = quantity("thrust_2_n")
    assert thrust is not None and thrust.unit == "lbf" and thrust.value(4448.2216152605) == pytest.approx(1000.0)
    throttle = quantity("throttle_3")
    assert throttle is not None and throttle.label == "Throttle 3" and throttle.value(0.5) == pytest.approx(50.0)
    assert Q["temp_k"].value(288.15) == pytest.approx(15.0) and Q["qbar_pa"].value(47.880258980) == pytest.approx(1.0)
    assert Q["lat_deg"].value(45.5) == 45.5  # already in degrees: the name says so
    assert Q["phi_rad"].text(math.pi).strip() == "-180.0" and Q["psi_rad"].text(-1e-6).strip() == "0.0"
    assert all(len(q.name) <= SHORT_W for q in Q.values())
    assert quantity("no_such_signal") is None
    group = group_for("signal:q_radps")
    assert group is not None and group.title == "Pitch rate (deg/s)" and group.signals == ("q_radps",)
    assert group_for("signal:no_such_signal") is None and group_for("rates") is not None


def test_a_range_between_two_coarse_ticks_gets_a_finer_step() -> None:
    """Oracle: by hand: 41.6..193.6 in 2 parts would be steps of 100 (only 100 inside): one tick
    says nothing, so the step halves to 50: 50, 100, 150."""
    assert ticks(41.6, 193.6, target=2) == [50.0, 100.0, 150.0]
    assert ticks(5.0, 5.0) == [] and ticks(0.0, math.nan) == []


def test_scroll_and_cursor_stop_at_the_oldest_sample() -> None:
    """Oracle: by hand: 7 s of history (chart 74..81 s) in a 60 s window paused at 81: the picture
    cannot scroll back (the window would start before the data: the edge stays at 81), and the
    cursor, 8 steps of 1.2 s back (9.6 s), stops at the oldest sample, 74."""
    v = ChartView(window_s=60.0)
    v.scroll(-1, 81.0, oldest=74.0)
    assert v.span(81.0) == (21.0, 81.0)
    for _ in range(8):
        v.move_cursor(-1, 81.0, oldest=74.0)
    assert v.cursor == 74.0


def test_a_title_too_wide_keeps_the_ranges_and_the_unit() -> None:
    """Oracle: by hand: plotext drops a title wider than the plot, so the title gives way first
    (the channel names and the unit say what is plotted), then the last ranges."""
    from console.widgets.strip import _fit_title

    parts = ["CAS 250.0..252.0", "TAS 262.0..265.0"]
    assert _fit_title("Speeds (kt)", parts, 60) == "Speeds (kt)  CAS 250.0..252.0  TAS 262.0..265.0"
    assert _fit_title("Airspeed / ground speed (kt)", parts, 40) == "CAS 250.0..252.0  TAS 262.0..265.0 (kt)"
    assert _fit_title("Altitude (ft)", ["min..max 8000..8100"], 25) == "Altitude (ft)"
