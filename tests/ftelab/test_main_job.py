"""The main job's daemon handling (plain ``ftelab`` / ``make run``) without a terminal."""

from __future__ import annotations

from pathlib import Path

import pytest

from ftelab import console_cli

pytestmark = pytest.mark.live  # a daemon or the ftelab command in a subprocess, in real time


def test_main_job_starts_a_daemon_and_stops_it(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Oracle: the CLI contract of README.md (make run, plain ``ftelab``): it starts a daemon on the default
    aircraft when none answers, and the daemon it started goes away cleanly (exit 0, no socket)."""
    monkeypatch.setenv("XDG_RUNTIME_DIR", str(tmp_path))
    monkeypatch.setenv("FTELAB_RECORD_DIR", str(tmp_path / "recordings"))  # its session log goes there, not into the repository
    sock = tmp_path / "d.sock"
    assert not console_cli.daemon_answers(sock)
    proc, log = console_cli.start_daemon("f16", sock)
    try:
        assert console_cli.daemon_answers(sock)
        from ftelab.client import Client

        with Client.connect(sock) as c:
            assert c.welcome["catalogue"]["profile"]["name"] == "f16"
            frame = c.subscribe(frames_hz=10.0) and next(c.frames())
            assert frame["state"] == "running"
    finally:
        console_cli.stop_daemon(proc)
    assert proc.returncode == 0
    assert not sock.exists()
    assert log == tmp_path / "ftelab" / "daemon.log" and "serving f16" in log.read_text()
    (session_log,) = (tmp_path / "recordings").glob("session-*.md")
    assert "aircraft: f16" in session_log.read_text() and "daemon stopping (signal SIGTERM)" in session_log.read_text()


def test_a_daemon_that_cannot_start_is_reported(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """Oracle: the error contract: a failed start says what happened and where the log is."""
    from sim_core.errors import SimError

    monkeypatch.setenv("XDG_RUNTIME_DIR", str(tmp_path))
    with pytest.raises(SimError, match="exited with status .* before it was ready; see .*daemon.log"):
        console_cli.start_daemon("no_such_aircraft", tmp_path / "d.sock")
