"""``ftelab daemon``: start the simulation daemon in the foreground (logs to stderr)."""

from __future__ import annotations

import argparse
import logging
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING, Literal

if TYPE_CHECKING:
    from ftelab.daemon.capabilities import Source
    from ftelab.daemon.visual import VisualStream
    from ftelab.daemon.xplane_source import XPlaneSource

log = logging.getLogger("ftelab.daemon")


def add_parser(sub: "argparse._SubParsersAction[argparse.ArgumentParser]") -> None:
    p = sub.add_parser(
        "daemon",
        help="run the simulation daemon (real-time loop, socket for consoles and ftelab ctl)",
        description="Fly PROFILE in real time (trimmed at its cruise condition unless the scenario says otherwise) "
        "and serve it on a local socket to consoles, 'ftelab ctl' and scripts.",
    )
    p.add_argument("profile", nargs="?", default="f16", metavar="PROFILE", help="profile path or bundled name (default f16)")
    p.add_argument("--scenario", metavar="FILE.toml", help="scenario file")
    p.add_argument("--socket", metavar="PATH", help="socket path (default $XDG_RUNTIME_DIR/ftelab/daemon.sock, or $FTELAB_SOCKET)")
    p.add_argument("--dt", type=float, metavar="S", help="physics time step (default 1/120 s)")
    p.add_argument(
        "--attitude",
        choices=("quaternion", "euler"),
        default="quaternion",
        help="attitude integrated as quaternions (default: flies through any attitude) or Euler angles (singular at +/-90 deg pitch)",
    )
    p.add_argument("--frame-rate", type=float, default=30.0, metavar="HZ", help="default frame rate offered to clients (default 30)")
    p.add_argument("--time-scale", default="1", metavar="X", help="simulated seconds per wall second, or 'max' (default 1)")
    p.add_argument("--frozen", action="store_true", help="start frozen")
    p.add_argument("--record", action="store_true", help="start recording at once")
    p.add_argument(
        "--record-dir",
        metavar="DIR",
        default=os.environ.get("FTELAB_RECORD_DIR", "recordings"),
        help="where every recording and the session test log go (default $FTELAB_RECORD_DIR, or ./recordings)",
    )
    p.add_argument("--replay", metavar="FILE.csv", help="serve a recording instead of flying (pause, seek, time scale work)")
    p.add_argument("--tcp-port", type=port_number, metavar="PORT", help="also listen on 127.0.0.1:PORT (needs the token; off by default)")
    p.add_argument("--tcp-token", metavar="TOKEN", help="the TCP token (default: random, written to tcp-token beside the socket)")
    p.add_argument("--joystick-map", metavar="FILE.toml", help="joystick axis/button mapping (see docs/joystick.md)")
    p.add_argument("--no-joystick", action="store_true", help="do not look for joysticks")
    x = p.add_argument_group("X-Plane (docs/xplane.md)")
    x.add_argument(
        "--source", choices=("engine", "xplane"), default="engine", help="who flies: our equations (default) or X-Plane's own flight model"
    )
    x.add_argument("--visual", choices=("xplane",), help="stream our aircraft to X-Plane, which only draws (its physics off)")
    x.add_argument("--host", metavar="HOST", help="X-Plane's address (default: found by its beacon)")
    x.add_argument("--port", type=port_number, metavar="PORT", help="X-Plane's UDP port (default 49000 with --host)")
    x.add_argument("--xplane-version", default="auto", choices=("auto", "10", "11", "12"), help="X-Plane version (default: detected)")
    x.add_argument("--xplane-timeout", type=float, default=10.0, metavar="S", help="how long to look for X-Plane at start (default 10 s)")
    p.set_defaults(handler=cmd_daemon)


def port_number(text: str) -> int:
    """A TCP/UDP port argument: an integer in 1..65535."""
    try:
        port = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"a port must be an integer in 1..65535, got {text!r}") from None
    if not 1 <= port <= 65535:
        raise argparse.ArgumentTypeError(f"a port must be within 1..65535, got {port}")
    return port


def cmd_daemon(args: argparse.Namespace) -> int:
    import asyncio  # here, not at the top: ftelab --help and the other commands do not need it

    from ftelab.daemon import handlers  # noqa: F401 - registers the commands
    from ftelab.daemon.app import Daemon
    from ftelab.daemon.listen import StartupError
    from ftelab.daemon.schema import CommandError
    from ftelab.daemon.sources import EngineSource, ReplaySource
    from ftelab.paths import PathError, socket_path
    from ftelab.warmup import ensure_compiled
    from sim_core.errors import SimError
    from sim_core.scenario import Scenario, load_scenario

    logging.getLogger().setLevel(logging.INFO if not args.verbose else logging.DEBUG)
    try:
        scale: float | None = None if args.time_scale == "max" else float(args.time_scale)
    except ValueError:
        raise SimError(f"--time-scale must be a number or 'max', got {args.time_scale!r}") from None
    if scale is not None and not 0.01 <= scale <= 1000.0:
        raise SimError(f"--time-scale must be within 0.01..1000, got {scale:g}")
    if not 0.1 <= args.frame_rate <= 1000.0:
        raise SimError(f"--frame-rate must be within 0.1..1000 Hz, got {args.frame_rate:g}")
    version: int | Literal["auto"] = "auto" if args.xplane_version == "auto" else int(args.xplane_version)
    port = args.port if args.port is not None else (49000 if args.host else None)
    if args.source == "xplane" and (args.replay or args.visual or args.scenario or args.profile != "f16"):
        raise SimError("--source xplane flies X-Plane's aircraft: it does not combine with a PROFILE, --replay, --visual or --scenario")
    if args.visual and args.replay:
        raise SimError("--visual xplane streams our own equations: it does not combine with --replay")
    if args.source != "xplane" and not args.visual and (args.host or args.port is not None or args.xplane_version != "auto"):
        raise SimError("--host, --port and --xplane-version need --source xplane or --visual xplane")
    visual: VisualStream | None = None
    xplane: XPlaneSource | None = None
    source: Source
    if args.source == "xplane":
        from ftelab.daemon.xplane_source import XPlaneSource

        source = xplane = XPlaneSource(host=args.host, port=port, version=version)
    elif args.replay:
        source = ReplaySource(Path(args.replay))
    else:
        ensure_compiled(lambda msg: print(msg, file=sys.stderr, flush=True))
        scenario = load_scenario(args.scenario) if args.scenario else Scenario()
        source = EngineSource(args.profile, scenario, dt=args.dt, attitude=args.attitude)
        if args.visual:
            from ftelab.daemon.visual import VisualStream

            visual = VisualStream(host=args.host, port=port, version=version)
    joystick = None
    if not args.no_joystick and not args.replay and args.source == "engine":
        from ftelab.inputs.joystick import JoystickInput

        joystick = JoystickInput.create(Path(args.joystick_map) if args.joystick_map else None)
    path = socket_path(args.socket)
    daemon = Daemon(
        source,
        socket_path=path,
        frame_hz=args.frame_rate,
        tcp_port=args.tcp_port,
        tcp_token=args.tcp_token,
        record_dir=Path(args.record_dir),
        joystick=joystick,
    )
    if args.frozen:
        daemon.pacer.running = False
    if scale != 1.0:
        daemon.pacer.set_scale(scale, 0.0)

    async def main() -> int:
        try:
            daemon.prepare_socket()  # refuse early (another daemon, a bad directory) before looking for X-Plane
        except (StartupError, PathError, OSError) as exc:
            print(f"ftelab: error: {exc}", file=sys.stderr)
            return 1
        from xplane.errors import XPlaneError

        try:
            if xplane is not None:
                print(
                    f"ftelab daemon: looking for X-Plane{f' at {args.host}:{port}' if args.host else ' (beacon)'} ...",
                    file=sys.stderr,
                    flush=True,
                )
                await xplane.start(timeout_s=args.xplane_timeout)
                xplane.attach(daemon.alarms)
            if visual is not None:
                await visual.start(daemon, timeout_s=args.xplane_timeout)
                daemon.peers.append(visual)
        except (XPlaneError, OSError) as exc:
            print(f"ftelab: error: X-Plane: {exc}", file=sys.stderr)
            for peer in (xplane, visual):
                if peer is not None:
                    await peer.link.close()
            return 1
        try:
            await daemon.listen()  # everything bound (and cleaned up on failure) before the banner
        except (StartupError, PathError, OSError) as exc:
            print(f"ftelab: error: {exc}", file=sys.stderr)
            for peer in (xplane, visual):
                if peer is not None:
                    await peer.link.close()
            return 1
        daemon.open_session_log()  # before --record's recording, so the log has it
        if args.record:
            try:
                daemon.recording.start(None, None)
            except CommandError as exc:
                print(f"ftelab: error: --record: {exc.message}", file=sys.stderr)
                daemon.unlisten()
                for peer in (xplane, visual):
                    if peer is not None:
                        await peer.link.close()
                return 1
        log.info(
            "serving %s on %s (%s, frames %g Hz%s)",
            daemon.describe_source(),
            path,
            source.kind,
            args.frame_rate,
            f", TCP 127.0.0.1:{args.tcp_port}" if args.tcp_port else "",
        )
        print(f"ftelab daemon: {daemon.describe_source()} on {path}; stop with Ctrl-C", file=sys.stderr, flush=True)
        return await daemon.serve()

    return asyncio.run(main())
