"""Recording in the daemon: every physics frame (or every k-th) to CSV, with a JSON sidecar.

The columns are chosen at the start (:class:`Columns`): some or all of the signals (SI), each
again in FTE units if asked (``alt_msl_ft``, ``cas_kt``: :mod:`sim_core.fte_units`), and an
``event`` text column (docs/recordings.md).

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
import logging
import math
import os
import socket
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ftelab import wire
from ftelab.daemon.capabilities import StateSource, WireMap
from ftelab.daemon.events import AlarmBoard, Event, EventLog
from ftelab.daemon.schema import CommandError
from ftelab.recording import CsvRecorder, write_sidecar
from sim_core.fte_units import FteUnit, fte_unit

log = logging.getLogger(__name__)

WRITE_PERIOD_S = 0.25
TIME_EPS_S = 1e-9
WRITE_ERRORS = (OSError, ValueError)
"""What writing a recording may raise (a full disk, a file gone, a text the file cannot encode):
the recording stops with an event and an alarm naming it, the simulation flies on."""
RECORDING_ALARM = "recording"


@dataclass(frozen=True)
class Columns:
    """What a recording's rows hold: some of the source's signals (by index), optionally each
    again in FTE units (appended after the SI columns), optionally an ``event`` column last."""

    names: tuple[str, ...]
    """The SI channels, ``t_s`` first."""
    index: np.ndarray
    fte: tuple[FteUnit, ...] = ()
    fte_index: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    events: bool = False

    @classmethod
    def choose(cls, signals: tuple[str, ...], channels: list[str] | None, *, fte_units: bool, events: bool) -> Columns:
        """The columns for ``channels`` of ``signals`` (every one when ``None``); an unknown
        channel is refused naming it."""
        if channels is not None:
            unknown = [c for c in channels if c not in signals]
            if unknown:
                raise CommandError(wire.BAD_ARGS, f"record_start: no signal {', '.join(map(repr, unknown))}; signals: {', '.join(signals)}")
        chosen = list(signals) if channels is None else ["t_s", *dict.fromkeys(c for c in channels if c != "t_s")]
        pos = {n: i for i, n in enumerate(signals)}
        units: list[FteUnit] = []
        if fte_units:
            for n in chosen:
                try:
                    u = fte_unit(n)
                except KeyError:  # a replayed recording's own column: no FTE unit known
                    continue
                if u.changed:
                    units.append(u)
        return cls(
            names=tuple(chosen), index=np.array([pos[n] for n in chosen], dtype=int), fte=tuple(units),
            fte_index=np.array([pos[u.signal] for u in units], dtype=int), events=events,
        )  # fmt: skip

    @property
    def header(self) -> list[str]:
        return [*self.names, *(u.name for u in self.fte), *(["event"] if self.events else [])]

    def units(self, si_units: dict[str, str]) -> dict[str, str]:
        """The unit of every column (the sidecar's ``columns``)."""
        out = {n: si_units.get(n, "") for n in self.names}
        out.update({u.name: u.unit for u in self.fte})
        if self.events:
            out["event"] = "text"
        return out

    def rows(self, full: np.ndarray) -> np.ndarray:
        """The recorded columns (numbers only) of full signal rows."""
        si = full[:, self.index]
        if not self.fte:
            return si
        factor = np.array([u.factor for u in self.fte])
        offset = np.array([u.offset for u in self.fte])
        return np.hstack([si, full[:, self.fte_index] * factor + offset])


class DaemonRecorder:
    def __init__(self, path: Path, columns: Columns, *, every: int, meta: WireMap) -> None:
        """Creates ``path`` exclusively (never over an existing file, never through a symlink)."""
        self.path = Path(path)
        self.every = max(1, every)
        self.columns = columns
        self._csv = CsvRecorder(self.path, columns.header, exclusive=True)
        self._pending: list[tuple[int, Event]] = []
        """Events not yet in the event column, each with the number of the row it goes into
        (:meth:`_row_for`)."""
        self._buffer: list[np.ndarray] = []
        self._count = 0
        self._last_t0 = math.inf
        """The sim time of the first physics row of the last :meth:`add` (kept or not)."""
        self._last_rows = (0, np.zeros(0))
        """The number of the first row the last :meth:`add` kept, and the times of those it kept."""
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
        self._last_t0 = float(rows[0, 0])
        kept = self.columns.rows(rows[first :: self.every]) if first < n else np.zeros((0, len(self.columns.names)))
        self._last_rows = (self.rows, kept[:, 0].copy())
        if len(kept):
            self._buffer.append(kept)

    def maybe_write(self, now: float | None = None) -> None:
        now = time.monotonic() if now is None else now
        if now - self._last_write >= WRITE_PERIOD_S:
            self.write()

    def write(self, *, last: bool = False) -> None:
        """Write the buffered rows but the newest (kept back, with an event column, for the events
        that may still come for it: an event goes into a row not yet written), or all of them
        with ``last`` (the close), the events still pending then going into the last row."""
        if self._buffer:
            block = np.vstack(self._buffer)
            keep = 0 if last or not self.columns.events else 1
            out, rest = block[: len(block) - keep], block[len(block) - keep :]
            self._buffer = [rest] if len(rest) else []
            if len(out):
                self._csv.write(out, self._event_texts(self._csv.rows, len(out), last=last) if self.columns.events else None)
        self._last_write = time.monotonic()

    def _row_for(self, t_s: float) -> int:
        """The number of the row an event at sim time ``t_s`` goes into: the first row added
        after it arrived, or one of the rows the last :meth:`add` kept, the first at or after
        its time, when it came from that block's steps (a failure fired, a gust ended: their
        step's row) or at its end (a command, a note: the row of the moment).  Never by time
        alone: the time goes back at a reset or a recall, and an event of the flight after the
        jump must not go into a row of the flight before it."""
        first, times = self._last_rows
        if t_s >= self._last_t0 - TIME_EPS_S:
            for i, t in enumerate(times.tolist()):
                if t >= t_s - TIME_EPS_S and first + i >= self._csv.rows:
                    return first + i
        return self.rows

    def _event_texts(self, start: int, n: int, *, last: bool) -> list[str]:
        """The event column of rows ``start`` .. ``start + n - 1``: each pending event in its row
        (one already written: in the first row written after it), all the others in the last
        row when ``last``."""
        out: list[list[Event]] = [[] for _ in range(n)]
        left: list[tuple[int, Event]] = []
        for row, e in self._pending:
            if row < start + n or last:
                out[min(max(row - start, 0), n - 1)].append(e)
            else:
                left.append((row, e))
        self._pending = left
        return [
            " | ".join(f"{e['kind']}: {e['message']}" for e in due).replace(",", ";").replace("\n", " ").replace("\r", " ") for due in out
        ]

    def event(self, event: Event) -> None:
        self._events.append(event)
        if self.columns.events:
            t = event.get("t_s")
            self._pending.append((self._row_for(float(t)) if isinstance(t, (int, float)) else self.rows, event))
        self._sidecar()

    def close(self, **final: object) -> WireMap:
        self.write(last=True)
        self._csv.close()
        self.meta.update(final)
        self.meta["status"] = "complete"
        self.meta["rows"] = self._csv.rows
        self._sidecar()
        return self.reply()

    def reply(self) -> WireMap:
        """``record_stop``'s reply: the file, its rows, the sidecar, the host (and the ``error``
        that stopped it, if one did)."""
        out: WireMap = {
            "path": str(self.path),
            "rows": self._csv.rows,
            "sidecar": str(self.path.with_suffix(".json")),
            "host": socket.gethostname(),
        }
        if "error" in self.meta:
            out["error"] = self.meta["error"]
        return out

    def abandon(self, error: str, **final: object) -> int:
        """Stop after a write failed (a full disk, ...): close the file, keeping the rows written,
        drop the rest, and say so in the sidecar if it can still be written.  Returns the rows kept."""
        self._buffer.clear()
        self._pending.clear()
        try:
            self._csv.close()
        except (OSError, ValueError) as exc:
            log.error("closing the recording %s: %s", self.path, exc)
        self.meta.update(final)
        self.meta.update(status="failed", error=error, rows=self._csv.rows)
        try:
            self._sidecar()
        except (OSError, ValueError) as exc:
            log.error("the sidecar of the recording %s cannot be written either: %s", self.path, exc)
        return self._csv.rows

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

    def __init__(self, source: StateSource, events: EventLog, *, record_dir: Path, alarms: AlarmBoard | None = None) -> None:
        self._source = source
        self._events = events
        self._alarms = alarms
        self.record_dir = Path(os.path.abspath(record_dir))
        """Absolute: the notices name the file wherever the reader's working directory is."""
        self.host = socket.gethostname()
        """Where the files are (a console may run on another machine): asked once, not at every frame."""
        self.active: DaemonRecorder | None = None

    def summary(self) -> WireMap:
        """The frames' and the status's ``recording``: active, path, rows."""
        rec = self.active
        return {
            "active": rec is not None, "path": str(rec.path) if rec else None, "rows": rec.rows if rec else 0,
            "host": self.host if rec else None,
        }  # fmt: skip

    def start(
        self, name: str | None, rate_hz: float | None, *, channels: list[str] | None = None, fte_units: bool = False, events: bool = False
    ) -> WireMap:
        """Record to ``name`` in the recordings directory (default ``<profile>-<time>.csv``):
        ``channels`` (default every signal), each again in FTE units with ``fte_units``, and an
        ``event`` column with ``events``."""
        src = self._source
        if self.active is not None:
            raise CommandError(wire.UNAVAILABLE, f"already recording to {self.active.path}")
        columns = Columns.choose(src.signal_names, channels, fte_units=fte_units, events=events)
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
            "host": self.host,
            "columns": columns.units(_si_units(description)),
        }
        try:
            self.active = DaemonRecorder(path, columns, every=every, meta=meta)
        except OSError as exc:
            reason = (
                "it is a symlink" if exc.errno == errno.ELOOP or path.is_symlink()
                else "it already exists; choose another name" if isinstance(exc, FileExistsError)
                else exc.strerror or str(exc)
            )  # fmt: skip
            raise CommandError(wire.BAD_ARGS, f"record_start: cannot record to {path}: {reason}") from None
        self.active.add(src.current()[None, :])
        if self._alarms is not None:
            self._alarms.clear_alarm(RECORDING_ALARM)  # an earlier recording's failure: this one writes
        host = self.host
        rate = 1.0 / (every * src.dt)
        self._events.emit(
            "recording", f"recording started: {host}:{path} ({rate:g} Hz, {len(columns.names)} channels)", path=str(path), host=host
        )
        return {"path": str(path), "host": host, "rate_hz": rate, "channels": list(columns.names), "columns": columns.header}

    def stop(self) -> WireMap:
        rec = self.active
        if rec is None:
            raise CommandError(wire.UNAVAILABLE, "not recording")
        self._events.emit("recording", f"recording stopped: {self.host}:{rec.path} ({rec.rows} rows)", path=str(rec.path))
        if self.active is None:  # writing that event failed: fault() stopped it and said why
            return rec.reply()
        self.active = None
        try:
            return rec.close(t_end_s=self._source.time_s())
        except WRITE_ERRORS as exc:
            self.active = rec
            self.fault(exc)
            return rec.reply()

    # --- the physics loop's and the event log's calls: a failure to write never reaches them
    def write_due(self) -> None:
        """Write the buffered rows if it is time (the loop's housekeeping)."""
        if self.active is not None:
            try:
                self.active.maybe_write()
            except WRITE_ERRORS as exc:
                self.fault(exc)

    def event(self, event: Event) -> None:
        """An event for the recording's sidecar and event column."""
        if self.active is not None:
            try:
                self.active.event(event)
            except WRITE_ERRORS as exc:
                self.fault(exc)

    def fault(self, exc: BaseException) -> None:
        """Writing the recording failed (a full disk, a file system gone, ...): stop it, keep what
        is on disk, and say so with an event and the ``recording`` alarm (cleared by the next
        recording), rather than let the failure reach the physics tick."""
        rec = self.active
        if rec is None:
            return
        self.active = None  # first: the event below must not be delivered to it
        error = _error(exc)
        log.error("writing the recording %s failed (%s); it is stopped", rec.path, error)
        rows = rec.abandon(error, t_end_s=self._source.time_s())
        text = f"recording stopped: cannot write {self.host}:{rec.path} ({error}); the {rows} rows written are kept"
        self._events.emit("recording", text, path=str(rec.path), error=error, rows=rows)
        if self._alarms is not None:
            self._alarms.raise_alarm(RECORDING_ALARM, "warning", text)


def _si_units(description: WireMap) -> dict[str, str]:
    """The SI unit of each signal, from the catalogue's ``signals``."""
    signals = description.get("signals")
    if not isinstance(signals, list):
        return {}
    return {str(s["name"]): str(s.get("unit", "")) for s in signals if isinstance(s, dict) and "name" in s}


def _error(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {exc}"
