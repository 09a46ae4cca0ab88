"""The Loading and Environment screens follow a real daemon that another client drives (as a
second console or ``ftelab ctl`` would): a loading and a weather set there, a snapshot recalled,
a reset.

Oracle: the daemon's own state, read through an independent blocking client (``status``,
``weather_get``) after each command, against what the console's forms show; and the issue's
behaviour contract (issue 17): the forms show the daemon's state after any command, whoever sent
it; staged edits stay, with the strip saying that the daemon changed and how to take it.
"""

from __future__ import annotations

import math
from typing import Any

import pytest
from textual.widgets import Input

from console.app import ConsoleApp
from ftelab.client import Client
from sim_core.units import MPS_PER_KT
from tests.console.test_console_live import connected, type_into, until
from tests.console.test_env_failures_live import text_of
from tests.console.test_forms_sync import speed_shown
from tests.ftelab.daemon_helpers import DaemonProcess

pytestmark = pytest.mark.live  # a daemon in a subprocess, in real time


@pytest.fixture(scope="module")
def daemon(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    d = DaemonProcess(tmp_path_factory.mktemp("console-forms"), "c310", "--no-joystick").wait_ready()
    yield d
    d.stop()


def other(d: DaemonProcess, command: str, /, **args: Any) -> dict[str, Any]:
    """A command from another client (not the console under test)."""
    with Client.connect(d.socket, role="instructor", client="other-console") as c:
        return c.command(command, **args)


def crosswind(speed_kt: float) -> dict[str, Any]:
    return {"surface": {"from_rad": math.radians(270.0), "speed_mps": speed_kt * MPS_PER_KT}, "turbulence": {"intensity": "moderate"}}


def fuel_shown(app: ConsoleApp, i: int) -> float:
    return float(app.panels["loading"].query_one(f"#fuel-{i}", Input).value)


async def test_the_forms_follow_another_clients_loading_weather_recall_and_reset(daemon: DaemonProcess) -> None:
    other(daemon, "reset")
    initial = other(daemon, "status")["loading"]
    tanks = list(initial["fuel_kg"])
    app = ConsoleApp(daemon.socket)
    async with app.run_test(size=(80, 24)) as pilot:
        await connected(pilot, app)
        loading, env = app.panels["loading"], app.panels["environment"]
        await pilot.press("6")
        await until(pilot, lambda: env.daemon_weather is not None and env._filled is not None, what="the daemon's weather in the form")  # noqa: SLF001

        # another console sets a crosswind and less fuel: both forms follow
        other(daemon, "weather", weather=crosswind(20.0))
        other(daemon, "loading", fuel_kg={tanks[0]: 100.0})
        await until(pilot, lambda: speed_shown(env) == "20", what="the crosswind in the form")
        await until(pilot, lambda: abs(fuel_shown(app, 0) - 100.0) < 1.0, what="the fuel in the Loading form")
        other(daemon, "snapshot_save", name="crosswind")

        # calm and full again, then the snapshot recalled: the forms show the recalled state
        other(daemon, "weather_preset", name="calm")
        other(daemon, "loading", fuel_kg={tanks[0]: initial["fuel_kg"][tanks[0]]})
        await until(pilot, lambda: speed_shown(env) == "", what="calm air in the form")
        other(daemon, "snapshot_recall", name="crosswind")
        daemon_fuel = other(daemon, "status")["loading"]["fuel_kg"][tanks[0]]
        assert other(daemon, "weather_get")["weather"]["surface"]["speed_mps"] == pytest.approx(
            20.0 * MPS_PER_KT
        )  # a snapshot holds the weather
        await until(pilot, lambda: abs(fuel_shown(app, 0) - daemon_fuel) < 1.0, what="the recalled fuel in the form")
        await until(pilot, lambda: speed_shown(env) == "20", what="the recalled crosswind in the form")

        # staged weather edits, then a reset by the other console: the edits stay, the strip says so
        await type_into(pilot, "surface-speed", "35")
        await until(pilot, lambda: env.modified, what="the edit staged")
        other(daemon, "reset")
        await until(pilot, lambda: env.changed_meanwhile.startswith("reset by other-console"), what="the reset noticed")
        state = text_of(env.state, 80)
        assert "MODIFIED, not applied" in state and "ctrl+r to take it" in state
        assert speed_shown(env) == "35"
        # the unedited Loading form took the reset's loading
        reset_fuel = other(daemon, "status")["loading"]["fuel_kg"][tanks[0]]
        await until(pilot, lambda: abs(fuel_shown(app, 0) - reset_fuel) < 1.0, what="the reset loading in the form")
        assert "APPLIED" not in text_of(loading.query_one("#load-state"), 80)
        await pilot.press("ctrl+r")
        reset_weather = other(daemon, "weather_get")["weather"]
        await until(pilot, lambda: env.daemon_weather == reset_weather and not env.modified, what="the daemon's weather taken")
        assert env.changed_meanwhile == "" and "APPLIED" in text_of(env.state, 80)
