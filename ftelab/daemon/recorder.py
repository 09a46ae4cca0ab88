"""Recording in the daemon: every physics frame (or every k-th) to CSV, with a JSON sidecar.

Rows are buffered and written four times a second; the file is flushed to the operating system at
every write, so a ``kill -9`` of the daemon loses at most the last quarter-second.  The sidecar
(profile, scenario, loading, events with their times, versions) is written when recording starts
and rewritten atomically (write, then rename) whenever an event arrives and at the end.

A recording goes into the recordings directory only (``--record-dir``), under a plain file name
the daemon checks (:func:`recording_name`), and is created exclusively: never over an existing
file or its sidecar, never through a symlink.  A refused start changes nothing.
"""

from __future__ import annotations

import errno
import os
import time
from pathlib import Path

import numpy as np

from ftelab import wire
from ftelab.daemon.capabilities import StateSource, WireMap
from ftelab.daemon.events import Event, EventLog
from ftelab.daemon.schema import CommandError
from ftelab.recording import CsvRecorder, write_sidecar

WRITE_PERIOD_S = 0.25


class DaemonRecorder:
    def __init__(self, path: Path, names: tuple[str, ...], *, every: int, meta: WireMap) -> None:
        """Creates ``path`` exclusively (never over an existing file, never through a symlink)."""
        self.path = Path(path)
        self.every = max(1, every)
        self._csv = CsvRecorder(self.path, names, exclusive=True)
        self._buffer: list[np.ndarray] = []
        self._count = 0
        self._last_write = time.monotonic()
        self.meta = dict(meta)
        self._events: list[Event] = []
        self.meta["events"] = self._events
        self.meta["status"] = "recording"
        self.started_wall = time.time()
        self.meta["started_utc_s"] = self.started_wall
        try:
            self._sidecar()
        except BaseException:
            self._csv.close()
            self.path.unlink(missing_ok=True)  # a refused start leaves nothing behind
            raise

    @property
    def rows(self) -> int:
        return self._csv.rows + sum(len(b) for b in self._buffer)

    def add(self, rows: np.ndarray) -> None:
        """Physics rows as they come; every ``every``-th is kept."""
        if rows.size == 0:
            return
        n = rows.shape[0]
        first = (-self._count) % self.every
        self._count += n
        if first < n:
            self._buffer.append(rows[first :: self.every].copy())

    def maybe_write(self, now: float | None = None) -> None:
        now = time.monotonic() if now is None else now
        if now - self._last_write >= WRITE_PERIOD_S:
            self.write()

    def write(self) -> None:
        if self._buffer:
            self._csv.write(np.vstack(self._buffer))
            self._buffer.clear()
        self._last_write = time.monotonic()

    def event(self, event: Event) -> None:
        self._events.append(event)
        self._sidecar()

    def close(self, **final: object) -> WireMap:
        self.write()
        self._csv.close()
        self.meta.update(final)
        self.meta["status"] = "complete"
        self.meta["rows"] = self._csv.rows
        self._sidecar()
        return {"path": str(self.path), "rows": self._csv.rows, "sidecar": str(self.path.with_suffix(".json"))}

    def _sidecar(self) -> None:
        write_sidecar(self.path, self.meta)


def recording_name(name: str) -> str:
    """A recording's file name as given to ``record_start``, checked: a plain name in the
    recordings directory (no directories, no ``..``, no leading dot, no control characters),
    ending ``.csv`` (added if missing, so the ``.json`` sidecar is never the CSV itself)."""
    bad = (
        "it is empty" if not name
        else "it names a directory: give a file name only (recordings go into the recordings directory)"
        if "/" in name or "\\" in name or os.sep in name
        else "it contains '..'" if ".." in name
        else "it starts with '.' or '~'" if name[0] in ".~"
        else "it contains control characters" if any(ord(ch) < 32 or ord(ch) == 127 for ch in name)
        else None
    )  # fmt: skip
    if bad is not None:
        raise CommandError(wire.BAD_ARGS, f"record_start: path {name!r} is refused: {bad}")
    return name if name.endswith(".csv") else name + ".csv"


class Recordings:
    """Starting and stopping the daemon's recording (at most one at a time)."""

    def __init__(self, source: StateSource, events: EventLog, *, record_dir: Path) -> None:
        self._source = source
        self._events = events
        self.record_dir = record_dir
        self.active: DaemonRecorder | None = None

    def summary(self) -> WireMap:
        """The frames' and the status's ``recording``: active, path, rows."""
        rec = self.active
        return {"active": rec is not None, "path": str(rec.path) if rec else None, "rows": rec.rows if rec else 0}

    def start(self, name: str | None, rate_hz: float | None) -> WireMap:
        """Record to ``name`` in the recordings directory (default ``<profile>-<time>.csv``)."""
        src = self._source
        if self.active is not None:
            raise CommandError(wire.UNAVAILABLE, f"already recording to {self.active.path}")
        every = 1 if not rate_hz else max(1, round(1.0 / (rate_hz * src.dt)))
        description = src.describe()
        if name is None:
            profile = description.get("profile")
            profile_name = profile.get("name") if isinstance(profile, dict) else None
            name = f"{profile_name or src.kind}-{time.strftime('%Y%m%d-%H%M%S')}.csv"
        path = self.record_dir / recording_name(name)
        sidecar = path.with_suffix(".json")
        if os.path.lexists(sidecar):
            raise CommandError(wire.BAD_ARGS, f"record_start: {sidecar} (the sidecar of {path.name}) already exists; choose another name")
        meta: WireMap = {
            "command": "ftelab daemon",
            "catalogue": description,
            "dt_s": src.dt,
            "rate_hz": 1.0 / (every * src.dt),
            "t_start_s": src.time_s(),
        }
        try:
            self.active = DaemonRecorder(path, src.signal_names, every=every, meta=meta)
        except OSError as exc:
            reason = (
                "it is a symlink" if exc.errno == errno.ELOOP or path.is_symlink()
                else "it already exists; choose another name" if isinstance(exc, FileExistsError)
                else exc.strerror or str(exc)
            )  # fmt: skip
            raise CommandError(wire.BAD_ARGS, f"record_start: cannot record to {path}: {reason}") from None
        self.active.add(src.current()[None, :])
        self._events.emit("recording", f"recording started: {path}", path=str(path))
        return {"path": str(path), "rate_hz": 1.0 / (every * src.dt)}

    def stop(self) -> WireMap:
        rec = self.active
        if rec is None:
            raise CommandError(wire.UNAVAILABLE, "not recording")
        self._events.emit("recording", f"recording stopped: {rec.path}", path=str(rec.path))
        self.active = None
        return rec.close(t_end_s=self._source.time_s())
