"""The Loading and Environment screens follow the daemon after any command, whoever sent it, in
process: a link that answers like the daemon from a state the test changes (as another console,
``ftelab ctl`` or a trigger would) and announces each change with the daemon's command event.

Oracle: the issue's behaviour contract (issue 17, "the console and the daemon disagree after
reset or recall"): after a reset, a recall or someone else's loading or weather, each form shows
the daemon's state; staged edits are kept, the strip says the daemon changed and how to take it
(ctrl+r), and nothing says "Applied" for a state the daemon no longer has; the stale preview goes.
The daemon's answers here are the test's own state, so what the screen must show is known.
"""

from __future__ import annotations

import copy
import io
import math
from typing import Any

import pytest
from rich.console import Console
from textual.widgets import Input, Static

import console.app
from console.app import ConsoleApp
from console.messages import DaemonMessage
from console.panels.loading import loading_changed
from sim_core.environment.weather import weather_from_mapping, weather_to_mapping
from tests.console.recorded import RecordedLink
from tests.console.waiting import until

KT = 1852.0 / 3600.0


@pytest.fixture(autouse=True)
def quiet_timers(monkeypatch: pytest.MonkeyPatch) -> None:
    """No repaint timers: the test looks at the forms, not at the numbers."""
    monkeypatch.setattr(console.app, "NUMBERS_HZ", 1e-3)
    monkeypatch.setattr(console.app, "PLOTS_HZ", 1e-3)


class DaemonState(RecordedLink):
    """The recorded F-16's catalogue and frames, answering ``status``, ``weather_get``,
    ``loading`` and ``weather`` (previews too) from ``loading`` and ``weather``, which a test
    changes as another client would, then announces with :meth:`changed`."""

    def __init__(self, app: Any, *, role: str = "instructor") -> None:
        super().__init__(app, role=role)
        self.weather: dict[str, Any] = copy.deepcopy(self.stream["replies"]["weather_get"]["weather"])
        self.loading: dict[str, Any] = {
            "payload_kg": {"pilot": 90.7, "centreline_store": 0.0},
            "fuel_kg": {"left_wing": 680.4, "right_wing": 680.4},
        }
        self.sent: list[str] = []

    def loading_reply(self, loading: dict[str, Any]) -> dict[str, Any]:
        """Mass as the sum of the parts on a 8000 kg empty aircraft; CG 30 % MAC moved 1 % per 100 kg of store."""
        pay, fuel = loading["payload_kg"], loading["fuel_kg"]
        mass = 8000.0 + sum(pay.values()) + sum(fuel.values())
        cg = loading.get("cg_x_mac", 0.30 + pay["centreline_store"] / 10_000.0)
        return {**copy.deepcopy(loading), "mass_kg": mass, "cg_x_mac": cg, "violations": []}

    async def command(self, name: str, /, **args: Any) -> dict[str, Any]:
        self.sent.append(name)
        if name == "status":
            return {"loading": self.loading_reply(self.loading), "alarms": []}
        if name == "weather_get":
            return {"weather": copy.deepcopy(self.weather), "storm": None, "gust": None, "presets": []}
        if name == "weather":  # the daemon's own parser: the form's map in, SI out
            si = weather_to_mapping(weather_from_mapping(args["weather"], "test"))
            if not args.get("preview"):
                self.weather = si
                self.changed("weather", "ftelab-console@here")
            return {"weather": copy.deepcopy(si), "applied": not args.get("preview")}
        if name == "loading":
            new = {k: {**self.loading[k], **args.get(k, {})} for k in ("payload_kg", "fuel_kg")}
            if "cg_x_mac" in args:
                new["cg_x_mac"] = args["cg_x_mac"]
            reply = self.loading_reply(new)
            if not args.get("preview"):
                self.loading = new
                self.changed("loading", "ftelab-console@here")
            return {k: reply[k] for k in ("mass_kg", "cg_x_mac", "violations")} | {"fuel_kg": sum(new["fuel_kg"].values())}
        return await super().command(name, **args)

    def changed(self, command: str, client: str) -> None:
        """The daemon's command event, as every subscribed console receives it."""
        t = self.stream["frames"][-1]["t_s"]
        message = {"type": "event", "t_s": t, "wall_s": 1.9e9 + len(self.sent), "kind": "command"}
        self.app.post_message(
            DaemonMessage({**message, "message": f"{command} applied ({client})", "data": {"command": command, "client": client}})
        )

    def reset(self, *, client: str = "ftelab-ctl@other") -> None:
        """What a reset by another client does: calm air, the profile's default loading."""
        self.weather = {"isa_dev_k": 0.0, "qnh_pa": 101325.0, "visibility_m": 40000.0, "precipitation": "none", "thunderstorm": 0}
        self.loading = {"payload_kg": {"pilot": 90.7, "centreline_store": 0.0}, "fuel_kg": {"left_wing": 680.4, "right_wing": 680.4}}
        self.changed("reset", client)


def text_of(widget: Static) -> str:
    out = Console(file=io.StringIO(), width=400, record=True, color_system=None)
    out.print(widget.content)
    return out.export_text()


def speed_shown(env: Any) -> str | None:
    """The surface wind speed in the Environment form (None while the daemon's weather is being put in)."""
    return None if env._filling else env.read_form().surface_speed  # noqa: SLF001


def make_app(role: str = "instructor") -> tuple[ConsoleApp, DaemonState]:
    app = ConsoleApp()
    link = DaemonState(app, role=role)
    app.link = link
    return app, link


async def loading_screen(pilot: Any, app: ConsoleApp) -> Any:
    await until(pilot, lambda: app.store.catalogue != {} and app.panels["loading"].daemon_loading is not None, "the daemon's loading")
    await pilot.press("4")
    return app.panels["loading"]


def strip(panel: Any, ident: str) -> str:
    return text_of(panel.query_one(ident, Static))


async def test_a_reset_by_another_client_refills_an_unedited_loading_form() -> None:
    app, link = make_app()
    async with app.run_test(size=(160, 48)) as pilot:
        panel = await loading_screen(pilot, app)
        panel.query_one("#payload-1", Input).value = "500"  # a store, set from this console
        await until(pilot, lambda: panel.modified, "the edit staged")
        await pilot.press("ctrl+s")
        await until(pilot, lambda: link.loading["payload_kg"]["centreline_store"] == 500.0, "the store applied")
        await until(pilot, lambda: "APPLIED" in strip(panel, "#load-state") and not panel.modified, "applied")
        link.reset()
        await until(pilot, lambda: panel.query_one("#payload-1", Input).value == "0.0", "the form refilled with the reset loading")
        state = strip(panel, "#load-state")
        assert "APPLIED" not in state and "AS IN THE DAEMON" in state and "9452 kg" in state  # 8000 + 90.7 + 2 x 680.4
        assert "Applied" not in strip(panel, "#result")
        assert all(env.preview is None for env in panel.query("CgEnvelope"))  # no stale preview mark beside the "now" one


async def test_staged_loading_edits_stay_and_the_strip_says_the_daemon_changed() -> None:
    app, link = make_app()
    async with app.run_test(size=(80, 24)) as pilot:
        panel = await loading_screen(pilot, app)
        panel.query_one("#fuel-0", Input).value = "300"
        await until(pilot, lambda: "Preview (not applied)" in strip(panel, "#result"), "the preview of the staged edit")
        link.loading["payload_kg"]["centreline_store"] = 400.0  # another console loads a store
        n_before = len(link.sent)
        link.changed("loading", "ftelab-console@other")
        await until(pilot, lambda: panel.changed_meanwhile != "", "the change noticed")
        state = strip(panel, "#load-state")
        assert "MODIFIED, not applied" in state
        assert "the daemon's loading changed (loading by ftelab-console@other): ctrl+r to take it" in state
        assert panel.query_one("#fuel-0", Input).value == "300"  # the edit kept
        # the preview made against the old loading goes; the staged edits (the whole form) are checked again
        await until(pilot, lambda: "loading" in link.sent[link.sent.index("status", n_before) :], "a fresh preview asked for")
        await until(pilot, lambda: "Preview (not applied)" in strip(panel, "#result"), "the fresh preview shown")
        assert panel.last_preview["mass_kg"] == pytest.approx(8000 + 90.7 + 0.0 + 300 + 680.4)
        await pilot.press("ctrl+r")
        await until(pilot, lambda: panel.query_one("#payload-1", Input).value == "400.0", "the daemon's loading taken")
        assert panel.query_one("#fuel-0", Input).value == "680.4" and panel.changed_meanwhile == ""
        assert "ctrl+r to take it" not in strip(panel, "#load-state")


async def test_a_weather_command_does_not_flag_a_staged_loading() -> None:
    app, link = make_app()
    async with app.run_test(size=(160, 48)) as pilot:
        panel = await loading_screen(pilot, app)
        panel.query_one("#fuel-0", Input).value = "300"
        await until(pilot, lambda: panel.modified, "the edit staged")
        n = link.sent.count("status")
        link.changed("trim", "ftelab-ctl@other")  # the loading is the same: nothing to say
        await until(pilot, lambda: link.sent.count("status") > n, "the loading read again")
        await pilot.pause()
        assert panel.changed_meanwhile == "" and panel.query_one("#fuel-0", Input).value == "300"


def test_fuel_burn_is_not_a_change_of_loading_and_a_reset_is() -> None:
    """Oracle: the definition (a burn only lowers the tanks, slowly; a reset fills them again)."""
    was = {"payload_kg": {"a": 90.0}, "fuel_kg": {"l": 500.0, "r": 500.0}, "cg_x_mac": 0.300}
    burnt = {"payload_kg": {"a": 90.0}, "fuel_kg": {"l": 497.0, "r": 497.5}, "cg_x_mac": 0.301}
    assert not loading_changed(was, burnt)
    assert loading_changed(burnt, was)  # fuel back up: a reset or a recall
    assert loading_changed(was, {**was, "payload_kg": {"a": 120.0}})
    assert loading_changed(was, {**was, "cg_x_mac": 0.35})
    assert loading_changed(None, was)


async def test_a_reset_by_another_client_refills_the_weather_or_flags_the_staged_edits() -> None:
    app, link = make_app()
    async with app.run_test(size=(160, 48)) as pilot:
        env = app.panels["environment"]
        await pilot.press("6")
        await until(pilot, lambda: env.daemon_weather is not None and not env.query_one("#surface-from", Input).disabled, "the weather")
        assert speed_shown(env) == "12"
        link.reset()
        await until(pilot, lambda: speed_shown(env) == "", "the calm air of the reset in the form")
        state = text_of(env.state)
        assert "APPLIED   as in the daemon: no wind, ISA+0" in state and "turbulence" not in state

        env.query_one("#surface-speed", Input).value = "25"  # staged
        await until(pilot, lambda: env.modified, "the edit staged")
        link.weather = {**link.weather, "surface": {"from_rad": math.radians(270.0), "speed_mps": 20 * KT}}
        link.changed("snapshot_recall", "ftelab-console@other")
        await until(pilot, lambda: env.changed_meanwhile != "", "the change noticed")
        state = text_of(env.state)
        assert "MODIFIED, not applied" in state and "APPLIED" not in state.replace("not applied", "")
        assert "the daemon's weather changed (snapshot_recall by ftelab-console@other): ctrl+r to take it" in state
        assert speed_shown(env) == "25"
        assert "270" in text_of(env.query_one("#env-current", Static))  # "Now in the daemon" shows the daemon's
        await pilot.press("ctrl+r")
        await until(pilot, lambda: speed_shown(env) == "20" and env.changed_meanwhile == "", "the daemon's weather taken")


async def test_an_own_apply_ends_applied_as_in_the_daemon() -> None:
    """The daemon announces this console's own apply before it replies: the form is not flagged."""
    app, link = make_app()
    async with app.run_test(size=(160, 48)) as pilot:
        env = app.panels["environment"]
        await pilot.press("6")
        await until(pilot, lambda: env.daemon_weather is not None and not env.query_one("#surface-from", Input).disabled, "the weather")
        env.query_one("#surface-speed", Input).value = "30"
        await until(pilot, lambda: env.check[0] == "ok", "the preview")
        await pilot.press("ctrl+s")
        await until(pilot, lambda: link.weather["surface"]["speed_mps"] == pytest.approx(30 * KT), "applied in the daemon")
        await until(pilot, lambda: "APPLIED" in text_of(env.state) and not env.modified, "applied in the form")
        await pilot.pause(0.3)
        assert env.changed_meanwhile == "" and "ctrl+r to take it" not in text_of(env.state)
