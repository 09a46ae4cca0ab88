"""Dataref writes confirmed by reading them back, sans-I/O.

X-Plane acknowledges no DREF and ignores writes to read-only or unknown datarefs, so the link
reads each written dataref back by RREF (through its subscription when the path is subscribed,
else a temporary one at :data:`CONFIRM_HZ`) and a :class:`WriteCheck` judges the values that come
back: a write has landed when a read-back is within ``abs_tol + rel_tol * |value|`` of it.  What
X-Plane answers to an RREF for an unknown dataref is UNVERIFIED (fact ``rref_unknown_dataref``):
nothing, or 0.0; either way the check fails and says which.

DREFs go out in bursts (:func:`bursts`): a hundred datagrams at once overflow a receiver's socket
buffer (seen with XP12's 90 weather writes) and UDP loses them silently.  Writes that got no reply
at all are sent :data:`RETRIES` more time(s), and their read-backs requested again (X-Plane drops
RREF requests beyond about 148 a frame).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Literal

from xplane.errors import XPlaneError
from xplane.messages import Dref

CONFIRM_HZ = 20  # the rate of the temporary read-back subscriptions
BURST = 20  # DREFs sent back to back ...
BURST_GAP_S = 0.01  # ... then this pause
RETRIES = 1  # writes with no reply at all are sent once more


def bursts(drefs: Sequence[Dref]) -> list[Sequence[Dref]]:
    """``drefs`` in bursts of :data:`BURST`, to be sent :data:`BURST_GAP_S` apart."""
    return [drefs[k : k + BURST] for k in range(0, len(drefs), BURST)]


def send_time_s(n: int) -> float:
    """The pauses between the bursts of ``n`` DREFs."""
    return BURST_GAP_S * (n // BURST)


@dataclass
class _Expected:
    dref: Dref
    tol: float
    seen: float | None = None
    ok: bool = False


Step = Literal["wait", "resend", "finished"]


class WriteCheck:
    """The read-back of one list of DREFs sent at ``t_sent`` (the last value written to a path is
    the one expected), with its time limits: ``timeout_s`` after ``t_sent`` plus ``slack_s`` (the
    batching of the read-back requests), and ``timeout_s`` again after each resend.

    ``indexes`` maps every written path to the RREF index that reads it back."""

    def __init__(
        self,
        drefs: Sequence[Dref],
        indexes: Mapping[str, int],
        *,
        rel_tol: float,
        abs_tol: float,
        t_sent: float,
        timeout_s: float,
        slack_s: float,
    ) -> None:
        self.timeout_s = timeout_s
        self._deadline = t_sent + timeout_s + slack_s
        self._retries = RETRIES
        self._expected = {d.dataref: _Expected(d, abs_tol + rel_tol * abs(d.value)) for d in drefs}
        missing = set(self._expected) - set(indexes)
        if missing:
            raise ValueError(f"no read-back index for {sorted(missing)}")
        self._by_index: dict[int, list[_Expected]] = {}
        for path, e in self._expected.items():
            self._by_index.setdefault(indexes[path], []).append(e)

    def observe(self, index: int, value: float) -> None:
        """A value read back by RREF ``index``."""
        for e in self._by_index.get(index, ()):
            e.seen = value
            e.ok = e.ok or abs(value - e.dref.value) <= e.tol

    @property
    def done(self) -> bool:
        """Every write has landed."""
        return all(e.ok for e in self._expected.values())

    def step(self, now: float) -> Step:
        """What to do at ``now``: wait for read-backs, send :meth:`unanswered` again (and request
        their read-backs again), or stop (all landed, or the time is up: see :meth:`failure`)."""
        if self.done:
            return "finished"
        if now < self._deadline:
            return "wait"
        if self._retries and self.unanswered():
            self._retries -= 1
            self._deadline = now + send_time_s(len(self.unanswered())) + self.timeout_s
            return "resend"
        return "finished"

    def unanswered(self) -> list[Dref]:
        """The writes not read back at all (UDP may have lost them, or their read-backs): to send again."""
        return [e.dref for e in self._expected.values() if not e.ok and e.seen is None]

    def failure(self, *, version: int | None) -> XPlaneError | None:
        """The error naming every write that did not land (None: all did)."""
        bad = [e for e in self._expected.values() if not e.ok]
        if not bad:
            return None
        xp = f"X-Plane {version}"
        parts = [
            f"{e.dref.dataref} = {e.dref.value:g}: "
            + (
                f"no reply in {self.timeout_s:g} s (not a dataref {xp} knows?)"
                if e.seen is None
                else f"reads back {e.seen:g} (read-only, or not a dataref {xp} knows?)"
            )
            for e in bad
        ]
        return XPlaneError(f"X-Plane did not take {len(bad)} of {len(self._expected)} writes: " + "; ".join(parts))


__all__ = ["BURST", "BURST_GAP_S", "CONFIRM_HZ", "RETRIES", "Step", "WriteCheck", "bursts", "send_time_s"]
