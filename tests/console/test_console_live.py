"""The console driven from the keyboard (Textual's Pilot) against a real daemon subprocess.

Oracle throughout: the daemon's own state, read through an independent blocking client
(``status``, frames), after the console's keystrokes; and the issue's behaviour contract (every
screen switches, loading applies and out-of-limit loadings need a confirmation, freeze/resume,
an injected doublet moves the elevator, a lost daemon is reported and the link comes back).

Each keystroke is followed by a wait for the state it produces (:func:`until`), never by a wait
of some time: a loaded machine makes the test slower, not wrong.  Where a test shows that a key
did *nothing*, a later key whose effect is visible (``?``, the help) is the proof that the keys
before it were handled.  What happens in simulated time (a doublet) is read from every frame the
daemon publishes (:class:`FrameLog`), not sampled while the test waits: a key press may return
seconds later on a loaded machine.
"""

from __future__ import annotations

import asyncio
import math
import threading
import time
from pathlib import Path
from typing import Any, Callable

import pytest
from textual.command import CommandList, CommandPalette

from console.app import ConsoleApp
from console.dialogs import ConfirmDialog, HelpDialog, ManoeuvreDialog
from console.keys import TABS
from ftelab.client import Client
from tests.ftelab.daemon_helpers import DaemonProcess

pytestmark = pytest.mark.live  # a daemon or the ftelab command in a subprocess, in real time


@pytest.fixture(scope="module")
def daemon(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    d = DaemonProcess(tmp_path_factory.mktemp("console"), "f16", "--no-joystick").wait_ready()
    yield d
    d.stop()


@pytest.fixture(autouse=True)
def initial_condition(request: pytest.FixtureRequest) -> None:
    """Each test on the module's shared daemon flies from the scenario's initial condition: the
    loading test moves the CG aft of its limit, and the F-16 it leaves departs, dives and at last
    stops the simulation under the tests that follow."""
    if "daemon" in request.fixturenames:
        with Client.connect(request.getfixturevalue("daemon").socket, role="instructor", client="test-oracle") as c:
            c.command("reset")
            if c.command("status")["state"] == "frozen":
                c.command("run")


def status(d: DaemonProcess) -> dict[str, Any]:
    with Client.connect(d.socket, client="test-oracle") as c:
        return c.command("status")


class FrameLog:
    """The frames the daemon publishes (``signals`` only), read in a thread by an independent
    blocking client while the ``with`` block runs: what happens in sim time, however slowly the
    console (on this event loop) takes its frames on a loaded machine."""

    def __init__(self, d: DaemonProcess, signals: list[str]) -> None:
        self.frames: list[tuple[float, dict[str, float]]] = []
        self._client = Client.connect(d.socket, client="test-oracle")
        self._client.subscribe(frames_hz=30.0, signals=signals)
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._read, daemon=True)

    def _read(self) -> None:
        for f in self._client.frames():
            self.frames.append((f["t_s"], f["signals"]))
            if self._stop.is_set():
                return

    def t_s(self) -> float:
        return self.frames[-1][0] if self.frames else -math.inf

    def __enter__(self) -> FrameLog:
        self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()
        self._thread.join(timeout=5.0)
        self._client.close()


async def until(pilot: Any, predicate: Callable[[], bool], timeout: float = 20.0, what: str = "") -> None:
    """Let the app run until ``predicate()`` holds (polled every 50 ms); fail after ``timeout`` s."""
    t_end = time.monotonic() + timeout
    while time.monotonic() < t_end:
        if predicate():
            return
        await pilot.pause(0.05)
    raise AssertionError(f"timed out waiting for {what or predicate}")


async def connected(pilot: Any, app: ConsoleApp) -> None:
    await until(pilot, lambda: app.link.connected and app.store.latest is not None and app.store.catalogue != {}, 15.0, "the link")


async def keys_handled(pilot: Any, app: ConsoleApp, *keys: str) -> None:
    """Press ``keys``, then ``?``: once the help shows on the main screen alone, every key before it
    was handled and none opened a dialog.  Then close the help."""
    await pilot.press(*keys, "question_mark")
    await until(pilot, lambda: isinstance(app.screen, HelpDialog), what=f"the help after {keys}")
    assert len(app.screen_stack) == 2, app.screen_stack  # the main screen and the help: no other dialog opened
    await pilot.press("escape")
    await until(pilot, lambda: app.screen is app.screen_stack[0], what="the help closed")


def palette_offers(app: ConsoleApp, label: str) -> bool:
    """The command palette is open and its highlighted (first) command is ``label``."""
    if not isinstance(app.screen, CommandPalette):
        return False
    commands = app.screen.query_one(CommandList)
    return commands.highlighted == 0 and label in str(commands.get_option_at_index(0).prompt)


async def type_into(pilot: Any, ident: str, text: str) -> None:
    """As a person would: tab to the field, clear it, type."""
    for _ in range(30):
        if pilot.app.focused is not None and pilot.app.focused.id == ident:
            break
        await pilot.press("tab")
    assert pilot.app.focused is not None and pilot.app.focused.id == ident, f"cannot tab to {ident}"
    await pilot.press("end", "ctrl+u", *text)


async def test_every_screen_switches_from_its_number_key(daemon: DaemonProcess) -> None:
    app = ConsoleApp(daemon.socket)
    async with app.run_test(size=(160, 48)) as pilot:
        await connected(pilot, app)
        # the events from before the console connected are in the log, in time order
        await until(
            pilot,
            lambda: any(e.get("kind") == "lifecycle" and "started" in e.get("message", "") for e in app.store.events),
            what="the daemon's earlier events",
        )
        walls = [e["wall_s"] for e in app.store.events if isinstance(e.get("wall_s"), float)]
        assert walls == sorted(walls)
        for i, (tid, _title) in enumerate(TABS):
            await pilot.press(str(i + 1))
            panel = app.panels[tid]
            await until(
                pilot,
                lambda tid=tid, panel=panel: app.active_tab == tid and panel.size.width > 40 and panel.size.height > 10,
                what=f"the {tid} screen shown and laid out",
            )
        await pilot.press("question_mark")
        await until(pilot, lambda: isinstance(app.screen, HelpDialog), what="the help")
        await pilot.press("escape")
        await until(pilot, lambda: app.screen is app.screen_stack[0], what="the help closed")
        await pilot.press("ctrl+p")  # the command palette runs the same actions by name
        await until(pilot, lambda: isinstance(app.screen, CommandPalette), what="the command palette")
        await pilot.press(*"Freeze/Run")
        await until(pilot, lambda: palette_offers(app, "Freeze/Run"), what="Freeze/Run offered first by the palette")
        await pilot.press("enter")
        await until(pilot, lambda: app.store.latest["state"] == "frozen", what="frozen from the palette")
        await pilot.press("space")
        await until(pilot, lambda: app.store.latest["state"] == "running", what="running again")


async def test_loading_applies_and_out_of_limits_needs_confirmation(daemon: DaemonProcess) -> None:
    app = ConsoleApp(daemon.socket)
    async with app.run_test(size=(160, 48)) as pilot:
        await connected(pilot, app)
        await pilot.press("4")
        await until(pilot, lambda: app.panels["loading"].last_preview is not None, what="the current loading in the form")
        tanks = [t["name"] for t in app.store.catalogue["tanks"]]
        await type_into(pilot, "fuel-0", "300")
        await pilot.press("ctrl+s")
        await until(
            pilot, lambda: abs(status(daemon)["loading"]["fuel_kg"][tanks[0]] - 300.0) <= 1.0, 5.0, "the new fuel in the daemon"
        )  # within the burn since the change
        s = status(daemon)
        await until(pilot, lambda: abs(app.store.values["mass_kg"] - s["loading"]["mass_kg"]) < 1.0, what="the new mass in the frames")

        await type_into(pilot, "cg", "45")
        await pilot.press("ctrl+s")
        await until(pilot, lambda: isinstance(app.screen, ConfirmDialog), what="the out-of-limits confirmation")
        assert status(daemon)["loading"]["cg_x_mac"] < 0.40  # refused until confirmed: nothing changed
        await pilot.press("y")
        await until(pilot, lambda: abs(app.store.values["cg_x_mac"] - 0.45) < 1e-3, what="the confirmed CG")
        assert "aft of the" in " ".join(status(daemon)["loading"]["violations"])

        await type_into(pilot, "cg", "25")
        await pilot.press("ctrl+s")
        await until(pilot, lambda: abs(app.store.values["cg_x_mac"] - 0.25) < 1e-3, what="the CG back at 25 %")
        await pilot.press("escape", "1")
        await until(pilot, lambda: app.active_tab == "observer", what="escape, then 1, to leave the form for the Observer")


async def test_freeze_resume_and_a_doublet(daemon: DaemonProcess) -> None:
    app = ConsoleApp(daemon.socket)
    async with app.run_test(size=(120, 40)) as pilot:
        await connected(pilot, app)
        await pilot.press("space")
        await until(pilot, lambda: app.store.latest["state"] == "frozen", what="frozen")
        t0, n0 = app.store.latest["t_s"], app.store.frames
        await until(pilot, lambda: app.store.frames >= n0 + 15, what="15 frames while frozen (half a second at 30 Hz)")
        assert app.store.latest["t_s"] == pytest.approx(t0, abs=1e-9) and status(daemon)["t_s"] == pytest.approx(t0, abs=1e-9)
        await pilot.press("space")
        await until(pilot, lambda: app.store.latest["state"] == "running" and app.store.latest["t_s"] > t0 + 0.2, what="running again")

        def injected() -> float | None:
            """The sim time of the daemon's event for the manoeuvre command, once it is in the log."""
            return next((e["t_s"] for e in app.store.events if e.get("data", {}).get("command") == "manoeuvre"), None)

        trim = app.store.values["elevator_trim_rad"]
        await pilot.press("m")
        await until(pilot, lambda: isinstance(app.screen, ManoeuvreDialog), what="the manoeuvre dialog")
        await type_into(pilot, "amplitude", "3")
        with FrameLog(daemon, ["elevator_rad"]) as published:
            await pilot.press("enter")
            await until(pilot, lambda: not isinstance(app.screen, ManoeuvreDialog), what="the dialog to close")
            await until(pilot, lambda: injected() is not None, what="the manoeuvre event")
            t_inj = injected()
            assert t_inj is not None
            # the doublet: two unit widths of 1 s from the command (no delay); a second more for the actuator
            await until(pilot, lambda: published.t_s() > t_inj + 3.0, what="the doublet over, in sim time")

        during = [s["elevator_rad"] for t, s in published.frames if t_inj <= t <= t_inj + 3.0]
        assert len(during) >= 30  # 30 Hz for 3 s (a slow reader may miss some)
        peak = max(abs(e - trim) for e in during)
        assert peak == pytest.approx(math.radians(3.0), rel=0.15)  # the actuator lag trims the peak a little


async def test_observer_mode_greys_out_what_changes_the_flight(daemon: DaemonProcess) -> None:
    app = ConsoleApp(daemon.socket, observer=True)
    async with app.run_test(size=(80, 24)) as pilot:
        await connected(pilot, app)
        assert app.store.role == "observer"
        assert app.check_action("toggle_freeze", ()) is None and app.check_action("cycle_window", ()) is True
        await keys_handled(pilot, app, "space", "x", "m")  # no dialog opened
        assert status(daemon)["state"] == "running"


async def test_resizing_and_garbage_do_not_crash(daemon: DaemonProcess) -> None:
    """Oracle: the behaviour contract: a resize or something unexpected from the daemon never takes
    the console down; garbage is ignored and the next good frame shows."""
    from console.messages import DaemonMessage, FrameArrived

    app = ConsoleApp(daemon.socket)
    async with app.run_test(size=(160, 48)) as pilot:
        await connected(pilot, app)
        for tid, _ in TABS:
            app.action_show_tab(tid)
            for size in ((80, 24), (60, 15), (200, 60), (160, 48)):
                await pilot.resize_terminal(*size)
                await until(pilot, lambda size=size: tuple(app.size) == size, what=f"the {tid} screen at {size}")
        app.post_message(FrameArrived({"t_s": "soon", "signals": {"alt_msl_m": "high"}}))
        app.post_message(FrameArrived({"t_s": 1.0, "signals": {"alt_msl_m": "high", "cas_mps": None}}))
        app.post_message(DaemonMessage({"type": "alarm", "severity": 3}))
        app.post_message(DaemonMessage({"type": "event", "t_s": "x", "data": 5}))
        # messages are handled in order: once the last one is in the log, the others were handled too
        await until(pilot, lambda: any(e.get("t_s") == "x" for e in app.store.events), what="the garbage handled")
        n = app.store.frames
        await until(
            pilot,
            lambda: app.store.frames > n and math.isfinite(app.store.values.get("alt_msl_m", math.nan)),
            what="a good frame after the garbage",
        )
        assert app.is_running


async def test_lost_daemon_is_reported_and_the_link_comes_back(tmp_path: Path) -> None:
    d = DaemonProcess(tmp_path, "navion", "--no-joystick", name="lost").wait_ready()
    app = ConsoleApp(d.socket)
    try:
        async with app.run_test(size=(120, 40)) as pilot:
            await connected(pilot, app)
            await asyncio.to_thread(d.stop)
            await until(pilot, lambda: not app.status_bar.link_ok, what="the link to go down")
            assert "no link" in app.status_bar.link
            assert any(e.get("kind") == "link" and "lost" in e.get("message", "") for e in app.store.events)
            d = DaemonProcess(tmp_path, "navion", "--no-joystick", name="lost")
            await asyncio.to_thread(d.wait_ready)
            await until(pilot, lambda: app.status_bar.link_ok and app.link.connected, 15.0, "the link to come back")
            await until(pilot, lambda: app.store.latest is not None and app.store.latest["t_s"] < 5.0, what="frames of the new daemon")
            assert app.is_running
    finally:
        d.stop()
