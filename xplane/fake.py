"""A fake X-Plane 10/11/12 on UDP, for tests and for ``ftelab xplane-fake``: the same native
protocol, that version's header quirks and dataref set, and our own engine as its stand-in
"X-Plane flight model".  This module is its server (the socket, the frames, the replies); its
datarefs are :mod:`xplane.fake_store`, and what it makes of the DREFs written to it
:mod:`xplane.fake_writes`.

What it emulates (what X-Plane does according to the sources of :data:`xplane.facts.SOURCES`):

* **Sockets**: one unicast socket (``port``, 0 = any free one), every datagram waiting on it read
  at once (what arrived before a frame is taken before it); replies go back to the sender's exact
  address; an optional beacon (BECN 1.1 for XP10, 1.2 with the RakNet port for 11/12,
  version 105101 / 115501 / 120100) every ``beacon_period_s`` to ``127.0.0.1:beacon_port`` and/or
  the multicast group (port 49000 for XP10, 49707 for 11/12).
* **RREF**: subscriptions keyed by (client address, index); a new path on a key replaces the old
  one, freq 0 removes it; replies at ``min(freq, rate_limit_hz, frame_hz)`` (at most once a frame),
  every due pair of a client packed into datagrams of at most 183 pairs, float32, with the
  version's header (``RREFO`` / ``RREF,``); at most ``requests_per_frame`` (148) requests are taken
  a frame, the rest are dropped; it keeps streaming to clients that went away.  An RREF for a
  dataref it does not know is answered with 0.0 (``unknown_dataref="zero"``) or not at all
  (``"silent"``): what X-Plane does is UNVERIFIED (fact ``rref_unknown_dataref``).
* **DREF**: applied when the dataref exists and is writable in that version (the catalogue's
  flags), else ignored (logged); never answered; failures, weather, loading, pilot inputs and the
  path override reach the flight model (:mod:`xplane.fake_writes`).
* **VEHX** (p = 0): the pose is set and the flight model frozen (fact
  ``vehx_sets_override_planepath``) until ``override_planepath[0]`` = 0; VEHS moves the aircraft
  once.  RPOS requests are answered; RESE clears every failure; ALRT is logged.
* **Flight**: ``sim`` flies in real time (``sim.dt`` steps, 2 x 1/120 s per 60 Hz frame), trimmed
  at the profile's cruise; the published datarefs are ``sim.signals()`` through the catalogue's
  ``from_si``; ``sim/time/total_running_time_sec`` is the fake's own clock (0 at start and at
  :meth:`FakeXPlane.restart`).

Not emulated: DATA output and input, DSEL/USEL, CMND, FAIL/RECO by number, RADR, ISE4, the other
aircraft (p > 0), X-Plane's own weather evolution, the 60 s weather update delay of XP12 (weather
is applied at the next frame), writes to flight-model state datarefs (P/Q/R, airspeeds, local
velocities: the next frame overwrites them), partial failure sets (one of the two datarefs of a
mode).  Garbage datagrams are counted and ignored.
"""

from __future__ import annotations

import asyncio
import logging
import math
import socket
from dataclasses import dataclass
from typing import Literal

from sim_core.environment.vector import Environment
from sim_core.errors import DivergenceError
from sim_core.scenario import Scenario
from sim_core.simulation import Simulation
from xplane import facts
from xplane.catalogue import load_catalogue
from xplane.codec import Decoder, encode
from xplane.fake_store import DatarefStore, fill, publish
from xplane.fake_writes import FlightModelWrites
from xplane.messages import Alrt, Becn, Dref, Rese, RposReply, RposRequest, RrefReply, RrefRequest, Vehs, Vehx

log = logging.getLogger("xplane.fake")

INTERNAL_VERSION = {10: 105101, 11: 115501, 12: 120100}  # the note's section 9
RAKNET_PORT = 49010  # the default of beacon 1.2 (note section 2)
F32_MAX = 3.4028234663852886e38
MAX_STEPS_PER_FRAME = 12  # 0.1 s at 1/120 s: beyond that the fake drops time rather than lag
MAX_READS_PER_TURN = 1000  # datagrams read in one go (then the frames get their turn)
Address = tuple[str, int]


@dataclass
class _Sub:
    path: str
    period: float
    next_due: float

    def due(self, now: float, eps: float) -> bool:
        """Whether a reply is due at ``now`` (then the next one is scheduled).  The first one is due at
        once; then the replies fall on the multiples of the period (a common grid: every dataref
        of one rate goes out in the same frame, whenever it was asked for), and one far behind
        goes back to the grid rather than catching up in a burst."""
        if now + eps < self.next_due:
            return False
        nxt = self.next_due + self.period
        if nxt <= now - self.period:
            nxt = (math.floor((now + eps) / self.period) + 1.0) * self.period
        self.next_due = nxt
        return True


@dataclass(frozen=True)
class _Options:
    port: int
    """The port to bind (0: any free one; the bound one is ``FakeXPlane.port``)."""
    beacon_port: int | None
    beacon_multicast: bool
    beacon_period_s: float
    rate_limit_hz: float
    frame_hz: float
    requests_per_frame: int
    unknown_dataref: Literal["zero", "silent"]
    computer_name: str


class FakeXPlane:
    """A fake X-Plane ``version`` (see the module docstring)."""

    def __init__(
        self,
        *,
        version: int = 12,
        port: int = 49000,
        host: str = "127.0.0.1",
        profile: str = "c310",
        sim: Simulation | None = None,
        beacon_port: int | None = None,
        beacon_multicast: bool = False,
        beacon_period_s: float | None = None,
        rate_limit_hz: float = 99.0,
        frame_hz: float = 60.0,
        requests_per_frame: int | None = None,
        unknown_dataref: Literal["zero", "silent"] = "zero",
        origin_lat_deg: float = 0.0,
        origin_lon_deg: float = 0.0,
        computer_name: str = "ftelab-fake",
    ) -> None:
        if version not in facts.VERSIONS:
            raise ValueError(f"X-Plane version {version!r} is not one of {facts.VERSIONS}")
        self.version, self.host = version, host
        self.catalogue = load_catalogue(version)
        if sim is None:
            env = Environment(origin_lat_rad=math.radians(origin_lat_deg), origin_lon_rad=math.radians(origin_lon_deg))
            sim = Simulation(profile, Scenario(environment=env))
        self.sim = sim
        self._opt = _Options(
            port=port,
            beacon_port=beacon_port,
            beacon_multicast=beacon_multicast,
            beacon_period_s=beacon_period_s if beacon_period_s is not None else facts.fact("beacon_period_s"),
            rate_limit_hz=rate_limit_hz,
            frame_hz=frame_hz,
            requests_per_frame=requests_per_frame if requests_per_frame is not None else facts.fact("max_rref_requests_per_frame"),
            unknown_dataref=unknown_dataref,
            computer_name=computer_name,
        )
        self.port = 0
        self.store = DatarefStore()
        self.writes = FlightModelWrites(self.catalogue, sim, self.store)
        self.subscriptions: dict[tuple[Address, int], _Sub] = {}
        self.replies_sent = 0
        self.dropped_requests = 0
        self._published = self.catalogue.subscriptions(sim.n_engines)
        self._decoder = Decoder("to_xplane")
        self._rpos: dict[Address, _Sub] = {}
        self._sock: socket.socket | None = None
        self._tasks: list[asyncio.Task[None]] = []
        self._requests_this_frame = 0
        self._silent_until = 0.0
        self._run_time = 0.0
        self._debt = 0.0

    # ---------------------------------------------------------------------------- lifecycle
    @property
    def garbage(self) -> int:
        """Datagrams rejected by the codec (counted, logged at debug level, ignored)."""
        return self._decoder.rejected

    @property
    def visual(self) -> bool:
        """True while X-Plane's flight model is overridden (``override_planepath[0]`` != 0)."""
        return self.writes.visual

    async def start(self) -> None:
        """Trim the aircraft at cruise, build the dataref store, bind the socket, start flying."""
        self.sim.reset()
        fill(self.store, self.catalogue, self.sim, internal_version=INTERNAL_VERSION[self.version])
        self.writes.reset()
        publish(self.store, self.catalogue, self.sim, self._published, run_time_s=self._run_time)
        loop = asyncio.get_running_loop()
        self._sock = sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            sock.bind((self.host, self._opt.port))
        except OSError:
            sock.close()
            self._sock = None
            raise
        sock.setblocking(False)
        loop.add_reader(sock.fileno(), self._read_all)
        self.port = int(sock.getsockname()[1])
        if self._opt.beacon_multicast:
            if self.host.startswith("127."):
                log.warning("bound to %s: its multicast beacon leaves from loopback and may reach no listener (bind 0.0.0.0)", self.host)
            sock.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 1)
            sock.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
        self._tasks.append(loop.create_task(self._frames()))
        if self._opt.beacon_port is not None or self._opt.beacon_multicast:
            self._tasks.append(loop.create_task(self._beacons()))
        log.info(
            "fake X-Plane %d on %s:%d flying %s (%d engines)", self.version, self.host, self.port, self.sim.profile.name, self.sim.n_engines
        )

    async def close(self) -> None:
        for t in self._tasks:
            t.cancel()
        for t in self._tasks:
            try:
                await t
            except (asyncio.CancelledError, Exception):  # noqa: BLE001 - closing
                pass
        self._tasks.clear()
        if self._sock is not None:
            asyncio.get_running_loop().remove_reader(self._sock.fileno())
            self._sock.close()
            self._sock = None

    def restart(self) -> None:
        """X-Plane restarting: every subscription is forgotten and its clock starts again."""
        self.subscriptions.clear()
        self._rpos.clear()
        self._run_time = 0.0
        log.info("restart: subscriptions dropped, clock reset")

    def pause_replies(self, seconds: float) -> None:
        """Send nothing (replies, beacons) for ``seconds``; keep the subscriptions."""
        self._silent_until = asyncio.get_running_loop().time() + seconds

    def apply_write(self, path: str, value: float) -> bool:
        """A DREF (see :meth:`xplane.fake_writes.FlightModelWrites.apply`); whether it was taken."""
        return self.writes.apply(path, value)

    # ------------------------------------------------------------------------------- frames
    async def _frames(self) -> None:
        loop = asyncio.get_running_loop()
        period = 1.0 / self._opt.frame_hz
        t_next = t_prev = loop.time()
        while True:
            t_next += period
            await asyncio.sleep(max(0.0, t_next - loop.time()))
            now = loop.time()
            if now - t_next > 5.0 * period:
                t_next = now  # far behind (a busy machine): skip ahead rather than burst
            try:
                self._frame(now, now - t_prev)
            except Exception:  # noqa: BLE001 - X-Plane keeps running whatever a frame does
                log.exception("frame failed")
            t_prev = now

    def _frame(self, now: float, dt: float) -> None:
        self._requests_this_frame = 0
        self._run_time += dt
        sim = self.sim
        if not self.visual:
            self._debt += dt
            n = min(int(self._debt / sim.dt + 1e-9), MAX_STEPS_PER_FRAME)
            if n:
                try:
                    sim.advance(n)
                except DivergenceError as exc:
                    log.error("the flight model diverged (%s): back to the trimmed cruise", exc)
                    sim.reset()
                    self.writes.reset()
                self._debt = min(self._debt - n * sim.dt, sim.dt)
        self.writes.apply_weather()
        publish(self.store, self.catalogue, sim, self._published, run_time_s=self._run_time)
        if now >= self._silent_until:
            self._send_replies(now)

    def _value(self, path: str) -> float | None:
        v = self.store.read(path)
        if v is None:
            return 0.0 if self._opt.unknown_dataref == "zero" else None
        return max(-F32_MAX, min(F32_MAX, v)) if math.isfinite(v) else v

    def _send_replies(self, now: float) -> None:
        eps = 0.5 / self._opt.frame_hz
        due: dict[Address, list[tuple[int, float]]] = {}
        for (addr, idx), s in self.subscriptions.items():
            if s.due(now, eps):
                v = self._value(s.path)
                if v is not None:
                    due.setdefault(addr, []).append((idx, v))
        limit = facts.fact("max_rref_pairs")
        for addr, pairs in due.items():
            for k in range(0, len(pairs), limit):
                self._sendto(encode(RrefReply(values=tuple(pairs[k : k + limit])), version=self.version), addr)
                self.replies_sent += 1
        for addr, s in self._rpos.items():
            if s.due(now, eps):
                self._sendto(encode(self._rpos_reply(), version=self.version), addr)

    def _sendto(self, data: bytes, addr: Address) -> None:
        if self._sock is None:
            return
        try:
            self._sock.sendto(data, addr)
        except OSError as exc:  # a full buffer, or a client that went away: UDP loses it, as X-Plane's would
            log.debug("send to %s:%d: %s", addr[0], addr[1], exc)

    def _read_all(self) -> None:
        """Every datagram waiting on the socket, at once: X-Plane takes what arrived before its next
        frame (one datagram per loop turn would let slow frames throttle what it hears)."""
        for _ in range(MAX_READS_PER_TURN):
            if self._sock is None:
                return
            try:
                data, addr = self._sock.recvfrom(65536)
            except (BlockingIOError, InterruptedError):
                return
            except OSError as exc:  # an ICMP error for an earlier send (a client that went away)
                log.debug("socket: %s", exc)
                continue
            self.handle_datagram(data, (addr[0], addr[1]))

    def _rpos_reply(self) -> RposReply:
        cat = self.catalogue

        def read(path: str) -> float:
            return self.store.read(path) or 0.0

        def sig(name: str) -> float:
            return read(cat.signal(name).path)

        return RposReply(
            lon_deg=sig("lon_deg"), lat_deg=sig("lat_deg"), ele_msl_m=sig("alt_msl_m"), y_agl_m=sig("alt_agl_m"),
            theta_deg=sig("theta_rad"), psi_true_deg=sig("psi_rad"), phi_deg=sig("phi_rad"),
            vx_east_mps=read(cat.aux_path("local_vx_mps")), vy_up_mps=read(cat.aux_path("local_vy_mps")),
            vz_south_mps=read(cat.aux_path("local_vz_mps")),
            p_radps=sig("p_radps"), q_radps=sig("q_radps"), r_radps=sig("r_radps"),
        )  # fmt: skip

    async def _beacons(self) -> None:
        minor = 1 if self.version == 10 else 2
        becn = Becn(major=1, minor=minor, host=1, version=INTERNAL_VERSION[self.version], role=1, port=self.port,
                    computer_name=self._opt.computer_name, raknet_port=RAKNET_PORT if minor >= 2 else None)  # fmt: skip
        data = encode(becn, version=self.version)
        loop = asyncio.get_running_loop()
        while True:
            if loop.time() >= self._silent_until:
                if self._opt.beacon_port is not None:
                    self._sendto(data, ("127.0.0.1", self._opt.beacon_port))
                if self._opt.beacon_multicast:
                    self._sendto(data, (facts.fact("beacon_group"), facts.fact(f"beacon_port.{self.version}")))
            await asyncio.sleep(self._opt.beacon_period_s)

    # ------------------------------------------------------------------------------- inputs
    def handle_datagram(self, data: bytes, addr: Address) -> None:
        """One datagram from ``addr`` (what the socket receives)."""
        msgs = self._decoder.feed(data)
        if not msgs:
            log.debug("dropped a datagram from %s:%d: %s", addr[0], addr[1], self._decoder.last_error)
            return
        m = msgs[0]
        if isinstance(m, RrefRequest):
            self._on_rref(m, addr)
        elif isinstance(m, Dref):
            self.writes.apply(m.dataref, m.value)
        elif isinstance(m, (Vehx, Vehs)):
            self.writes.on_pose(m)
        elif isinstance(m, RposRequest):
            if m.rate_hz == 0:
                self._rpos.pop(addr, None)
            else:
                self._rpos[addr] = _Sub("RPOS", 1.0 / min(m.rate_hz, self._opt.rate_limit_hz, self._opt.frame_hz), 0.0)
        elif isinstance(m, Rese):
            log.info("RESE: every failure recovered")
            self.writes.recover_all()
        elif isinstance(m, Alrt):
            log.info("ALRT: %s", " / ".join(x for x in m.lines if x))
        else:
            log.info("%s from %s:%d: not emulated (ignored)", type(m).__name__.upper(), addr[0], addr[1])

    def _on_rref(self, m: RrefRequest, addr: Address) -> None:
        if self._requests_this_frame >= self._opt.requests_per_frame:
            self.dropped_requests += 1
            log.debug(
                "RREF %s from %s:%d dropped: more than %d requests this frame", m.dataref, addr[0], addr[1], self._opt.requests_per_frame
            )
            return
        self._requests_this_frame += 1
        key = (addr, m.index)
        if m.freq_hz == 0:
            if self.subscriptions.pop(key, None) is not None:
                log.debug("%s:%d unsubscribed index %d (%s)", addr[0], addr[1], m.index, m.dataref)
            return
        period = 1.0 / min(m.freq_hz, self._opt.rate_limit_hz, self._opt.frame_hz)
        old = self.subscriptions.get(key)
        if old is None and self.store.read(m.dataref) is None:
            log.info("%s:%d asks for %s, which X-Plane %d does not have", addr[0], addr[1], m.dataref, self.version)
        elif old is None:
            log.debug("%s:%d subscribed %s at %d Hz (index %d)", addr[0], addr[1], m.dataref, m.freq_hz, m.index)
        self.subscriptions[key] = _Sub(m.dataref, period, old.next_due if old is not None else 0.0)


def free_port() -> int:
    """A UDP port that was free a moment ago (for tests that need a port before binding it)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


__all__ = ["FakeXPlane", "INTERNAL_VERSION", "free_port"]
