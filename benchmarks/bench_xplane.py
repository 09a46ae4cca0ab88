"""X-Plane link benchmark on loopback: state rate, VEHX rate, jitter and end-to-end latency.

Prints (does not judge):

* the RREF state rate a client gets from the fake X-Plane when it asks for 60 Hz, with the
  inter-arrival jitter and the loss (replies missing against the rate asked);
* the VEHX rate ``ftelab daemon --visual xplane`` streams (as the fake receives it), with jitter;
* the latency from a state change inside the fake X-Plane (engine 1 fails in its flight model) to
  the first daemon frame a console would receive that shows it (``ftelab daemon --source xplane``),
  p50 and p99.

Goals (X-Plane issue): 60 Hz both ways with no loss on loopback, latency under 50 ms p99.  The fake
runs in this process (so its receive times and state changes can be timed); each daemon is a
separate process, as in the lab.  Run: ``python benchmarks/bench_xplane.py [--seconds S] [--samples N]``.
"""

from __future__ import annotations

import argparse
import asyncio
import os
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ftelab.client import AsyncClient  # noqa: E402
from xplane.codec import decode, encode  # noqa: E402
from xplane.fake import FakeXPlane  # noqa: E402
from xplane.messages import RrefRequest  # noqa: E402


def pct(xs: list[float], q: float) -> float:
    s = sorted(xs)
    return s[min(len(s) - 1, int(q * len(s)))] if s else float("nan")


def rate_line(times: list[float], asked: float) -> str:
    if len(times) < 3:
        return "too few packets"
    gaps = [b - a for a, b in zip(times, times[1:])]
    span = times[-1] - times[0]
    rate = (len(times) - 1) / span
    loss = max(0.0, 100.0 * (1.0 - rate / asked))
    p50, p99 = 1e3 * statistics.median(gaps), 1e3 * pct(gaps, 0.99)
    return (
        f"{rate:6.1f} Hz (asked {asked:g}), loss {loss:4.1f} %, interval p50 {p50:.1f} ms, p99 {p99:.1f} ms, max {1e3 * max(gaps):.1f} ms"
    )


async def rref_rate(fake: FakeXPlane, seconds: float) -> list[float]:
    """A raw UDP client asking the fake for one dataref at 60 Hz: the reply arrival times."""
    loop = asyncio.get_running_loop()
    times: list[float] = []

    class P(asyncio.DatagramProtocol):
        def datagram_received(self, data: bytes, addr: object) -> None:
            try:
                decode(data, direction="from_xplane")
            except Exception:  # noqa: BLE001 - count only what decodes
                return
            times.append(time.monotonic())

    transport, _ = await loop.create_datagram_endpoint(P, local_addr=("127.0.0.1", 0))
    req = RrefRequest(60, 1, "sim/flightmodel/position/elevation")
    transport.sendto(encode(req), ("127.0.0.1", fake.port))
    await asyncio.sleep(1.0)  # settle
    times.clear()
    await asyncio.sleep(seconds)
    transport.sendto(encode(RrefRequest(0, 1, "sim/flightmodel/position/elevation")), ("127.0.0.1", fake.port))
    transport.close()
    return list(times)


def start_daemon(sock: Path, *args: str) -> subprocess.Popen[bytes]:
    env = dict(os.environ, FTELAB_SOCKET=str(sock))
    return subprocess.Popen([sys.executable, "-m", "ftelab", "daemon", *args, "--socket", str(sock), "--no-joystick"], env=env, cwd=ROOT,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip


async def wait_socket(sock: Path, timeout: float = 60.0) -> None:
    t_end = time.monotonic() + timeout
    while time.monotonic() < t_end:
        if sock.exists():
            try:
                c = await AsyncClient.connect(sock)
                await c.close()
                return
            except Exception:  # noqa: BLE001 - not up yet
                pass
        await asyncio.sleep(0.2)
    raise RuntimeError(f"no daemon on {sock}")


async def vehx_rate(fake: FakeXPlane, tmp: Path, seconds: float) -> list[float]:
    """``ftelab daemon c310 --visual xplane`` streaming to the fake: the VEHX arrival times."""
    times: list[float] = []
    handle = fake.handle_datagram

    def timed(data: bytes, addr: tuple[str, int]) -> None:
        if data[:4] == b"VEHX":
            times.append(time.monotonic())
        handle(data, addr)

    fake.handle_datagram = timed  # type: ignore[method-assign]
    sock = tmp / "visual.sock"
    proc = start_daemon(
        sock, "c310", "--visual", "xplane", "--host", "127.0.0.1", "--port", str(fake.port), "--xplane-version", str(fake.version)
    )
    try:
        await wait_socket(sock)
        await asyncio.sleep(1.0)
        times.clear()
        await asyncio.sleep(seconds)
        return list(times)
    finally:
        proc.terminate()
        proc.wait(10)
        fake.handle_datagram = handle  # type: ignore[method-assign]


async def latency(fake: FakeXPlane, tmp: Path, samples: int) -> list[float]:
    """Fail / clear engine 1 inside the fake's flight model; time the first daemon frame showing it."""
    sock = tmp / "source.sock"
    proc = start_daemon(sock, "--source", "xplane", "--host", "127.0.0.1", "--port", str(fake.port))
    out: list[float] = []
    try:
        await wait_socket(sock)
        c = await AsyncClient.connect(sock, client="bench-xplane")
        await c.subscribe(frames_hz=120.0, signals=["thrust_1_n"], events=False, alarms=False)
        await asyncio.sleep(1.0)
        for k in range(samples):
            failing = k % 2 == 0
            if failing:
                fake.sim.fail({"id": "engine.1", "mode": "flameout"})
            else:
                fake.sim.clear_failure("engine.1")
            t0 = time.monotonic()
            while True:
                f = await c.next_frame()
                thrust = f["signals"]["thrust_1_n"]
                if (thrust == 0.0) == failing:
                    out.append(time.monotonic() - t0)
                    break
                if time.monotonic() - t0 > 2.0:
                    break
            await asyncio.sleep(0.1 if failing else 0.6)  # let the thrust come back
        await c.close()
    finally:
        proc.terminate()
        proc.wait(10)
    return out


async def main_async(args: argparse.Namespace) -> None:
    tmp = Path(tempfile.mkdtemp(prefix="ftelab-bench-xp-"))
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    fake = FakeXPlane(version=12, port=port, profile="c310")
    await fake.start()
    try:
        print(f"ftelab X-Plane benchmark: fake X-Plane 12 on 127.0.0.1:{fake.port} (in this process), daemons as separate processes")
        print(f"  RREF state, one dataref at 60 Hz:   {rate_line(await rref_rate(fake, args.seconds), 60.0)}")
        print(f"  VEHX from --visual xplane at 60 Hz: {rate_line(await vehx_rate(fake, tmp, args.seconds), 60.0)}")
        lat = await latency(fake, tmp, args.samples)
        print(
            f"  fake state change -> daemon frame:  p50 {1e3 * pct(lat, 0.5):.1f} ms, p99 "
            f"{1e3 * pct(lat, 0.99):.1f} ms, max {1e3 * max(lat):.1f} ms over {len(lat)} changes (goal p99 < 50 ms)"
        )
    finally:
        await fake.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=10.0, help="measurement window for each rate, s")
    ap.add_argument("--samples", type=int, default=60, help="state changes for the latency figure")
    asyncio.run(main_async(ap.parse_args()))


if __name__ == "__main__":
    main()
