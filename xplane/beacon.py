"""Finding X-Plane by its beacon (asyncio, sockets): the first master X-Plane beacon (BECN, host 1,
role 1) heard on the multicast group of :mod:`xplane.facts` (port 49707 for XP11/12, 49000 for
XP10: both with ``version="auto"``), or on a unicast ``beacon_port`` (tests, ``--beacon-port`` of
the fake).  The beacon gives X-Plane's address, its receive port and its version.
"""

from __future__ import annotations

import asyncio
import logging
import socket
import struct
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from xplane import facts
from xplane.codec import decode
from xplane.errors import CodecError, XPlaneError
from xplane.link_events import LinkEvent
from xplane.messages import Becn

log = logging.getLogger("xplane.link")


@dataclass(frozen=True)
class Found:
    host: str
    port: int
    beacon: Becn
    garbage: int
    """Datagrams on the beacon sockets the codec rejected."""

    def version(self, asked: int | None) -> tuple[int, list[LinkEvent]]:
        """The version to use (one ``asked`` for wins over the beacon's) and the events to tell."""
        major, full = self.beacon.xplane_major, self.beacon.version
        if major not in facts.VERSIONS:
            raise XPlaneError(f"the beacon says X-Plane {major} (version {full}): only {', '.join(map(str, facts.VERSIONS))} are supported")
        events = [LinkEvent("found", f"X-Plane {major} ({full}) found by its beacon at {self.host}:{self.port}")]
        if asked is not None and asked != major:
            events.append(LinkEvent("version", f"X-Plane's beacon says version {major}, but {asked} was asked for: using {asked}"))
        return asked if asked is not None else major, events


class DatagramProtocol(asyncio.DatagramProtocol):
    """Hands every datagram to ``on_datagram``; socket errors (ICMP port unreachable while X-Plane
    is away) are logged at debug level."""

    def __init__(self, on_datagram: Callable[[bytes, Any], None], what: str) -> None:
        self.on_datagram, self.what = on_datagram, what

    def datagram_received(self, data: bytes, addr: Any) -> None:
        self.on_datagram(data, addr)

    def error_received(self, exc: Exception) -> None:
        log.debug("%s socket: %s", self.what, exc)


def _beacon_socket(port: int, *, multicast: bool) -> socket.socket:
    """A socket for X-Plane's beacon: SO_REUSEADDR (and SO_REUSEPORT) on this one only (S1)."""
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
    try:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        if multicast and hasattr(socket, "SO_REUSEPORT"):
            s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEPORT, 1)
        s.bind(("", port))
        if multicast:
            mreq = struct.pack("=4s4s", socket.inet_aton(facts.fact("beacon_group")), socket.inet_aton("0.0.0.0"))
            s.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, mreq)
        s.setblocking(False)
    except OSError:
        s.close()
        raise
    return s


def _listen_plan(beacon_port: int | None, version: int | None) -> tuple[str, list[tuple[int, bool]]]:
    """(where, [(port, multicast)]) to listen on."""
    if beacon_port is not None:
        return f"unicast port {beacon_port}", [(beacon_port, False)]
    versions = facts.VERSIONS if version is None else (version,)
    ports = sorted({int(facts.fact(f"beacon_port.{v}")) for v in versions}, reverse=True)
    return f"{facts.fact('beacon_group')} port {' and '.join(map(str, ports))}", [(p, True) for p in ports]


async def discover(*, beacon_port: int | None, version: int | None, timeout_s: float) -> Found:
    """The first master X-Plane beacon heard within ``timeout_s`` (``version`` None: any version's
    port); an :class:`XPlaneError` when none is, or when no beacon socket can be opened."""
    loop = asyncio.get_running_loop()
    found: asyncio.Future[tuple[str, int, Becn]] = loop.create_future()
    garbage = 0

    def on_beacon(data: bytes, addr: Any) -> None:
        nonlocal garbage
        try:
            m = decode(data, direction="from_xplane")
        except CodecError as exc:
            garbage += 1
            log.debug("beacon socket: dropped a datagram from %s: %s", addr, exc)
            return
        if isinstance(m, Becn) and m.host == 1 and m.role == 1 and not found.done():
            found.set_result((addr[0], m.port, m))

    where, plan = _listen_plan(beacon_port, version)
    transports, errors = [], []
    for port, multicast in plan:
        try:
            sock = _beacon_socket(port, multicast=multicast)
        except OSError as exc:
            errors.append(f"port {port}: {exc}")
            continue
        tr, _ = await loop.create_datagram_endpoint(lambda: DatagramProtocol(on_beacon, "beacon"), sock=sock)
        transports.append(tr)
    if not transports:
        raise XPlaneError(f"cannot listen for X-Plane's beacon ({'; '.join(errors)}): give host and port")
    try:
        host, port, becn = await asyncio.wait_for(found, timeout_s)
    except TimeoutError:
        raise XPlaneError(
            f"no X-Plane beacon on {where} within {timeout_s:g} s: is X-Plane running on this network? (or give host and port)"
        ) from None
    finally:
        for tr in transports:
            tr.close()
    return Found(host, port, becn, garbage)


__all__ = ["DatagramProtocol", "Found", "discover"]
