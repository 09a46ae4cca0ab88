"""The session test log of a real daemon process: what a ``kill -9`` leaves on disk."""

from __future__ import annotations

import signal
import time
from pathlib import Path

import pytest

from tests.ftelab.daemon_helpers import DaemonProcess

pytestmark = pytest.mark.live  # a daemon in a subprocess


def test_the_session_log_keeps_every_line_when_the_daemon_is_killed(tmp_path: Path) -> None:
    """Oracle: contract item 6 (written incrementally, nothing lost if the daemon is killed): a
    note and a failure sent to a daemon that is then killed with SIGKILL (no clean-up runs) are in
    its session log, whose path status gave, with the header before them."""
    d = DaemonProcess(tmp_path, "c310", "--frozen").wait_ready()
    try:
        with d.client("instructor") as c:
            path = Path(c.command("status")["session_log"])
            assert path.parent == d.record_dir.absolute()
            c.command("note", text="engine cut at the rotation")
            c.command("fail", id="engine.1", mode="flameout", after_s=20.0)
            time.sleep(0.3)  # the writer thread is a few microseconds behind
    finally:
        d.stop(signal.SIGKILL)
    text = path.read_text()
    assert text.index("# ftelab session test log") < text.index("| note | engine cut at the rotation |")
    assert "engine.1 flameout armed: after 20 s (fires at t = 20.0 s)" in text
