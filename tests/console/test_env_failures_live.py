"""The Failures and Environment screens driven from the keyboard (Textual's Pilot) against a real
daemon subprocess on the light twin (c310).

Oracle throughout: the daemon's own state read through an independent blocking client
(``failures``, ``weather_get``, frames) after the console's keystrokes, and the issue's behaviour
contract: a failure scheduled from the keyboard is armed with its trigger in SI (the dialog takes
ft / kt / deg), fires, acts (the engine's thrust goes), shows as active in the list and the
header, and clears; the weather staged in the form changes nothing until it is applied in one
command; a bad value or a bad layer order is refused in place and changes nothing.

As in test_console_live, each keystroke is followed by a wait for the state it produces.
"""

from __future__ import annotations

import io
import math
from typing import Any

import pytest
from rich.console import Console
from textual.widgets import Input, Select, Static

from console.app import ConsoleApp
from console.dialogs import ChoiceDialog, ConfirmDialog
from console.panels.failure_dialog import ScheduleDialog
from console.panels.weather_dialogs import GustDialog, StormDialog
from ftelab.client import Client
from sim_core.units import M_PER_FT, MPS_PER_KT
from tests.console.test_console_live import connected, keys_handled, type_into, until
from tests.ftelab.daemon_helpers import DaemonProcess

pytestmark = pytest.mark.live  # a daemon or the ftelab command in a subprocess, in real time


def _no_failures(listing: dict) -> bool:
    """Nothing armed, nothing active (the listing also carries the sim time ``t_s``)."""
    return listing["armed"] == [] and listing["active"] == []


@pytest.fixture(scope="module")
def daemon(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    d = DaemonProcess(tmp_path_factory.mktemp("console-env"), "c310", "--no-joystick").wait_ready()
    yield d
    d.stop()


def ask(d: DaemonProcess, name: str, **args: Any) -> dict[str, Any]:
    with Client.connect(d.socket, client="test-oracle") as c:
        return c.command(name, **args)


def text_of(widget: Static, width: int = 400) -> str:
    """What a Static shows, as plain text (wide enough not to wrap)."""
    out = Console(file=io.StringIO(), width=width, record=True, color_system=None)
    out.print(widget.content)
    return out.export_text()


async def tab_to(pilot: Any, ident: str) -> None:
    for _ in range(40):
        if pilot.app.focused is not None and pilot.app.focused.id == ident:
            return
        await pilot.press("tab")
    raise AssertionError(f"cannot tab to {ident}")


async def choose(pilot: Any, ident: str, value: str) -> None:
    """As a person would: tab to the drop-down, open it, arrow to the choice, enter."""
    await tab_to(pilot, ident)
    sel = pilot.app.focused
    assert isinstance(sel, Select)
    values = [v for _, v in sel._options]  # noqa: SLF001 - the order the FTE sees
    steps = values.index(value) - values.index(sel.value)
    await pilot.press("enter")
    await until(pilot, lambda: sel.expanded, what=f"the {ident} drop-down open")
    await pilot.press(*(["down"] * steps if steps > 0 else ["up"] * -steps), "enter")
    await until(pilot, lambda: not sel.expanded and sel.value == value, what=f"{value!r} chosen in {ident}")


async def add_layer(pilot: Any, env: Any, values: tuple[str, str, str]) -> None:
    """ctrl+n, then type the new row's altitude, direction and speed as a person would: each key
    only once the state the previous one produces is there (the row mounted and focused; the
    values in the form), never after a fixed time."""
    before = len(env.read_form().layers)
    await pilot.press("ctrl+n")

    def new_row_focused() -> bool:
        focused = pilot.app.focused
        return (
            len(env.read_form().layers) == before + 1
            and isinstance(focused, Input)
            and focused.value == ""
            and env._focused_row() is not None
        )  # noqa: SLF001

    await until(pilot, new_row_focused, what="the new wind layer, focused")
    row = env._focused_row()  # noqa: SLF001
    for i, text in enumerate(values):
        if i:
            await pilot.press("tab")
        await pilot.press(*text)
    await until(pilot, lambda: tuple(i.value for i in row.query(Input)) == values, what=f"the layer {values} in the form")


async def on_failures(pilot: Any, app: ConsoleApp, fid: str) -> Any:
    """Show the Failures screen and arrow down to ``fid``."""
    await pilot.press("5")
    panel = app.panels["failures"]
    await until(pilot, lambda: panel.selected is not None and app.focused is panel.table, what="the catalogue with the focus")
    for _ in range(20):
        if panel.selected.id == fid:
            return panel
        await pilot.press("down")
    raise AssertionError(f"{fid} is not in the catalogue")


async def test_a_flameout_scheduled_from_the_keyboard_is_armed_fires_shows_and_clears(daemon: DaemonProcess) -> None:
    app = ConsoleApp(daemon.socket)
    async with app.run_test(size=(160, 48)) as pilot:
        await connected(pilot, app)
        panel = await on_failures(pilot, app, "engine.1")
        # frozen while it is armed: the 2 s delay is sim time, so the armed state stays to be looked at
        await pilot.press("space")
        await until(pilot, lambda: app.store.latest["state"] == "frozen", what="frozen")
        await pilot.press("F")
        await until(pilot, lambda: isinstance(app.screen, ScheduleDialog), what="the schedule dialog")
        await choose(pilot, "start", "after")
        await type_into(pilot, "after", "2")
        await choose(pilot, "end", "for")
        await type_into(pilot, "for", "600")
        await pilot.press("enter")
        await until(pilot, lambda: not isinstance(app.screen, ScheduleDialog), what="the dialog to close")
        await until(pilot, lambda: ask(daemon, "failures")["armed"] != [], 5.0, "the failure armed in the daemon")  # sent on close
        armed = ask(daemon, "failures")["armed"]
        assert [(a["id"], a["mode"], a["after_s"], a["for_s"]) for a in armed] == [("engine.1", "flameout", 2.0, 600.0)]
        await until(pilot, lambda: "engine.1" in text_of(panel.armed_box), 3.0, "the armed list")
        shown = text_of(panel.armed_box)
        assert "ARMED (1)" in shown and "after 2 s, for 600 s" in shown and " s" in shown.split("for 600 s")[1]  # the countdown
        assert "armed" in str(panel.table.get_cell("engine.1", "state"))

        await pilot.press("space")
        await until(pilot, lambda: app.store.latest["state"] == "running", what="running again")
        await until(pilot, lambda: "ACTIVE (1)" in text_of(panel.active_box), 10.0, "the failure to fire")
        assert "FAIL engine.1" in str(app.status_bar.render())
        assert "FAILED flameout" in str(panel.table.get_cell("engine.1", "state"))
        active = ask(daemon, "failures")["active"]
        assert [(a["id"], a["mode"]) for a in active] == [("engine.1", "flameout")] and active[0]["ends_in_s"] > 590.0
        await until(pilot, lambda: app.store.values["thrust_1_n"] < 0.05 * app.store.values["thrust_2_n"], 5.0, "engine 1's thrust to go")

        await pilot.press("u")
        await until(pilot, lambda: "Active: none" in text_of(panel.active_box), 5.0, "the failure to clear")
        assert _no_failures(ask(daemon, "failures"))
        await until(pilot, lambda: "FAIL" not in str(app.status_bar.render()), 5.0, "the header without the failure")


async def test_bad_values_are_refused_in_the_dialog_and_a_crossing_is_armed_in_si(daemon: DaemonProcess) -> None:
    app = ConsoleApp(daemon.socket)
    async with app.run_test(size=(160, 48)) as pilot:
        await connected(pilot, app)
        panel = await on_failures(pilot, app, "engine.2")
        await pilot.press("enter")  # enter on a row opens the dialog too
        await until(pilot, lambda: isinstance(app.screen, ScheduleDialog), what="the schedule dialog")
        dialog = app.screen
        await choose(pilot, "mode", "power_loss")
        await type_into(pilot, "p-power_loss-percent", "150")
        await pilot.press("enter")
        await until(pilot, lambda: "0..100" in str(dialog.query_one("#error", Static).content), what="the refusal in the dialog")
        assert app.screen is dialog
        assert _no_failures(ask(daemon, "failures"))  # nothing was sent

        await type_into(pilot, "p-power_loss-percent", "50")
        await choose(pilot, "start", "crossing")
        await choose(pilot, "signal", "alt_msl_m")
        await type_into(pilot, "value", "25000")  # ft, out of the c310's reach: stays armed
        await pilot.press("enter")
        await until(pilot, lambda: not isinstance(app.screen, ScheduleDialog), what="the dialog to close")
        (armed,) = ask(daemon, "failures")["armed"]
        assert (armed["id"], armed["mode"], armed["signal"], armed["sense"]) == ("engine.2", "power_loss", "alt_msl_m", "rising")
        assert armed["value"] == pytest.approx(25000 * M_PER_FT) and armed["percent"] == pytest.approx(50.0)
        await until(pilot, lambda: "altitude MSL rises above 25 000 ft" in text_of(panel.armed_box), 3.0, "the trigger in ft")

        await pilot.press("U")
        await until(pilot, lambda: isinstance(app.screen, ConfirmDialog), what="the clear-all confirmation")
        await pilot.press("y")
        await until(pilot, lambda: "Armed: none" in text_of(panel.armed_box), 5.0, "the lists empty")
        assert _no_failures(ask(daemon, "failures"))

        await pilot.press("u")  # nothing to clear: the daemon's refusal is shown and logged
        await until(
            pilot,
            lambda: any(e.get("kind") == "error" and "failure_clear" in e.get("message", "") for e in app.store.events),
            what="the refusal in the log",
        )


async def test_a_second_arm_from_the_keyboard_asks_and_replaces_the_first(daemon: DaemonProcess) -> None:
    """Issue 17: a second arm on an armed item asks first ("engine.1 is already armed (fires at
    t = ...). Replace it?") and on yes leaves the daemon with the new arm only.  Written against the
    wire contract of issue 17 (``replace = true``); a daemon from before it takes the console's
    fallback (it disarms the earlier arm first), so this passes on either side of the merge."""
    app = ConsoleApp(daemon.socket)
    async with app.run_test(size=(160, 48)) as pilot:
        await connected(pilot, app)
        panel = await on_failures(pilot, app, "engine.1")
        await pilot.press("space")  # frozen: the fire times stay put while the test looks
        await until(pilot, lambda: app.store.latest["state"] == "frozen", what="frozen")
        for delay in ("100", "200"):
            await pilot.press("F")
            await until(pilot, lambda: isinstance(app.screen, ScheduleDialog), what="the schedule dialog")
            await choose(pilot, "start", "after")
            await type_into(pilot, "after", delay)
            await pilot.press("enter")
            await until(pilot, lambda: not isinstance(app.screen, ScheduleDialog), what="the dialog to close")
            if delay == "100":
                await until(pilot, lambda: len(ask(daemon, "failures")["armed"]) == 1, 5.0, "the first arm in the daemon")
                (first,) = ask(daemon, "failures")["armed"]
                at = first.get("fires_at_t_s") or (ask(daemon, "failures")["t_s"] + first["fires_in_s"])
                await until(pilot, lambda: f"at t = {at:.1f} s" in text_of(panel.armed_box), 3.0, "the fire time")
        await until(pilot, lambda: isinstance(app.screen, ConfirmDialog), what="the replace question")
        assert f"engine.1 is already armed (fires at t = {at:.1f} s). Replace it?" in " ".join(
            " ".join(text_of(w) for w in app.screen.query(Static)).split()
        )
        await pilot.press("y")
        await until(pilot, lambda: [a.get("after_s") for a in ask(daemon, "failures")["armed"]] == [200.0], 5.0, "the new arm only")
        await pilot.press("U")
        await until(pilot, lambda: isinstance(app.screen, ConfirmDialog), what="the clear-all confirmation")
        await pilot.press("y")
        await until(pilot, lambda: _no_failures(ask(daemon, "failures")), 5.0, "the lists empty")
        await pilot.press("space")


async def test_crosswind_and_turbulence_apply_at_once_and_a_bad_layer_order_changes_nothing(daemon: DaemonProcess) -> None:
    app = ConsoleApp(daemon.socket)
    async with app.run_test(size=(160, 48)) as pilot:
        await connected(pilot, app)
        await pilot.press("6")
        env = app.panels["environment"]
        await until(
            pilot,
            lambda: env.daemon_weather is not None and not env.query_one("#surface-from", Input).disabled,
            what="the daemon's weather in the form",
        )
        before = ask(daemon, "weather_get")["weather"]
        await type_into(pilot, "surface-from", "270")
        await type_into(pilot, "surface-speed", "20")
        await choose(pilot, "turb-intensity", "moderate")
        await until(pilot, lambda: env.check[0] == "ok", what="the daemon's preview")
        assert "MODIFIED, not applied" in text_of(env.state)
        assert ask(daemon, "weather_get")["weather"] == before  # staged: nothing applied yet
        await pilot.press("ctrl+s")
        await until(pilot, lambda: not env.modified and "APPLIED" in text_of(env.state), what="applied")
        w = ask(daemon, "weather_get")["weather"]
        assert w["surface"]["from_rad"] == pytest.approx(math.radians(270.0))
        assert w["surface"]["speed_mps"] == pytest.approx(20.0 * MPS_PER_KT)
        assert w["turbulence"]["intensity"] == "moderate"

        await add_layer(pilot, env, ("3000", "280", "30"))  # a wind layer, typed into as it comes
        await add_layer(pilot, env, ("1000", "250", "25"))  # below the focused one: out of order
        await pilot.press("ctrl+s")
        await until(pilot, lambda: env.check[0] == "refused", what="the refusal")
        assert "out of order" in text_of(env.state) and "nothing was changed" in text_of(env.state)
        assert ask(daemon, "weather_get")["weather"] == w
        await pilot.press("ctrl+y")  # delete the bad layer: the first one is applied
        await until(pilot, lambda: len(env.read_form().layers) == 1, what="one layer left")
        await pilot.press("ctrl+s")
        await until(pilot, lambda: len(ask(daemon, "weather_get")["weather"]["layers"]) == 1, what="the layer applied")
        layer = ask(daemon, "weather_get")["weather"]["layers"][0]
        assert layer["alt_m"] == pytest.approx(3000 * M_PER_FT) and layer["speed_mps"] == pytest.approx(30 * MPS_PER_KT)

        await pilot.press("escape", "p")  # the calm preset through the chooser
        await until(pilot, lambda: isinstance(app.screen, ChoiceDialog), what="the preset chooser")
        dialog = app.screen
        names = [v for _, v in dialog._options]  # noqa: SLF001
        await pilot.press(*["down"] * names.index("calm"), "enter")
        await until(pilot, lambda: "surface" not in ask(daemon, "weather_get")["weather"], what="the calm preset")
        await until(
            pilot, lambda: env.read_form().surface_speed == "" and env.read_form().layers == [], what="the form following the preset"
        )


async def test_gust_and_storm_from_their_dialogs(daemon: DaemonProcess) -> None:
    app = ConsoleApp(daemon.socket)
    async with app.run_test(size=(160, 48)) as pilot:
        await connected(pilot, app)
        await pilot.press("6")
        env = app.panels["environment"]
        await until(pilot, lambda: env.daemon_weather is not None, what="the daemon's weather")
        await pilot.press("escape", "g")
        await until(pilot, lambda: isinstance(app.screen, GustDialog), what="the gust dialog")
        await type_into(pilot, "amplitude", "0")
        await pilot.press("enter")
        dialog = app.screen
        await until(pilot, lambda: "non-zero" in str(dialog.query_one("#error", Static).content), what="the refusal in the dialog")
        assert app.screen is dialog
        await type_into(pilot, "amplitude", "10")
        await pilot.press("enter")
        await until(pilot, lambda: any(e.get("kind") == "gust" for e in app.store.events), what="the gust event")

        await pilot.press("escape", "b")
        await until(pilot, lambda: isinstance(app.screen, StormDialog), what="the storm dialog")
        await type_into(pilot, "ahead", "3")
        await pilot.press("enter")
        await until(pilot, lambda: ask(daemon, "weather_get").get("storm") is not None, what="the storm cell")
        storm = ask(daemon, "weather_get")["storm"]
        assert storm["radius_m"] == pytest.approx(3300 * M_PER_FT) and storm["u_max_mps"] == pytest.approx(40 * MPS_PER_KT)
        await pilot.press("escape", "b")
        await until(pilot, lambda: isinstance(app.screen, StormDialog), what="the storm dialog")
        await choose(pilot, "where", "clear")
        await pilot.press("ctrl+s")
        await until(pilot, lambda: ask(daemon, "weather_get").get("storm") is None, what="the storm removed")


async def test_an_observer_sees_the_lists_and_cannot_act(daemon: DaemonProcess) -> None:
    app = ConsoleApp(daemon.socket, observer=True)
    async with app.run_test(size=(80, 24)) as pilot:
        await connected(pilot, app)
        await pilot.press("5")
        await until(pilot, lambda: app.active_tab == "failures", what="the Failures screen")
        assert app.check_action("panel", ("fail_now",)) is None and app.check_action("panel", ("schedule",)) is None
        await keys_handled(pilot, app, "f", "F", "enter", "U")  # no dialog opened
        assert _no_failures(ask(daemon, "failures"))
        await pilot.press("6")
        env = app.panels["environment"]
        await until(pilot, lambda: env.daemon_weather is not None, what="the daemon's weather")
        assert env.query_one("#surface-from", Input).disabled and app.check_action("panel", ("apply",)) is None
        assert app.check_action("panel", ("revert",)) is True
        await until(pilot, lambda: "read-only" in text_of(env.state, 80), what="the form marked read-only")
