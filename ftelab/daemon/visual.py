"""Visual mode (set-up 2: our equations fly, X-Plane only draws).

X-Plane's physics is switched off (its path override) and our aircraft's pose is streamed to it at
a fixed rate with VEHX: latitude, longitude and elevation from the flat-earth north/east about the
scenario's origin (``origin_lat_deg``/``origin_lon_deg`` of its ``[environment]``), heading, pitch
and roll, and the surface deflections for the animation.  Closing the link gives X-Plane its
physics back.
"""

from __future__ import annotations

import asyncio
import logging
import math
import time

from ftelab.daemon import capabilities as cap
from ftelab.daemon.capabilities import WireMap
from ftelab.daemon.context import Surroundings

log = logging.getLogger("ftelab.daemon.visual")


class VisualStream(cap.Linked, cap.Closing):
    """Streams the daemon's current state to X-Plane as its visual system."""

    def __init__(self, *, host: str | None, port: int | None, version: int | str = "auto", rate_hz: float = 60.0) -> None:
        from xplane.link import XPlaneLink

        self.rate_hz = rate_hz
        self.link = XPlaneLink(host=host, port=port, version=version, signals=("t_s",), n_engines=1, rate_hz=5.0, on_event=self._on_event)
        self._task: asyncio.Task[None] | None = None
        self._daemon: Surroundings | None = None
        self.sent = 0
        self.send_times: list[float] = []

    def _on_event(self, kind: str, message: str) -> None:
        d = self._daemon
        if d is not None:
            d.events.emit("link", f"visual: {message}")
            if "stale" in message:
                d.alarms.raise_alarm("xplane_link", "critical", f"visual: {message}")
            elif "xplane_link" in d.alarms.alarms and "link up" in message:
                d.alarms.clear_alarm("xplane_link")

    async def start(self, daemon: Surroundings, timeout_s: float = 10.0) -> None:
        self._daemon = daemon
        await self.link.start(timeout_s=timeout_s)
        self.link.start_visual()
        self._task = asyncio.get_running_loop().create_task(self._run())
        daemon.events.emit(
            "link", f"visual mode: streaming our aircraft to X-Plane {self.link.stats().get('version')} at {self.rate_hz:g} Hz"
        )

    async def _run(self) -> None:
        period = 1.0 / self.rate_hz
        loop = asyncio.get_running_loop()
        nxt = loop.time()
        while True:
            nxt += period
            await asyncio.sleep(max(0.0, nxt - loop.time()))
            if loop.time() - nxt > period:
                nxt = loop.time()
            try:
                self.send_current()
            except Exception:  # noqa: BLE001 - a visual hiccup must not stop the daemon
                log.exception("visual stream: could not send the pose")

    def send_current(self) -> None:
        d = self._daemon
        if d is None:
            return
        row: dict[str, float] = dict(zip(d.source.signal_names, d.source.current().tolist()))
        if not all(math.isfinite(row.get(k, math.nan)) for k in ("lat_deg", "lon_deg", "alt_msl_m", "psi_rad", "theta_rad", "phi_rad")):
            return
        surfaces: dict[str, float] = {k: row[k] for k in ("elevator_rad", "aileron_rad", "rudder_rad", "flap_rad") if k in row}
        self.link.send_pose(
            lat_deg=row["lat_deg"], lon_deg=row["lon_deg"], elev_msl_m=row["alt_msl_m"],
            psi_deg=math.degrees(row["psi_rad"]), theta_deg=math.degrees(row["theta_rad"]), phi_deg=math.degrees(row["phi_rad"]),
            surfaces=surfaces,
        )  # fmt: skip
        self.sent += 1
        self.send_times.append(time.monotonic())
        del self.send_times[:-600]

    def link_stats(self) -> WireMap:
        t = self.send_times
        rate = (len(t) - 1) / (t[-1] - t[0]) if len(t) > 1 and t[-1] > t[0] else 0.0
        link = self.link.stats()
        # the header's rate is what this stream sends (the link's own RREF replies are a 5 Hz watch)
        return {**link, "rref_rate_hz": link.get("rate_hz"), "rate_hz": rate, "visual": True, "poses_sent": self.sent, "pose_rate_hz": rate}

    async def close(self) -> None:
        if self._task is not None:
            self._task.cancel()
            try:
                await self._task
            except asyncio.CancelledError:
                pass
        try:
            self.link.stop_visual()
        finally:
            await self.link.close()
