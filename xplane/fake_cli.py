"""``ftelab xplane-fake``: run the fake X-Plane (:mod:`xplane.fake`) in the foreground, logging to
stderr what it does (subscriptions, writes, failures, weather, loading, visual mode), until
SIGINT or SIGTERM."""

from __future__ import annotations

import argparse
import logging
import signal
import sys
from typing import Any

from xplane import facts

log = logging.getLogger("xplane.fake")


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "xplane-fake",
        help="run a fake X-Plane 10/11/12 on UDP (our engine flies its aircraft)",
        description="A stand-in for X-Plane on its native UDP protocol (RREF, DREF, VEHX, BECN ...) with the chosen "
        "version's header quirks and datarefs; our own engine flies its aircraft, trimmed in cruise, and takes the "
        "failure, weather and loading datarefs written to it.  Stop it with Ctrl-C.",
    )
    p.add_argument("--version", dest="xp_version", type=int, choices=facts.VERSIONS, default=12, help="X-Plane version to be (default 12)")
    p.add_argument("--port", type=int, default=facts.fact("receive_port"), help="UDP port to receive on (default 49000; 0 = any free one)")
    p.add_argument("--host", help="address to bind (default 127.0.0.1, or 0.0.0.0 with --beacon: a beacon is for the network)")
    p.add_argument("--profile", default="c310", metavar="PROFILE", help="aircraft profile its flight model flies (default c310)")
    p.add_argument("--beacon", action="store_true", help="multicast X-Plane's beacon (BECN) as X-Plane does")
    p.add_argument("--beacon-port", type=int, metavar="PORT", help="also send the beacon to 127.0.0.1:PORT (unicast)")
    p.add_argument(
        "--origin", nargs=2, type=float, default=(0.0, 0.0), metavar=("LAT_DEG", "LON_DEG"), help="lat/lon of its flat-earth origin"
    )
    p.add_argument("--rate-limit-hz", type=float, default=99.0, help="highest RREF rate it answers (default 99; at most its frame rate)")
    p.add_argument("--frame-hz", type=float, default=60.0, help="its frame rate (default 60)")
    p.set_defaults(handler=cmd_xplane_fake)


def cmd_xplane_fake(args: argparse.Namespace) -> int:
    import asyncio  # here, not at the top: ftelab --help does not need it

    from sim_core.errors import SimError
    from xplane.errors import XPlaneError

    level = logging.DEBUG if getattr(args, "verbose", False) else logging.INFO
    if not logging.getLogger().handlers:  # run on its own (ftelab's main configures logging first)
        logging.basicConfig(format="%(asctime)s %(levelname)s %(name)s: %(message)s")
    logging.getLogger().setLevel(level)
    if not 1.0 <= args.frame_hz <= 1000.0 or not 0.0 < args.rate_limit_hz <= 1000.0:
        print("ftelab: error: --frame-hz must be within 1..1000 and --rate-limit-hz within 0..1000", file=sys.stderr)
        return 2
    try:
        return asyncio.run(_run(args))
    except (XPlaneError, SimError) as exc:
        print(f"ftelab: error: {exc}", file=sys.stderr)
        return 1


async def _run(args: argparse.Namespace) -> int:
    import asyncio

    from xplane.fake import FakeXPlane

    host = args.host or ("0.0.0.0" if args.beacon else "127.0.0.1")
    fake = FakeXPlane(
        version=args.xp_version, port=args.port, host=host, profile=args.profile, beacon_port=args.beacon_port,
        beacon_multicast=args.beacon, rate_limit_hz=args.rate_limit_hz, frame_hz=args.frame_hz,
        origin_lat_deg=args.origin[0], origin_lon_deg=args.origin[1],
    )  # fmt: skip
    loop = asyncio.get_running_loop()
    stop = asyncio.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        try:
            loop.add_signal_handler(sig, stop.set)
        except (NotImplementedError, RuntimeError):  # pragma: no cover - not on this platform
            pass
    await fake.start()
    beacon = " and its beacon" if args.beacon or args.beacon_port else ""
    log.info("fake X-Plane %d listening on %s:%d%s; Ctrl-C stops it", args.xp_version, host, fake.port, beacon)
    try:
        await stop.wait()
    finally:
        log.info(
            "stopping: %d RREF subscriptions open, %d replies sent, %d garbage datagrams",
            len(fake.subscriptions),
            fake.replies_sent,
            fake.garbage,
        )
        await fake.close()
    return 0
