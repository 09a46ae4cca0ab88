"""Which X-Plane answers, from its RREF replies, sans-I/O.

Two probes are requested (and again every :data:`RESEND_S` until one answers):
``sim/version/xplane_internal_version`` (X-Plane 11 on) and ``sim/time/total_running_time_sec``
(every version).  A reply header ``RREFO`` means X-Plane 10 (``RREF,`` from 11 on: facts
``header_byte.RREF.*``); then the internal version number (xxyyzz) tells 11 from 12.  An X-Plane
that answers ``RREF,`` but not the version dataref for :data:`PATIENCE_S` is taken as 11, with a
``version`` event.
"""

from __future__ import annotations

import math

from xplane import facts
from xplane.link_events import LinkEvent
from xplane.messages import RrefReply, RrefRequest
from xplane.subscriptions import CLOCK_PATH

VERSION_PATH = "sim/version/xplane_internal_version"
VERSION_INDEX = 900_001
CLOCK_INDEX = 900_002
PROBE_HZ = 5
RESEND_S = 0.5  # UDP: ask again until X-Plane answers
PATIENCE_S = 1.0  # after the first reply, how long to wait for the version dataref


class VersionProbe:
    """Feed it every RREF reply (with its header's fifth byte); ask :meth:`verdict`."""

    def __init__(self) -> None:
        self._headers: dict[int, bytes] = {}
        self._internal_version: float | None = None
        self._t_first = 0.0
        self._t_sent = -math.inf

    def requests(self, now: float) -> list[RrefRequest]:
        """The probe requests to send at ``now`` (none when they went out less than :data:`RESEND_S` ago)."""
        if now - self._t_sent <= RESEND_S:
            return []
        self._t_sent = now
        return self._both(PROBE_HZ)

    def stop_requests(self) -> list[RrefRequest]:
        """The unsubscriptions (freq 0) of both probes."""
        return self._both(0)

    def receive(self, fifth_byte: bytes, reply: RrefReply, now: float) -> None:
        for idx, value in reply.values:
            if idx not in (VERSION_INDEX, CLOCK_INDEX):
                continue
            self._t_first = self._t_first or now
            self._headers[idx] = fifth_byte
            if idx == VERSION_INDEX:
                self._internal_version = value

    def verdict(self, now: float) -> tuple[int, LinkEvent | None] | None:
        """``(version, note)`` once the replies tell; None while they do not yet."""
        if facts.header_byte("RREF", 10) in self._headers.values():
            return 10, None
        v = self._internal_version
        if v is not None and int(v) // 10000 in facts.VERSIONS:
            return int(v) // 10000, None
        if self._headers and now - self._t_first > PATIENCE_S:
            text = f"X-Plane answers 'RREF,' but not {VERSION_PATH}: taking it as X-Plane 11"
            return 11, LinkEvent("version", text)
        return None

    @staticmethod
    def _both(freq_hz: int) -> list[RrefRequest]:
        return [
            RrefRequest(freq_hz=freq_hz, index=VERSION_INDEX, dataref=VERSION_PATH),
            RrefRequest(freq_hz=freq_hz, index=CLOCK_INDEX, dataref=CLOCK_PATH),
        ]


__all__ = ["VersionProbe", "VERSION_PATH"]
