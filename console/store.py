"""What the console knows: the newest frame, a rolling history for the strip charts, events and
alarms.  Frames are ingested as they arrive; the screens read this store on their own timers, so a
slow terminal always shows the latest state and never a backlog."""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from console.values import finite, mapping, number

HISTORY_S = 600.0
"""Longest strip-chart window (10 min)."""
SAMPLE_HZ = 10.0
"""History resolution (strip charts redraw at a few hertz; 10 samples a second is plenty)."""

MARKED_KINDS = frozenset({"command", "limit", "alarm", "sim"})
"""Events that get a mark on the strip charts' time axis: what the FTE did, and what went wrong."""
UNMARKED_COMMANDS = frozenset({"snapshot_save", "record_start", "record_stop", "time_scale"})
"""Commands that do not change the flight (no mark)."""


@dataclass
class Store:
    signals: tuple[str, ...] = ()
    latest: dict[str, Any] | None = None
    """The newest frame as received (its signals as :attr:`values`)."""
    values: dict[str, float] = field(default_factory=dict)
    """The newest frame's signals, each a float (NaN where the frame's value is not a number)."""
    catalogue: dict[str, Any] = field(default_factory=dict)
    role: str = "observer"
    events: deque[dict[str, Any]] = field(default_factory=lambda: deque(maxlen=5000))
    """The events in the order of their wall-clock time (``wall_s``)."""
    alarms: dict[str, dict[str, Any]] = field(default_factory=dict)
    unacknowledged: set[str] = field(default_factory=set)
    markers: deque[tuple[float, str]] = field(default_factory=lambda: deque(maxlen=200))
    """(t_s, label) of events worth a mark on the strip charts' time axis."""
    frames: int = 0

    def __post_init__(self) -> None:
        self._n = int(HISTORY_S * SAMPLE_HZ) + 1
        self._t = np.full(self._n, np.nan)
        self._v = np.full((self._n, 0), np.nan)
        self._i = 0
        self._count = 0
        self._last_t = -math.inf

    # --- ingest ---------------------------------------------------------------------------
    def command_available(self, name: str) -> bool:
        """Whether the daemon's source can run command ``name``: the catalogue lists each command
        with the capability it needs and the source's capabilities (a daemon that does not say:
        everything is)."""
        caps = self.catalogue.get("capabilities")
        if not isinstance(caps, list):
            return True
        for c in self.catalogue.get("commands", []):
            if c.get("name") == name:
                needs = c.get("needs")
                return needs is None or needs in caps
        return False

    def set_catalogue(self, catalogue: dict[str, Any], role: str) -> None:
        catalogue = _clean_catalogue(catalogue)
        self.catalogue = catalogue
        self.role = role
        names = tuple(s["name"] for s in catalogue.get("signals", []))
        if names != self.signals:
            self.signals = names
            self._v = np.full((self._n, len(names)), np.nan)
            self._t[:] = np.nan
            self._count = 0
            self._last_t = -math.inf

    def add_frame(self, frame: dict[str, Any]) -> bool:
        """Take a frame; one without a finite time or a signals map is ignored (False).  Signal
        values that are not numbers become NaN (shown as '----'), so nothing downstream breaks."""
        t = number(frame.get("t_s"))
        raw = frame.get("signals")
        if not math.isfinite(t) or not isinstance(raw, dict):
            return False
        sig = {str(k): number(v) for k, v in raw.items()}
        self.latest = {**frame, "t_s": t, "signals": sig}
        self.values = sig
        self.frames += 1
        if t < self._last_t - 1e-9:  # reset, recall, seek: time went back; start the history again
            self._t[:] = np.nan
            self._count = 0
            self._last_t = -math.inf
            kept = [(tm, label) for tm, label in self.markers if tm <= t]
            self.markers.clear()
            self.markers.extend(kept)
        if t - self._last_t < 1.0 / SAMPLE_HZ - 1e-9:
            return True
        self._last_t = t
        self._t[self._i] = t
        self._v[self._i, :] = [sig.get(n, np.nan) for n in self.signals]
        self._i = (self._i + 1) % self._n
        self._count = min(self._count + 1, self._n)
        return True

    def add_event(self, event: dict[str, Any]) -> bool:
        """Take an event, in its place in wall-clock order: True if it is the newest (it went at the
        end), False if it went before others (an alarm the daemon sends again on connect; an
        event without a wall-clock time counts as the newest)."""
        wall = finite(event.get("wall_s"))
        at = len(self.events)
        while wall is not None and at > 0 and wall < number(self.events[at - 1].get("wall_s"), -math.inf):
            at -= 1
        newest = at == len(self.events)
        if newest:
            self.events.append(event)
        else:
            if len(self.events) == self.events.maxlen:  # full: the oldest goes, as an append would drop it
                self.events.popleft()
                at = max(0, at - 1)
            self.events.insert(at, event)
        data = mapping(event.get("data"))
        t = number(event.get("t_s"))
        if event.get("kind") in MARKED_KINDS and data.get("command") not in UNMARKED_COMMANDS and math.isfinite(t):
            self.markers.append((t, str(data.get("command") or event.get("kind", ""))))
        return newest

    def add_alarm(self, alarm: dict[str, Any]) -> None:
        if "id" not in alarm:
            return
        aid = str(alarm.get("id"))
        if alarm.get("active"):
            self.alarms[aid] = alarm
            self.unacknowledged.add(aid)
        else:
            self.alarms.pop(aid, None)
            self.unacknowledged.discard(aid)

    def acknowledge(self) -> None:
        self.unacknowledged.clear()

    # --- read -----------------------------------------------------------------------------
    def history(self, names: list[str], window_s: float, max_points: int) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """(t, {name: values}) over the last ``window_s``, decimated to ``max_points``."""
        if self._count == 0:
            return np.zeros(0), {n: np.zeros(0) for n in names}
        idx = (self._i - self._count + np.arange(self._count)) % self._n
        t = self._t[idx]
        keep = t >= t[-1] - window_s
        idx, t = idx[keep], t[keep]
        step = max(1, len(idx) // max(1, max_points))
        idx, t = idx[::step], t[::step]
        cols = {n: self.signals.index(n) for n in names if n in self.signals}
        return t, {n: self._v[idx, c] for n, c in cols.items()}


_REQUIRED = {
    "stations": ("max_kg",),
    "tanks": ("capacity_kg",),
    "engines": (),
    "signals": (),
    "commands": (),
    "failures": (),
    "weather": (),
}
_IDENT = {"failures": "id"}
"""The key naming an entry, where it is not ``name``."""


def _clean_catalogue(catalogue: Any) -> dict[str, Any]:
    """The catalogue with every list entry the screens rely on well-formed: a map with a string
    ``name`` (and the numbers a form needs); anything else is dropped rather than crash a screen."""
    if not isinstance(catalogue, dict):
        return {}
    out = dict(catalogue)
    for key, numbers in _REQUIRED.items():
        items = catalogue.get(key)
        out[key] = [
            e for e in (items if isinstance(items, list) else [])
            if isinstance(e, dict) and isinstance(e.get(_IDENT.get(key, "name")), str)
            and all(math.isfinite(number(e.get(n))) for n in numbers)
        ]  # fmt: skip
    for key in ("profile", "limits", "surfaces", "geometry"):
        if not isinstance(out.get(key), dict):
            out[key] = {}
    return out
