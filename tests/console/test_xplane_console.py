"""The console on a daemon whose source is X-Plane (the fake, a separate process): the FTE fails
an engine from the keyboard and sees X-Plane's aircraft yaw, exactly as on our own model."""

from __future__ import annotations

from pathlib import Path

import pytest

from console.app import ConsoleApp
from tests.console.test_console_live import connected, until
from tests.console.test_env_failures_live import on_failures, text_of
from tests.ftelab.daemon_helpers import DaemonProcess, FakeXPlaneProcess
from xplane.fake import free_port

pytestmark = pytest.mark.live  # a daemon or the ftelab command in a subprocess, in real time


@pytest.fixture(scope="module")
def xp_daemon(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    tmp: Path = tmp_path_factory.mktemp("console-xp")
    port = free_port()
    fake = FakeXPlaneProcess(tmp, 12, port)
    d = DaemonProcess(tmp, "--source", "xplane", "--host", "127.0.0.1", "--port", str(port), "--no-joystick").wait_ready()
    yield d
    d.stop()
    fake.stop()


async def test_an_engine_failed_from_the_keyboard_yaws_xplanes_aircraft(xp_daemon: DaemonProcess) -> None:
    """Oracle: asymmetric thrust (the engine-out yaw towards the dead engine) seen through X-Plane:
    on the Failures screen, `f` on engine.1 fails it now; the header shows FAIL engine.1 and the
    X-Plane link; the fake's twin loses engine 1's thrust and yaws left; `u` clears it."""
    app = ConsoleApp(xp_daemon.socket)
    async with app.run_test(size=(160, 48)) as pilot:
        await connected(pilot, app)
        panel = await on_failures(pilot, app, "engine.1")
        await pilot.press("f")
        await until(pilot, lambda: "ACTIVE (1)" in text_of(panel.active_box), 10.0, "the failure to show as active")
        await until(
            pilot,
            lambda: app.store.values.get("r_radps", 0.0) < -0.01 and app.store.values.get("thrust_1_n") == 0.0,
            10.0,
            "a left yaw with engine 1 out",
        )
        header = str(app.status_bar.render())
        assert "FAIL engine.1" in header and "X-Plane 12 up" in header
        # what X-Plane's source cannot do is greyed, as for an observer
        assert app.check_action("toggle_freeze", ()) is None and app.check_action("reset", ()) is None
        await pilot.press("u")
        await until(pilot, lambda: "Active: none" in text_of(panel.active_box), 8.0, "the failure to clear")
        await until(pilot, lambda: (app.store.values.get("thrust_1_n") or 0.0) > 100.0, 10.0, "engine 1's thrust back")
