"""The session test log: one Markdown file per daemon session that an FTE can print or attach to a
report.

It opens with the aircraft, the scenario, the loading, the weather and the failures armed at the
start, and then has one line per event, in FTE units, each with the sim time and the wall time
(UTC): loading and weather changes, failures armed, fired, ended and cleared, manoeuvres, alarms
(raised and cleared, once each), snapshots, resets, recordings and the FTE's notes.

Lines are handed to a writer thread and written and flushed one by one, so a daemon killed
at any moment leaves every line it had queued but the last few microseconds' on disk, and the
physics loop never waits on the disk: emitting an event only puts a string on a queue.
"""

from __future__ import annotations

import logging
import os
import queue
import threading
import time
from pathlib import Path

from ftelab.daemon import capabilities as cap
from ftelab.daemon.capabilities import StateSource
from ftelab.daemon.events import Event
from ftelab.daemon.keeping import weather_text
from ftelab.recording import TEXT_ENCODING, TEXT_ERRORS

log = logging.getLogger(__name__)

SKIPPED_KINDS = frozenset({"client"})
"""Events not worth a line (clients connecting and going)."""
SAID_BY_THE_SOURCE = frozenset(
    {"fail", "failure_clear", "failure_clear_all", "failure_disarm", "gust", "storm", "weather", "weather_preset", "note"}
)
"""Commands whose effect is an event of its own (the failure armed, the weather set): their
command event would say it twice."""


def log_name(now: float | None = None) -> str:
    """``session-YYYYmmdd-HHMMSS.md`` (UTC)."""
    return time.strftime("session-%Y%m%d-%H%M%S.md", time.gmtime(time.time() if now is None else now))


def _wall(wall_s: float) -> str:
    return time.strftime("%H:%M:%SZ", time.gmtime(wall_s))


def line(event: Event) -> str | None:
    """The log line of an event, or ``None`` for one the log leaves out."""
    kind = str(event.get("kind", ""))
    data = event.get("data")
    if kind in SKIPPED_KINDS or (kind == "command" and isinstance(data, dict) and data.get("command") in SAID_BY_THE_SOURCE):
        return None
    t, wall = event.get("t_s"), event.get("wall_s")
    t_text = f"{float(t):9.2f} s" if isinstance(t, (int, float)) else "        - s"
    wall_text = _wall(float(wall)) if isinstance(wall, (int, float)) else "--:--:--Z"
    message = " ".join(str(event.get("message", "")).split())  # one line, whatever the text held
    return f"| {t_text} | {wall_text} | {kind} | {message.replace('|', '/')} |\n"


class SessionLog:
    """The log file of this daemon session, written by its own thread."""

    def __init__(self, directory: Path, header: list[str]) -> None:
        """Create the file in ``directory`` (never over another: ``-2``, ``-3``, ... are added
        when a daemon started within the same second) and write ``header`` (Markdown lines)."""
        directory.mkdir(parents=True, exist_ok=True)
        base = log_name()
        path = directory / base
        n = 1
        while True:
            try:
                fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL | os.O_NOFOLLOW, 0o644)
                break
            except FileExistsError:
                n += 1
                path = directory / base.replace(".md", f"-{n}.md")
        self.path = Path(os.path.abspath(path))
        self._f = os.fdopen(fd, "w", encoding=TEXT_ENCODING, errors=TEXT_ERRORS)
        self._queue: queue.SimpleQueue[str | None] = queue.SimpleQueue()
        self._write("".join(f"{h}\n" for h in header))
        self._write("\n| sim time | wall (UTC) | kind | what |\n|---:|---|---|---|\n")
        self._thread = threading.Thread(target=self._run, name="session-log", daemon=True)
        self._thread.start()

    def _write(self, text: str) -> None:
        self._f.write(text)
        self._f.flush()

    def _run(self) -> None:
        while True:
            text = self._queue.get()
            if text is None:
                break
            try:
                self._write(text)
            except (OSError, ValueError) as exc:  # a full disk must not take the daemon down: say it once and stop
                log.error("the session log %s cannot be written (%s); it stops here", self.path, exc)
                break

    def event(self, event: Event) -> None:
        """Queue the event's line (returns at once)."""
        text = line(event)
        if text is not None:
            self._queue.put(text)

    def close(self, timeout_s: float = 2.0) -> None:
        """Write what is queued, then close the file."""
        self._queue.put(None)
        self._thread.join(timeout_s)
        if not self._thread.is_alive():
            self._f.close()


def header(source: StateSource, *, host: str, version: str) -> list[str]:
    """The log's opening: the aircraft, the scenario, and the loading, weather and failures at the start."""
    d = source.describe()
    profile = d.get("profile") if isinstance(d.get("profile"), dict) else {}
    scenario = d.get("scenario") if isinstance(d.get("scenario"), dict) else {}
    recording = d.get("recording") if isinstance(d.get("recording"), dict) else {}
    assert isinstance(profile, dict) and isinstance(scenario, dict) and isinstance(recording, dict)
    out = [
        "# ftelab session test log",
        "",
        f"- started {time.strftime('%Y-%m-%d %H:%M:%SZ', time.gmtime())} on {host}, ftelab {version}",
        f"- source: {source.kind}, physics step {source.dt:.6g} s"
        + (f", attitude {a}" if (a := getattr(source, "attitude", None)) else ""),
        f"- aircraft: {profile.get('name') or '-'}" + (f" ({profile['title']})" if profile.get("title") else ""),
        f"- scenario: {scenario.get('name') or '-'}" + (f" ({scenario['path']})" if scenario.get("path") else ""),
    ]
    if recording:
        out.append(f"- replaying {recording.get('path')}")
    loading = cap.LOADING.of(source)
    if loading is not None:
        state = loading.loading_state()
        out += ["", "## Loading at the start", "", f"- {loading_text(state)}"]
        for key, what in (("payload_kg", "payload"), ("fuel_kg", "fuel")):
            items = state.get(key)
            if isinstance(items, dict) and items:
                out.append(f"- {what}: " + ", ".join(f"{k} {float(v):.1f} kg" for k, v in items.items()))
    weather = cap.WEATHER.of(source)
    if weather is not None:
        out += ["", "## Weather at the start", "", f"- {weather_text(weather.weather_spec())}"]
    failures = cap.FAILURES.of(source)
    if failures is not None:
        listing = failures.failure_listing()
        armed = listing.get("armed")
        lines = (
            [f"- {e.get('id')} {e.get('mode')}: {e.get('trigger')}" for e in armed if isinstance(e, dict)]
            if isinstance(armed, list)
            else []
        )
        out += ["", "## Failures armed at the start", "", *(lines or ["- none"])]
    out += ["", "## Events", "", "Sim time from the daemon's clock (a reset puts it back to 0); wall time UTC."]
    return out


def loading_text(state: dict[str, object]) -> str:
    """``mass 2087 kg, CG 33.0 % MAC, fuel 290 kg`` (and the limits it breaks)."""
    mass, cg, violations = state.get("mass_kg"), state.get("cg_x_mac"), state.get("violations")
    fuel = state.get("fuel_kg")
    fuel_total = sum(float(v) for v in fuel.values()) if isinstance(fuel, dict) else None
    text = f"mass {float(mass):.0f} kg" if isinstance(mass, (int, float)) else "mass -"
    if isinstance(cg, (int, float)):
        text += f", CG {cg * 100:.1f} % MAC"
    if fuel_total is not None:
        text += f", fuel {fuel_total:.0f} kg"
    if isinstance(violations, list) and violations:
        text += " (outside the limits: " + "; ".join(map(str, violations)) + ")"
    return text
