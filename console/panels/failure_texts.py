"""What the Failures screen says about one failure, in FTE units: its mode and parameters, its
trigger, when it fires (a countdown and a sim time), how far a crossing trigger has to go, and the
lines of the failure history.

Pure functions of the daemon's ``failures`` listing (SI, docs/protocol.md) and the newest frame:
the screen repaints them between polls from the frames, so the countdowns and a crossing's live
value move on at the frame rate while the listing is asked for only twice a second.  A daemon
that gives less (an older one, the X-Plane source) gets the same texts from what it does give:
``fires_at_t_s`` from the listing's ``t_s`` + ``fires_in_s``, a crossing's distance from its
``signal``/``value``/``sense`` and the frame, the history from the failure events seen.
"""

from __future__ import annotations

from typing import Any, Iterable, Literal, Mapping

from console.panels.failure_dialog import SIGNALS, FailureItem, param_display
from console.values import finite, mapping

DECIMALS = {"ft": 0, "kt": 1, "deg": 1, "deg/s": 2, "s": 1, "%": 0}
"""Decimals an FTE reads a value with, by its display unit."""

MODE_SHORT = {
    "loss_of_effectiveness": "eff. loss",
    "runaway_trim": "trim runaway",
    "stuck_throttle": "stuck lever",
    "power_loss": "power loss",
}
"""Short forms of the long mode names for narrow screens (still words, never cut letters)."""

SYSTEM_SHORT = {"flight controls": "controls", "instruments": "instrum.", "engines": "engines"}

EVENT_WHAT = {
    "failure_armed": "armed",
    "failure_active": "fired",
    "failure_cleared": "cleared",
    "failure_disarmed": "disarmed",
    "failure_replaced": "replaced",
}
"""A failure event's ``data.what`` -> the history's ``what`` (the daemon's history uses the latter)."""

Style = Literal["full", "short"]


def amount(v: float, unit: str) -> str:
    """``7 969 ft``, ``12.5 kt``, ``-2.0 deg``: thousands grouped with a space as an FTE writes them."""
    text = f"{v + 0.0:,.{DECIMALS.get(unit, 2)}f}".replace(",", " ")
    return f"{text} {unit}".rstrip()


def t_text(t: float) -> str:
    """A sim time: ``t = 44.9 s``."""
    return f"t = {t:.1f} s"


def _t(v: float) -> str:
    """A time the FTE typed, as typed: 120, 367.9 (to 0.1 s, no trailing zeros)."""
    return f"{round(v, 1):g}"


def mode_name(mode: str, style: Style = "full") -> str:
    return MODE_SHORT.get(mode, mode.replace("_", " ")) if style == "short" else mode.replace("_", " ")


def param_text(p: Mapping[str, Any], v: float) -> str:
    """One mode parameter, in FTE units: ``30 %``, ``at -2.0 deg``, ``lever 0.45``, ``+1``."""
    name = p["name"]
    _, unit, factor = param_display(dict(p))
    if name == "direction":
        return "to +limit" if v > 0 else "to -limit"
    if name == "position":
        return f"lever {v:.2f}"
    if name == "position_rad":
        return f"at {amount(v * factor, unit)}"
    if name == "rate_radps":
        return f"{v * factor:+.2f} {unit}"
    return amount(v * factor, unit)


def mode_text(e: Mapping[str, Any], items: Mapping[str, FailureItem], style: Style = "full") -> str:
    """``power loss 30 %``, ``jam at -2.0 deg``: the mode and its parameters (those the entry gives)."""
    mode = str(e.get("mode", "?"))
    item = items.get(str(e.get("id")))
    parts = [mode_name(mode, style)]
    for p in item.modes.get(mode, ()) if item else ():
        v = finite(e.get(p["name"]))
        if v is not None:
            parts.append(param_text(p, v))
    return " ".join(parts)


def signal_name(signal: str) -> tuple[str, str, float]:
    """(what the FTE reads, unit, factor) of a crossing signal (unknown ones in SI, as named)."""
    return SIGNALS.get(signal, (signal, "", 1.0))


def trigger_text(e: Mapping[str, Any]) -> str:
    """When an armed failure starts and ends, in FTE units, from its ``fail`` arguments (SI), so an
    older daemon's SI description reads the same."""
    if finite(e.get("at_s")) is not None:
        start = f"at t = {_t(e['at_s'])} s"
    elif finite(e.get("after_s")) is not None:
        start = f"after {_t(e['after_s'])} s"
    elif isinstance(e.get("signal"), str) and finite(e.get("value")) is not None:
        name, unit, factor = signal_name(e["signal"])
        verb = "falls below" if e.get("sense") == "falling" else "rises above"
        start = f"when {name} {verb} {amount(e['value'] * factor, unit)}"
    elif finite(e.get("mtbf_s")) is not None:
        seed = e.get("seed")
        start = f"random, MTBF {e['mtbf_s']:g} s" + (f", seed {seed}" if isinstance(seed, int) and not isinstance(seed, bool) else "")
    else:
        start = str(e.get("trigger") or "now")
    return start + end_text(e)


def end_text(e: Mapping[str, Any]) -> str:
    if finite(e.get("until_s")) is not None:
        return f", until t = {_t(e['until_s'])} s"
    if finite(e.get("for_s")) is not None:
        return f", for {_t(e['for_s'])} s"
    return ""


def fires_at(e: Mapping[str, Any], listing_t: float | None) -> float | None:
    """The sim time an armed failure fires at: the daemon's ``fires_at_t_s`` (null: not known, a
    crossing or a random time it keeps to itself), or for a daemon without the key the listing's
    ``t_s`` + ``fires_in_s``."""
    if "fires_at_t_s" in e:
        return finite(e.get("fires_at_t_s"))
    fires_in = finite(e.get("fires_in_s"))
    return listing_t + fires_in if fires_in is not None and listing_t is not None else None


def fires_text(e: Mapping[str, Any], *, listing_t: float | None, now: float | None) -> str | None:
    """``fires in 18.8 s, at t = 44.9 s`` (the countdown from the sim time ``now`` of the newest
    frame); ``fires in 18.8 s`` when only the countdown is known; None when neither is."""
    at = fires_at(e, listing_t)
    if now is None:
        now = listing_t
    if at is not None:
        left = at - now if now is not None else finite(e.get("fires_in_s"))
        return f"fires in {max(0.0, left):.1f} s, at {t_text(at)}" if left is not None else f"fires at {t_text(at)}"
    fires_in = finite(e.get("fires_in_s"))
    if fires_in is None:
        return None
    elapsed = max(0.0, now - listing_t) if now is not None and listing_t is not None else 0.0
    return f"fires in {max(0.0, fires_in - elapsed):.1f} s"


def watch_of(e: Mapping[str, Any]) -> tuple[str, float, str, float | None] | None:
    """(signal, threshold, direction, the daemon's value now) of a crossing trigger, SI: the
    listing's ``watch``, or the arming's ``signal``/``value``/``sense`` (an older daemon)."""
    w = mapping(e.get("watch"))
    signal = w.get("signal", e.get("signal"))
    threshold = finite(w.get("threshold", e.get("value")))
    if not isinstance(signal, str) or threshold is None:
        return None
    direction = w.get("direction", e.get("sense"))
    return signal, threshold, "falling" if direction == "falling" else "rising", finite(w.get("now"))


def watch_text(e: Mapping[str, Any], values: Mapping[str, float]) -> str | None:
    """``now 8 120 ft, 151 ft to go`` for a crossing trigger: the live value of the watched signal
    (the newest frame's; the listing's ``watch.now`` when the frame lacks it) and the distance to
    its threshold.  On the far side it says it waits for a new crossing; None: not a crossing,
    or no value known yet."""
    watch = watch_of(e)
    if watch is None:
        return None
    signal, threshold, direction, daemon_now = watch
    now = finite(values.get(signal))
    if now is None:
        now = daemon_now
    if now is None:
        return None
    name, unit, factor = signal_name(signal)
    to_go = (threshold - now) if direction == "rising" else (now - threshold)
    head = f"now {amount(now * factor, unit)}, "
    if to_go > 0.0:
        return head + f"{amount(to_go * factor, unit)} to go"
    side = "above" if direction == "rising" else "below"
    verb = "rise" if direction == "rising" else "fall"
    return head + f"{side} it by {amount(-to_go * factor, unit)}: fires on the next {verb} through it"


def pending_text(e: Mapping[str, Any], *, listing_t: float | None, now: float | None, values: Mapping[str, float]) -> str:
    """The armed entry's state: its fire time, a crossing's distance to go, or what is known."""
    return (
        fires_text(e, listing_t=listing_t, now=now)
        or watch_text(e, values)
        or ("random time" if finite(e.get("mtbf_s")) is not None else "waits for its trigger")
    )


def arm_summary(e: Mapping[str, Any], *, listing_t: float | None, now: float | None) -> str:
    """What the replace question says of an existing arm: ``fires at t = 44.9 s`` or its trigger."""
    at = fires_at(e, listing_t)
    return f"fires at {t_text(at)}" if at is not None else trigger_text(e)


def active_times(e: Mapping[str, Any], *, listing_t: float | None, now: float | None) -> tuple[str, str]:
    """(since, ends) of an active failure: ``t = 26.1 s`` and ``in 87.1 s, at t = 132.0 s``
    (``ends_at_t_s`` from the daemon, or the listing's ``t_s`` + ``ends_in_s``), or ``until cleared``."""
    since = finite(e.get("since_s"))
    if "ends_at_t_s" in e:
        ends_at = finite(e.get("ends_at_t_s"))
    else:
        ends_in = finite(e.get("ends_in_s"))
        ends_at = listing_t + ends_in if ends_in is not None and listing_t is not None else None
    ref = now if now is not None else listing_t
    if ends_at is None:
        ends = "until cleared"
    elif ref is None:
        ends = f"at {t_text(ends_at)}"
    else:
        ends = f"in {max(0.0, ends_at - ref):.1f} s, at {t_text(ends_at)}"
    return (t_text(since) if since is not None else "?", ends)


def jam_fallback(e: Mapping[str, Any], values: Mapping[str, float]) -> Mapping[str, Any]:
    """An active jam without ``position_rad`` (an older daemon) with the surface's position from the
    frame: a jammed whole surface stays where it is, so its actual deflection is the jam position.
    Half surfaces (``elevator.left``) have no signal of their own and stay as given."""
    if e.get("mode") != "jam" or finite(e.get("position_rad")) is not None:
        return e
    surface = {"elevator": "elevator_rad", "aileron": "aileron_rad", "rudder": "rudder_rad", "flaps": "flap_rad"}.get(str(e.get("id")))
    pos = finite(values.get(surface)) if surface else None
    return {**e, "position_rad": pos} if pos is not None else e


# --- the history ---------------------------------------------------------------------------------
def history_from_listing(listing: Mapping[str, Any]) -> list[dict[str, Any]] | None:
    """The daemon's ``history`` (oldest first), well-formed entries only; None when it gives none."""
    h = listing.get("history")
    if not isinstance(h, list):
        return None
    return [e for e in h if isinstance(e, dict) and isinstance(e.get("what"), str)]


def history_from_events(events: Iterable[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """The history, for a daemon that keeps none, from the failure events the console saw (oldest
    first).  A clearing at the end of the failure's own interval (``until_s``, or ``for_s`` after it
    fired) is an ``ended``; the text is the daemon's event message."""
    out: list[dict[str, Any]] = []
    fired_at: dict[str, float] = {}
    for ev in events:
        data = mapping(ev.get("data"))
        what = EVENT_WHAT.get(str(data.get("what")))
        if ev.get("kind") != "failure" or what is None:
            continue
        f = mapping(data.get("failure"))
        fid, t = str(f.get("id", "?")), finite(ev.get("t_s"))
        if what == "fired" and t is not None:
            fired_at[fid] = t
        elif what == "cleared" and t is not None:
            until, dur, start = finite(f.get("until_s")), finite(f.get("for_s")), fired_at.get(fid)
            end = until if until is not None else (start + dur if start is not None and dur is not None else None)
            if end is not None and abs(t - end) < 0.05:
                what = "ended"
        out.append({"t_s": t, "uid": data.get("uid"), "id": fid, "mode": f.get("mode"), "what": what, "detail": str(ev.get("message", ""))})
    return out


WHAT_STYLES = {
    "armed": "yellow",
    "fired": "bold red",
    "ended": "green",
    "cleared": "green",
    "disarmed": "dim",
    "replaced": "magenta",
    "reset": "cyan",
    "kept": "red",
}
