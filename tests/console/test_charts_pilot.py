"""The strip charts driven as an FTE drives them (Pilot, on the recorded stream): pause, cursor,
zoom, scroll and back to live on the Observer's keys; the picture frozen while the flight goes
on; heading through north; a time jump; any signal as a channel; read-out labels at 80x24."""

from __future__ import annotations

import math
import re
import time
from typing import Any

import numpy as np
import pytest

from console.app import ConsoleApp
from console.dialogs import ChannelsDialog
from console.messages import DaemonMessage, FrameArrived
from console.units import Q
from console.widgets.readouts import OBSERVER_READOUTS
from console.widgets.strip import StripChart
from tests.console.recorded import RecordedLink
from tests.console.test_snapshots import settle
from tests.console.waiting import until

FT_PER_M = 1.0 / 0.3048


def _app(role: str = "instructor") -> ConsoleApp:
    app = ConsoleApp(observer=role == "observer")
    app.link = RecordedLink(app, role=role)
    return app


def _chart(app: ConsoleApp, key: str) -> StripChart:
    return next(c for c in app.observer_panel.query(StripChart) if c.group.key == key)


def _plain(chart: StripChart) -> str:
    return re.sub(r"\x1b\[[0-9;]*m", "", chart.plt.build())


def _later_frames(app: ConsoleApp, seconds: float, **signals_deg: float) -> list[dict[str, Any]]:
    """Frames after the recording's last, at 10 Hz, with some signals overridden (deg, per second)."""
    last = app.link.stream["frames"][-1]
    out = []
    for k in range(1, int(seconds * 10) + 1):
        t = float(last["t_s"]) + 0.1 * k
        sig = dict(last["signals"], t_s=t)
        for name, start_rate in signals_deg.items():
            start, rate = start_rate if isinstance(start_rate, tuple) else (start_rate, 0.0)
            sig[name] = math.radians(start + rate * 0.1 * k)
        out.append({**last, "t_s": t, "signals": sig})
    return out


async def test_pause_cursor_zoom_scroll_and_back_to_live() -> None:
    """Oracle: the recorded frames themselves: the cursor's read-out names a sample time and the
    altitude there, which must be the recorded frame's at that time in ft (/ 0.3048); a zoom from
    2 min is 1 min and back; a scroll is a quarter window, and none goes before the 40 s
    recorded; ``end`` is live again."""
    async with _app().run_test(size=(160, 48)) as pilot:
        app = pilot.app
        await settle(pilot)
        view = app.observer_panel.view
        await pilot.press("h")
        assert not view.live and "PAUSED" in app.observer_panel.bar.render().plain
        for _ in range(5):
            await pilot.press("less_than_sign")
        readout = _chart(app, "alt").readout
        m = re.match(r"t (\d+\.\d) s \(([-+]\d+\.\d) s\): Alt (\d+)", readout)
        assert m, readout
        t_shown, alt_shown = float(m.group(1)), int(m.group(3))
        frame = min(app.link.stream["frames"], key=lambda f: abs(f["t_s"] - t_shown))
        assert abs(frame["t_s"] - t_shown) < 0.06
        assert alt_shown == round(frame["signals"]["alt_msl_m"] * FT_PER_M)
        assert float(m.group(2)) < 0  # five steps back from the pause
        speed = _chart(app, "speed").readout
        assert "CAS" in speed and "TAS" in speed and "GS" in speed and speed.startswith(f"t {t_shown:.1f} s")
        await pilot.press("z")
        assert view.window_s == 60.0
        await pilot.press("Z")
        assert view.window_s == 120.0
        end = view.end
        await pilot.press("left_square_bracket")  # 40 s recorded: a 2-min window cannot go back
        assert view.end == end
        await pilot.press("z", "z", "z", "z")
        assert view.window_s == 10.0
        end = view.end
        await pilot.press("left_square_bracket")
        assert view.end == pytest.approx(end - 2.5)  # a quarter of 10 s
        await pilot.press("right_square_bracket")
        assert view.end == pytest.approx(end)
        await pilot.press("end")
        assert view.live and _chart(app, "alt").readout == "" and "LIVE" in app.observer_panel.bar.render().plain
        await pilot.press("w")  # the global window key goes on from the zoomed 10 s: 30 s
        assert view.window_s == 30.0 and "last 30 s" in app.observer_panel.bar.render().plain


async def test_the_paused_picture_stays_while_frames_come_and_the_keys_are_the_observers() -> None:
    """Oracle: the issue: pause freezes the charts' picture while the flight goes on (the store
    takes the new frames); live, the same frames move the picture.  The chart keys change only the
    picture, so an observer console has them; they do nothing on another screen."""
    async with _app("observer").run_test(size=(160, 48)) as pilot:
        app = pilot.app
        await settle(pilot)
        assert app.store.role == "observer"
        await pilot.press("h")
        assert not app.observer_panel.view.live
        chart = _chart(app, "alt")
        chart.redraw()
        before = _plain(chart)
        for f in _later_frames(app, 5.0, alt_msl_m=(3000.0 / FT_PER_M * math.pi / 180.0, 0.0)):
            app.store.add_frame(f)
        app.observer_panel.redraw_charts()
        assert _plain(chart) == before
        await pilot.press("end")
        assert _plain(chart) != before
        await pilot.press("2")
        await until(pilot, lambda: app.active_tab == "instruments", "the instruments screen")
        await pilot.press("h")
        assert app.observer_panel.view.live


async def test_heading_through_north_reads_0_to_360_and_roll_through_180_stays_in_range() -> None:
    """Oracle: by hand: a turn from 350 deg at +4 deg/s for 5 s crosses north (to 10 deg); the y
    labels are round (multiples of 5 or 10 here) and all in 0..360 (no 369 or -9.3); a roll from
    170 deg at +4 deg/s goes through 180: its labels stay in -180..180."""
    async with _app().run_test(size=(160, 48)) as pilot:
        app = pilot.app
        await settle(pilot)
        for f in _later_frames(app, 5.0, psi_rad=(350.0, 4.0), track_rad=(350.0, 4.0), phi_rad=(170.0, 4.0)):
            app.store.add_frame(f)
        app.observer_panel.view.window_s = 10.0
        app.observer_panel.redraw_charts()
        for key, lo, hi in (("heading", 0.0, 360.0), ("roll", -180.0, 180.0)):
            labels = [float(v) for v in re.findall(r"^\s*(-?\d+(?:\.\d+)?)┤", _plain(_chart(app, key)), re.M)]
            assert len(labels) >= 2, _plain(_chart(app, key))
            assert all(lo <= v <= hi for v in labels), labels
            assert all(v % 5 == 0 for v in labels), labels
        heading = _plain(_chart(app, "heading"))
        assert "0┤" in heading or "360┤" in heading  # north is on the axis, one continuous scale


def _command_event(command: str, t: float) -> DaemonMessage:
    """The event another client's command makes (ftelab/daemon/app.py), sent to every console."""
    return DaemonMessage(
        {
            "type": "event", "t_s": t, "wall_s": time.time(), "kind": "command",
            "message": f"{command} applied (other@uid 1)", "data": {"command": command, "args": {}, "client": "other@uid 1"},
        }
    )  # fmt: skip


async def _fly(pilot: Any, frames: list[dict[str, Any]]) -> None:
    """The frames into the store as the link does (posted frames are coalesced: a newer one
    replaces one not yet handled), the last one posted."""
    app = pilot.app
    for f in frames[:-1]:
        app.store.add_frame(f)
    app.post_message(FrameArrived(frames[-1]))
    await until(pilot, lambda: (app.store.latest or {}).get("t_s") == frames[-1]["t_s"], "the frames")


async def test_a_recall_and_a_reset_from_another_client_keep_the_history_and_are_marked() -> None:
    """Oracle: the issue: recall and reset wipe nothing: every sample before the jump is still
    there and the chart time goes on.  Another client's recall (its event before the frames that
    go back to 10 s) and then its reset (the frames back to 0 s before its event) are named in
    the legend, J1 recall and J2 reset, and drawn on the charts."""
    async with _app().run_test(size=(160, 48)) as pilot:
        app = pilot.app
        await settle(pilot)
        n_before = len(app.store.between(["alt_msl_m"], -math.inf, math.inf).t)
        last = app.link.stream["frames"][-1]

        def frames(t0: float) -> list[dict[str, Any]]:
            return [{**last, "t_s": t, "signals": dict(last["signals"], t_s=t)} for t in (t0 + 0.1 * k for k in range(20))]

        app.post_message(_command_event("snapshot_recall", 10.0))
        await pilot.pause()
        await _fly(pilot, frames(10.0))
        await _fly(pilot, frames(0.0))
        app.post_message(_command_event("reset", 0.1))
        await until(pilot, lambda: len(app.store.markers) and app.store.markers[-1].text == "reset", "the reset event")
        trace = app.store.between(["alt_msl_m"], -math.inf, math.inf)
        assert len(trace.t) == n_before + 40 and np.all(np.diff(trace.t) > 0)
        app.observer_panel.redraw_charts()
        await pilot.pause()
        legend = app.observer_panel.bar.render().plain
        assert "J1 recall @ 10.0 s" in legend and "J2 reset @ 0.0 s" in legend, legend
        assert "J2" in _plain(_chart(app, "alt"))


async def test_any_signal_can_be_chosen_and_is_plotted_in_fte_units() -> None:
    """Oracle: the catalogue of the recording lists thrust_1_n (N) and q_radps (rad/s); the dialog
    offers them; chosen, they come after the groups in the catalogue's order, the thrust chart says
    lbf, and its max over the window is the recorded maximum / 4.4482216152605 (1 lbf in N)."""
    async with _app().run_test(size=(160, 48)) as pilot:
        app = pilot.app
        await settle(pilot)
        await pilot.press("c")
        await until(pilot, lambda: isinstance(app.screen, ChannelsDialog), "the channels dialog")
        options = app.screen.query_one("#groups")
        keys = [options.get_option_at_index(i).value for i in range(options.option_count)]
        assert "signal:thrust_1_n" in keys and "signal:q_radps" in keys and "alt" in keys
        options.select("signal:thrust_1_n")
        options.select("signal:q_radps")  # ticked after the thrust: plotted before it, in the catalogue's order
        await pilot.press("enter")
        await until(pilot, lambda: any(c.group.key == "signal:thrust_1_n" for c in app.observer_panel.query(StripChart)), "the chart")
        keys = [c.group.key for c in app.observer_panel.query(StripChart)]
        assert keys[-2:] == ["signal:q_radps", "signal:thrust_1_n"] and keys[0] == "alt"
        chart = _chart(app, "signal:thrust_1_n")
        chart.redraw()
        text = _plain(chart)
        top = max(f["signals"]["thrust_1_n"] for f in app.link.stream["frames"] if f["t_s"] >= app.link.stream["frames"][-1]["t_s"] - 120)
        assert "Thrust 1 (lbf)" in text
        assert f"..{top / 4.4482216152605:.0f}" in text


async def test_readout_labels_are_whole_at_80x24_with_trend_arrows() -> None:
    """Oracle: the issue: at 80x24 no label is cut (``Altitud``, ``Sidesli``, ``Throttl``): each
    line starts with the quantity's full label or its abbreviation, and ends in an arrow."""
    async with _app().run_test(size=(80, 24)) as pilot:
        app = pilot.app
        await settle(pilot)
        lines = app.observer_panel.readouts.render().plain.splitlines()
        assert lines
        for name, line in zip(OBSERVER_READOUTS, lines):
            q = Q[name]
            label = line.split("  ")[0].strip()
            assert label in (q.label, q.short), (label, line)
            assert line.rstrip()[-1] in "↑↓→", line
