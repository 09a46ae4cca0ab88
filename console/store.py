"""What the console knows: the newest frame, a rolling history for the strip charts, events and
alarms.  Frames are ingested as they arrive; the screens read this store on their own timers, so a
slow terminal always shows the latest state and never a backlog.

The history runs on a *chart time* that never goes back: the simulated time plus an offset that
grows at each jump back (reset, snapshot recall), so the strip charts show the flight before and
after a jump side by side, with a J mark at the jump, instead of starting again empty."""

from __future__ import annotations

import math
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from console.values import finite, mapping, number
from console.widgets.chart_marks import JUMP_COMMANDS, PlacedMark, mark_for

HISTORY_S = 600.0
"""Longest strip-chart window (10 min)."""
SAMPLE_HZ = 10.0
"""History resolution (strip charts redraw at a few hertz; 10 samples a second is plenty)."""

JUMP_MATCH_S = 3.0
"""A reset or recall command and the time jump it caused are one mark when they come within this
(chart time) of each other, in either order (the reply, the event and the next frame race)."""
LIVE_EVENT_S = 30.0
"""A reset or recall event older than this (wall clock) is history merged on connect, not the
jump about to come: it names no jump.  Loose, for a daemon on another host with its own clock."""
FUTURE_MARK_S = 1.0
"""An event later than the newest frame by more than this belongs to a flight before a jump back
(a backlog after a reconnect): it gets no mark (it would land in the wrong place)."""


@dataclass(frozen=True)
class Trace:
    """The history over a stretch of chart time, at full resolution."""

    t: np.ndarray
    """Chart time (s), increasing."""
    sim_t: np.ndarray
    """Simulated time of each sample (s)."""
    cols: dict[str, np.ndarray]
    """Signal values (SI) by name."""

    def decimated(self, max_points: int) -> Trace:
        """Every k-th sample so that at most ``max_points`` remain (the newest is kept)."""
        step = max(1, -(-len(self.t) // max(1, max_points)))
        if step == 1:
            return self
        keep = np.arange(len(self.t) - 1, -1, -step)[::-1]
        return Trace(self.t[keep], self.sim_t[keep], {n: v[keep] for n, v in self.cols.items()})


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
    markers: deque[PlacedMark] = field(default_factory=lambda: deque(maxlen=200))
    """The marks on the strip charts' time axis (:mod:`console.widgets.chart_marks`), oldest first."""
    frames: int = 0
    offset_s: float = 0.0
    """Chart time - simulated time: the sum of the jumps back so far."""
    clock: Callable[[], float] = time.time
    """Wall clock (to tell a live reset event from one of the backlog)."""

    def __post_init__(self) -> None:
        self._n = int(HISTORY_S * SAMPLE_HZ) + 1
        self._t = np.full(self._n, np.nan)
        self._sim = np.full(self._n, np.nan)
        self._v = np.full((self._n, 0), np.nan)
        self._i = 0
        self._count = 0
        self._last_t = -math.inf
        """Chart time of the newest sample."""
        self._frame_t = -math.inf
        """Simulated time of the newest frame."""
        self._numbers: dict[str, int] = {}
        self._pending_jump: tuple[float, str] | None = None
        """(chart time, label) of a reset or recall command whose jump has not come yet."""
        self.last_jump_t = -math.inf
        """Chart time of the latest jump back (the trend arrows look only after it)."""
        self._offsets: deque[tuple[float, float]] = deque(maxlen=1000)
        """(chart time of a jump, the offset from then on)."""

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
        if t < self._frame_t - 1e-9:  # reset, recall, seek: time went back; the chart time goes on
            self._jump(t)
        self._frame_t = t
        chart_t = t + self.offset_s
        if self._pending_jump is not None and chart_t - self._pending_jump[0] > JUMP_MATCH_S:
            at, label = self._pending_jump  # a reset or recall that did not put the time back
            self._pending_jump = None
            self._place(PlacedMark(at, at - self.offset_s, self._number("J"), label))
        if chart_t - self._last_t < 1.0 / SAMPLE_HZ - 1e-9:
            return True
        self._last_t = chart_t
        self._t[self._i] = chart_t
        self._sim[self._i] = t
        self._v[self._i, :] = [sig.get(n, np.nan) for n in self.signals]
        self._i = (self._i + 1) % self._n
        self._count = min(self._count + 1, self._n)
        return True

    def add_event(self, event: dict[str, Any], *, mark: bool = True) -> bool:
        """Take an event, in its place in wall-clock order: True if it is the newest (it went at the
        end), False if it went before others (an alarm the daemon sends again on connect; an
        event without a wall-clock time counts as the newest).  ``mark = False``: logged but not
        marked on the charts (an event of a flight before a jump this console did not see)."""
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
        if mark:
            self._mark(event)
        return newest

    # --- marks and jumps --------------------------------------------------------------------
    @property
    def chart_now(self) -> float:
        """Chart time of the newest frame (-inf before the first)."""
        return self._frame_t + self.offset_s

    @property
    def chart_oldest(self) -> float:
        """Chart time of the oldest sample kept (-inf with none)."""
        return float(self._t[(self._i - self._count) % self._n]) if self._count else -math.inf

    def offset_s_at(self, chart_t: float) -> float:
        """Chart time - simulated time at chart time ``chart_t`` (the offset changes at each jump)."""
        for at, offset in reversed(self._offsets):
            if chart_t >= at:
                return offset
        return 0.0

    def _number(self, letter: str) -> str:
        self._numbers[letter] = self._numbers.get(letter, 0) + 1
        return f"{letter}{self._numbers[letter]}"

    def _place(self, mark: PlacedMark) -> None:
        """Add a mark in chart-time order (a manoeuvre's mark may lie ahead of later events')."""
        at = len(self.markers)
        while at > 0 and self.markers[at - 1].chart_t > mark.chart_t:
            at -= 1
        if len(self.markers) == self.markers.maxlen:
            self.markers.popleft()
            at = max(0, at - 1)
        self.markers.insert(at, mark)

    def _mark(self, event: dict[str, Any]) -> None:
        data = mapping(event.get("data"))
        jump = JUMP_COMMANDS.get(str(data.get("command"))) if event.get("kind") == "command" else None
        if jump is not None:
            wall = finite(event.get("wall_s"))
            if wall is None or abs(self.clock() - wall) < LIVE_EVENT_S:
                self._label_jump(jump)
            return
        mark = mark_for(event)
        if mark is None or (mark.type != "M" and math.isfinite(self._frame_t) and mark.sim_t > self._frame_t + FUTURE_MARK_S):
            return
        self._place(PlacedMark(mark.sim_t + self.offset_s, mark.sim_t, self._number(mark.type), mark.text))

    def _jump(self, t: float) -> None:
        """Time went back to ``t``: move the chart time on past the newest sample and mark it."""
        before = max(self._last_t, self._frame_t + self.offset_s)
        self.offset_s = before + 1.0 / SAMPLE_HZ - t
        self.last_jump_t = t + self.offset_s
        self._offsets.append((self.last_jump_t, self.offset_s))
        label = "time jump"
        if self._pending_jump is not None:
            label = self._pending_jump[1]
            self._pending_jump = None
        self._place(PlacedMark(self.last_jump_t, t, self._number("J"), label))

    def _label_jump(self, label: str) -> None:
        """A reset or recall command: it names the jump that just came, or the next one."""
        now = self.chart_now
        for k in range(len(self.markers) - 1, -1, -1):
            m = self.markers[k]
            if m.label.startswith("J") and m.text == "time jump" and now - m.chart_t <= JUMP_MATCH_S:
                self.markers[k] = PlacedMark(m.chart_t, m.sim_t, m.label, label)
                return
        self._pending_jump = (now, label)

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
        """(chart t, {name: values}) over the last ``window_s``, decimated to ``max_points``."""
        trace = self.between(names, self._last_t - window_s, self._last_t).decimated(max_points)
        return trace.t, trace.cols

    def recent(self, names: list[str], seconds: float) -> Trace:
        """The last ``seconds`` of history, none of it from before the latest jump back."""
        return self.between(names, max(self._last_t - seconds, self.last_jump_t), self._last_t)

    def between(self, names: list[str], t0: float, t1: float) -> Trace:
        """The samples with chart time in [t0, t1], at full resolution (10 Hz: 6000 at most)."""
        if self._count == 0:
            return Trace(np.zeros(0), np.zeros(0), {n: np.zeros(0) for n in names if n in self.signals})
        start = self._i - self._count
        t = np.concatenate((self._t[start:], self._t[: self._i])) if start < 0 else self._t[start : self._i]
        lo, hi = np.searchsorted(t, t0, side="left"), np.searchsorted(t, t1, side="right")
        idx = (start + np.arange(lo, hi)) % self._n
        cols = {n: self.signals.index(n) for n in names if n in self.signals}
        return Trace(self._t[idx], self._sim[idx], {n: self._v[idx, c] for n, c in cols.items()})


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
