"""The link's RREF subscriptions and its liveness, sans-I/O: a state machine that is handed the
time.

Inputs: the RREF replies the codec decoded (:meth:`Subscriptions.receive`) and the passing of
time (:meth:`Subscriptions.tick`), each with ``now`` (seconds, any monotonic clock).  Outputs: RREF
requests, put on a :class:`RequestQueue` that hands them out in batches, and
:class:`~xplane.link_events.LinkEvent` lists.  The asyncio link (:mod:`xplane.link`) owns the socket
and the clock; everything decided here is tested with a fake clock (``tests/xplane/test_subscriptions.py``).

* **Subscribing.**  One stable index per dataref path, from 1 in the order given; every request
  goes through the queue, ``batch`` requests at a time ``gap_s`` apart (X-Plane queues only about
  148 requests a frame: fact ``max_rref_requests_per_frame``); a newer request for an index
  replaces one still waiting.
* **States.**  ``connecting`` (subscribed, no reply yet: re-subscribed every
  ``max(stale_after_s, 0.5)``) -> ``up`` (event ``up``) -> ``stale`` after ``stale_after_s``
  without a packet (event ``stale``; every subscription re-sent each ``max(stale_after_s, 0.5)``,
  since X-Plane forgets them when it restarts) -> ``up`` again with the next reply (event
  ``back``); ``closed`` after :meth:`Subscriptions.close`, which unsubscribes everything (freq 0).
* **Re-subscribing while up.**  An index silent for ``max(2 stale_after_s, 3 / freq)`` while the
  others reply is requested again; X-Plane's clock (``sim/time/total_running_time_sec``, when
  subscribed) going back by more than 1 s means a restart or a new flight: event ``restarted``
  and every subscription again.
* **Temporary subscriptions** (the read-backs of writes) have indexes from
  :data:`TEMP_INDEX_BASE`; they are unsubscribed when dropped and on close.
* **Rate.**  The reply rate of one reference index (the clock, else the first) over the last
  second, and the loss against the rate asked.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

from xplane.link_events import LinkEvent
from xplane.messages import RrefReply, RrefRequest

LinkState = Literal["connecting", "up", "stale", "closed"]

CLOCK_PATH = "sim/time/total_running_time_sec"
CLOCK_BACK_S = 1.0  # X-Plane's clock going back by more than this is a restart (or a new flight)
TEMP_INDEX_BASE = 1_000_000  # temporary subscriptions (read-backs of writes)
RATE_WINDOW_S = 1.0
MIN_RESEND_S = 0.5  # while not up, every subscription is re-sent at most this often
NOT_STARTED: dict[str, Any] = {"state": "connecting", "rate_hz": 0.0, "loss_pct": 0.0, "last_packet_age_s": None, "resubscribes": 0}
"""What :meth:`Subscriptions.stats` says before there are subscriptions."""


class RequestQueue:
    """RREF requests waiting to go out: the newest request for an index replaces a waiting one;
    :meth:`take` hands out at most ``batch`` of them each ``gap_s``."""

    def __init__(self, batch: int, gap_s: float) -> None:
        if batch < 1 or gap_s < 0.0:
            raise ValueError(f"RREF batches of {batch} every {gap_s} s: need at least 1 request and a gap >= 0")
        self.batch, self.gap_s = batch, gap_s
        self._waiting: dict[int, RrefRequest] = {}
        self._t_next = -math.inf

    def __len__(self) -> int:
        return len(self._waiting)

    def put(self, request: RrefRequest) -> None:
        self._waiting.pop(request.index, None)  # re-inserted last: it goes out in its new turn
        self._waiting[request.index] = request

    def take(self, now: float) -> list[RrefRequest]:
        """The next batch, if one is due at ``now`` (else nothing)."""
        if not self._waiting or now < self._t_next:
            return []
        out = [self._waiting.pop(k) for k in list(self._waiting)[: self.batch]]
        self._t_next = now + self.gap_s
        return out

    def next_due(self) -> float | None:
        """When :meth:`take` will next hand something out (None: nothing waits)."""
        return self._t_next if self._waiting else None

    def drain_s(self) -> float:
        """How long the requests waiting now take to go out, beyond the first batch."""
        return self.gap_s * (len(self._waiting) // self.batch)


@dataclass
class _Sub:
    path: str
    freq_hz: int
    t_req: float = 0.0
    t_reply: float = 0.0


class Subscriptions:
    """The subscriptions of one link to one X-Plane (see the module docstring).

    ``paths`` get the indexes 1, 2, ... in their order; ``peer`` names X-Plane in event texts
    (``"X-Plane 12 at 127.0.0.1:49000"``)."""

    def __init__(self, paths: Sequence[str], *, freq_hz: int, stale_after_s: float, queue: RequestQueue, peer: str) -> None:
        if len(set(paths)) != len(paths):
            raise ValueError("a dataref path is subscribed once (one index per path)")
        if freq_hz < 1 or not stale_after_s > 0.0:
            raise ValueError("freq_hz must be >= 1 and stale_after_s > 0")
        self.freq_hz, self.stale_after_s, self.peer = freq_hz, stale_after_s, peer
        self._queue = queue
        self._subs = {i: _Sub(p, freq_hz) for i, p in enumerate(paths, start=1)}
        self._index = {p: i for i, p in enumerate(paths, start=1)}
        self._temps: dict[int, RrefRequest] = {}
        self._next_temp = TEMP_INDEX_BASE
        self._clock = self._index.get(CLOCK_PATH)
        self._liveness = _Liveness()
        self._rate = _Rate(self._clock if self._clock is not None else (1 if paths else None))

    # ----------------------------------------------------------------------------- queries
    @property
    def state(self) -> LinkState:
        return self._liveness.state

    @property
    def t_last_packet(self) -> float:
        """When the last reply came (0.0: none yet)."""
        return self._liveness.t_last_packet

    @property
    def resubscribes(self) -> int:
        return self._liveness.resubscribes

    def __len__(self) -> int:
        return len(self._subs)

    def index_of(self, path: str) -> int | None:
        """The index ``path`` is subscribed with (None: it is not)."""
        return self._index.get(path)

    def tick_period_s(self) -> float:
        """How often :meth:`tick` should be called to see silence in time."""
        return max(0.02, min(0.1, self.stale_after_s / 5.0))

    def stats(self, now: float) -> dict[str, Any]:
        rate, loss = self._rate.measure(now, self.freq_hz)
        t = self._liveness.t_last_packet
        return {
            "state": self.state,
            "rate_hz": rate,
            "loss_pct": loss,
            "last_packet_age_s": now - t if t else None,  # None: nothing yet
            "resubscribes": self.resubscribes,
        }

    # ----------------------------------------------------------------------------- inputs
    def subscribe(self, now: float) -> None:
        """Request every subscription (the first time)."""
        self._liveness.t_subscribed = self._liveness.t_resub = now
        self._request(list(self._subs), now)

    def receive(self, reply: RrefReply, now: float) -> list[LinkEvent]:
        """A reply from X-Plane: one that carries any of our indexes shows it is alive (a straggler
        for indexes we never asked, or already dropped, such as the version probe's, does not)."""
        if self.state == "closed" or not any(i in self._subs or i in self._temps for i, _ in reply.values):
            return []
        events = self._liveness.packet(now, self)
        for idx, value in reply.values:
            sub = self._subs.get(idx)
            if sub is None:
                continue
            sub.t_reply = now
            self._rate.seen(idx, now)
            if idx == self._clock:
                events += self._check_clock(value, now)
        return events

    def tick(self, now: float) -> list[LinkEvent]:
        """Time passes: silence makes the link stale, and silent subscriptions are requested again."""
        lv = self._liveness
        if self.state == "closed":
            return []
        age = now - (lv.t_last_packet or lv.t_subscribed)
        if self.state == "up" and age > self.stale_after_s:
            lv.state, lv.t_stale = "stale", lv.t_last_packet
            self._resubscribe(list(self._subs), now)
            return [LinkEvent("stale", f"X-Plane silent for {self.stale_after_s:.1f} s: link stale")]
        if self.state != "up":
            if now - lv.t_resub >= max(self.stale_after_s, MIN_RESEND_S):
                self._resubscribe(list(self._subs), now)
            return []
        limit = max(2.0 * self.stale_after_s, 3.0 / self.freq_hz)
        silent = [i for i, s in self._subs.items() if now - max(s.t_reply, s.t_req) > limit]
        if silent:
            self._resubscribe(silent, now)
        return []

    def read_back(self, paths: Sequence[str], freq_hz: int) -> tuple[dict[str, int], list[int]]:
        """The index that reads each of ``paths``: its subscription's, else a new temporary one
        (``freq_hz``); and the temporary indexes (to drop afterwards)."""
        indexes: dict[str, int] = {}
        temps: list[int] = []
        for path in dict.fromkeys(paths):
            idx = self.index_of(path)
            if idx is None:
                idx = self.add_temporary(path, freq_hz)
                temps.append(idx)
            indexes[path] = idx
        return indexes, temps

    def add_temporary(self, path: str, freq_hz: int) -> int:
        """Subscribe ``path`` for a while (a read-back); its index."""
        idx = self._next_temp
        self._next_temp += 1
        self._temps[idx] = RrefRequest(freq_hz=freq_hz, index=idx, dataref=path)
        self._queue.put(self._temps[idx])
        return idx

    def renew_temporary(self, index: int) -> None:
        """Request a temporary subscription again (X-Plane may have dropped the request)."""
        if index in self._temps:
            self._queue.put(self._temps[index])

    def drop_temporary(self, index: int) -> None:
        req = self._temps.pop(index, None)
        if req is not None:
            self._queue.put(RrefRequest(freq_hz=0, index=index, dataref=req.dataref))

    def close(self) -> None:
        """Unsubscribe everything (freq 0); nothing is requested again."""
        if self.state == "closed":
            return
        for idx, sub in self._subs.items():
            self._queue.put(RrefRequest(freq_hz=0, index=idx, dataref=sub.path))
        for idx in list(self._temps):
            self.drop_temporary(idx)
        self._liveness.state = "closed"

    # ----------------------------------------------------------------------------- inside
    def _check_clock(self, clock: float, now: float) -> list[LinkEvent]:
        last, self._liveness.last_clock = self._liveness.last_clock, clock
        if clock >= last - CLOCK_BACK_S:
            return []
        self._resubscribe(list(self._subs), now)
        text = f"X-Plane's clock went back from {last:.1f} s to {clock:.1f} s (restarted?): re-subscribing"
        return [LinkEvent("restarted", text)]

    def _request(self, indexes: Sequence[int], now: float) -> None:
        for idx in indexes:
            sub = self._subs[idx]
            sub.t_req = now
            self._queue.put(RrefRequest(freq_hz=sub.freq_hz, index=idx, dataref=sub.path))

    def _resubscribe(self, indexes: Sequence[int], now: float) -> None:
        self._request(indexes, now)
        self._liveness.resubscribes += 1
        self._liveness.t_resub = now


@dataclass
class _Liveness:
    """When X-Plane was last heard, and what the link makes of it."""

    state: LinkState = "connecting"
    t_last_packet: float = 0.0
    t_subscribed: float = 0.0
    t_resub: float = 0.0
    t_stale: float = 0.0
    resubscribes: int = 0
    last_clock: float = -math.inf

    def packet(self, now: float, subs: Subscriptions) -> list[LinkEvent]:
        was, self.state, self.t_last_packet = self.state, "up", now
        if was == "stale":
            return [LinkEvent("back", f"X-Plane back after {now - self.t_stale:.1f} s without a packet: link up")]
        if was == "connecting":
            return [LinkEvent("up", f"{subs.peer}: link up ({len(subs)} datarefs at {subs.freq_hz} Hz)")]
        return []


class _Rate:
    """Reply times of one reference index over the last :data:`RATE_WINDOW_S`."""

    def __init__(self, index: int | None) -> None:
        self.index = index
        self._times: deque[float] = deque()
        self._t_first = 0.0

    def seen(self, index: int, now: float) -> None:
        if index == self.index:
            self._times.append(now)
            self._t_first = self._t_first or now

    def measure(self, now: float, freq_hz: int) -> tuple[float, float]:
        """(replies per second, % missing against ``freq_hz``)."""
        t = self._times
        while t and t[0] < now - RATE_WINDOW_S:
            t.popleft()
        n = len(t)
        span = min(RATE_WINDOW_S, now - self._t_first) if self._t_first else 0.0
        if span < RATE_WINDOW_S:
            rate = (n - 1) / (t[-1] - t[0]) if n > 1 and t[-1] > t[0] else 0.0
        else:
            rate = n / RATE_WINDOW_S
        expected = freq_hz * span
        loss = max(0.0, 100.0 * (1.0 - n / expected)) if expected >= 1.0 else 0.0
        return rate, loss


__all__ = ["CLOCK_PATH", "NOT_STARTED", "LinkState", "RequestQueue", "Subscriptions", "TEMP_INDEX_BASE"]
