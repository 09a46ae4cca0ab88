"""The daemon's event log and alarm board.

Events (``docs/protocol.md``: a client connected, a command was applied, a failure fired, a
limit was exceeded, ...) are kept (the latest :data:`MAX_EVENTS`) for the ``events`` command and
handed to whoever delivers them (the subscribed clients, the recording).  Alarms are conditions
that hold until they clear (the loop fell behind, the simulation stopped, the loading is outside
its limits, the X-Plane link went stale); raising or clearing one is also an event.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Mapping
from typing import Any, cast

from ftelab.daemon.capabilities import Severity, WireMap

log = logging.getLogger("ftelab.daemon")

MAX_EVENTS = 2000

Event = WireMap
"""An ``event`` message: type, t_s, wall_s, kind, message, data."""
Alarm = WireMap
"""An ``alarm`` message: type, id, severity, message, active, t_s, wall_s."""


class EventLog:
    """Events stamped with the simulated time, kept and delivered."""

    def __init__(self, *, now_s: Callable[[], float], deliver: Callable[[Event], None]) -> None:
        self._now_s = now_s
        self._deliver = deliver
        self._events: list[Event] = []

    def emit(self, kind: str, message: str, *, t_s: float | None = None, **data: object) -> Event:
        """Record an event (at simulated time ``t_s``, default now) and deliver it."""
        event: Event = {
            "type": "event",
            "t_s": self._now_s() if t_s is None else t_s,
            "wall_s": time.time(),
            "kind": kind,
            "message": message,
            "data": data,
        }
        self._events.append(event)
        del self._events[:-MAX_EVENTS]
        self._deliver(event)
        log.log(logging.DEBUG if kind == "client" else logging.INFO, "event: %s", message)
        return event

    def recent(self, count: int) -> list[Event]:
        """The latest ``count`` events, oldest first."""
        return self._events[-count:]


class AlarmBoard:
    """The active alarms by id; raising and clearing are delivered and logged as events."""

    def __init__(self, events: EventLog, *, now_s: Callable[[], float], deliver: Callable[[Alarm], None]) -> None:
        self._events = events
        self._now_s = now_s
        self._deliver = deliver
        self._alarms: dict[str, Alarm] = {}

    @property
    def alarms(self) -> Mapping[str, Alarm]:
        return self._alarms

    def active(self) -> list[Alarm]:
        return list(self._alarms.values())

    def message(self, alarm_id: str) -> str | None:
        """The message of an active alarm, or ``None`` when it is not active."""
        alarm = self._alarms.get(alarm_id)
        return None if alarm is None else str(alarm["message"])

    def raise_alarm(self, alarm_id: str, severity: Severity, message: str, *, kind: str = "alarm", **data: object) -> None:
        """Raise (or re-word) an alarm; its one event is of ``kind`` (``limit`` for an operating
        limit), with ``data``: one alarm is one event, never an alarm event and a second one."""
        alarm: Alarm = {
            "type": "alarm",
            "id": alarm_id,
            "severity": severity,
            "message": message,
            "active": True,
            "t_s": self._now_s(),
            "wall_s": time.time(),
        }
        self._alarms[alarm_id] = alarm
        self._deliver(alarm)
        self._events.emit(kind, f"alarm {alarm_id}: {message}", alarm=alarm_id, severity=severity, **cast("dict[str, Any]", data))

    def clear_alarm(self, alarm_id: str) -> None:
        alarm = self._alarms.pop(alarm_id, None)
        if alarm is None:
            return
        self._deliver(dict(alarm, active=False, t_s=self._now_s(), wall_s=time.time()))
        self._events.emit("alarm", f"alarm {alarm_id} cleared", alarm=alarm_id)
