"""The header and the footer at 80x24, in process (the recorded F-16 stream).

Oracle: the issue's behaviour contract (issue 17): a stopped run's reason is shown in full, never
cut ("sim_stopped: run…" was all the FTE saw); the CG read-out and "? Help" stay on screen at 80x24.
The texts checked are the test's own alarm message and the recording's last frame (25.0 % MAC).
"""

from __future__ import annotations

import pytest
from textual.widgets._footer import FooterKey

import console.app
from console.app import ConsoleApp
from console.messages import DaemonMessage
from tests.console.recorded import RecordedLink
from tests.console.waiting import until

REASON = (
    "pitch angle reached +/-89.9 deg: Euler angles are singular there; fly with the quaternion attitude "
    "(ftelab daemon --attitude quaternion) to go through it"
)


@pytest.fixture(autouse=True)
def quiet_timers(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(console.app, "NUMBERS_HZ", 1e-3)
    monkeypatch.setattr(console.app, "PLOTS_HZ", 1e-3)


def screen_lines(app: ConsoleApp) -> list[str]:
    return [strip.text for strip in app.screen._compositor.render_strips()]  # noqa: SLF001 - what the terminal shows


@pytest.mark.parametrize("size", [(80, 24), (160, 48)])
async def test_a_stopped_runs_reason_is_shown_in_full_and_the_cg_and_help_stay_on_screen(size: tuple[int, int]) -> None:
    app = ConsoleApp()
    app.link = RecordedLink(app)
    async with app.run_test(size=size) as pilot:
        await until(pilot, lambda: app.link.done.is_set() and app.store.latest is not None, "the stream")
        alarm = {"type": "alarm", "id": "sim_stopped", "severity": "critical", "active": True, "t_s": 40.0, "wall_s": 1.8e9}
        app.post_message(DaemonMessage({**alarm, "message": REASON}))
        await until(pilot, lambda: "sim_stopped" in app.store.alarms, "the alarm")
        app.status_bar.refresh()
        lines_needed = 1 + -(-len(f" sim_stopped: {REASON}  (a: acknowledge)") // (size[0] - 2))
        await until(pilot, lambda: app.status_bar.size.height >= lines_needed, "the header grown to hold the reason")
        await pilot.pause()
        header = screen_lines(app)[: app.status_bar.size.height]
        shown = " ".join(" ".join(line.split()) for line in header)
        assert " ".join(REASON.split()) in shown  # every word, in order, none cut
        assert "25.0%MAC" in header[0]  # the CG of the recording's last frame
        keys = list(app.screen.query(FooterKey))
        assert keys[0].action == "help" and app.screen.region.contains_region(keys[0].region)
        assert "? Help" in screen_lines(app)[-1]


async def test_the_environment_layer_tables_are_reached_from_the_keyboard_at_80x24() -> None:
    """Tab from the tab bar through the form: each wind and cloud layer field comes on screen."""
    app = ConsoleApp()
    app.link = RecordedLink(app)
    async with app.run_test(size=(80, 24)) as pilot:
        await until(pilot, lambda: app.link.done.is_set() and app.panels["environment"].daemon_weather is not None, "the weather")
        await pilot.press("6")
        env = app.panels["environment"]
        await until(pilot, lambda: len(env.read_form().layers) == 2 and not env._filling, "the layers in the form")  # noqa: SLF001
        wanted = [*env.query(".layer-row Input"), *env.query(".cloud-row Input")]
        seen = set()
        for _ in range(40):
            await pilot.press("tab")
            focused = app.focused
            if focused in wanted:
                assert app.screen.region.contains_region(focused.region) and focused.region.area > 0, focused
                seen.add(focused)
            if len(seen) == len(wanted):
                break
        assert len(seen) == len(wanted) == 8  # 2 wind layers x 3 fields, 1 cloud layer x 2 text fields
