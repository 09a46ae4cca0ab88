"""The asyncio UDP link to X-Plane 10/11/12 (native UDP, no plugin): find it, learn its version,
subscribe to its datarefs, keep the latest values in our signal names and SI, write datarefs and
read them back, and drive it as a visual system.

* **Finding X-Plane.**  With ``host``/``port`` given, those; otherwise the first master X-Plane
  beacon (BECN, ``host`` 1, ``role`` 1) heard on the multicast group of :mod:`xplane.facts` (port
  49707 for XP11/12, 49000 for XP10: both are tried with ``version="auto"``), or on the unicast
  ``beacon_port`` (tests).  The beacon gives the address, the receive port and the version.
* **The version.**  Given, or the beacon's ``version`` field (xxyyzz), or a probe: RREF for
  ``sim/version/xplane_internal_version`` (XP11+) and for ``sim/time/total_running_time_sec``
  (every version).  A reply header ``RREFO`` means X-Plane 10 (``RREF,`` from 11 on); then the
  internal version number tells 11 from 12.  An X-Plane answering ``RREF,`` but not the version
  dataref is taken as 11, with a warning.
* **Subscriptions.**  One stable RREF index per dataref path, from 1 in the catalogue's order;
  requests go out in batches of ``facts.rref_batch`` (100, 100 ms apart: X-Plane queues only
  about 148 requests a frame).  Unsubscribing (freq 0) on :meth:`XPlaneLink.close`.
* **Liveness.**  No packet for ``stale_after_s``: the link goes stale (``on_event("link", ...)``)
  and re-sends every subscription each ``stale_after_s`` (X-Plane forgets them when it
  restarts) until replies come back; an index that stays silent while the others reply is
  re-requested; X-Plane's clock running backwards (a restart or a new flight) re-subscribes too.
  Malformed datagrams are counted, logged at debug level and dropped.
* **Writes.**  DREF each value; with ``confirm`` read it back (through the subscription when the
  path is subscribed, else a temporary RREF) and raise :class:`XPlaneError` naming every dataref
  that did not land within tolerance.  X-Plane acknowledges nothing and ignores writes to
  read-only or unknown datarefs (what it answers to an RREF for an unknown one is UNVERIFIED,
  fact ``rref_unknown_dataref``: either way the confirmation fails and says so).
* **Visual mode.**  ``override_planepath[0]`` = 1 (and ``override_control_surfaces`` = 1) turns
  X-Plane's flight model off; VEHX streams the pose (float64 lat/lon/elevation, true heading,
  pitch, roll); surface deflections go as DREFs at most ``surface_rate_hz``; 0 gives X-Plane its
  physics back (facts ``release_physics_by_override_planepath``, ``surface_drefs_under_vehx``,
  ``vehx_on_xp10``: UNVERIFIED).

Derived signals (the catalogues' ``[unmapped]`` reasons): ``eas_mps``, ``qbar_pa`` from the true
airspeed and density; ``track_rad``, ``gamma_rad`` from X-Plane's local velocity (aux
``local_v[xyz]_mps``); ``north_m``/``east_m`` from lat/lon when a reference origin is given (the
same WGS-84 local tangent plane as ``sim_core.dynamics.outputs``).  ``values["n_engines"]`` is X-Plane's
engine count (``acf_num_engines``).
"""

from __future__ import annotations

import asyncio
import logging
import math
import socket
import struct
import time
from collections import deque
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

from sim_core.environment.earth import north_east_from_lat_lon
from sim_core.units import RHO_SL
from xplane import facts
from xplane.catalogue import Catalogue, load_catalogue
from xplane.codec import Decoder, decode, encode
from xplane.errors import CodecError, XPlaneError
from xplane.messages import Becn, Dref, RrefReply, RrefRequest, Vehx

log = logging.getLogger("xplane.link")

VERSION_PROBE = "sim/version/xplane_internal_version"
CLOCK_PROBE = "sim/time/total_running_time_sec"
PROBE_VERSION_INDEX = 900_001
PROBE_CLOCK_INDEX = 900_002
TEMP_INDEX_BASE = 1_000_000  # read-backs of writes
CONFIRM_HZ = 20
RHO_SL_KGPM3 = RHO_SL  # standard sea-level density (U.S. Standard Atmosphere 1976, sim_core.units)
RATE_WINDOW_S = 1.0
AUX_READ = ("local_vx_mps", "local_vy_mps", "local_vz_mps", "engine_count")
DERIVED = {
    "eas_mps": ("tas_mps", "rho_kgpm3"),
    "qbar_pa": ("tas_mps", "rho_kgpm3"),
    "track_rad": (),
    "gamma_rad": (),
    "north_m": ("lat_deg", "lon_deg"),
    "east_m": ("lat_deg", "lon_deg"),
}
SURFACES = ("elevator_rad", "aileron_rad", "rudder_rad", "flap_rad")


VISUAL_REFRESH_S = 1.0  # visual mode: override flags and all surfaces re-sent this often
DREF_BURST = 20  # DREFs sent back to back ...
DREF_GAP_S = 0.01  # ... then this pause
DREF_RETRIES = 1  # unconfirmed writes with no reply at all are sent once more


@dataclass
class _Sub:
    path: str
    freq: int
    targets: list[tuple[str, Callable[[float], float]]] = field(default_factory=list)
    t_req: float = 0.0
    t_reply: float = 0.0


@dataclass
class _Confirm:
    path: str
    target: float
    t0: float
    tol: float
    seen: float | None = None
    ok: bool = False


class _Protocol(asyncio.DatagramProtocol):
    def __init__(self, on_datagram: Callable[[bytes, Any], None], what: str) -> None:
        self.on_datagram, self.what = on_datagram, what

    def datagram_received(self, data: bytes, addr: Any) -> None:
        self.on_datagram(data, addr)

    def error_received(self, exc: Exception) -> None:  # ICMP port unreachable while X-Plane is away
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


class XPlaneLink:
    """One X-Plane, seen over UDP (see the module docstring)."""

    def __init__(
        self,
        *,
        host: str | None = None,
        port: int | None = None,
        version: int | str = "auto",
        signals: Sequence[str] | None = None,
        n_engines: int = 1,
        rate_hz: float = 60.0,
        local_port: int = 0,
        beacon_port: int | None = None,
        stale_after_s: float = 1.0,
        on_event: Callable[[str, str], None] | None = None,
        origin_lat_lon_deg: tuple[float, float] | None = None,
        rref_batch: tuple[int, float] | None = None,
        surface_rate_hz: float = 30.0,
    ) -> None:
        if isinstance(version, str) and version.strip().isdigit():
            version = int(version)  # "12" from a command line
        if version != "auto" and version not in facts.VERSIONS:
            raise XPlaneError(f"X-Plane version {version!r}: use 'auto' or one of {', '.join(map(str, facts.VERSIONS))}")
        if not 0.0 < rate_hz <= 1000.0 or not stale_after_s > 0.0 or not 1 <= n_engines <= 8:
            raise XPlaneError("rate_hz must be within 0..1000 Hz, stale_after_s > 0 and n_engines 1..8")
        self.host, self.port = host, port
        self.version: int | None = version if isinstance(version, int) else None
        self._version_arg = version
        self._signals = tuple(signals) if signals is not None else None
        self.n_engines, self.rate_hz = n_engines, rate_hz
        self._freq = max(1, round(rate_hz))
        self.local_port_arg, self.beacon_port, self.stale_after_s = local_port, beacon_port, stale_after_s
        self._on_event = on_event
        self._origin = origin_lat_lon_deg
        self._batch_n, self._batch_gap_s = rref_batch if rref_batch is not None else facts.fact("rref_batch")
        self._surface_period_s = 1.0 / surface_rate_hz
        self.catalogue: Catalogue | None = None
        self.values: dict[str, float] = {}
        self._aux: dict[str, float] = {}
        self.t_last_packet = 0.0
        self._state = "connecting"
        self._decoder = Decoder("from_xplane")
        self._beacon_garbage = 0
        self._transport: asyncio.DatagramTransport | None = None
        self._paths: dict[str, int] = {}
        self._subs: dict[int, _Sub] = {}
        self._temps: dict[int, str] = {}
        self._next_temp = TEMP_INDEX_BASE
        self._confirms: dict[int, list[_Confirm]] = {}
        self._probe: dict[int, tuple[bytes, float]] = {}
        self._t_probe_first = 0.0
        self._derived: list[str] = []
        self._pending: dict[int, RrefRequest] = {}
        self._pending_event = asyncio.Event()
        self._next_batch_t = 0.0
        self._tasks: list[asyncio.Task[Any]] = []
        self._ref_index: int | None = None
        self._ref_times: deque[float] = deque()
        self._t_first_ref = 0.0
        self._t_subscribed = 0.0
        self._t_resub = 0.0
        self._t_stale = 0.0
        self._resubscribes = 0
        self._last_clock = -math.inf
        self._visual = False
        self._t_surfaces = -math.inf
        self._sent_surfaces: dict[str, float] = {}
        self._closed = False
        self._t_refresh = time.monotonic()
        self._foreign = 0
        self._peer_ip = ""

    # ---------------------------------------------------------------------------- lifecycle
    async def start(self, timeout_s: float = 10.0) -> None:
        """Find X-Plane, learn its version, load its catalogue and subscribe (see the module docstring)."""
        loop = asyncio.get_running_loop()
        deadline = time.monotonic() + timeout_s
        how = "given"
        if self.host is None and self.port is None:
            self.host, self.port, becn = await self._discover(timeout_s)
            how = f"beacon from {becn.computer_name!r}"
            major = becn.xplane_major
            if major not in facts.VERSIONS:
                raise XPlaneError(
                    f"the beacon says X-Plane {major} (version {becn.version}): only {', '.join(map(str, facts.VERSIONS))} are supported"
                )
            if self.version is None:
                self.version = major
            elif self.version != major:
                self._event(f"X-Plane's beacon says version {major}, but {self.version} was asked for: using {self.version}")
        self.host = self.host or "127.0.0.1"
        self.port = self.port or facts.fact("receive_port")
        try:
            self._peer_ip = socket.gethostbyname(self.host)
        except OSError as exc:
            raise XPlaneError(f"cannot resolve X-Plane's host {self.host!r}: {exc}") from None
        self._transport, _ = await loop.create_datagram_endpoint(
            lambda: _Protocol(self._datagram, "link"), local_addr=("0.0.0.0", self.local_port_arg), family=socket.AF_INET
        )
        self._tasks.append(loop.create_task(self._sender()))
        try:
            if self.version is None:
                self.version = await self._probe_version(max(0.5, deadline - time.monotonic()))
                how += ", version from its RREF replies"
            self.catalogue = load_catalogue(self.version)
            self._subscribe_all()
        except BaseException:
            self._closed = True
            await self._teardown()
            raise
        self._tasks.append(loop.create_task(self._monitor()))
        log.info("X-Plane %s at %s:%s (%s): %d datarefs at %d Hz", self.version, self.host, self.port, how, len(self._subs), self._freq)

    async def close(self) -> None:
        """Leave visual mode, unsubscribe everything (freq 0) and close the socket."""
        if self._transport is None or self._closed:
            return
        try:
            if self._visual:
                self.stop_visual()
            self._closed = True
            for idx, sub in self._subs.items():
                self._queue(RrefRequest(freq_hz=0, index=idx, dataref=sub.path))
            for idx, path in self._temps.items():
                self._queue(RrefRequest(freq_hz=0, index=idx, dataref=path))
            t_end = time.monotonic() + 2.0 + self._batch_gap_s * (len(self._pending) // max(1, self._batch_n))
            while self._pending and time.monotonic() < t_end:
                await asyncio.sleep(0.01)
        finally:
            self._closed = True
            await self._teardown()

    async def _teardown(self) -> None:
        for t in self._tasks:
            t.cancel()
        for t in self._tasks:
            try:
                await t
            except (asyncio.CancelledError, Exception):  # noqa: BLE001 - closing: nothing to report
                pass
        self._tasks.clear()
        if self._transport is not None:
            self._transport.close()

    @property
    def local_port(self) -> int:
        """The port the link receives on (0 before :meth:`start`)."""
        return int(self._transport.get_extra_info("sockname")[1]) if self._transport is not None else 0

    def stats(self) -> dict[str, Any]:
        now = time.monotonic()
        while self._ref_times and self._ref_times[0] < now - RATE_WINDOW_S:
            self._ref_times.popleft()
        n = len(self._ref_times)
        span = min(RATE_WINDOW_S, now - self._t_first_ref) if self._t_first_ref else 0.0
        if span < RATE_WINDOW_S:
            rate = (n - 1) / (self._ref_times[-1] - self._ref_times[0]) if n > 1 and self._ref_times[-1] > self._ref_times[0] else 0.0
        else:
            rate = n / RATE_WINDOW_S
        expected = self._freq * span
        loss = max(0.0, 100.0 * (1.0 - n / expected)) if expected >= 1.0 else 0.0
        return {
            "state": self._state,
            "version": self.version,
            "host": self.host,
            "port": self.port,
            "rate_hz": rate,
            "loss_pct": loss,
            "last_packet_age_s": now - self.t_last_packet if self.t_last_packet else None,  # None: nothing yet
            "garbage": self._decoder.rejected + self._beacon_garbage + self._foreign,
            "resubscribes": self._resubscribes,
        }

    # ------------------------------------------------------------------------------ finding
    async def _discover(self, timeout_s: float) -> tuple[str, int, Becn]:
        loop = asyncio.get_running_loop()
        found: asyncio.Future[tuple[str, int, Becn]] = loop.create_future()

        def on_beacon(data: bytes, addr: Any) -> None:
            try:
                m = decode(data, direction="from_xplane")
            except CodecError as exc:
                self._beacon_garbage += 1
                log.debug("beacon socket: dropped a datagram from %s: %s", addr, exc)
                return
            if isinstance(m, Becn) and m.host == 1 and m.role == 1 and not found.done():
                found.set_result((addr[0], m.port, m))

        if self.beacon_port is not None:
            where, plan = f"unicast port {self.beacon_port}", [(self.beacon_port, False)]
        else:
            versions = facts.VERSIONS if self._version_arg == "auto" else (self._version_arg,)
            ports = sorted({facts.fact(f"beacon_port.{v}") for v in versions}, reverse=True)
            where, plan = f"{facts.fact('beacon_group')} port {' and '.join(map(str, ports))}", [(p, True) for p in ports]
        transports, errors = [], []
        for port, multicast in plan:
            try:
                sock = _beacon_socket(port, multicast=multicast)
            except OSError as exc:
                errors.append(f"port {port}: {exc}")
                continue
            tr, _ = await loop.create_datagram_endpoint(lambda: _Protocol(on_beacon, "beacon"), sock=sock)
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
        self._event(f"X-Plane {becn.xplane_major} ({becn.version}) found by its beacon at {host}:{port}")
        return host, port, becn

    async def _probe_version(self, timeout_s: float) -> int:
        """X-Plane 10 answers 'RREFO', 11 and 12 'RREF,'; the internal version tells 11 from 12."""
        self._probe.clear()
        deadline = time.monotonic() + timeout_s
        t_send = -math.inf
        try:
            while time.monotonic() < deadline:
                now = time.monotonic()
                clock, ver = self._probe.get(PROBE_CLOCK_INDEX), self._probe.get(PROBE_VERSION_INDEX)
                replies = [r for r in (clock, ver) if r is not None]
                if any(hdr == facts.header_byte("RREF", 10) for hdr, _ in replies):
                    return 10
                if ver is not None and int(ver[1]) // 10000 in facts.VERSIONS:
                    return int(ver[1]) // 10000
                if replies and now - self._t_probe_first > 1.0:
                    self._event("X-Plane answers 'RREF,' but not sim/version/xplane_internal_version: taking it as X-Plane 11")
                    return 11
                if now - t_send > 0.5:  # UDP: ask again until it answers
                    self._queue(RrefRequest(freq_hz=5, index=PROBE_VERSION_INDEX, dataref=VERSION_PROBE))
                    self._queue(RrefRequest(freq_hz=5, index=PROBE_CLOCK_INDEX, dataref=CLOCK_PROBE))
                    t_send = now
                await asyncio.sleep(0.01)
            raise XPlaneError(
                f"X-Plane at {self.host}:{self.port} did not answer RREF within {timeout_s:.1f} s (is it running, and is the port right?)"
            )
        finally:
            self._queue(RrefRequest(freq_hz=0, index=PROBE_VERSION_INDEX, dataref=VERSION_PROBE))
            self._queue(RrefRequest(freq_hz=0, index=PROBE_CLOCK_INDEX, dataref=CLOCK_PROBE))

    # ------------------------------------------------------------------------ subscriptions
    def _index_for(self, path: str) -> int:
        if path not in self._paths:
            self._paths[path] = len(self._paths) + 1
        return self._paths[path]

    def _add(self, path: str, name: str, conv: Callable[[float], float]) -> None:
        idx = self._index_for(path)
        sub = self._subs.setdefault(idx, _Sub(path, self._freq))
        sub.targets.append((name, conv))

    def _subscribe_all(self) -> None:
        cat = self.catalogue
        assert cat is not None
        if self._signals is None:
            refs = cat.subscriptions(self.n_engines)
            derived = [d for d in DERIVED if d not in ("north_m", "east_m") or self._origin is not None]
        else:
            derived = [s for s in self._signals if s in DERIVED]
            if ("north_m" in derived or "east_m" in derived) and self._origin is None:
                raise XPlaneError("north_m/east_m need a reference origin (origin_lat_lon_deg)")
            wanted = [s for s in self._signals if s not in DERIVED]
            wanted += [dep for d in derived for dep in DERIVED[d] if dep not in wanted]
            refs = [cat.signal(s) for s in wanted]
        for ref in refs:
            self._add(ref.path, ref.signal, ref.to_si)
        aux = [
            a
            for a in AUX_READ
            if a in cat.aux and (a == "engine_count" or self._signals is None or {"track_rad", "gamma_rad"} & set(derived))
        ]
        for a in aux:
            e = cat.aux[a]
            self._add(e.path(), "aux:" + a, e.to_si)
        if self._signals is None:  # the whole state: the loading too (tanks, payload, capacities)
            lm = cat.loading
            n_tanks = lm.fuel_tanks.length or 1
            for i in range(n_tanks):
                self._add(lm.fuel_tanks.path(i), f"aux:fuel_tank_{i}", lm.fuel_tanks.to_si)
                if "tank_ratio" in cat.aux:
                    self._add(cat.aux_path("tank_ratio", i), f"aux:tank_ratio_{i}", cat.aux["tank_ratio"].to_si)
            self._add(lm.payload.path(), "aux:payload", lm.payload.to_si)
            for a in ("fuel_capacity", "max_mass"):
                if a in cat.aux:
                    self._add(cat.aux_path(a), "aux:" + a, cat.aux[a].to_si)
        self._derived = derived
        clock = self._paths.get(CLOCK_PROBE)
        self._ref_index = clock if clock is not None else (min(self._subs) if self._subs else None)
        now = time.monotonic()
        self._t_subscribed = self._t_resub = now
        for idx, sub in self._subs.items():
            sub.t_req = now
            self._queue(RrefRequest(freq_hz=sub.freq, index=idx, dataref=sub.path))

    def _resubscribe(self, why: str, indexes: Sequence[int] | None = None) -> None:
        now = time.monotonic()
        for idx in indexes if indexes is not None else list(self._subs):
            sub = self._subs[idx]
            sub.t_req = now
            self._queue(RrefRequest(freq_hz=sub.freq, index=idx, dataref=sub.path))
        self._resubscribes += 1
        self._t_resub = now
        log.debug("re-subscribing %d datarefs: %s", len(indexes) if indexes is not None else len(self._subs), why)

    def _queue(self, req: RrefRequest) -> None:
        self._pending.pop(req.index, None)  # the newest request for an index replaces a waiting one
        self._pending[req.index] = req
        self._pending_event.set()

    async def _sender(self) -> None:
        """RREF requests in batches (``rref_batch``), so X-Plane's per-frame queue never overflows."""
        while True:
            await self._pending_event.wait()
            wait = self._next_batch_t - time.monotonic()
            if wait > 0:
                await asyncio.sleep(wait)
            keys = list(self._pending)[: self._batch_n]
            for k in keys:
                self._send(encode(self._pending.pop(k)))
            self._next_batch_t = time.monotonic() + self._batch_gap_s
            if not self._pending:
                self._pending_event.clear()

    def _send(self, data: bytes) -> None:
        if self._transport is not None and not self._transport.is_closing():
            self._transport.sendto(data, (self.host, self.port))

    # ------------------------------------------------------------------------------ receiving
    def _datagram(self, data: bytes, addr: Any) -> None:
        if addr is not None and getattr(self, "_peer_ip", None) and addr[0] != self._peer_ip:
            self._foreign += 1  # not from X-Plane's host: never taken as state
            log.debug("dropped a datagram from %s (X-Plane is %s)", addr, self._peer_ip)
            return
        msgs = self._decoder.feed(data)
        if not msgs:
            log.debug("dropped a datagram from %s: %s", addr, self._decoder.last_error)
            return
        msg = msgs[0]
        if not isinstance(msg, RrefReply):
            return  # DATA, RPOS, DREF+ output or a beacon: not what this link asked for
        now = time.monotonic()
        self.t_last_packet = now
        if self._state != "up" and self.catalogue is not None:
            was = self._state
            self._state = "up"
            if was == "stale":
                self._event(f"X-Plane back after {now - self._t_stale:.1f} s without a packet: link up")
            else:
                self._event(f"X-Plane {self.version} at {self.host}:{self.port}: link up ({len(self._subs)} datarefs at {self._freq} Hz)")
        header = data[4:5]
        for idx, v in msg.values:
            sub = self._subs.get(idx)
            if sub is not None:
                sub.t_reply = now
                for name, conv in sub.targets:
                    if name.startswith("aux:"):
                        self._aux[name[4:]] = conv(v)
                    else:
                        self.values[name] = conv(v)
                if idx == self._ref_index:
                    self._ref_times.append(now)
                    self._t_first_ref = self._t_first_ref or now
            elif idx in (PROBE_VERSION_INDEX, PROBE_CLOCK_INDEX):
                self._t_probe_first = self._t_probe_first or now
                self._probe[idx] = (header, v)
            for c in self._confirms.get(idx, ()):
                c.seen = v
                c.ok = c.ok or abs(v - c.target) <= c.tol
        if self.catalogue is not None:
            self._derive()

    def _derive(self) -> None:
        v, a = self.values, self._aux
        clock = v.get("t_s")
        if clock is not None:
            if clock < self._last_clock - 1.0:
                self._event(f"X-Plane's clock went back from {self._last_clock:.1f} s to {clock:.1f} s (restarted?): re-subscribing")
                self._resubscribe("X-Plane's clock went back")
            self._last_clock = clock
        if "engine_count" in a:
            v["n_engines"] = a["engine_count"]
        tas, rho = v.get("tas_mps"), v.get("rho_kgpm3")
        if tas is not None and rho is not None:
            if "eas_mps" in self._derived:
                v["eas_mps"] = tas * math.sqrt(max(rho, 0.0) / RHO_SL_KGPM3)
            if "qbar_pa" in self._derived:
                v["qbar_pa"] = 0.5 * rho * tas * tas
        vx, vy, vz = a.get("local_vx_mps"), a.get("local_vy_mps", v.get("vs_mps")), a.get("local_vz_mps")
        if vx is not None and vz is not None:
            if "track_rad" in self._derived:
                v["track_rad"] = math.atan2(vx, -vz) % (2.0 * math.pi)
            if "gamma_rad" in self._derived and vy is not None:
                v["gamma_rad"] = math.atan2(vy, math.hypot(vx, vz))
        if self._origin is not None and "lat_deg" in v and "lon_deg" in v:
            lat0, lon0 = math.radians(self._origin[0]), math.radians(self._origin[1])
            v["north_m"], v["east_m"] = north_east_from_lat_lon(lat0, lon0, math.radians(v["lat_deg"]), math.radians(v["lon_deg"]))

    async def _monitor(self) -> None:
        """Stale detection and re-subscription (see the module docstring)."""
        period = max(0.02, min(0.1, self.stale_after_s / 5.0))
        while True:
            await asyncio.sleep(period)
            now = time.monotonic()
            age = now - (self.t_last_packet or self._t_subscribed)
            if self._state == "up" and age > self.stale_after_s:
                self._state, self._t_stale = "stale", self.t_last_packet
                self._event(f"X-Plane silent for {self.stale_after_s:.1f} s: link stale")
                self._resubscribe("X-Plane is silent")
            elif self._state != "up" and now - self._t_resub >= max(self.stale_after_s, 0.5):
                self._resubscribe("X-Plane is silent" if self._state == "stale" else "no reply yet")
            elif self._state == "up":
                silent = [i for i, s in self._subs.items() if now - max(s.t_reply, s.t_req) > max(2.0 * self.stale_after_s, 3.0 / s.freq)]
                if silent:
                    self._resubscribe(f"{len(silent)} datarefs get no replies", silent)

    def _event(self, text: str) -> None:
        log.info("%s", text)
        if self._on_event is not None:
            try:
                self._on_event("link", text)
            except Exception:  # noqa: BLE001 - a listener's bug must not stop the link
                log.exception("link event listener failed")

    def aux(self, name: str) -> float:
        """The latest value (SI) of an auxiliary dataref the link reads (tank contents, capacities,
        the engine count ...); NaN before it arrives."""
        return float(self._aux.get(name, math.nan))

    def set_origin(self, lat_deg: float, lon_deg: float) -> None:
        """The point whose flat-earth north/east are zero (the derived ``north_m``/``east_m``)."""
        self._origin = (float(lat_deg), float(lon_deg))
        if "north_m" not in self._derived:
            self._derived += ["north_m", "east_m"]

    # --------------------------------------------------------------------------------- writes
    def _require_started(self) -> Catalogue:
        if self.catalogue is None or self._transport is None or self._closed:
            raise XPlaneError("the X-Plane link is not started (or closed)")
        return self.catalogue

    async def write(
        self, writes: list[tuple[str, float]], *, confirm: bool = True, timeout_s: float = 0.5, rel_tol: float = 1e-3, abs_tol: float = 1e-3
    ) -> None:
        """DREF each ``(dataref, value)`` in order (X-Plane's units); with ``confirm``, read each
        back and raise :class:`XPlaneError` naming those that did not land within
        ``abs_tol + rel_tol * |value|`` in ``timeout_s`` (plus the batching of temporary RREFs)."""
        self._require_started()
        drefs = [Dref(value=float(v), dataref=str(p)) for p, v in writes]  # validates every one before sending any
        t0 = time.monotonic()
        await self._send_paced(drefs)
        if not confirm or not drefs:
            return
        pending: dict[str, _Confirm] = {}
        temps: list[int] = []
        for d in drefs:
            pending[d.dataref] = _Confirm(d.dataref, d.value, t0, abs_tol + rel_tol * abs(d.value))
        for path, c in pending.items():
            idx = self._paths.get(path)
            if idx is None or idx not in self._subs:
                idx = self._next_temp
                self._next_temp += 1
                self._temps[idx] = path
                temps.append(idx)
                self._queue(RrefRequest(freq_hz=CONFIRM_HZ, index=idx, dataref=path))
            self._confirms.setdefault(idx, []).append(c)
        deadline = (
            t0 + timeout_s + self._batch_gap_s * (len(self._pending) // max(1, self._batch_n)) + DREF_GAP_S * (len(drefs) // DREF_BURST)
        )
        try:
            for attempt in range(1 + DREF_RETRIES):
                while time.monotonic() < deadline and not all(c.ok for c in pending.values()):
                    await asyncio.sleep(0.005)
                lost = [d for d in drefs if not pending[d.dataref].ok and pending[d.dataref].seen is None]
                if not lost or attempt == DREF_RETRIES:
                    break
                # UDP may have dropped them (or their read-backs): send those again, once more
                await self._send_paced(lost)
                deadline = time.monotonic() + timeout_s
        finally:
            ours = {id(c) for c in pending.values()}
            for idx, lst in list(self._confirms.items()):
                lst[:] = [c for c in lst if id(c) not in ours]
                if not lst:
                    del self._confirms[idx]
            for idx in temps:
                self._queue(RrefRequest(freq_hz=0, index=idx, dataref=self._temps.pop(idx)))
        bad = [c for c in pending.values() if not c.ok]
        if bad:
            parts = [
                f"{c.path} = {c.target:g}: "
                + (
                    f"no reply in {timeout_s:g} s (not a dataref X-Plane {self.version} knows?)"
                    if c.seen is None
                    else f"reads back {c.seen:g} (read-only, or not a dataref X-Plane {self.version} knows?)"
                )
                for c in bad
            ]
            raise XPlaneError(f"X-Plane did not take {len(bad)} of {len(pending)} writes: " + "; ".join(parts))

    async def _send_paced(self, drefs: Sequence[Dref]) -> None:
        """DREFs in bursts of :data:`DREF_BURST` with :data:`DREF_GAP_S` between them: a burst
        of a hundred datagrams overflows a receiver's socket buffer (seen with XP12's 90 weather
        writes) and UDP loses them silently."""
        for k in range(0, len(drefs), DREF_BURST):
            if k:
                await asyncio.sleep(DREF_GAP_S)
            for d in drefs[k : k + DREF_BURST]:
                self._send(encode(d))

    # ---------------------------------------------------------------------------- visual mode
    def _dref(self, path: str, value: float) -> None:
        self._send(encode(Dref(value=value, dataref=path)))

    def start_visual(self) -> None:
        """Turn X-Plane's flight model off (``override_planepath[0]`` = 1) and let our surface
        deflections through (``override_control_surfaces`` = 1)."""
        cat = self._require_started()
        if self.version == 10:
            log.warning("X-Plane 10 may not take VEHX (fact vehx_on_xp10: UNVERIFIED; its VEH1 is not implemented)")
        self._dref(cat.aux_path("override_planepath"), 1.0)
        self._dref(cat.aux_path("override_control_surfaces"), 1.0)
        self._visual = True
        self._event(f"visual mode: X-Plane {self.version}'s flight model is off")

    def send_pose(
        self,
        *,
        lat_deg: float,
        lon_deg: float,
        elev_msl_m: float,
        psi_deg: float,
        theta_deg: float,
        phi_deg: float,
        surfaces: dict[str, float] | None = None,
    ) -> None:
        """One VEHX for the user's aircraft (true heading, pitch, roll in degrees; elevation m MSL),
        plus DREFs of ``surfaces`` (our signal names, rad) at most ``surface_rate_hz``."""
        cat = self._require_started()
        self._send(
            encode(
                Vehx(
                    aircraft=0,
                    lat_deg=lat_deg,
                    lon_deg=lon_deg,
                    ele_msl_m=elev_msl_m,
                    psi_true_deg=psi_deg % 360.0,
                    theta_deg=theta_deg,
                    phi_deg=phi_deg,
                )
            )
        )
        self._visual = True  # VEHX turns the physics off by itself (fact vehx_sets_override_planepath)
        now = time.monotonic()
        if now - self._t_refresh >= VISUAL_REFRESH_S:
            # once a second: the override flags again (a restarted X-Plane forgot them) and every
            # surface, changed or not (a lost DREF is not repeated otherwise)
            self._t_refresh = now
            self._dref(cat.aux_path("override_planepath"), 1.0)
            self._dref(cat.aux_path("override_control_surfaces"), 1.0)
            self._sent_surfaces.clear()
        if surfaces and now - self._t_surfaces >= self._surface_period_s:
            self._t_surfaces = now
            mirrors = {name: (path, sign) for name, path, sign in facts.fact("visual_mirror_surfaces")}
            for name, rad in surfaces.items():
                path, xp = cat.signal_write(name, rad)
                if abs(self._sent_surfaces.get(path, math.inf) - xp) > 1e-3:
                    self._dref(path, xp)
                    self._sent_surfaces[path] = xp
                    if name in mirrors:  # the other side of the aircraft
                        self._dref(mirrors[name][0], mirrors[name][1] * xp)

    def stop_visual(self) -> None:
        """Give X-Plane its flight model back (override flags 0; fact release_physics_by_override_planepath)."""
        cat = self._require_started()
        if not self._visual:
            return
        for _ in range(3):  # unconfirmed UDP: say it three times
            self._dref(cat.aux_path("override_control_surfaces"), 0.0)
            self._dref(cat.aux_path("override_planepath"), 0.0)
        self._visual = False
        self._sent_surfaces.clear()
        self._event(f"visual mode off: X-Plane {self.version} flies again")


__all__ = ["XPlaneLink", "XPlaneError"]
