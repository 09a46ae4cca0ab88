"""The daemon: lifecycle, the paced physics loop, publishing, commands, events and alarms."""

from __future__ import annotations

import asyncio
import logging
import os
import secrets
import signal
import socket
import struct
import time
from pathlib import Path
from typing import Any

from ftelab import __version__, wire
from ftelab.daemon import commands
from ftelab.daemon.controls import ControlInputs
from ftelab.daemon.pacing import Pacer
from ftelab.daemon.recorder import DaemonRecorder
from ftelab.daemon.session import Session
from ftelab.daemon.sources import SourceStopped, StateSource
from ftelab.paths import ensure_private_dir
from sim_core.errors import SimError
from sim_core.units import DEG_PER_RAD, MPS_PER_KT

log = logging.getLogger(__name__)

MAX_EVENTS = 2000
MAX_STEPS_PER_SLICE = 2400  # as-fast-as-possible mode: physics steps between yields to the event loop


class StartupError(Exception):
    """The daemon cannot start (socket owned by another daemon, bad directory, ...)."""


class Daemon:
    def __init__(
        self,
        source: StateSource,
        *,
        socket_path: Path,
        frame_hz: float = 30.0,
        tcp_port: int | None = None,
        tcp_token: str | None = None,
        record_dir: Path | None = None,
        joystick: Any = None,
    ) -> None:
        self.source = source
        self.socket_path = Path(socket_path)
        self.frame_hz = frame_hz
        self.tcp_port = tcp_port
        self.tcp_token = tcp_token or (secrets.token_urlsafe(24) if tcp_port is not None else None)
        self.record_dir = Path(record_dir) if record_dir else Path.cwd() / "recordings"
        self.joystick = joystick
        self.pacer = Pacer(source.dt)
        self.controls = ControlInputs()
        self.control_sources: dict[str, str] = {}
        self.snapshots: dict[str, Any] = {}
        self.recorder: DaemonRecorder | None = None
        self.sessions: set[Session] = set()
        self.events: list[dict[str, Any]] = []
        self.alarms: dict[str, dict[str, Any]] = {}
        self.stopped_reason: str | None = None
        self.seq = 0
        self._stop = asyncio.Event()
        self._servers: list[asyncio.base_events.Server] = []
        self._loop: asyncio.AbstractEventLoop | None = None
        self._tasks: set[asyncio.Task[Any]] = set()
        self.started_wall = time.time()
        self.peers: list[Any] = []
        """Things started with the daemon and closed with it (the X-Plane visual stream)."""

    # ================================================================ lifecycle
    def prepare_socket(self) -> None:
        """Refuse if a live daemon owns the socket; remove a stale one."""
        ensure_private_dir(self.socket_path.parent)
        if self.socket_path.exists() or self.socket_path.is_symlink():
            probe = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            probe.settimeout(1.0)
            try:
                probe.connect(str(self.socket_path))
            except (ConnectionRefusedError, FileNotFoundError, socket.timeout, OSError):
                log.info("removing stale socket %s", self.socket_path)
                self.socket_path.unlink(missing_ok=True)
            else:
                raise StartupError(f"another ftelab daemon is running on {self.socket_path} (stop it, or use --socket)")
            finally:
                probe.close()

    async def serve(self) -> int:
        """Run until SIGTERM/SIGINT or a shutdown command; returns the exit status."""
        self._loop = asyncio.get_running_loop()
        self.prepare_socket()
        old_umask = os.umask(0o177)
        try:
            self._servers.append(await asyncio.start_unix_server(self._accept_unix, path=str(self.socket_path)))
        finally:
            os.umask(old_umask)
        os.chmod(self.socket_path, 0o600)
        if self.tcp_port is not None:
            self._servers.append(await asyncio.start_server(self._accept_tcp, host="127.0.0.1", port=self.tcp_port))
            token_file = self.socket_path.parent / "tcp-token"
            token_file.write_text(self.tcp_token + "\n")  # type: ignore[operator]
            os.chmod(token_file, 0o600)
        for sig in (signal.SIGTERM, signal.SIGINT):
            self._loop.add_signal_handler(sig, self.request_stop, f"signal {signal.Signals(sig).name}")
        self.emit_event("lifecycle", f"daemon started ({self.source.kind} source, {self.describe_source()})")
        physics = asyncio.create_task(self._physics_loop())
        await self._stop.wait()
        physics.cancel()
        try:
            await physics
        except asyncio.CancelledError:
            pass
        await self._shutdown()
        return 0

    def request_stop(self, reason: str = "shutdown") -> None:
        self.stopped_reason = reason
        self._stop.set()

    async def _shutdown(self) -> None:
        reason = self.stopped_reason or "shutdown"
        if self.recorder is not None:
            self.stop_recording()
        for peer in [*self.peers, self.source]:
            close = getattr(peer, "close", None)
            if close is not None:
                try:
                    await asyncio.wait_for(close(), 2.0)
                except Exception:  # noqa: BLE001 - stopping must finish whatever a peer does
                    log.exception("closing %s", type(peer).__name__)
        for s in list(self.sessions):
            s.close(f"daemon stopping ({reason})")
        await asyncio.sleep(0.05)
        for srv in self._servers:
            srv.close()
        for srv in self._servers:
            try:
                await asyncio.wait_for(srv.wait_closed(), 1.0)
            except asyncio.TimeoutError:
                pass
        self.socket_path.unlink(missing_ok=True)
        if self.tcp_port is not None:
            (self.socket_path.parent / "tcp-token").unlink(missing_ok=True)
        log.info("daemon stopped: %s", reason)

    def describe_source(self) -> str:
        d = self.source.describe()
        name = d.get("profile", {}).get("name") or d.get("recording", {}).get("path", "")
        return f"{name}, dt {self.source.dt:.6g} s"

    # ================================================================ connections
    async def _accept_unix(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        sock = writer.get_extra_info("socket")
        try:
            creds = sock.getsockopt(socket.SOL_SOCKET, socket.SO_PEERCRED, struct.calcsize("3i"))
            _pid, uid, _gid = struct.unpack("3i", creds)
        except (OSError, AttributeError):
            uid = -1
        if uid != os.getuid():
            log.warning("refused a connection from uid %s", uid)
            writer.close()
            return
        await self._run_session(Session(self, reader, writer, transport="unix", peer=f"uid {uid}"))

    async def _accept_tcp(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        peer = writer.get_extra_info("peername")
        await self._run_session(Session(self, reader, writer, transport="tcp", peer=f"{peer[0]}:{peer[1]}" if peer else "tcp"))

    async def _run_session(self, session: Session) -> None:
        self.sessions.add(session)
        w = asyncio.create_task(session.writer_task())
        try:
            await session.reader_task()
        finally:
            session.close("connection closed")
            try:
                await asyncio.wait_for(w, 2.0)
            except (asyncio.TimeoutError, ConnectionError, OSError):
                w.cancel()
            self.sessions.discard(session)
            if session.greeted:
                self.emit_event("client", f"{session.label} disconnected", client=session.label, dropped_frames=session.frames_dropped)

    # ================================================================ the loop
    async def _physics_loop(self) -> None:
        loop = asyncio.get_running_loop()
        next_tick = loop.time()
        self.pacer.anchor(next_tick)
        while True:
            if self.pacer.max_mode and self.pacer.running:
                self._advance(MAX_STEPS_PER_SLICE)
                now = loop.time()
                self._tick_housekeeping(now)
                await asyncio.sleep(0)
                next_tick = now
                self.pacer.anchor(now)
                continue
            next_tick += self.pacer.tick_s
            delay = next_tick - loop.time()
            if delay > 0:
                await asyncio.sleep(delay)
            now = loop.time()
            lateness = now - next_tick
            if lateness > self.pacer.tick_s:
                next_tick = now  # do not try to replay missed ticks
            n = self.pacer.steps_due(now, lateness)
            self._poll_inputs()
            if n:
                self._advance(n)
            self._tick_housekeeping(now)

    def _advance(self, n: int) -> None:
        try:
            rows = self.source.advance(n)
        except SourceStopped as exc:
            if self.recorder is not None and exc.rows.size:
                self.recorder.add(exc.rows)
            self.pacer.running = False
            self.raise_alarm("sim_stopped", "critical", str(exc))
            self.emit_event("sim", f"simulation stopped: {exc}")
            self._request_frames()
            return
        self.pacer.done(n)
        if self.recorder is not None:
            self.recorder.add(rows)
        self.publish_source_events()

    def publish_source_events(self) -> None:
        """Failure activations/clearings and weather changes from the source, as events stamped
        with the simulation time they happened at."""
        pop = getattr(self.source, "pop_events", None)
        if pop is None:
            return
        for ev in pop():
            kind = "failure" if ev["kind"].startswith("failure") else ev["kind"]
            data = {k: v for k, v in ev.items() if k not in ("kind", "t_s", "text")}
            self.emit_event(kind, ev["text"], t_s=ev["t_s"], what=ev["kind"], **data)
            if ev["kind"] == "failure_active":
                self._request_frames()

    def _tick_housekeeping(self, now: float) -> None:
        if self.recorder is not None:
            self.recorder.maybe_write()
        self._publish(now)
        self._check_pacing_alarm()
        if now - self._limits_checked > 0.1:
            self._limits_checked = now
            self._check_limits()

    _limits_checked = 0.0

    def _check_limits(self) -> None:
        """Alarms while the aircraft is beyond its profile's Vne, Mmo or stall angle."""
        limits = getattr(self.source, "limits", None)
        if limits is None:
            return
        lim = limits()
        s = dict(zip(self.source.signal_names, self.source.current().tolist()))
        checks = (
            (
                "overspeed",
                s["cas_mps"] > lim["vne_mps"],
                f"CAS {s['cas_mps'] / MPS_PER_KT:.0f} kt above Vne {lim['vne_mps'] / MPS_PER_KT:.0f} kt",
            ),
            ("mach", s["mach"] > lim["mmo"], f"Mach {s['mach']:.2f} above Mmo {lim['mmo']:.2f}"),
            (
                "stall",
                s["alpha_rad"] > lim["stall_alpha_rad"],
                f"angle of attack {s['alpha_rad'] * DEG_PER_RAD:.1f} deg beyond "
                f"the stall angle {lim['stall_alpha_rad'] * DEG_PER_RAD:.1f} deg",
            ),
        )
        for alarm_id, exceeded, message in checks:
            if exceeded and alarm_id not in self.alarms:
                self.raise_alarm(alarm_id, "warning", message)
                self.emit_event("limit", message)
            elif not exceeded and alarm_id in self.alarms:
                self.clear_alarm(alarm_id)

    def _poll_inputs(self) -> None:
        if self.joystick is None:
            return
        changed = self.joystick.poll(self)
        if changed:
            self.apply_controls()

    def apply_controls(self) -> None:
        """Push the effective pilot inputs into the source (engine only)."""
        values, self.control_sources = self.controls.effective()
        sim = getattr(self.source, "sim", None)
        if sim is None:
            return
        pilot = {k: values[k] for k in ("stick_pitch", "stick_roll", "pedal") if k in values}
        if pilot:
            sim.set_pilot(**{k: float(v) for k, v in pilot.items()})  # type: ignore[arg-type]
        if "throttle" in values:
            thr = values["throttle"]
            sim.set_throttle(thr if isinstance(thr, list) and len(thr) > 1 else (thr[0] if isinstance(thr, list) else thr))
        self.source.refresh()  # type: ignore[attr-defined]

    _overruns_seen = 0
    _pacing_alarm_since = 0.0

    def _check_pacing_alarm(self) -> None:
        o = self.pacer.stats.overruns
        if o > self._overruns_seen:
            self._overruns_seen = o
            self._pacing_alarm_since = time.monotonic()
            if "pacing" not in self.alarms:
                self.raise_alarm("pacing", "warning", f"frame overrun: the loop fell behind wall time ({o} so far)")
        elif "pacing" in self.alarms and time.monotonic() - self._pacing_alarm_since > 5.0:
            self.clear_alarm("pacing")

    # ================================================================ publishing
    def _request_frames(self) -> None:
        for s in self.sessions:
            s.next_frame_at = 0.0

    def _publish(self, now: float) -> None:
        due = [s for s in self.sessions if s.greeted and s.frames_hz > 0.0 and now >= s.next_frame_at]
        if not due:
            return
        row = self.source.current()
        values = dict(zip(self.source.signal_names, row.tolist()))
        self.seq += 1
        common = self._frame_header()
        for s in due:
            period = 1.0 / s.frames_hz
            s.next_frame_at = max(s.next_frame_at + period, now + 0.5 * period) if s.next_frame_at else now + period
            frame = dict(common)
            frame["signals"] = values if s.signals is None else {k: values[k] for k in s.signals}
            s.offer_frame(frame)

    def _frame_header(self) -> dict[str, Any]:
        rec = self.recorder
        return {
            "type": "frame",
            "seq": self.seq,
            "t_s": self.source.time_s(),
            "wall_s": time.time(),
            "state": self.run_state(),
            "time_scale": "max" if self.pacer.max_mode else self.pacer.scale,
            "source": self.source.kind,
            "pacing": self.pacer.summary(),
            "recording": {"active": rec is not None, "path": str(rec.path) if rec else None, "rows": rec.rows if rec else 0},
            "controls_source": dict(self.control_sources) or self.controls.effective()[1],
            "alarms": len(self.alarms),
            "failures": self.source.active_failures() if "failures" in self.source.capabilities else [],
            "link": self.link_summary(),
        }

    def link_summary(self) -> dict[str, Any] | None:
        """The X-Plane link's health (version, rate, packet loss, last packet age), if there is one."""
        link = getattr(self.source, "link", None)
        if link is None and self.peers:
            return self.peers[0].stats()
        return link.stats() if link is not None else None

    def run_state(self) -> str:
        if "sim_stopped" in self.alarms:
            return "stopped"
        return "running" if self.pacer.running else "frozen"

    # ================================================================ commands
    def execute(self, session: Session, name: str, args: dict[str, Any], command_id: int) -> dict[str, Any]:
        try:
            result = commands.run(self, name, args, session.role)
        except commands.CommandError as exc:
            return wire.error_reply(command_id, exc.code, exc.message)
        except SimError as exc:
            return wire.error_reply(command_id, wire.SIM_ERROR, str(exc))
        except Exception as exc:  # noqa: BLE001 - a bug must not take the daemon down
            log.exception("command %s failed", name)
            return wire.error_reply(command_id, wire.INTERNAL, f"internal error in {name}: {type(exc).__name__}: {exc}")
        spec = commands.REGISTRY[name]
        if spec.role == "instructor" and not args.get("preview"):  # a preview changes nothing
            self.emit_event("command", f"{name}{_args_text(args)} applied ({session.label})", command=name, args=args, client=session.label)
            self.publish_source_events()
            self._request_frames()
        return wire.ok_reply(command_id, result)

    def discontinuity(self) -> None:
        """The state jumped (reset, trim, recall, seek): re-anchor pacing, publish at once."""
        if self._loop is not None:
            self.pacer.anchor(self._loop.time())
        self._request_frames()

    # ================================================================ events and alarms
    def emit_event(self, kind: str, message: str, *, t_s: float | None = None, **data: Any) -> dict[str, Any]:
        t = self.source.time_s() if t_s is None else t_s
        event = {"type": "event", "t_s": t, "wall_s": time.time(), "kind": kind, "message": message, "data": data}
        self.events.append(event)
        del self.events[:-MAX_EVENTS]
        for s in self.sessions:
            if s.want_events:
                s.send(event)
        if self.recorder is not None:
            self.recorder.event(event)
        log.log(logging.DEBUG if kind == "client" else logging.INFO, "event: %s", message)
        return event

    def raise_alarm(self, alarm_id: str, severity: str, message: str) -> None:
        alarm = {
            "type": "alarm",
            "id": alarm_id,
            "severity": severity,
            "message": message,
            "active": True,
            "t_s": self.source.time_s(),
            "wall_s": time.time(),
        }
        self.alarms[alarm_id] = alarm
        for s in self.sessions:
            if s.want_alarms:
                s.send(alarm)
        self.emit_event("alarm", f"alarm {alarm_id}: {message}", alarm=alarm_id, severity=severity)

    def clear_alarm(self, alarm_id: str) -> None:
        alarm = self.alarms.pop(alarm_id, None)
        if alarm is None:
            return
        cleared = dict(alarm, active=False, t_s=self.source.time_s(), wall_s=time.time())
        for s in self.sessions:
            if s.want_alarms:
                s.send(cleared)
        self.emit_event("alarm", f"alarm {alarm_id} cleared", alarm=alarm_id)

    def active_alarms(self) -> list[dict[str, Any]]:
        return list(self.alarms.values())

    # ================================================================ recording
    def start_recording(self, path: Path | None, rate_hz: float | None) -> dict[str, Any]:
        if self.recorder is not None:
            raise commands.CommandError(wire.UNAVAILABLE, f"already recording to {self.recorder.path}")
        every = 1 if not rate_hz else max(1, round(1.0 / (rate_hz * self.source.dt)))
        if path is None:
            stamp = time.strftime("%Y%m%d-%H%M%S")
            name = self.source.describe().get("profile", {}).get("name", self.source.kind)
            path = self.record_dir / f"{name}-{stamp}.csv"
        meta = {
            "command": "ftelab daemon",
            "catalogue": self.source.describe(),
            "dt_s": self.source.dt,
            "rate_hz": 1.0 / (every * self.source.dt),
            "t_start_s": self.source.time_s(),
        }
        try:
            self.recorder = DaemonRecorder(path, self.source.signal_names, every=every, meta=meta)
        except OSError as exc:
            raise commands.CommandError(wire.BAD_ARGS, f"cannot record to {path}: {exc}") from None
        self.recorder.add(self.source.current()[None, :])
        self.emit_event("recording", f"recording started: {path}", path=str(path))
        return {"path": str(path), "rate_hz": 1.0 / (every * self.source.dt)}

    def stop_recording(self) -> dict[str, Any]:
        if self.recorder is None:
            raise commands.CommandError(wire.UNAVAILABLE, "not recording")
        rec = self.recorder
        self.emit_event("recording", f"recording stopped: {rec.path}", path=str(rec.path))
        self.recorder = None
        return rec.close(t_end_s=self.source.time_s())

    # ================================================================ descriptions
    def catalogue(self) -> dict[str, Any]:
        cat = self.source.describe()
        cat["commands"] = commands.catalogue_entries()
        cat["capabilities"] = sorted(self.source.capabilities)
        cat["controls"] = ["stick_pitch", "stick_roll", "pedal", "throttle"]
        cat["daemon"] = {"version": __version__, "protocol": wire.PROTOCOL_VERSION, "frame_hz": self.frame_hz, "roles": list(wire.ROLES)}
        return cat

    def welcome(self, session: Session) -> dict[str, Any]:
        return {
            "type": "welcome",
            "protocol": wire.PROTOCOL_VERSION,
            "role": session.role,
            "daemon": __version__,
            "catalogue": self.catalogue(),
        }

    def status(self) -> dict[str, Any]:
        rec = self.recorder
        return {
            "state": self.run_state(),
            "t_s": self.source.time_s(),
            "time_scale": "max" if self.pacer.max_mode else self.pacer.scale,
            "source": self.source.kind,
            "description": self.describe_source(),
            "pacing": self.pacer.summary(),
            "recording": {"active": rec is not None, "path": str(rec.path) if rec else None, "rows": rec.rows if rec else 0},
            "clients": [
                {
                    "name": s.label,
                    "role": s.role,
                    "frames_hz": s.frames_hz,
                    "frames_sent": s.frames_sent,
                    "frames_dropped": s.frames_dropped,
                }
                for s in self.sessions
                if s.greeted
            ],
            "alarms": self.active_alarms(),
            "snapshots": sorted(self.snapshots),
            "controls_source": self.controls.effective()[1],
            "uptime_s": time.time() - self.started_wall,
            "loading": self.source.loading_state() if "loading" in self.source.capabilities else None,
            "failures": self.source.failure_listing() if "failures" in self.source.capabilities else None,
            "weather": self.source.weather_state() if "weather" in self.source.capabilities else None,
            "link": self.link_summary(),
        }


def _args_text(args: dict[str, Any], limit: int = 120) -> str:
    """`` shape=doublet, amplitude=0.0349`` for an event message (numbers to 4 significant digits)."""
    if not args:
        return ""
    parts = [f"{k}={v:.4g}" if isinstance(v, float) else f"{k}={v}" for k, v in args.items()]
    text = " " + ", ".join(parts)
    return text if len(text) <= limit else text[: limit - 1] + "…"
