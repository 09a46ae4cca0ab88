"""Defects a review of issue 17 found in the daemon: files written in the locale's encoding, a
failed recording write halting the simulation, the event column around a reset or a recall, a gust
that ends unsaid, and a failure kept over a reset taken for a firing (in-process, as
test_daemon_session.py; the physics loop itself where the fault path is the point)."""

from __future__ import annotations

import asyncio
import contextlib
import csv
import errno
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from ftelab.daemon.app import Daemon
from ftelab.daemon.clock import PHYSICS
from ftelab.recording import CsvRecorder
from tests.ftelab.test_daemon_session import Desk
from tests.helpers import ROOT


def _rows(path: Path) -> tuple[list[str], list[list[str]]]:
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    return rows[0], rows[1:]


# ---------------------------------------------------------------- text files in UTF-8
@pytest.mark.live
def test_recordings_and_the_session_log_are_utf8_in_an_ascii_locale(tmp_path: Path) -> None:
    """Oracle: docs/recordings.md (UTF-8 whatever the locale): in the C locale without UTF-8 mode
    (Python's text files default to ASCII there), a recording row whose event text holds "°" and
    "é", its sidecar and a session log line with them are written, and read back (the replay
    source too), as the UTF-8 bytes of those characters (U+00B0 = C2 B0, U+00E9 = C3 A9)."""
    script = textwrap.dedent(
        f"""
        import locale, sys
        from pathlib import Path
        import numpy as np
        assert locale.getpreferredencoding(False).lower() in ("ansi_x3.4-1968", "ascii", "us-ascii"), locale.getpreferredencoding(False)
        from ftelab.recording import CsvRecorder, write_sidecar
        from ftelab.daemon.session_log import SessionLog
        from ftelab.daemon.sources import ReplaySource
        d = Path({str(tmp_path)!r})
        rec = CsvRecorder(d / "r.csv", ["t_s", "alt_msl_m", "event"])
        rec.write(np.array([[0.0, 100.0], [0.5, 101.0]]), ["weather: sfc 270°/20 kt", "note: café"])
        rec.close()
        write_sidecar(d / "r.csv", {{"events": [{{"message": "sfc 270°/20 kt"}}]}})
        log = SessionLog(d, ["# log", "- weather: sfc 270°/20 kt"])
        log.event({{"kind": "note", "message": "café at 270°", "t_s": 1.0, "wall_s": 0.0}})
        log.close()
        print(log.path)
        src = ReplaySource(d / "r.csv")
        assert src.signal_names == ("t_s", "alt_msl_m") and src.current()[1] == 100.0
        """
    )
    env = {**os.environ, "LC_ALL": "C", "LANG": "C", "PYTHONUTF8": "0", "PYTHONPATH": str(ROOT)}
    env.pop("PYTHONIOENCODING", None)
    (tmp_path / "write.py").write_text(script, encoding="utf-8")  # a source file is UTF-8 in any locale, a command line is not
    out = subprocess.run([sys.executable, str(tmp_path / "write.py")], cwd=ROOT, env=env, capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    csv_bytes = (tmp_path / "r.csv").read_bytes()
    assert "270°/20 kt".encode() in csv_bytes and "café".encode() in csv_bytes
    assert json.loads((tmp_path / "r.json").read_text(encoding="utf-8"))["events"][0]["message"] == "sfc 270°/20 kt"
    log_bytes = Path(out.stdout.strip()).read_bytes()
    assert "| note | café at 270° |".encode() in log_bytes and "sfc 270°/20 kt".encode() in log_bytes


# ---------------------------------------------------------------- a failed write stops the recording, not the sim
async def _run_loop(daemon: Daemon, seconds: float) -> None:
    """The daemon's own physics loop (paced at real time) for ``seconds``."""
    daemon._loop = asyncio.get_running_loop()
    task = asyncio.create_task(daemon._physics_loop())
    await asyncio.sleep(seconds)
    task.cancel()
    with contextlib.suppress(asyncio.CancelledError):
        await task


ERRORS = [OSError(errno.ENOSPC, "No space left on device"), UnicodeEncodeError("ascii", "270°", 3, 4, "ordinal not in range(128)")]


def _failing_writes(monkeypatch: pytest.MonkeyPatch, error: Exception) -> list[int]:
    """Make the second CSV write (and every later one) raise ``error``; returns the blocks' lengths."""
    real = CsvRecorder.write
    calls: list[int] = []

    def failing(self: CsvRecorder, block: np.ndarray, text: object = None) -> None:
        calls.append(len(block))
        if len(calls) >= 2:
            raise error
        real(self, block, text)  # type: ignore[arg-type]

    monkeypatch.setattr(CsvRecorder, "write", failing)
    return calls


def _check_stopped(desk: Desk, path: Path, error: Exception, calls: list[int]) -> None:
    assert desk.daemon.recording.active is None and len(calls) == 2
    why = f"{type(error).__name__}: {error}"
    stopped = [e for e in desk.daemon.events.recent(2000) if e["kind"] == "recording" and "cannot write" in str(e["message"])]
    assert len(stopped) == 1 and why in str(stopped[0]["message"]) and stopped[0]["data"]["error"] == why  # type: ignore[index]
    assert why in str(desk.daemon.alarms.message("recording"))
    header, body = _rows(path)
    assert header[0] == "t_s" and header[-1] == "event" and len(body) == calls[0]
    sidecar = json.loads(path.with_suffix(".json").read_text(encoding="utf-8"))
    assert (sidecar["status"], sidecar["error"], sidecar["rows"]) == ("failed", why, calls[0])


@pytest.mark.parametrize("error", ERRORS, ids=["disk-full", "encoding"])
def test_a_recording_write_that_fails_stops_the_recording_not_the_tick(
    desk: Desk, monkeypatch: pytest.MonkeyPatch, error: Exception
) -> None:
    """Oracle: docs/recordings.md: when a write fails the recording stops keeping the rows written
    (the file holds the header and the first block, and the sidecar says ``failed`` with the
    error), a ``recording`` event and the ``recording`` alarm name the error, and the tick's
    housekeeping returns (nothing for the loop's fault path); the sim flies on and the next
    recording clears the alarm."""
    from ftelab.daemon import recorder

    monkeypatch.setattr(recorder, "WRITE_PERIOD_S", 0.0)  # a write at every housekeeping
    calls = _failing_writes(monkeypatch, error)
    out = desk("record_start", path="full", events=True)
    desk("note", text="sfc 270°/20 kt, café")
    for _ in range(3):
        desk.fly(0.5)
        desk.daemon._tick_housekeeping(0.0)
    _check_stopped(desk, Path(out["path"]), error, calls)
    monkeypatch.undo()
    desk("record_start", path="again")
    assert desk.daemon.alarms.message("recording") is None
    desk("record_stop")


@pytest.mark.live
def test_the_physics_loop_flies_on_through_a_failed_recording(desk: Desk, monkeypatch: pytest.MonkeyPatch) -> None:
    """Oracle: as above, through the daemon's own physics loop paced at real time for 1.5 s: no
    ``physics`` alarm, no halt, and the sim time goes on to about the wall time run (1x)."""
    calls = _failing_writes(monkeypatch, ERRORS[1])
    out = desk("record_start", path="full", events=True)
    desk("note", text="sfc 270°/20 kt, café")
    t0 = desk.source.time_s()
    asyncio.run(_run_loop(desk.daemon, 1.5))
    assert PHYSICS not in desk.daemon.alarms.alarms and desk.daemon.clock.halted() is None
    assert desk.source.time_s() - t0 > 1.0
    _check_stopped(desk, Path(out["path"]), ERRORS[1], calls)


def test_a_sidecar_that_cannot_be_written_stops_the_recording_not_the_command(desk: Desk, monkeypatch: pytest.MonkeyPatch) -> None:
    """Oracle: as above, for the sidecar rewritten at each event: the note that could not go into
    it is still a note (its command succeeds), and the recording stops with its event."""
    from ftelab.daemon import recorder

    desk("record_start", path="side")

    def full(*_a: object, **_k: object) -> None:
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(recorder, "write_sidecar", full)
    assert desk("note", text="buffet onset")["t_s"] == desk.source.time_s()
    assert desk.daemon.recording.active is None and "No space left on device" in str(desk.daemon.alarms.message("recording"))
    desk.fly(0.5)  # and the sim flies on


# ---------------------------------------------------------------- the event column through jumps
def test_the_event_column_follows_the_rows_through_a_reset_and_a_recall(desk: Desk) -> None:
    """Oracle: docs/recordings.md: an event of the steps recorded is in its step's row (the
    failure fired at t = 0.3 s); one after a jump is in the first row after it (the recall's, the
    reset's: the rows where t_s goes back), never in a row of the flight before with the same
    time; the ``recording stopped`` event, after the last thinned row, is in the last row."""
    desk("snapshot_save", name="s")
    out = desk("record_start", path="jumps", rate_hz=60.0, events=True)  # every second step
    desk("fail", id="engine.1", mode="flameout", after_s=0.3)
    desk.fly(1.0)
    desk("snapshot_recall", name="s")
    desk.fly(0.5)
    desk("reset")
    desk.fly(0.5)
    desk("note", text="after the reset")
    desk.daemon._advance(1)  # the stop comes after the last thinned row
    desk("record_stop")
    header, body = _rows(Path(out["path"]))
    t = np.array([float(r[0]) for r in body])
    events = [r[-1] for r in body]
    jumps = [i for i in range(1, len(t)) if t[i] < t[i - 1]]
    assert len(jumps) == 2  # the recall, the reset

    def row_of(text: str) -> int:
        (i,) = [i for i, e in enumerate(events) if text in e]
        return i

    fired = next(e for e in desk.daemon.events.recent(2000) if e["kind"] == "failure" and "active" in str(e["message"]))
    assert t[row_of("engine.1 flameout active")] == pytest.approx(float(fired["t_s"]), abs=1e-9)  # type: ignore[arg-type]
    assert row_of("snapshot_recall") == jumps[0] and row_of("command: reset") == jumps[1]
    assert row_of("note: after the reset") > jumps[1]
    assert row_of("recording stopped") == len(body) - 1


# ---------------------------------------------------------------- a gust that ends by itself
def test_a_gust_that_ends_is_an_event_and_leaves_the_weather(desk: Desk) -> None:
    """Oracle: 8785C §3.7.4 ("full" shape: over after 2 dm flown, 2 x 30 m at about 80 m/s is
    under a second): the daemon sends a ``gust`` event "gust ended", the weather shows no gust
    in progress, and the reset preview no longer names one."""
    desk("gust", amplitude_mps=3.0, length_m=30.0, axis="w")
    assert desk("weather_get")["gust"] is not None
    desk.fly(2.0)
    ended = [e for e in desk.daemon.events.recent(2000) if e["kind"] == "gust" and str(e["message"]).startswith("gust ended")]
    assert len(ended) == 1 and ended[0]["data"] == {"what": "gust"}
    assert desk("weather_get")["gust"] is None
    assert all("gust in progress" not in d["detail"] for d in desk("reset", preview=True)["discards"])


# ---------------------------------------------------------------- a failure kept over a reset
def test_a_failure_kept_over_a_reset_is_kept_in_the_history_and_its_event(desk: Desk) -> None:
    """Oracle: docs/protocol.md and docs/failures.md: the history files a failure a reset kept
    active under ``kept`` (``reset`` is a discarded one); its event (kind ``failure``) says
    "engine.1 flameout kept over the reset" with ``what`` failure_active and ``why`` kept, under
    its own number, while a discarded one is ``reset``."""
    uid = desk("fail", id="engine.1", mode="flameout")["uid"]
    desk.fly(0.5)
    desk("reset", keep_failures=True)
    history = desk("failures")["history"]
    assert [(h["uid"], h["what"]) for h in history] == [(uid, "armed"), (uid, "fired"), (uid, "kept")]
    assert history[-1]["detail"] == "engine.1 flameout kept over the reset" and history[-1]["t_s"] == 0.0
    (kept,) = [e for e in desk.daemon.events.recent(2000) if e["kind"] == "failure" and "kept" in str(e["message"])]
    data = kept["data"]
    assert kept["message"] == "engine.1 flameout kept over the reset" and kept["t_s"] == 0.0
    assert isinstance(data, dict) and (data["what"], data["why"], data["uid"]) == ("failure_active", "kept", uid)
    desk("reset")
    assert [(h["uid"], h["what"]) for h in desk("failures")["history"]][-1] == (uid, "reset")
