"""A fake X-Plane 10/11/12 on UDP, for tests and for ``ftelab xplane-fake``: the same native
protocol, that version's header quirks and dataref set, and our own engine as its stand-in
"X-Plane flight model".

What it emulates (the research note's section 9):

* **Sockets**: one unicast socket (``port``, 0 = any free one); replies go back to the sender's
  exact address; an optional beacon (BECN 1.1 for XP10, 1.2 with the RakNet port for 11/12,
  version 105101 / 115501 / 120100) every ``beacon_period_s`` to ``127.0.0.1:beacon_port`` and/or
  the multicast group (port 49000 for XP10, 49707 for 11/12).
* **RREF**: subscriptions keyed by (client address, index); a new path on a key replaces the old
  one, freq 0 removes it; replies at ``min(freq, rate_limit_hz, frame_hz)`` (at most once a frame),
  every due pair of a client packed into datagrams of at most 183 pairs, float32, with the
  version's header (``RREFO`` / ``RREF,``); at most ``requests_per_frame`` (148) requests are taken
  a frame, the rest are dropped; it keeps streaming to clients that went away.  An RREF for a
  dataref it does not know is answered with 0.0 (``unknown_dataref="zero"``) or not at all
  (``"silent"``): what X-Plane does is UNVERIFIED (fact ``rref_unknown_dataref``).
* **DREF**: applied to the store when the dataref exists and is writable in that version (the
  catalogue's flags), else ignored (logged); never answered.  Failure datarefs (6 = failed) become
  ``sim.fail`` (the reverse of the catalogue's failure writes), weather datarefs a
  :class:`~sim_core.environment.weather.WeatherSpec` at the next frame (XP10/11 layers or the XP12 region
  arrays), loading datarefs ``sim.set_loading`` (fuel per tank, the payload spread over the
  stations in proportion, the CG offset), the yoke and throttle ratios the pilot inputs.
* **VEHX** (p = 0): the pose is set and ``override_planepath[0]`` = 1, which freezes the flight
  model (fact ``vehx_sets_override_planepath``); writing it 0 hands the aircraft back: the sim is
  re-trimmed at the pose (same airspeed, the pose's heading), or resumes where it froze when it
  cannot trim.  ``override_control_surfaces`` = 1 keeps the written surface deflections.  VEHS
  moves the aircraft once (re-trim there) and keeps flying.  RPOS requests are answered; RESE
  clears every failure; ALRT is logged.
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
import re
import socket
from dataclasses import dataclass
from typing import Any, Literal

from sim_core.analysis.trim import TrimTarget
from sim_core.environment.earth import north_east_from_lat_lon
from sim_core.environment.vector import Environment
from sim_core.environment.weather import (
    ISA_DEV_RANGE_K,
    QNH_RANGE_PA,
    VISIBILITY_RANGE_M,
    WeatherSpec,
    weather_from_mapping,
    weather_to_mapping,
)
from sim_core.environment.wind import ALT_RANGE_M, SURFACE_REF_AGL_M
from sim_core.errors import DivergenceError, SimError
from sim_core.scenario import Scenario
from sim_core.simulation import Simulation
from xplane import facts
from xplane.catalogue import load_catalogue
from xplane.catalogue_schema import ENGINE_ID
from xplane.codec import Decoder, encode
from xplane.messages import Alrt, Becn, Dref, Rese, RposReply, RposRequest, RrefReply, RrefRequest, Vehs, Vehx
from xplane.weather_writes import ISA_SEA_LEVEL_K

log = logging.getLogger("xplane.fake")

INTERNAL_VERSION = {10: 105101, 11: 115501, 12: 120100}  # the note's section 9
RAKNET_PORT = 49010  # the default of beacon 1.2 (note section 2)
F32_MAX = 3.4028234663852886e38
MAX_STEPS_PER_FRAME = 12  # 0.1 s at 1/120 s: beyond that the fake drops time rather than lag
POSE = ("lat_deg", "lon_deg", "alt_msl_m", "alt_agl_m", "phi_rad", "theta_rad", "psi_rad")
SURFACE_SIGNALS = ("elevator_rad", "aileron_rad", "rudder_rad", "flap_rad")
PILOT = {"stick_pitch": "stick_pitch", "stick_roll": "stick_roll", "pedal": "pedal"}
_ELEMENT = re.compile(r"^(?P<base>[^\[\]]+)\[(?P<i>[0-9]+)\]$")
Address = tuple[str, int]


def _split(path: str) -> tuple[str, int | None]:
    m = _ELEMENT.match(path)
    return (m.group("base"), int(m.group("i"))) if m else (path, None)


@dataclass
class _Sub:
    path: str
    period: float
    next_due: float


@dataclass(frozen=True)
class _FailureCandidate:
    fid: str
    mode: str
    params: tuple[tuple[str, float], ...]
    datarefs: frozenset[str]


class _Protocol(asyncio.DatagramProtocol):
    def __init__(self, fake: FakeXPlane) -> None:
        self.fake = fake

    def datagram_received(self, data: bytes, addr: Any) -> None:
        self.fake.handle_datagram(data, (addr[0], addr[1]))

    def error_received(self, exc: Exception) -> None:  # a client that went away (ICMP port unreachable)
        log.debug("socket: %s", exc)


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
        self.version, self.host, self._port_arg = version, host, port
        self.catalogue = load_catalogue(version)
        if sim is None:
            env = Environment(origin_lat_rad=math.radians(origin_lat_deg), origin_lon_rad=math.radians(origin_lon_deg))
            sim = Simulation(profile, Scenario(environment=env))
        self.sim = sim
        self.beacon_port, self.beacon_multicast = beacon_port, beacon_multicast
        self.beacon_period_s = beacon_period_s if beacon_period_s is not None else facts.fact("beacon_period_s")
        self.rate_limit_hz, self.frame_hz = rate_limit_hz, frame_hz
        self.requests_per_frame = requests_per_frame if requests_per_frame is not None else facts.fact("max_rref_requests_per_frame")
        self.unknown_dataref = unknown_dataref
        self.computer_name = computer_name
        self.port = 0
        self.store: dict[str, float | list[float]] = {}
        self.subscriptions: dict[tuple[Address, int], _Sub] = {}
        self.replies_sent = 0
        self.dropped_requests = 0
        self.writes: list[tuple[str, float]] = []
        self._decoder = Decoder("to_xplane")
        self._writable: dict[str, bool] = {}
        self._ints: set[str] = set()
        self._cg_mac_path = self.catalogue.signals["cg_x_mac"].dataref if "cg_x_mac" in self.catalogue.signals else None
        self._failure_paths: set[str] = set()
        self._weather_paths: set[str] = set()
        self._failure_candidates: list[_FailureCandidate] = []
        self._published: list[tuple[str, str, Any]] = []
        self._rpos: dict[Address, _Sub] = {}
        self._transport: asyncio.DatagramTransport | None = None
        self._tasks: list[asyncio.Task[Any]] = []
        self._closed = asyncio.Event()
        self._requests_this_frame = 0
        self._silent_until = 0.0
        self._run_time = 0.0
        self._debt = 0.0
        self._weather_dirty = False
        self._applied_failures: dict[str, tuple[str, tuple[tuple[str, float], ...]]] = {}
        self._cg_offset_m = 0.0
        self._pose: tuple[float, float, float, float, float, float] | None = None

    # ---------------------------------------------------------------------------- lifecycle
    @property
    def garbage(self) -> int:
        """Datagrams rejected by the codec (counted, logged at debug level, ignored)."""
        return self._decoder.rejected

    @property
    def visual(self) -> bool:
        """True while X-Plane's flight model is overridden (``override_planepath[0]`` != 0)."""
        return self._get(self.catalogue.aux_path("override_planepath")) != 0.0

    async def start(self) -> None:
        """Trim the aircraft at cruise, build the dataref store, bind the socket, start flying."""
        self.sim.reset()
        self._init_store()
        loop = asyncio.get_running_loop()
        self._transport, _ = await loop.create_datagram_endpoint(
            lambda: _Protocol(self), local_addr=(self.host, self._port_arg), family=socket.AF_INET
        )
        sock = self._transport.get_extra_info("socket")
        self.port = int(sock.getsockname()[1])
        if self.beacon_multicast:
            if self.host.startswith("127."):
                log.warning("bound to %s: its multicast beacon leaves from loopback and may reach no listener (bind 0.0.0.0)", self.host)
            sock.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 1)
            sock.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_LOOP, 1)
        self._tasks.append(loop.create_task(self._frames()))
        if self.beacon_port is not None or self.beacon_multicast:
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
        if self._transport is not None:
            self._transport.close()
            self._transport = None
        self._closed.set()

    async def run_forever(self) -> None:
        if self._transport is None:
            await self.start()
        await self._closed.wait()

    def restart(self) -> None:
        """X-Plane restarting: every subscription is forgotten and its clock starts again."""
        self.subscriptions.clear()
        self._rpos.clear()
        self._run_time = 0.0
        log.info("restart: subscriptions dropped, clock reset")

    def pause_replies(self, seconds: float) -> None:
        """Send nothing (replies, beacons) for ``seconds``; keep the subscriptions."""
        self._silent_until = asyncio.get_running_loop().time() + seconds

    # -------------------------------------------------------------------------------- store
    def _declare(self, base: str, length: int | None, writable: bool, kind: str = "float") -> None:
        if kind == "int":
            self._ints.add(base)
        if base not in self.store:
            self.store[base] = [0.0] * length if length else 0.0
        self._writable[base] = self._writable.get(base, False) or writable

    def _init_store(self) -> None:
        cat, sim = self.catalogue, self.sim
        self.store.clear()
        self._writable.clear()
        self._ints.clear()
        for e in list(cat.signals.values()) + list(cat.aux.values()):
            self._declare(e.dataref, e.length, e.writable, e.type)
        lm = cat.loading
        for e in (lm.fuel_tanks, lm.payload, lm.cg_offset):
            self._declare(e.dataref, e.length, True)
        self._failure_paths = {p for p, _ in cat.failure_clear_all_writes(cat.max_engines)}
        for p in self._failure_paths:
            self._declare(p, None, True, "int")
        wm = cat.weather
        self._weather_paths = {r.dataref for r in (wm.visibility, wm.rain, wm.sealevel_pressure, wm.sealevel_temperature)}
        self._weather_paths |= {p for p, _ in wm.before + wm.after} | ({wm.thunderstorm.dataref} if wm.thunderstorm else set())
        for r in wm.wind.values():
            self._declare(r.dataref, wm.wind_layers, True)
            self._weather_paths.add(r.dataref)
        for r in wm.cloud.values():
            self._declare(r.dataref, wm.cloud_layers, True)
            self._weather_paths.add(r.dataref)
        for p in self._weather_paths:
            self._declare(p, None, True)
        self._failure_candidates = self._failure_table()
        self._published = [(ref.signal, ref.path, ref.from_si) for ref in cat.subscriptions(sim.n_engines)]
        sig = sim.signals()
        ground = sig["alt_msl_m"] - sig["alt_agl_m"]
        for path, v in cat.weather_writes(weather_to_mapping(sim.weather.spec), ground_msl_m=ground):
            self._set(path, v)
        if "xplane_version" in cat.aux:
            self._set(cat.aux_path("xplane_version"), float(INTERNAL_VERSION[self.version]))
        self._set(cat.aux_path("engine_count"), float(sim.n_engines))
        tanks = sim.profile.tanks
        total = sum(t.capacity_kg for t in tanks) or 1.0
        for i, t in enumerate(tanks[:9]):
            self._set(cat.aux_path("tank_ratio", i), t.capacity_kg / total)
        if "fuel_capacity" in cat.aux:
            self._set(cat.aux_path("fuel_capacity"), total)
        if "max_mass" in cat.aux and math.isfinite(sim.profile.limits.max_mass_kg):
            self._set(cat.aux_path("max_mass"), sim.profile.limits.max_mass_kg)
        self._applied_failures.clear()
        self._cg_offset_m = 0.0
        self._pose = None
        self._publish(sig)

    def _get(self, path: str) -> float | None:
        base, i = _split(path)
        v = self.store.get(base)
        if v is None:
            return None
        if isinstance(v, list):
            return v[i or 0] if (i or 0) < len(v) else 0.0
        return v if not i else 0.0

    def _set(self, path: str, value: float) -> None:
        base, i = _split(path)
        v = self.store.get(base)
        if isinstance(v, list):
            if i is not None and i < len(v):
                v[i] = value
            elif i is None:
                v[0] = value
        else:
            self.store[base] = value

    def _array(self, base: str, n: int) -> list[float]:
        v = self.store.get(base, 0.0)
        return list(v[:n]) if isinstance(v, list) else [float(v)] * n

    def _publish(self, sig: dict[str, float]) -> None:
        """The sim's signals into the store, in X-Plane's units (what it overrides stays)."""
        cat = self.catalogue
        visual = self.visual
        surfaces = self._get(cat.aux_path("override_control_surfaces")) != 0.0
        for name, path, from_si in self._published:
            if (visual and name in POSE) or (surfaces and name in SURFACE_SIGNALS):
                continue
            self._set(path, from_si(sig[name]))
        self._set("sim/time/total_running_time_sec", self._run_time)
        gs, track = sig["gs_mps"], sig["track_rad"]
        self._set(cat.aux_path("local_vx_mps"), gs * math.sin(track))
        self._set(cat.aux_path("local_vz_mps"), -gs * math.cos(track))
        self._set(cat.aux_path("heading_ind_mag_rad"), math.degrees(sig["psi_ind_rad"]))
        loading = self.sim.current_loading()
        for i, kg in enumerate(list(loading["fuel_kg"].values())[:9]):
            self._set(cat.loading.fuel_tanks.path(i), cat.loading.fuel_tanks.from_si(kg))
        self._set(cat.loading.payload.path(), cat.loading.payload.from_si(sum(loading["payload_kg"].values())))

    # ------------------------------------------------------------------------------- frames
    async def _frames(self) -> None:
        loop = asyncio.get_running_loop()
        period = 1.0 / self.frame_hz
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
                    self._applied_failures.clear()
                    self._sync_failures()
                self._debt = min(self._debt - n * sim.dt, sim.dt)
        if self._weather_dirty:
            self._weather_dirty = False
            self._apply_weather()
        self._publish(sim.signals())
        if now >= self._silent_until:
            self._send_replies(now)

    def _value(self, path: str) -> float | None:
        v = self._get(path)
        if v is None:
            return 0.0 if self.unknown_dataref == "zero" else None
        return max(-F32_MAX, min(F32_MAX, v)) if math.isfinite(v) else v

    def _send_replies(self, now: float) -> None:
        eps = 0.5 / self.frame_hz
        due: dict[Address, list[tuple[int, float]]] = {}
        for (addr, idx), s in self.subscriptions.items():
            if now + eps >= s.next_due:
                s.next_due = s.next_due + s.period if s.next_due + s.period > now - s.period else now + s.period
                v = self._value(s.path)
                if v is not None:
                    due.setdefault(addr, []).append((idx, v))
        limit = facts.fact("max_rref_pairs")
        for addr, pairs in due.items():
            for k in range(0, len(pairs), limit):
                self._sendto(encode(RrefReply(values=tuple(pairs[k : k + limit])), version=self.version), addr)
                self.replies_sent += 1
        for addr, s in self._rpos.items():
            if now + eps >= s.next_due:
                s.next_due = s.next_due + s.period if s.next_due + s.period > now - s.period else now + s.period
                self._sendto(encode(self._rpos_reply(), version=self.version), addr)

    def _sendto(self, data: bytes, addr: Address) -> None:
        if self._transport is not None:
            self._transport.sendto(data, addr)

    def _rpos_reply(self) -> RposReply:
        g, cat = self._get, self.catalogue

        def sig(name: str) -> float:
            return g(cat.signal(name).path) or 0.0

        return RposReply(
            lon_deg=sig("lon_deg"), lat_deg=sig("lat_deg"), ele_msl_m=sig("alt_msl_m"), y_agl_m=sig("alt_agl_m"),
            theta_deg=sig("theta_rad"), psi_true_deg=sig("psi_rad"), phi_deg=sig("phi_rad"),
            vx_east_mps=g(cat.aux_path("local_vx_mps")) or 0.0, vy_up_mps=g(cat.aux_path("local_vy_mps")) or 0.0,
            vz_south_mps=g(cat.aux_path("local_vz_mps")) or 0.0,
            p_radps=sig("p_radps"), q_radps=sig("q_radps"), r_radps=sig("r_radps"),
        )  # fmt: skip

    async def _beacons(self) -> None:
        minor = 1 if self.version == 10 else 2
        becn = Becn(major=1, minor=minor, host=1, version=INTERNAL_VERSION[self.version], role=1, port=self.port,
                    computer_name=self.computer_name, raknet_port=RAKNET_PORT if minor >= 2 else None)  # fmt: skip
        data = encode(becn, version=self.version)
        loop = asyncio.get_running_loop()
        while True:
            if loop.time() >= self._silent_until:
                if self.beacon_port is not None:
                    self._sendto(data, ("127.0.0.1", self.beacon_port))
                if self.beacon_multicast:
                    self._sendto(data, (facts.fact("beacon_group"), facts.fact(f"beacon_port.{self.version}")))
            await asyncio.sleep(self.beacon_period_s)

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
            self.apply_write(m.dataref, m.value)
        elif isinstance(m, (Vehx, Vehs)):
            self._on_pose(m, once=isinstance(m, Vehs))
        elif isinstance(m, RposRequest):
            if m.rate_hz == 0:
                self._rpos.pop(addr, None)
            else:
                self._rpos[addr] = _Sub("RPOS", 1.0 / min(m.rate_hz, self.rate_limit_hz, self.frame_hz), 0.0)
        elif isinstance(m, Rese):
            log.info("RESE: every failure recovered")
            for p in self._failure_paths:
                self._set(p, float(self.catalogue.ok_value))
            self._sync_failures()
        elif isinstance(m, Alrt):
            log.info("ALRT: %s", " / ".join(x for x in m.lines if x))
        else:
            log.info("%s from %s:%d: not emulated (ignored)", type(m).__name__.upper(), addr[0], addr[1])

    def _on_rref(self, m: RrefRequest, addr: Address) -> None:
        if self._requests_this_frame >= self.requests_per_frame:
            self.dropped_requests += 1
            log.debug("RREF %s from %s:%d dropped: more than %d requests this frame", m.dataref, addr[0], addr[1], self.requests_per_frame)
            return
        self._requests_this_frame += 1
        key = (addr, m.index)
        if m.freq_hz == 0:
            if self.subscriptions.pop(key, None) is not None:
                log.debug("%s:%d unsubscribed index %d (%s)", addr[0], addr[1], m.index, m.dataref)
            return
        period = 1.0 / min(m.freq_hz, self.rate_limit_hz, self.frame_hz)
        old = self.subscriptions.get(key)
        if old is None and self._get(m.dataref) is None:
            log.info("%s:%d asks for %s, which X-Plane %d does not have", addr[0], addr[1], m.dataref, self.version)
        elif old is None:
            log.debug("%s:%d subscribed %s at %d Hz (index %d)", addr[0], addr[1], m.dataref, m.freq_hz, m.index)
        self.subscriptions[key] = _Sub(m.dataref, period, old.next_due if old is not None else 0.0)

    def apply_write(self, path: str, value: float) -> bool:
        """A DREF: applied when ``path`` exists and is writable (then its effects on the flight);
        returns whether it was taken."""
        base, i = _split(path)
        if base not in self._writable:
            log.info("DREF %s = %g: X-Plane %d has no such dataref (ignored)", path, value, self.version)
            return False
        if not self._writable[base]:
            log.info("DREF %s = %g: read-only (ignored)", path, value)
            return False
        if base in self._ints:
            value = float(math.trunc(value)) if math.isfinite(value) else 0.0  # an int dataref takes the integer part
        self._set(path, value)
        self.writes.append((path, value))
        del self.writes[:-1000]
        cat = self.catalogue
        lm = cat.loading
        if base in self._failure_paths:
            self._sync_failures()
        elif base in self._weather_paths:
            self._weather_dirty = True
        elif base in (lm.fuel_tanks.dataref, lm.payload.dataref, lm.cg_offset.dataref) or base == self._cg_mac_path:
            self._apply_loading(base, i, value)
        elif path == cat.aux_path("override_planepath") or (base == cat.aux["override_planepath"].dataref and i is None):
            self._set_visual(value != 0.0)
        else:
            self._apply_control(base, i, value)
        return True

    # ------------------------------------------------------------------------------ effects
    def _failure_table(self) -> list[_FailureCandidate]:
        """Every (failure id, mode, params) the catalogue maps, with its dataref set, largest first."""
        cat, out = self.catalogue, []
        for (fid, mode), fm in cat.failures.items():
            if fm.unsupported is not None:
                continue
            ids = (
                [(f"engine.{n}", {"n": n, "n0": n - 1}) for n in range(1, min(self.sim.n_engines, cat.max_engines) + 1)]
                if fid == ENGINE_ID
                else [(fid, {})]
            )
            params = tuple((p, v) for p, (v, _) in fm.requires.items())
            variants = (
                [((), fm.datarefs)] if not fm.positive else [((("direction", 1.0),), fm.positive), ((("direction", -1.0),), fm.negative)]
            )
            for real_id, subs in ids:
                for extra, drefs in variants:
                    out.append(_FailureCandidate(real_id, mode, params + extra, frozenset(d.format(**subs) for d in drefs)))
        return sorted(out, key=lambda c: -len(c.datarefs))

    def _sync_failures(self) -> None:
        """The sim's failures to match the failure datarefs (6 = failed, others working)."""
        failed = {p for p in self._failure_paths if self._get(p) == float(self.catalogue.failed_value)}
        chosen: dict[str, tuple[str, tuple[tuple[str, float], ...]]] = {}
        covered: set[str] = set()
        for c in self._failure_candidates:
            if c.datarefs <= failed and not (c.datarefs & covered) and c.fid not in chosen:
                chosen[c.fid] = (c.mode, c.params)
                covered |= c.datarefs
        for fid in list(self._applied_failures):
            if chosen.get(fid) != self._applied_failures[fid]:
                del self._applied_failures[fid]
                self.sim.clear_failure(fid)
                log.info("failure cleared: %s", fid)
        for fid, (mode, params) in chosen.items():
            if fid not in self._applied_failures:
                try:
                    self.sim.fail({"id": fid, "mode": mode, **dict(params)})
                except SimError as exc:
                    log.warning("failure %s %s: the fake's aircraft cannot take it: %s", fid, mode, exc)
                    continue
                self._applied_failures[fid] = (mode, params)
                log.info("failure applied: %s %s%s", fid, mode, "".join(f" {k}={v:g}" for k, v in params))
        for p in sorted(failed - covered):
            log.info("failure dataref %s = 6 stored; no whole failure mode of ours matches it", p)

    def _weather_from_store(self) -> WeatherSpec:
        """The reverse of the catalogue's weather writes: the store's weather datarefs as a WeatherSpec."""
        wm, cur = self.catalogue.weather, self.sim.weather.spec
        w, n = wm.wind, wm.wind_layers

        def col(key: str) -> list[float]:
            return [w[key].conversion.to_si(x) for x in self._array(w[key].dataref, n)]

        layers = [
            (a, f % (2.0 * math.pi), max(0.0, s)) for a, f, s in zip(col("wind_altitude"), col("wind_from"), col("wind_speed"), strict=True)
        ]
        while len(layers) > 1 and abs(layers[-1][1] - layers[-2][1]) < 1e-4 and abs(layers[-1][2] - layers[-2][2]) < 1e-3:
            layers.pop()  # the padding weather_writes adds above the top layer
        ground = self.sim.scenario.environment.terrain_m
        surface = layers.pop(0) if layers and abs(layers[0][0] - (ground + SURFACE_REF_AGL_M)) < 0.5 else None
        if surface is None and all(s == 0.0 for _, _, s in layers):
            layers = []
        kept: list[tuple[float, float, float]] = []
        for a, f, s in layers:
            if ALT_RANGE_M[0] <= a <= ALT_RANGE_M[1] and (not kept or a > kept[-1][0]):
                kept.append((a, f, s))
        turb = max(col("turbulence") or [0.0])

        def nearest(levels: dict[str, float], x: float) -> str:
            return min(levels, key=lambda k: abs(levels[k] - x))

        def scalar(ref: Any) -> float:
            return ref.conversion.to_si(self._get(ref.dataref) or 0.0)

        m: dict[str, Any] = {
            "isa_dev_k": min(max(scalar(wm.sealevel_temperature) - ISA_SEA_LEVEL_K, ISA_DEV_RANGE_K[0]), ISA_DEV_RANGE_K[1]),
            "qnh_pa": min(max(scalar(wm.sealevel_pressure), QNH_RANGE_PA[0]), QNH_RANGE_PA[1]),
            "visibility_m": min(max(scalar(wm.visibility), VISIBILITY_RANGE_M[0]), VISIBILITY_RANGE_M[1]),
            "precipitation": nearest(wm.rain_levels, scalar(wm.rain)),
            "precipitation_type": "rain",
            "thunderstorm": cur.thunderstorm,
            "layers": [{"alt_m": a, "from_rad": f, "speed_mps": s} for a, f, s in kept],
            "turbulence": {"spec": cur.turbulence.spec, "intensity": nearest(wm.turbulence_levels, turb), "seed": cur.turbulence.seed},
        }
        if wm.thunderstorm is not None:
            x = scalar(wm.thunderstorm)
            m["thunderstorm"] = min(range(4), key=lambda k: abs(wm.thunderstorm_levels[k] - x))
        if surface is not None:
            m["surface"] = {"from_rad": surface[1], "speed_mps": surface[2]}
        c, k = wm.cloud, wm.cloud_layers
        types = self._array(c["cloud_type"].dataref, k)
        cov = [c["cloud_coverage"].conversion.to_si(x) for x in self._array(c["cloud_coverage"].dataref, k)]
        base = [c["cloud_base"].conversion.to_si(x) for x in self._array(c["cloud_base"].dataref, k)]
        tops = [c["cloud_tops"].conversion.to_si(x) for x in self._array(c["cloud_tops"].dataref, k)]
        clouds: list[dict[str, Any]] = []
        for i in range(k):
            if cov[i] <= 0.01 or tops[i] <= base[i] or (clouds and base[i] <= clouds[-1]["base_m"]):
                continue
            cover = min(
                wm.cloud_covers,
                key=lambda name: abs(wm.cloud_covers[name][1] - cov[i]) + (0.0 if wm.cloud_covers[name][0] == round(types[i]) else 0.5),
            )
            clouds.append({"base_m": base[i], "tops_m": tops[i], "cover": cover})
        m["clouds"] = clouds
        return weather_from_mapping(m, f"X-Plane {self.version} weather datarefs")

    def _apply_weather(self) -> None:
        try:
            spec = self._weather_from_store()
            self.sim.set_weather(spec)
        except SimError as exc:
            log.warning("weather datarefs stored; the fake's weather cannot take them: %s", exc)
            return
        log.info("weather applied: %s", next((e["text"] for e in reversed(self.sim.pop_events()) if e["kind"] == "weather"), "set"))

    def _apply_loading(self, base: str, i: int | None, value: float) -> None:
        cat, sim = self.catalogue, self.sim
        lm = cat.loading
        try:
            if base == lm.fuel_tanks.dataref:
                tanks = sim.profile.tanks
                if (i or 0) >= len(tanks):
                    log.info("fuel tank %d: the fake's %s has %d tanks (stored only)", (i or 0) + 1, sim.profile.name, len(tanks))
                    return
                sim.set_loading(fuel_kg={tanks[i or 0].name: lm.fuel_tanks.to_si(value)})
            elif base == lm.payload.dataref:
                total, now = lm.payload.to_si(value), sim.current_loading()["payload_kg"]
                have = sum(now.values())
                weights = now if have > 0.0 else {s.name: s.max_kg for s in sim.profile.stations}
                norm = sum(weights.values()) or 1.0
                sim.set_loading(payload_kg={k: total * w / norm for k, w in weights.items()})
            elif base == lm.cg_offset.dataref:
                offset = lm.cg_offset.to_si(value)
                sim.set_loading(cg_x_mac=sim.cg_x_mac + (offset - self._cg_offset_m) / sim.profile.geometry.mac_m)
                self._cg_offset_m = offset
            else:  # XP12 cg_offset_z_mac
                sim.set_loading(cg_x_mac=cat.signal("cg_x_mac").to_si(value))
        except SimError as exc:
            log.warning("loading write %s = %g: the fake's aircraft cannot take it: %s", base, value, exc)
            return
        s = sim.signals()
        log.info("loading applied: mass %.1f kg, fuel %.1f kg, CG %.1f %% MAC", s["mass_kg"], s["fuel_kg"], 100.0 * s["cg_x_mac"])

    def _apply_control(self, base: str, i: int | None, value: float) -> None:
        """Pilot inputs written to the yoke and throttle ratios reach the sim."""
        cat, sim = self.catalogue, self.sim
        try:
            for sig, kw in PILOT.items():
                if base == cat.signals[sig].dataref:
                    sim.set_pilot(**{kw: min(1.0, max(-1.0, value))})
                    return
            if base == cat.signals["throttle_cmd"].dataref:
                sim.set_throttle(min(1.0, max(0.0, value)))
            elif base == cat.signals["throttle_{i}"].dataref and i is not None and i < sim.n_engines:
                levers = [sim.signals()[f"throttle_{k + 1}"] for k in range(sim.n_engines)]
                levers[i] = min(1.0, max(0.0, value))
                sim.set_throttle(levers)
        except SimError as exc:
            log.warning("control write %s = %g refused: %s", base, value, exc)

    def _set_visual(self, on: bool) -> None:
        was = self._pose is not None
        if on and not was:
            s = self.sim.signals()
            self._pose = (
                s["lat_deg"],
                s["lon_deg"],
                s["alt_msl_m"],
                math.degrees(s["psi_rad"]),
                math.degrees(s["theta_rad"]),
                math.degrees(s["phi_rad"]),
            )
            log.info("override_planepath[0] = 1: the flight model is off")
        elif not on and was:
            log.info("override_planepath[0] = 0: the flight model flies again from the pose")
            self._retrim_at_pose()
            self._pose = None

    def _on_pose(self, m: Vehx | Vehs, *, once: bool) -> None:
        if m.aircraft != 0:
            log.debug("%s for aircraft %d: other aircraft are not emulated", type(m).__name__.upper(), m.aircraft)
            return
        cat = self.catalogue
        if not once and not self.visual:
            self._set(cat.aux_path("override_planepath"), 1.0)  # fact vehx_sets_override_planepath
            log.info("VEHX: the flight model is off (override_planepath[0] = 1)")
        self._pose = (m.lat_deg, m.lon_deg, m.ele_msl_m, m.psi_true_deg, m.theta_deg, m.phi_deg)
        ground = self.sim.scenario.environment.terrain_m
        pose = {"lat_deg": m.lat_deg, "lon_deg": m.lon_deg, "alt_msl_m": m.ele_msl_m, "alt_agl_m": m.ele_msl_m - ground,
                "psi_rad": m.psi_true_deg % 360.0, "theta_rad": m.theta_deg, "phi_rad": m.phi_deg}  # fmt: skip
        for name, v in pose.items():
            self._set(cat.signal(name).path, v)
        if once:
            self._retrim_at_pose()
            self._pose = None

    def _retrim_at_pose(self) -> None:
        """Fly on from the pose: trimmed there at the airspeed the aircraft had (or on where it froze)."""
        if self._pose is None:
            return
        lat, lon, ele, psi, _theta, _phi = self._pose
        sim, env = self.sim, self.sim.scenario.environment
        north, east = north_east_from_lat_lon(env.origin_lat_rad, env.origin_lon_rad, math.radians(lat), math.radians(lon))
        try:
            sim.trim(
                TrimTarget(
                    tas_mps=sim.signals()["tas_mps"], alt_m=ele, heading_rad=math.radians(psi) % (2.0 * math.pi), north_m=north, east_m=east
                )
            )
        except SimError as exc:
            log.warning("cannot trim at the pose (%s): flying on from where the flight model stopped", exc)
        self._debt = 0.0


def free_port() -> int:
    """A UDP port that was free a moment ago (for tests that need a port before binding it)."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


__all__ = ["FakeXPlane", "INTERNAL_VERSION", "free_port"]
