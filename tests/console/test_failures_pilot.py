"""The Failures screen and its schedule dialog driven with Textual's Pilot against an in-process
daemon stand-in that answers ``failures``, ``fail`` and ``failure_disarm`` with the shapes of the
wire contract of issue 17 (item 3: ``fires_at_t_s``, ``watch``, ``position_rad``, ``history``, the
refusal of a second arm and ``replace``), or, with ``contract=False``, as a daemon from before it.

Oracle: the contract's shapes and numbers, converted by hand to what the FTE must read (ft, kt,
deg, sim times to 0.1 s): e.g. 7 969 ft = 2428.9512 m, 2.0 deg = 0.0349066 rad; and the contract's
behaviour (the question before the refusal; ``replace = true`` on yes).  Times are the stand-in's
and the frames' (posted by the test), never the wall clock's.
"""

from __future__ import annotations

import asyncio
import copy
from typing import Any

import pytest
from textual import events
from textual.widgets import Input, Label

from console.app import ConsoleApp
from console.dialogs import ConfirmDialog
from console.messages import FrameArrived, LinkUp
from console.panels.failure_dialog import ScheduleDialog
from ftelab.client import ClientError, CommandError
from sim_core.units import M_PER_FT
from tests.console.test_console_live import type_into
from tests.console.test_env_failures_live import choose
from tests.console.waiting import until

DEG = 0.017453292519943295
"""rad per deg."""


def _param(name: str, unit: str, lo: float, hi: float, *, required: bool = False) -> dict[str, Any]:
    return {"name": name, "unit": unit, "min": lo, "max": hi, "required": required, "help": ""}


CATALOGUE: dict[str, Any] = {
    "source": "engine",
    "profile": {"name": "twin", "title": "A light twin"},
    "signals": [{"name": n} for n in ("alt_msl_m", "cas_mps", "elevator_rad", "alpha_rad")],
    "failures": [
        {
            "id": "engine.1",
            "system": "engines",
            "label": "engine 1 (IO-470)",
            "modes": {"flameout": [], "power_loss": [_param("percent", "%", 0, 100, required=True)]},
        },
        {
            "id": "elevator",
            "system": "flight controls",
            "label": "elevator",
            "modes": {
                "jam": [_param("position_rad", "rad", -0.4, 0.4)],
                "hardover": [_param("direction", "1", -1, 1, required=True)],
                "float": [],
                "loss_of_effectiveness": [_param("percent", "%", 0, 100, required=True)],
                "runaway_trim": [_param("rate_radps", "rad/s", -0.5, 0.5, required=True)],
            },
        },
        {"id": "pitot", "system": "instruments", "label": "pitot", "modes": {"blocked": []}},
    ],
    "failure_triggers": {"signals": ["alt_msl_m", "alt_agl_m", "cas_mps", "tas_mps", "alpha_rad", "t_s"]},
}
FAIL_ARGS = ["id", "mode", "percent", "position_rad", "direction", "at_s", "after_s", "signal", "value", "sense", "for_s", "until_s"]


class FakeDaemon:
    """A link whose daemon keeps armed and active failures the contract's way, in sim time
    ``self.t`` (set by the test, which posts the frames too).  ``contract=False``: a daemon from
    before issue 17 (no ``fires_at_t_s``, ``watch``, ``history``, ``position_rad``; a second arm
    accepted; no ``replace``).  ``hidden``: the listing leaves the arms out until a ``fail`` is
    refused (another console armed since the last listing)."""

    def __init__(self, app: ConsoleApp, *, contract: bool = True, t: float = 26.1) -> None:
        self.app = app
        self.contract = contract
        self.t = t
        self.connected = False
        self.armed: list[dict[str, Any]] = []
        self.active: list[dict[str, Any]] = []
        self.history: list[dict[str, Any]] = []
        self.sent: list[tuple[str, dict[str, Any]]] = []
        self.hidden = False
        self.stale: dict[str, Any] | None = None
        """A fixed listing to answer instead (the countdowns must then run on from the frames)."""
        self._uid = 0
        cat = copy.deepcopy(CATALOGUE)
        args = FAIL_ARGS + (["replace"] if contract else [])
        cat["commands"] = [{"name": "fail", "args": [{"name": a} for a in args]}, {"name": "failures", "args": []}]
        self.catalogue = cat

    async def run(self) -> None:
        self.connected = True
        self.app.post_message(LinkUp({"protocol": 1, "role": "instructor", "catalogue": self.catalogue}))
        self.frame()
        await asyncio.Event().wait()  # a link lives until the app closes

    def frame(self, **signals: float) -> None:
        base = {"alt_msl_m": 8120 * M_PER_FT, "cas_mps": 70.0, "elevator_rad": 0.0, "alpha_rad": 0.05}
        self.app.post_message(FrameArrived({"t_s": self.t, "state": "running", "failures": [], "signals": {**base, **signals}}))

    # --- the daemon's failures, as the contract says --------------------------------------------
    def arm(self, args: dict[str, Any]) -> dict[str, Any]:
        self._uid += 1
        e: dict[str, Any] = {"uid": self._uid, **args, "trigger": "given by the daemon"}
        fire = args.get("at_s", self.t + args["after_s"] if "after_s" in args else None)
        if fire is not None:
            e["fires_in_s"] = fire - self.t
        if self.contract:
            e["fires_at_t_s"] = fire
            if "signal" in args:
                e["watch"] = {"signal": args["signal"], "now": 8120 * M_PER_FT, "threshold": args["value"], "direction": args["sense"]}
                e["watch"]["to_go"] = e["watch"]["threshold"] - e["watch"]["now"]
        self.armed.append(e)
        self._log("armed", e, f"{e['id']} {e['mode']} armed")
        return e

    def _log(self, what: str, e: dict[str, Any], detail: str) -> None:
        self.history.append({"t_s": self.t, "uid": e["uid"], "id": e["id"], "mode": e["mode"], "what": what, "detail": detail})

    def listing(self) -> dict[str, Any]:
        if self.stale is not None:
            return copy.deepcopy(self.stale)
        out: dict[str, Any] = {
            "t_s": self.t,
            "armed": [] if self.hidden else copy.deepcopy(self.armed),
            "active": copy.deepcopy(self.active),
        }
        for e in out["armed"]:
            if "fires_at_t_s" in e and e["fires_at_t_s"] is not None:
                e["fires_in_s"] = e["fires_at_t_s"] - self.t
        if self.contract:
            out["history"] = copy.deepcopy(self.history)
        return out

    async def command(self, name: str, /, **args: Any) -> dict[str, Any]:
        self.sent.append((name, dict(args)))
        if name == "events":
            return {"events": []}
        if name == "status":
            return {"loading": None, "alarms": []}
        if name == "failures":
            return self.listing()
        if name == "fail":
            replace = args.pop("replace", False)
            if replace and not self.contract:
                raise CommandError("bad_args", "unknown argument 'replace'")
            earlier = [e for e in self.armed if e["id"] == args["id"]]
            if earlier and self.contract and not replace:
                self.hidden = False
                at = earlier[0].get("fires_at_t_s")
                raise CommandError(
                    "bad_args",
                    f"{args['id']} is already armed (uid {earlier[0]['uid']}, fires at t = {at:.1f} s): disarm it or send replace = true",
                )
            for e in earlier if replace else []:
                self.armed.remove(e)
                self._log("replaced", e, f"{e['id']} {e['mode']} replaced")
            e = self.arm(args)
            return {"uid": e["uid"], "fires_at_t_s": e.get("fires_at_t_s"), **self.listing()}
        if name == "failure_disarm":
            (e,) = [e for e in self.armed if e["uid"] == args["uid"]]
            self.armed.remove(e)
            self._log("disarmed", e, f"{e['id']} {e['mode']} disarmed")
            return self.listing()
        raise ClientError(f"{name}: not part of this stand-in")


def start_app(**fake: Any) -> tuple[ConsoleApp, FakeDaemon]:
    app = ConsoleApp()
    link = FakeDaemon(app, **fake)
    app.link = link
    return app, link


def screen_text(app: ConsoleApp) -> str:
    """The terminal as the FTE sees it, as plain text."""
    strips = app.screen._compositor.render_strips()  # noqa: SLF001 - what is on the terminal
    return "\n".join("".join(seg.text for seg in s) for s in strips)


def flat(app: ConsoleApp) -> str:
    """The screen's text with runs of spaces as one (a table's cells then read as words)."""
    return " ".join(screen_text(app).split())


async def on_failures(pilot: Any, app: ConsoleApp) -> Any:
    await until(pilot, lambda: app.store.latest is not None and app.store.catalogue != {}, "the link")
    await pilot.press("5")
    panel = app.panels["failures"]
    await until(pilot, lambda: panel.selected is not None and app.focused is panel.table, "the catalogue with the focus")
    return panel


async def frame_at(pilot: Any, app: ConsoleApp, link: FakeDaemon, t: float, **signals: float) -> None:
    link.t = t
    link.frame(**signals)
    await until(pilot, lambda: (app.store.latest or {}).get("t_s") == t, f"the frame at t = {t}")
    app.panels["failures"].update_view()  # the app's repaint tick, at once
    await pilot.pause()


async def test_an_armed_failure_says_when_it_fires_and_counts_down_between_polls() -> None:
    """fires_at_t_s = 44.9 at t = 26.1: 18.8 s to go; a frame at t = 30.0 with the listing unchanged
    (the daemon not asked again): 14.9 s to go, still at t = 44.9 s."""
    app, link = start_app()
    async with app.run_test(size=(160, 48)) as pilot:
        panel = await on_failures(pilot, app)
        link.arm({"id": "engine.1", "mode": "flameout", "at_s": 44.9})
        link.stale = link.listing()
        panel.poll()
        await until(pilot, lambda: "fires in 18.8 s, at t = 44.9 s" in flat(app), "the fire time")
        await frame_at(pilot, app, link, 30.0)
        await until(pilot, lambda: "fires in 14.9 s, at t = 44.9 s" in flat(app), "the countdown from the frames")


async def test_an_older_daemon_gets_the_fire_time_from_the_listing_time() -> None:
    """No fires_at_t_s: t_s 26.1 + fires_in_s 18.8 = 44.9; at t = 40.0 it is 4.9 s away."""
    app, link = start_app(contract=False)
    async with app.run_test(size=(160, 48)) as pilot:
        panel = await on_failures(pilot, app)
        link.arm({"id": "engine.1", "mode": "flameout", "after_s": 18.8})
        link.stale = link.listing()
        assert "fires_at_t_s" not in link.stale["armed"][0]
        panel.poll()
        await until(pilot, lambda: "fires in 18.8 s, at t = 44.9 s" in flat(app), "the fire time")
        await frame_at(pilot, app, link, 40.0)
        await until(pilot, lambda: "fires in 4.9 s, at t = 44.9 s" in flat(app), "the countdown")
        region = panel.region  # the Failures screen (the header's mass and CG are not in this stream)
        assert "----" not in "\n".join(screen_text(app).split("\n")[region.y : region.bottom])


@pytest.mark.parametrize("contract", [True, False], ids=["contract", "older-daemon"])
async def test_a_crossing_shows_the_live_value_and_the_distance_to_go(contract: bool) -> None:
    """Falling below 7 969 ft, now 8 120 ft: 151 ft to go; a frame at 8 000 ft between polls: 31 ft."""
    app, link = start_app(contract=contract)
    async with app.run_test(size=(160, 48)) as pilot:
        panel = await on_failures(pilot, app)
        link.arm({"id": "elevator", "mode": "jam", "signal": "alt_msl_m", "value": 7969 * M_PER_FT, "sense": "falling"})
        link.stale = link.listing()
        panel.poll()
        await until(pilot, lambda: "when altitude MSL falls below 7 969 ft" in flat(app), "the trigger in ft")
        assert "now 8 120 ft, 151 ft to go" in flat(app)
        await frame_at(pilot, app, link, 27.0, alt_msl_m=8000 * M_PER_FT)
        await until(pilot, lambda: "now 8 000 ft, 31 ft to go" in flat(app), "the live value")


async def test_a_second_arm_asks_before_replacing_and_replaces_with_replace_true() -> None:
    app, link = start_app()
    async with app.run_test(size=(160, 48)) as pilot:
        panel = await on_failures(pilot, app)
        link.arm({"id": "engine.1", "mode": "flameout", "at_s": 44.9})
        panel.poll()
        await until(pilot, lambda: "ARMED (1)" in flat(app), "the first arm")
        await pilot.press("f")  # engine.1 is the first row
        await until(pilot, lambda: isinstance(app.screen, ConfirmDialog), "the question")
        assert "engine.1 is already armed (fires at t = 44.9 s). Replace it?" in flat(app)
        assert not [s for s in link.sent if s[0] == "fail"]  # asked before anything was sent
        await pilot.press("n")
        await until(pilot, lambda: not isinstance(app.screen, ConfirmDialog), "the question closed")
        await pilot.pause(0.2)
        assert not [s for s in link.sent if s[0] == "fail"] and len(link.armed) == 1

        await pilot.press("f")
        await until(pilot, lambda: isinstance(app.screen, ConfirmDialog), "the question again")
        await pilot.press("y")
        await until(pilot, lambda: [s for s in link.sent if s[0] == "fail"] != [], "the fail sent")
        (sent,) = [a for n, a in link.sent if n == "fail"]
        assert sent == {"id": "engine.1", "mode": "flameout", "replace": True}
        assert [(e["uid"], e["id"]) for e in link.armed] == [(2, "engine.1")]
        await until(pilot, lambda: "replaced" in flat(app), "the history")
        text = flat(app)
        assert "History newest first, from the daemon" in text
        assert text.index("t = 26.1 s armed 2 engine.1") < text.index("t = 26.1 s replaced 1 engine.1")


async def test_a_refused_second_arm_asks_then_replaces() -> None:
    """Another console armed engine.1 after this one's last listing: the daemon refuses; the
    console then sees the arm, asks, and on yes sends replace = true."""
    app, link = start_app()
    async with app.run_test(size=(160, 48)) as pilot:
        panel = await on_failures(pilot, app)
        link.arm({"id": "engine.1", "mode": "flameout", "at_s": 44.9})
        link.hidden = True
        panel.poll()
        await until(pilot, lambda: "Armed: none" in flat(app), "the listing without the arm")
        await pilot.press("f")
        await until(pilot, lambda: isinstance(app.screen, ConfirmDialog), "the question after the refusal")
        assert "engine.1 is already armed (fires at t = 44.9 s). Replace it?" in flat(app)
        assert any(e.get("kind") == "error" and "already armed" in e.get("message", "") for e in app.store.events)
        await pilot.press("y")
        await until(pilot, lambda: len([s for s in link.sent if s[0] == "fail"]) == 2, "the second fail")
        assert link.sent[-1][0] in ("fail", "failures")
        assert [a for n, a in link.sent if n == "fail"][-1]["replace"] is True


async def test_an_older_daemon_replaces_by_disarming_first() -> None:
    """Without ``replace`` in the daemon's ``fail`` arguments, yes disarms the earlier arm (its uid)
    and arms the new one: the earlier fire time does not linger."""
    app, link = start_app(contract=False)
    async with app.run_test(size=(160, 48)) as pilot:
        panel = await on_failures(pilot, app)
        link.arm({"id": "engine.1", "mode": "flameout", "at_s": 44.9})
        panel.poll()
        await until(pilot, lambda: "ARMED (1)" in flat(app), "the first arm")
        await pilot.press("f")
        await until(pilot, lambda: isinstance(app.screen, ConfirmDialog), "the question")
        await pilot.press("y")
        await until(pilot, lambda: any(n == "fail" for n, _ in link.sent), "the fail")
        names = [(n, a) for n, a in link.sent if n in ("fail", "failure_disarm")]
        assert names == [("failure_disarm", {"uid": 1}), ("fail", {"id": "engine.1", "mode": "flameout"})]
        assert [e["uid"] for e in link.armed] == [2]
        # no history from this daemon: the console shows what it saw (no failure events here)
        await until(pilot, lambda: "the failure events this console saw" in flat(app), "the fallback history")


@pytest.mark.parametrize("contract", [True, False], ids=["contract", "older-daemon"])
async def test_an_active_jam_shows_its_position_in_degrees(contract: bool) -> None:
    """position_rad -0.0349066 = -2.0 deg; an older daemon gives none: the elevator's frame value."""
    app, link = start_app(contract=contract)
    async with app.run_test(size=(160, 48)) as pilot:
        panel = await on_failures(pilot, app)
        entry: dict[str, Any] = {"uid": 1, "id": "elevator", "mode": "jam", "since_s": 20.0}
        if contract:
            entry |= {"position_rad": -2.0 * DEG, "ends_at_t_s": 80.0}
        else:
            entry |= {"ends_in_s": 80.0 - link.t}
        link.active.append(entry)
        await frame_at(pilot, app, link, link.t, elevator_rad=-2.0 * DEG)
        panel.poll()
        await until(pilot, lambda: "ACTIVE (1)" in flat(app), "the active jam")
        assert "elevator jam at -2.0 deg t = 20.0 s in 53.9 s, at t = 80.0 s" in flat(app)
        assert "FAILED jam" in str(panel.table.get_cell("elevator", "state"))


@pytest.mark.parametrize(
    ("size", "modes", "mode"),
    [
        ((160, 48), "jam, hardover, float, loss of effectiveness, runaway trim", "loss of effectiveness 50 %"),
        ((80, 24), "jam, hardover, float, eff. loss, trim runaway", "eff. loss 50 %"),
    ],
    ids=["160x48", "80x24"],
)
async def test_the_mode_columns_are_never_cut(size: tuple[int, int], modes: str, mode: str) -> None:
    """At 160 columns every catalogue column in full; at 80 the short words, whole."""
    app, link = start_app()
    async with app.run_test(size=size) as pilot:
        panel = await on_failures(pilot, app)
        link.arm({"id": "elevator", "mode": "loss_of_effectiveness", "percent": 50.0, "after_s": 100.0})
        panel.poll()
        await until(pilot, lambda: "ARMED (1)" in flat(app), "the arm")
        text = flat(app)
        assert modes in text and mode in text
        if size[0] == 160:
            assert "engine 1 (IO-470)" in text and "flight controls" in text  # the item and system columns
        for col in panel.table.columns.values():  # each column as wide as its widest cell
            cells = [str(panel.table.get_cell(r, col.key)) for r in panel.table.rows]
            assert col.width >= max(len(c) for c in cells), col.label


async def test_the_schedule_dialogs_time_follows_the_flight_without_touching_the_fields() -> None:
    """ "t now" follows the frames (6.0 s, then 7.5 s) while the FTE types a value: the keystrokes
    before and after the update land in the same field, which keeps the focus."""
    app, link = start_app(t=6.0)
    async with app.run_test(size=(160, 48)) as pilot:
        await on_failures(pilot, app)
        await pilot.press("F")
        await until(pilot, lambda: isinstance(app.screen, ScheduleDialog), "the schedule dialog")
        dialog = app.screen
        hint = dialog.query_one("#now", Label)
        assert "t now = 6.0 s" in str(hint.content)
        await choose(pilot, "mode", "power_loss")
        await type_into(pilot, "p-power_loss-percent", "3")
        field = app.focused
        assert isinstance(field, Input) and field.id == "p-power_loss-percent"
        link.t = 7.5
        link.frame()
        await until(pilot, lambda: "t now = 7.5 s" in str(hint.content), "t now to follow the frames")
        await pilot.press("0")
        assert app.focused is field and field.value == "30" and app.screen is dialog
        assert dialog.now_s == 7.5  # the end-time check uses the time now too


async def test_a_fast_typist_s_duration_lands_in_the_schedule_dialog() -> None:
    """Seen in tmux: "ctrl+u 1 2 0" typed fast into the duration gave an empty field (Textual runs
    ctrl+u after the digits queued behind it, issue #6605): the dialog's fields take their keys in
    the order typed, so the arm lasts 120 s."""
    app, link = start_app(t=6.0)
    async with app.run_test(size=(160, 48)) as pilot:
        await on_failures(pilot, app)
        await pilot.press("F")
        await until(pilot, lambda: isinstance(app.screen, ScheduleDialog), "the schedule dialog")
        await choose(pilot, "start", "after")
        await choose(pilot, "end", "for")
        app.screen.query_one("#after", Input).focus()
        await pilot.pause()
        for key in ("ctrl+u", "2", "0", "tab", "tab", "ctrl+u", "1", "2", "0", "enter"):  # all queued at once
            app.post_message(events.Key(key, key if len(key) == 1 else None))
        await until(pilot, lambda: any(n == "fail" for n, _ in link.sent), "the arm")
        ((_, args),) = [(n, a) for n, a in link.sent if n == "fail"]
        assert args["after_s"] == 20.0 and args["for_s"] == 120.0
