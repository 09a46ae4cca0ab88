"""The Events screen: each event with its sim time beside the wall clock, and a list that follows
the newest entry at 80x24 (shown, hidden behind another screen, after a rewrite in time order)
unless the FTE scrolled up to read.

Oracle: the issue's behaviour contract, checked on what is on the terminal (the newest event's
text on the last line of the log) and the log's scroll position against its scroll range; the
line texts against strings written by hand (``t = 44.9 s``, ``14:03:07`` for a wall time in UTC).
"""

from __future__ import annotations

import time
from typing import Any

import pytest

from console.messages import DaemonMessage
from console.panels.events import event_cells
from tests.console.test_failures_pilot import screen_text, start_app
from tests.console.waiting import until

WALL0 = 1_800_000_000.0
"""2027-01-15 08:00:00 UTC."""


@pytest.fixture
def utc(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("TZ", "UTC")
    time.tzset()


def test_an_event_shows_its_sim_time_beside_the_wall_clock(utc: None) -> None:
    e = {"t_s": 44.94, "wall_s": WALL0 + 6 * 3600 + 3 * 60 + 7, "kind": "failure", "message": "engine.1 flameout active"}
    assert event_cells(e) == ("t = 44.9 s", "14:03:07", "failure", "engine.1 flameout active")
    assert event_cells({"kind": "link", "message": "connected"}) == ("", "", "link", "connected")  # no times: blank, not '--'
    assert event_cells({"t_s": True, "wall_s": "x", "message": 3})[:2] == ("", "")  # not numbers: blank, no crash


def _event(i: int, *, wall: float | None = None) -> DaemonMessage:
    """A command event long enough to wrap at 80 columns."""
    return DaemonMessage(
        {
            "type": "event",
            "t_s": 10.0 + i,
            "wall_s": WALL0 + 100 + i if wall is None else wall,
            "kind": "command",
            "message": f"event number {i}: " + "elevator doublet 2.0 deg for 1.5 s, then back " * 2,
        }
    )


def _log_text(app: Any) -> list[str]:
    """The log's rows on the terminal, without the scrollbar (its thumb moves as the log grows)."""
    return [row[:-2] for row in screen_text(app).splitlines()[4:-1]]


def _at_end(log: Any) -> bool:
    return log.max_scroll_y > 0 and log.scroll_y == log.max_scroll_y


async def _shows_newest(pilot: Any, app: Any, i: int) -> None:
    log = app.panels["events"]
    await until(pilot, lambda: _at_end(log) and f"event number {i}:" in screen_text(app), f"event {i} in view at the end")


async def test_the_events_list_follows_the_newest_entry_at_80x24(utc: None) -> None:
    app, link = start_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await until(pilot, lambda: app.store.latest is not None, "the link")
        await pilot.press("7")
        log = app.panels["events"]
        for i in range(30):
            app.post_message(_event(i))
        await _shows_newest(pilot, app, 29)
        assert "t = 39.0 s" in screen_text(app)  # the sim time shown with it

        await pilot.press("1")  # behind another screen
        for i in range(30, 40):
            app.post_message(_event(i))
        await until(pilot, lambda: len(log.events) == 40 + 1, "the events while hidden")  # + the link's own
        await pilot.press("7")
        await _shows_newest(pilot, app, 39)

        app.post_message(_event(99, wall=WALL0 + 1))  # older than those shown: the log is rewritten in time order
        await until(pilot, lambda: list(log.events)[1]["message"].startswith("event number 99"), "the rewrite")
        await _shows_newest(pilot, app, 39)

        app.post_message(_event(40))
        await _shows_newest(pilot, app, 40)


async def test_the_events_list_stays_where_the_fte_scrolled_up_to_read(utc: None) -> None:
    app, link = start_app()
    async with app.run_test(size=(80, 24)) as pilot:
        await until(pilot, lambda: app.store.latest is not None, "the link")
        await pilot.press("7")
        log = app.panels["events"]
        assert app.focused is log  # the arrows and page keys scroll it at once
        for i in range(30):
            app.post_message(_event(i))
        await _shows_newest(pilot, app, 29)
        await pilot.press("pageup")
        await until(pilot, lambda: not log.follow and log.scroll_y < log.max_scroll_y, "scrolled up")
        shown = _log_text(app)
        app.post_message(_event(30))
        app.post_message(_event(31, wall=WALL0 + 2))  # a rewrite too
        await until(pilot, lambda: len(log.events) == 33, "the new events")
        await pilot.pause(0.2)
        # what the FTE reads stays in view: the new event went after it, the older one before it
        assert _log_text(app) == shown and not _at_end(log)

        await pilot.press("end")  # back to the end: it follows again
        await until(pilot, lambda: log.follow, "following again")
        app.post_message(_event(32))
        await _shows_newest(pilot, app, 32)
