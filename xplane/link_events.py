"""What the X-Plane link tells its listener: an event is a **kind** (a closed set, for code to act
on) and a **text** (for people: the events log, the alarm).

========== ==================================================================================
kind       when
========== ==================================================================================
found      X-Plane was found by its beacon
version    a note on the version: the beacon disagrees with the one asked for, or X-Plane
           answers ``RREF,`` but not the version dataref (taken as 11)
up         the first reply after the subscriptions: the link is up
stale      no packet for ``stale_after_s``: the link is stale (and re-subscribes until replies
           come back)
back       replies again after a stale spell: the link is up again (X-Plane may have restarted
           and forgotten what was written to it)
restarted  X-Plane's clock went back (a restart or a new flight): everything is re-subscribed
visual_on  visual mode: X-Plane's flight model is off
visual_off X-Plane flies again
========== ==================================================================================
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal, get_args

LinkEventKind = Literal["found", "version", "up", "stale", "back", "restarted", "visual_on", "visual_off"]
LINK_EVENT_KINDS: tuple[LinkEventKind, ...] = get_args(LinkEventKind)


@dataclass(frozen=True, slots=True)
class LinkEvent:
    kind: LinkEventKind
    text: str


__all__ = ["LINK_EVENT_KINDS", "LinkEvent", "LinkEventKind"]
