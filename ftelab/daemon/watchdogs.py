"""Alarms the daemon raises by watching: the aircraft beyond its operating limits (Vne, Mmo, the
stall angle of attack, from the profile), and the loop falling behind wall time."""

from __future__ import annotations

import time
from collections import deque
from typing import Protocol, runtime_checkable

from ftelab.daemon.capabilities import Limited, StateSource
from ftelab.daemon.events import AlarmBoard
from ftelab.daemon.pacing import Pacer
from sim_core.fte_units import beyond_text

LIMITS_PERIOD_S = 0.1
PACING_WINDOW_S = 5.0
PACING_RAISE_OVERRUNS = 3
"""The pacing alarm is raised by this many overruns within :data:`PACING_WINDOW_S`..."""
PACING_RAISE_SLIP_S = 0.5
"""... or by one overrun that gives up more than this much simulated time (s)."""
PACING_CLEAR_S = 10.0
"""The pacing alarm clears after this long without a new overrun (the hold that keeps one
episode of lateness one alarm)."""


@runtime_checkable
class Watched(StateSource, Limited, Protocol):
    """A source with operating limits."""


class LimitWatch:
    """Alarms (each one event of kind ``limit``) while the aircraft is beyond its limits."""

    def __init__(self, source: Watched, alarms: AlarmBoard) -> None:
        self._source, self._alarms = source, alarms
        self._checked = -LIMITS_PERIOD_S

    def check(self, now: float) -> None:
        if now - self._checked < LIMITS_PERIOD_S:
            return
        self._checked = now
        lim = self._source.limits()
        s: dict[str, float] = dict(zip(self._source.signal_names, self._source.current().tolist()))
        checks = (
            ("overspeed", "cas_mps", s["cas_mps"], lim["vne_mps"], "above Vne", "Vne"),
            ("mach", "mach", s["mach"], lim["mmo"], "above Mmo", "Mmo"),
            ("stall", "alpha_rad", s["alpha_rad"], lim["stall_alpha_rad"], "beyond the stall angle", "the stall angle"),
        )
        for alarm_id, signal, value, limit, over, at in checks:
            exceeded = value > limit
            if exceeded and alarm_id not in self._alarms.alarms:
                self._alarms.raise_alarm(alarm_id, "warning", beyond_text(signal, value, limit, over=over, at=at), kind="limit")
            elif not exceeded and alarm_id in self._alarms.alarms:
                self._alarms.clear_alarm(alarm_id)


class PacingWatch:
    """The ``pacing`` alarm while the loop keeps falling behind wall time: raised once when
    :data:`PACING_RAISE_OVERRUNS` overruns come within :data:`PACING_WINDOW_S` (or one slips
    more than :data:`PACING_RAISE_SLIP_S` of simulated time), cleared once after
    :data:`PACING_CLEAR_S` without an overrun.  A single late tick (a trim, the machine busy for
    a moment) is counted in the pacing figures, not alarmed: an alarm that comes and goes with
    every late tick floods the event log and says nothing."""

    def __init__(self, pacer: Pacer, alarms: AlarmBoard) -> None:
        self._pacer, self._alarms = pacer, alarms
        self._seen = 0
        self._slipped = 0.0
        self._recent: deque[float] = deque()
        self._since = 0.0

    def check(self, now: float | None = None) -> None:
        now = time.monotonic() if now is None else now
        st = self._pacer.stats
        o, slipped = st.overruns, st.slipped_s
        if o > self._seen:
            jump = slipped - self._slipped
            self._recent.extend([now] * (o - self._seen))
            self._seen, self._slipped, self._since = o, slipped, now
            while self._recent and now - self._recent[0] > PACING_WINDOW_S:
                self._recent.popleft()
            if "pacing" not in self._alarms.alarms and (len(self._recent) >= PACING_RAISE_OVERRUNS or jump > PACING_RAISE_SLIP_S):
                self._alarms.raise_alarm(
                    "pacing",
                    "warning",
                    f"the loop is falling behind wall time: {len(self._recent)} overruns in {PACING_WINDOW_S:g} s, "
                    f"{slipped:.2f} s of simulated time given up so far",
                )
        elif "pacing" in self._alarms.alarms and now - self._since > PACING_CLEAR_S:
            self._alarms.clear_alarm("pacing")
            self._recent.clear()
