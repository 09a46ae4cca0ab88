"""The history of one session's failures: what was armed, fired, ended, cleared, disarmed,
replaced, kept active over a reset or dropped by one, and when.

The failure manager forgets a failure once it is over (and a reset replaces the manager); an FTE
reviewing a session, or a console that connected late, needs the whole story.  Each source keeps
one :class:`FailureHistory` for the daemon's life and feeds it the failure events it emits.
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable, Mapping

MAX_HISTORY = 200

_WHAT = {
    "failure_armed": "armed",
    "failure_active": "fired",
    "failure_disarmed": "disarmed",
    "failure_replaced": "replaced",
}

HistoryEntry = dict[str, object]
"""``t_s``, ``uid``, ``id``, ``mode``, ``what`` (armed, fired, ended, cleared, disarmed, replaced,
kept: active across a reset that kept the failures, reset: discarded by a reset), ``detail`` (the
event's text, in FTE units)."""


class FailureHistory:
    """The last :data:`MAX_HISTORY` failure events, oldest first."""

    def __init__(self) -> None:
        self._entries: deque[HistoryEntry] = deque(maxlen=MAX_HISTORY)

    def record(self, events: Iterable[Mapping[str, object]]) -> None:
        """Note the failure events among ``events`` (others are ignored)."""
        for ev in events:
            kind, why = str(ev.get("kind", "")), ev.get("why")
            if why == "kept":  # a reset kept it active (``reset`` is one the reset discarded)
                what = "kept"
            elif kind == "failure_cleared":
                what = "ended" if why == "ended" else "cleared"
            else:
                what = _WHAT.get(kind, "")
            if what:
                self.add(ev, what)

    def add(self, ev: Mapping[str, object], what: str) -> None:
        f = ev.get("failure")
        failure = f if isinstance(f, Mapping) else {}
        t, uid = ev.get("t_s"), ev.get("uid")
        self._entries.append({
            "t_s": float(t) if isinstance(t, (int, float)) else 0.0,
            "uid": int(uid) if isinstance(uid, int) else 0,
            "id": str(failure.get("id", "")),
            "mode": str(failure.get("mode", "")),
            "what": what,
            "detail": str(ev.get("text", "")),
        })  # fmt: skip

    def entries(self) -> list[HistoryEntry]:
        return list(self._entries)
