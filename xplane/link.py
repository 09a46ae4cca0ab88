"""The asyncio UDP link to X-Plane 10/11/12 (native UDP, no plugin): the one place of the link
with a socket and tasks.  It decides little itself; it drives the sans-I/O parts with the clock
and the datagrams:

* finding X-Plane: ``host``/``port`` given, or its beacon (:mod:`xplane.beacon`);
* its version: given, the beacon's (``version // 10000``; a given version wins, with an event),
  or probed by RREF (:mod:`xplane.version_probe`);
* subscriptions and liveness (:mod:`xplane.subscriptions`): batches within X-Plane's per-frame
  limit, stale and back, re-subscription after a silence, a restart or a silent index,
  unsubscription on :meth:`XPlaneLink.close`;
* the values, in our signal names and SI, and the derived ones (:mod:`xplane.readings`,
  :mod:`xplane.derived`): ``values``, :meth:`XPlaneLink.aux`;
* writes confirmed by reading them back (:mod:`xplane.writes`);
* visual mode (:mod:`xplane.visual_mode`).

Events go to ``on_event(kind, text)``, ``kind`` one of :data:`xplane.link_events.LinkEventKind`.
Datagrams the codec rejects, and any from another host than X-Plane's, are counted
(``stats()["garbage"]``), logged at debug level and dropped.
"""

from __future__ import annotations

import asyncio
import logging
import math
import socket
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from xplane import facts
from xplane.beacon import DatagramProtocol, discover
from xplane.catalogue import Catalogue, load_catalogue
from xplane.codec import Decoder, encode
from xplane.errors import XPlaneError
from xplane.link_events import LinkEvent, LinkEventKind
from xplane.messages import Dref, Message, RrefReply, RrefRequest
from xplane.readings import Readings, plan_reads
from xplane.subscriptions import NOT_STARTED, RequestQueue, Subscriptions
from xplane.version_probe import VersionProbe
from xplane.visual_mode import VisualMode
from xplane.writes import BURST_GAP_S, CONFIRM_HZ, WriteCheck, bursts, send_time_s

log = logging.getLogger("xplane.link")

OnEvent = Callable[[LinkEventKind, str], None]
CLOSE_GRACE_S = 2.0  # close: how long the unsubscriptions may take to go out (plus their batching)
WRITE_POLL_S = 0.005


@dataclass(frozen=True)
class _Options:
    version: int | None
    """None: find out."""
    signals: tuple[str, ...] | None
    n_engines: int
    freq_hz: int
    local_port: int
    beacon_port: int | None
    stale_after_s: float
    surface_rate_hz: float


@dataclass(frozen=True)
class _Connected:
    """What the link has once it knows X-Plane's version."""

    catalogue: Catalogue
    subs: Subscriptions
    readings: Readings
    visual: VisualMode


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
        on_event: OnEvent | None = None,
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
        if not surface_rate_hz > 0.0:
            raise XPlaneError("surface_rate_hz must be > 0")
        self._opt = _Options(
            version=version if isinstance(version, int) else None,
            signals=tuple(signals) if signals is not None else None,
            n_engines=n_engines,
            freq_hz=max(1, round(rate_hz)),
            local_port=local_port,
            beacon_port=beacon_port,
            stale_after_s=stale_after_s,
            surface_rate_hz=surface_rate_hz,
        )
        self.host, self.port, self.version = host, port, self._opt.version
        self._on_event = on_event
        self._origin = origin_lat_lon_deg
        batch, gap_s = rref_batch if rref_batch is not None else facts.fact("rref_batch")
        self._queue = RequestQueue(int(batch), float(gap_s))
        self._probe: VersionProbe | None = None
        self._live: _Connected | None = None
        self._checks: list[WriteCheck] = []
        self._decoder = Decoder("from_xplane")
        self._dropped = 0  # beacon garbage and datagrams from other hosts (the decoder counts its own)
        self._peer_ip = ""
        self._transport: asyncio.DatagramTransport | None = None
        self._tasks: list[asyncio.Task[None]] = []
        self._wakeup = asyncio.Event()
        self._closed = False

    # ---------------------------------------------------------------------------- lifecycle
    async def start(self, timeout_s: float = 10.0) -> None:
        """Find X-Plane, learn its version, load its catalogue and subscribe (see the module docstring)."""
        loop = asyncio.get_running_loop()
        deadline = time.monotonic() + timeout_s
        how = "given"
        if self.host is None and self.port is None:
            found = await discover(beacon_port=self._opt.beacon_port, version=self._opt.version, timeout_s=timeout_s)
            self._dropped += found.garbage
            self.host, self.port, how = found.host, found.port, f"beacon from {found.beacon.computer_name!r}"
            self.version, events = found.version(self.version)
            for event in events:
                self._emit(event)
        self.host = self.host or "127.0.0.1"
        self.port = self.port or facts.fact("receive_port")
        try:
            self._peer_ip = socket.gethostbyname(self.host)
        except OSError as exc:
            raise XPlaneError(f"cannot resolve X-Plane's host {self.host!r}: {exc}") from None
        self._transport, _ = await loop.create_datagram_endpoint(
            lambda: DatagramProtocol(self._datagram, "link"), local_addr=("0.0.0.0", self._opt.local_port), family=socket.AF_INET
        )
        self._tasks.append(loop.create_task(self._pump()))
        try:
            if self.version is None:
                self.version = await self._probe_version(max(0.5, deadline - time.monotonic()))
                how += ", version from its RREF replies"
            self._subscribe(load_catalogue(self.version))
        except BaseException:
            self._closed = True
            await self._teardown()
            raise
        n = len(self._live.subs) if self._live is not None else 0
        log.info("X-Plane %s at %s:%s (%s): %d datarefs at %d Hz", self.version, self.host, self.port, how, n, self._opt.freq_hz)

    async def _probe_version(self, timeout_s: float) -> int:
        self._probe = probe = VersionProbe()
        deadline = time.monotonic() + timeout_s
        try:
            while time.monotonic() < deadline:
                now = time.monotonic()
                verdict = probe.verdict(now)
                if verdict is not None:
                    version, note = verdict
                    if note is not None:
                        self._emit(note)
                    return version
                self._put(probe.requests(now))
                await asyncio.sleep(0.01)
            raise XPlaneError(
                f"X-Plane at {self.host}:{self.port} did not answer RREF within {timeout_s:.1f} s (is it running, and is the port right?)"
            )
        finally:
            self._probe = None
            self._put(probe.stop_requests())

    def _subscribe(self, cat: Catalogue) -> None:
        plan = plan_reads(cat, signals=self._opt.signals, n_engines=self._opt.n_engines, with_origin=self._origin is not None)
        peer = f"X-Plane {cat.version} at {self.host}:{self.port}"
        subs = Subscriptions(plan.paths, freq_hz=self._opt.freq_hz, stale_after_s=self._opt.stale_after_s, queue=self._queue, peer=peer)
        now = time.monotonic()
        visual = VisualMode(cat, surface_rate_hz=self._opt.surface_rate_hz, now=now)
        self._live = _Connected(cat, subs, Readings(plan, self._origin), visual)
        subs.subscribe(now)
        self._wakeup.set()

    async def close(self) -> None:
        """Leave visual mode, unsubscribe everything (freq 0) and close the socket."""
        if self._transport is None or self._closed:
            return
        try:
            if self._live is not None and self._live.visual.active:
                self.stop_visual()
            self._closed = True
            if self._live is not None:
                self._live.subs.close()
                self._wakeup.set()
            t_end = time.monotonic() + CLOSE_GRACE_S + self._queue.drain_s()
            while len(self._queue) and time.monotonic() < t_end:
                await asyncio.sleep(0.01)
        finally:
            self._closed = True
            await self._teardown()

    async def _teardown(self) -> None:
        for t in self._tasks:
            t.cancel()
        await asyncio.gather(*self._tasks, return_exceptions=True)  # closing: nothing to report
        self._tasks.clear()
        if self._transport is not None:
            self._transport.close()

    # ---------------------------------------------------------------------------- the state
    @property
    def catalogue(self) -> Catalogue | None:
        """X-Plane's dataref catalogue (None before :meth:`start` knows the version)."""
        return self._live.catalogue if self._live is not None else None

    @property
    def values(self) -> dict[str, float]:
        """The latest value of every signal read (our names, SI), the derived ones included."""
        return self._live.readings.values if self._live is not None else {}

    def aux(self, name: str) -> float:
        """The latest value (SI) of an auxiliary dataref the link reads (tank contents, capacities,
        the engine count ...); NaN before it arrives."""
        return float(self._live.readings.aux.get(name, math.nan)) if self._live is not None else math.nan

    def set_origin(self, lat_deg: float, lon_deg: float) -> None:
        """The point whose flat-earth north/east are zero (the derived ``north_m``/``east_m``)."""
        self._origin = (float(lat_deg), float(lon_deg))
        if self._live is not None:
            self._live.readings.set_origin(lat_deg, lon_deg)

    @property
    def t_last_packet(self) -> float:
        """``time.monotonic()`` of the last RREF reply (0.0: none yet)."""
        return self._live.subs.t_last_packet if self._live is not None else 0.0

    @property
    def local_port(self) -> int:
        """The port the link receives on (0 before :meth:`start`)."""
        return int(self._transport.get_extra_info("sockname")[1]) if self._transport is not None else 0

    def stats(self) -> dict[str, Any]:
        """The link's state, X-Plane's version and address, the reply rate and loss, the age of the
        last packet (None: nothing yet), the datagrams dropped and the re-subscriptions."""
        live = self._live.subs.stats(time.monotonic()) if self._live is not None else dict(NOT_STARTED)
        return {**live, "version": self.version, "host": self.host, "port": self.port, "garbage": self._decoder.rejected + self._dropped}

    # ------------------------------------------------------------------------------- the wire
    def _datagram(self, data: bytes, addr: Any) -> None:
        if addr is not None and self._peer_ip and addr[0] != self._peer_ip:
            self._dropped += 1  # not from X-Plane's host: never taken as state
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
        if self._probe is not None:
            self._probe.receive(data[4:5], msg, now)
        live = self._live
        if live is None:
            return
        for event in live.subs.receive(msg, now):
            self._emit(event)
        for idx, value in msg.values:
            live.readings.take(idx, value)
            for check in self._checks:
                check.observe(idx, value)
        live.readings.derive()
        if len(self._queue):
            self._wakeup.set()  # a re-subscription (X-Plane's clock went back) waits

    async def _pump(self) -> None:
        """Time for the subscriptions (silence, re-subscription) and the queue's batches out."""
        while True:
            now = time.monotonic()
            if self._live is not None:
                for event in self._live.subs.tick(now):
                    self._emit(event)
            for req in self._queue.take(now):
                self._send(req)
            due = self._queue.next_due()
            tick = self._live.subs.tick_period_s() if self._live is not None else 0.1
            wait = min(tick, due - now) if due is not None else tick
            self._wakeup.clear()
            try:
                async with asyncio.timeout(max(0.0, wait)):  # not wait_for: in 3.11 it can swallow a cancel
                    await self._wakeup.wait()
            except TimeoutError:
                pass

    def _put(self, requests: Sequence[RrefRequest]) -> None:
        for r in requests:
            self._queue.put(r)
        if requests:
            self._wakeup.set()

    def _send(self, message: Message) -> None:
        if self._transport is not None and not self._transport.is_closing():
            self._transport.sendto(encode(message), (self.host, self.port))

    def _emit(self, event: LinkEvent) -> None:
        log.info("%s", event.text)
        if self._on_event is not None:
            try:
                self._on_event(event.kind, event.text)
            except Exception:  # noqa: BLE001 - a listener's bug must not stop the link
                log.exception("link event listener failed")

    def _require_started(self) -> _Connected:
        if self._live is None or self._transport is None or self._closed:
            raise XPlaneError("the X-Plane link is not started (or closed)")
        return self._live

    # --------------------------------------------------------------------------------- writes
    async def write(
        self, writes: list[tuple[str, float]], *, confirm: bool = True, timeout_s: float = 0.5, rel_tol: float = 1e-3, abs_tol: float = 1e-3
    ) -> None:
        """DREF each ``(dataref, value)`` in order (X-Plane's units); with ``confirm``, read each
        back and raise :class:`XPlaneError` naming those that did not land within
        ``abs_tol + rel_tol * |value|`` in ``timeout_s`` (plus the batching of the read-backs)."""
        subs = self._require_started().subs
        drefs = [Dref(value=float(v), dataref=str(p)) for p, v in writes]  # validates every one before sending any
        t0 = time.monotonic()
        await self._send_paced(drefs)
        if not confirm or not drefs:
            return
        indexes, temps = subs.read_back([d.dataref for d in drefs], CONFIRM_HZ)
        self._wakeup.set()
        slack_s = self._queue.drain_s() + send_time_s(len(drefs))
        check = WriteCheck(drefs, indexes, rel_tol=rel_tol, abs_tol=abs_tol, t_sent=t0, timeout_s=timeout_s, slack_s=slack_s)
        self._checks.append(check)
        try:
            while (step := check.step(time.monotonic())) != "finished":
                if step == "resend":  # UDP may have lost them, or X-Plane dropped their read-back requests
                    lost = check.unanswered()
                    await self._send_paced(lost)
                    for d in lost:
                        subs.renew_temporary(indexes[d.dataref])
                    self._wakeup.set()
                await asyncio.sleep(WRITE_POLL_S)
        finally:
            self._checks.remove(check)
            for idx in temps:
                subs.drop_temporary(idx)
            self._wakeup.set()
        error = check.failure(version=self.version)
        if error is not None:
            raise error

    async def _send_paced(self, drefs: Sequence[Dref]) -> None:
        for k, burst in enumerate(bursts(drefs)):
            if k:
                await asyncio.sleep(BURST_GAP_S)
            for d in burst:
                self._send(d)

    # ---------------------------------------------------------------------------- visual mode
    def start_visual(self) -> None:
        """Turn X-Plane's flight model off (``override_planepath[0]`` = 1) and let our surface
        deflections through (``override_control_surfaces`` = 1)."""
        visual = self._require_started().visual
        if self.version == 10:
            log.warning("X-Plane 10 may not take VEHX (fact vehx_on_xp10: UNVERIFIED; its VEH1 is not implemented)")
        for m in visual.start():
            self._send(m)
        self._emit(LinkEvent("visual_on", f"visual mode: X-Plane {self.version}'s flight model is off"))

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
        visual = self._require_started().visual
        pose = visual.pose(
            time.monotonic(), lat_deg=lat_deg, lon_deg=lon_deg, elev_msl_m=elev_msl_m,
            psi_deg=psi_deg, theta_deg=theta_deg, phi_deg=phi_deg, surfaces=surfaces,
        )  # fmt: skip
        for m in pose:
            self._send(m)

    def stop_visual(self) -> None:
        """Give X-Plane its flight model back (override flags 0; fact release_physics_by_override_planepath)."""
        visual = self._require_started().visual
        if not visual.active:
            return
        for m in visual.stop():
            self._send(m)
        self._emit(LinkEvent("visual_off", f"visual mode off: X-Plane {self.version} flies again"))


__all__ = ["OnEvent", "XPlaneError", "XPlaneLink"]
