"""The strip charts' event marks: which events get one, and their label (type letter and number,
M1 elevator doublet, F1 engine.1 fired, C1 freeze, A1 alarm stall, J1 reset).

Pure: an event map (``docs/protocol.md``: kind, t_s, message, data) in, a :class:`Mark` or None
out.  The letters name the kind of mark so that an FTE can tell a doublet from a failure at a
glance and look the number up in the legend under the charts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Literal

from console.values import mapping, number

MarkType = Literal["M", "F", "C", "A", "J"]
"""Manoeuvre, failure (fired, ended), command, alarm or limit, time jump (reset, recall)."""
UNMARKED_COMMANDS = frozenset({"snapshot_save", "record_start", "record_stop", "time_scale", "note", "step", "manoeuvre"})
"""Commands that do not change the flight (no mark); a manoeuvre gets its own (M) mark where
the input starts, not where it was commanded."""
JUMP_COMMANDS = {"reset": "reset", "snapshot_recall": "recall"}
"""Commands that put the time back: their mark is the jump in the chart's time (J)."""
PACING_WORDS = ("pacing", "overrun", "fell behind")
"""The daemon's own timing trouble: not the flight's, it stays off the plots."""


@dataclass(frozen=True)
class Mark:
    sim_t: float
    """Simulated time of the mark (s)."""
    type: MarkType
    text: str
    """What happened, short (``elevator doublet``, ``engine.1 fired``)."""


@dataclass(frozen=True)
class PlacedMark:
    """A mark on the charts' own time axis, numbered within its type."""

    chart_t: float
    """Chart time (s): the store's monotonic time axis (simulated time + the jumps' offset)."""
    sim_t: float
    label: str
    """Type letter and number: ``M1``, ``F2``."""
    text: str


def _deg(rad: object) -> str:
    v = number(rad)
    return f"{math.degrees(v):+.1f} deg" if math.isfinite(v) else "?"


def is_pacing(event: dict[str, Any]) -> bool:
    """An alarm or event about the daemon's pacing (alarm id ``pacing``, overruns)."""
    data = mapping(event.get("data"))
    if data.get("alarm") == "pacing" or str(event.get("message", "")).startswith("pacing "):
        return True
    return event.get("kind") in ("alarm", "limit", "sim") and any(w in str(event.get("message", "")).lower() for w in PACING_WORDS)


SURFACE_CONTROLS = frozenset({"elevator", "aileron", "rudder", "flap"})
"""Controls whose manoeuvre amplitude is an angle (rad on the wire, deg on the mark); a stick,
pedal or throttle input is a fraction of its travel."""


def mark_for(event: dict[str, Any]) -> Mark | None:
    """The mark an event gets on the charts, or None: commands that change the flight (C; a
    manoeuvre: M, at its start, its delay after the command), failures firing and ending (F),
    alarms raised and limits exceeded (A; not the pacing alarm, and not the console's own copy of
    an alarm message, which carries no ``data``), a stopped simulation (A).  Reset and recall are
    not marked here: their mark is the time jump (:data:`JUMP_COMMANDS`)."""
    t = number(event.get("t_s"))
    if not math.isfinite(t) or is_pacing(event):
        return None
    kind = event.get("kind")
    data = mapping(event.get("data"))
    message = str(event.get("message", ""))
    if kind == "command":
        command = str(data.get("command", ""))
        args = mapping(data.get("args"))
        if command == "manoeuvre":
            delay = number(args.get("delay_s"), 0.0)
            control = str(args.get("control", "?"))
            amp = _deg(args.get("amplitude")) if control in SURFACE_CONTROLS else f"{number(args.get('amplitude')):+.2f}"
            text = f"{control} {args.get('shape', '?')} {amp}"
            return Mark(t + (delay if math.isfinite(delay) else 0.0), "M", text)
        if not command or command in UNMARKED_COMMANDS or command in JUMP_COMMANDS:
            return None
        target = args.get("id") or args.get("failure") or args.get("name")
        return Mark(t, "C", f"{command} {target}" if isinstance(target, str) else command)
    if kind == "failure":
        failure = mapping(data.get("failure"))
        what = {"failure_active": "fired", "failure_cleared": "ended"}.get(str(data.get("what", "")))
        if what is None or data.get("why") == "kept":
            return None  # armed, disarmed, or kept active over a reset: nothing happened to the aircraft now
        return Mark(t, "F", f"{failure.get('id', '?')} {what}")
    if kind == "alarm":
        if "alarm" not in data or "severity" not in data:
            return None  # cleared, or the console's own copy of the alarm message
        return Mark(t, "A", f"alarm {data['alarm']}")
    if kind in ("limit", "sim"):
        return Mark(t, "A", message[:40] or str(kind))
    return None
