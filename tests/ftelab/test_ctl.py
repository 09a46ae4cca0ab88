"""``ftelab ctl`` against a running daemon, as a user types it."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from tests.ftelab.daemon_helpers import DaemonProcess
from tests.helpers import ROOT

pytestmark = pytest.mark.live  # a daemon or the ftelab command in a subprocess, in real time


@pytest.fixture(scope="module")
def daemon(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    d = DaemonProcess(tmp_path_factory.mktemp("ctl"), "f16").wait_ready()
    yield d
    d.stop()


def ctl(d: DaemonProcess, *args: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, FTELAB_SOCKET=str(d.socket))
    return subprocess.run([sys.executable, "-m", "ftelab", "ctl", *args], capture_output=True, text=True, timeout=60, env=env, cwd=ROOT)


def test_freeze_snapshot_loading_watch(daemon: DaemonProcess) -> None:
    """Oracle: the CLI contract of ftelab/ctl.py and README.md: one-shot commands, --json output, exit 0 on success
    and non-zero with the daemon's reason on a refusal; watch prints N frames as JSON lines."""
    assert ctl(daemon, "freeze").returncode == 0
    out = json.loads(ctl(daemon, "--json", "status").stdout)
    assert out["ok"] and out["result"]["state"] == "frozen"
    assert ctl(daemon, "snapshot", "save", "before-stall").returncode == 0
    assert "before-stall" in ctl(daemon, "snapshot", "list").stdout
    ok = ctl(daemon, "--json", "loading", "--cg-x-mac", "0.30")
    assert json.loads(ok.stdout)["result"]["applied"] is True
    bad = ctl(daemon, "loading", "--cg-x-mac", "0.55")
    assert bad.returncode == 1 and "out_of_limits" in bad.stderr and "confirm" in bad.stderr
    assert ctl(daemon, "snapshot", "recall", "before-stall").returncode == 0
    assert ctl(daemon, "run").returncode == 0
    w = ctl(daemon, "watch", "alt_msl_m", "tas_mps", "--count", "3", "--json")
    lines = [json.loads(x) for x in w.stdout.splitlines()]
    assert len(lines) == 3 and {"t_s", "alt_msl_m", "tas_mps", "state"} <= set(lines[0])
    assert lines[2]["t_s"] > lines[0]["t_s"]
    human = ctl(daemon, "watch", "--count", "2")
    assert "alt_msl_m" in human.stdout.splitlines()[0] and "running" in human.stdout


def test_units_on_the_command_line(daemon: DaemonProcess) -> None:
    """Oracle: unit conversion at the edge: --alt-ft 10000 --tas-kt 300 trims at 3048 m and
    154.33 m/s; --heading-deg 90 points east."""
    assert ctl(daemon, "reposition", "--alt-ft", "10000", "--tas-kt", "300", "--heading-deg", "90").returncode == 0
    w = json.loads(ctl(daemon, "watch", "alt_msl_m", "tas_mps", "psi_rad", "--count", "1", "--json").stdout)
    assert w["alt_msl_m"] == pytest.approx(3048.0, abs=1.0)
    assert w["tas_mps"] == pytest.approx(300 * 1852 / 3600, abs=0.2)
    assert w["psi_rad"] == pytest.approx(1.5708, abs=0.01)


def test_exit_codes(daemon: DaemonProcess, tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Oracle: the exit-code contract: 1 refused, 2 usage, 3 no daemon."""
    assert ctl(daemon, "raw", "warp_speed").returncode == 1
    assert ctl(daemon, "step").returncode == 2
    env = dict(os.environ, FTELAB_SOCKET=str(tmp_path / "none.sock"))
    p = subprocess.run([sys.executable, "-m", "ftelab", "ctl", "status"], capture_output=True, text=True, env=env, cwd=ROOT, timeout=60)
    assert p.returncode == 3 and "no ftelab daemon" in p.stderr


def test_failures_and_weather_from_the_command_line(daemon: DaemonProcess, tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Oracle: docs/failures.md and docs/weather.md through the CLI contract: a failure armed with
    KEY=VALUE parameters is listed, cleared, and a bad one exits non-zero with the reason; a weather
    file is applied whole; a preset by name."""
    assert ctl(daemon, "fail", "engine.1", "power_loss", "percent=30", "after_s=600").returncode == 0
    listed = json.loads(ctl(daemon, "--json", "failures").stdout)["result"]
    assert listed["armed"][0]["id"] == "engine.1" and listed["armed"][0]["percent"] == 30.0
    bad = ctl(daemon, "fail", "engine.1", "power_loss", "percent=300")
    assert bad.returncode == 1 and "percent" in bad.stderr
    assert ctl(daemon, "failure-clear", "--all").returncode == 0
    assert json.loads(ctl(daemon, "--json", "failures").stdout)["result"]["armed"] == []
    wx = tmp_path / "wx.toml"
    wx.write_text("[weather]\nvisibility_m = 5000\nsurface = { from_deg = 200, speed_kt = 12 }\n")
    assert ctl(daemon, "weather", str(wx)).returncode == 0
    got = json.loads(ctl(daemon, "--json", "raw", "weather_get").stdout)["result"]["weather"]
    assert got["visibility_m"] == 5000.0 and abs(got["surface"]["speed_mps"] - 12 * 0.514444) < 1e-3
    assert ctl(daemon, "weather", "--preset", "calm").returncode == 0
    assert ctl(daemon, "gust", "3", "40", "w").returncode == 0
