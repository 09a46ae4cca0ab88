"""Alarms the daemon raises by watching: the aircraft beyond its operating limits (Vne, Mmo, the
stall angle of attack, from the profile), and the loop falling behind wall time."""

from __future__ import annotations

import time
from typing import Protocol, runtime_checkable

from ftelab.daemon.capabilities import Limited, StateSource
from ftelab.daemon.events import AlarmBoard, EventLog
from ftelab.daemon.pacing import Pacer
from sim_core.units import DEG_PER_RAD, MPS_PER_KT

LIMITS_PERIOD_S = 0.1
PACING_CLEAR_S = 5.0
"""The pacing alarm clears after this long without a new overrun."""


@runtime_checkable
class Watched(StateSource, Limited, Protocol):
    """A source with operating limits."""


class LimitWatch:
    """Alarms (and a ``limit`` event) while the aircraft is beyond its limits."""

    def __init__(self, source: Watched, alarms: AlarmBoard, events: EventLog) -> None:
        self._source, self._alarms, self._events = source, alarms, events
        self._checked = -LIMITS_PERIOD_S

    def check(self, now: float) -> None:
        if now - self._checked < LIMITS_PERIOD_S:
            return
        self._checked = now
        lim = self._source.limits()
        s: dict[str, float] = dict(zip(self._source.signal_names, self._source.current().tolist()))
        checks = (
            (
                "overspeed",
                s["cas_mps"] > lim["vne_mps"],
                f"CAS {s['cas_mps'] / MPS_PER_KT:.0f} kt above Vne {lim['vne_mps'] / MPS_PER_KT:.0f} kt",
            ),
            ("mach", s["mach"] > lim["mmo"], f"Mach {s['mach']:.2f} above Mmo {lim['mmo']:.2f}"),
            (
                "stall",
                s["alpha_rad"] > lim["stall_alpha_rad"],
                f"angle of attack {s['alpha_rad'] * DEG_PER_RAD:.1f} deg beyond "
                f"the stall angle {lim['stall_alpha_rad'] * DEG_PER_RAD:.1f} deg",
            ),
        )
        for alarm_id, exceeded, message in checks:
            if exceeded and alarm_id not in self._alarms.alarms:
                self._alarms.raise_alarm(alarm_id, "warning", message)
                self._events.emit("limit", message)
            elif not exceeded and alarm_id in self._alarms.alarms:
                self._alarms.clear_alarm(alarm_id)


class PacingWatch:
    """The ``pacing`` alarm while the loop overruns (cleared a few seconds after the last)."""

    def __init__(self, pacer: Pacer, alarms: AlarmBoard) -> None:
        self._pacer, self._alarms = pacer, alarms
        self._seen = 0
        self._since = 0.0

    def check(self) -> None:
        o = self._pacer.stats.overruns
        if o > self._seen:
            self._seen = o
            self._since = time.monotonic()
            if "pacing" not in self._alarms.alarms:
                self._alarms.raise_alarm("pacing", "warning", f"frame overrun: the loop fell behind wall time ({o} so far)")
        elif "pacing" in self._alarms.alarms and time.monotonic() - self._since > PACING_CLEAR_S:
            self._alarms.clear_alarm("pacing")
