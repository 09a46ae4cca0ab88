"""Daemon benchmark: CPU, pacing, command latency and memory of a real ``ftelab daemon`` process.

Prints (does not judge):

* the daemon's CPU share of one core at real time, with 1 and with 8 clients subscribed at 30 Hz,
  and with 1 client while turbulence, a wind shear and a failure are active;
* frame overruns and pacing jitter (p50/p99) over the measurement;
* the latency from a command to the first frame that reflects it (p50/p99);
* the daemon's resident memory at the start and after the long run (default 10 minutes).

Goals (daemon issue): 8 clients at <= 15 % of one core, zero overruns, command latency p99 under two
publish intervals (66 ms at 30 Hz), flat memory.  Run: ``python benchmarks/bench_daemon.py
[--window S] [--long-min M]`` (``--quick`` = 15 s windows and a 1-minute long run).
"""

from __future__ import annotations

import argparse
import asyncio
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from ftelab.client import AsyncClient, Client, ClientError  # noqa: E402

HZ = os.sysconf("SC_CLK_TCK")


def cpu_s(pid: int) -> float:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / HZ


def rss_mb(pid: int) -> float:
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    return float("nan")


def start_daemon(sock: Path) -> subprocess.Popen[bytes]:
    env = dict(os.environ, FTELAB_SOCKET=str(sock), SDL_VIDEODRIVER="dummy")
    proc = subprocess.Popen(
        [sys.executable, "-m", "ftelab", "daemon", "f16", "--no-joystick"],
        env=env,
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    t_end = time.monotonic() + 300
    while time.monotonic() < t_end:
        try:
            Client.connect(sock, timeout=2.0).close()
            return proc
        except ClientError:
            time.sleep(0.2)
    raise SystemExit("daemon did not start")


async def clients_window(sock: Path, n: int, window: float, pid: int) -> tuple[float, int]:
    """CPU share of the daemon while ``n`` clients read frames at 30 Hz for ``window`` s."""
    cs = [await AsyncClient.connect(sock, client=f"bench{i}") for i in range(n)]
    for c in cs:
        await c.subscribe(frames_hz=30.0, events=False, alarms=False)
    received = [0] * n

    async def reader(i: int, c: AsyncClient) -> None:
        while True:
            await c.next_frame()
            received[i] += 1

    tasks = [asyncio.create_task(reader(i, c)) for i, c in enumerate(cs)]
    await asyncio.sleep(1.0)
    c0 = cpu_s(pid)
    t0 = time.monotonic()
    received[:] = [0] * n
    await asyncio.sleep(window)
    share = (cpu_s(pid) - c0) / (time.monotonic() - t0)
    for t in tasks:
        t.cancel()
    for c in cs:
        await c.close()
    return share, sum(received)


async def latency(sock: Path, samples: int) -> list[float]:
    """Seconds from sending a throttle command to the first frame showing it."""
    c = await AsyncClient.connect(sock, role="instructor", client="bench-latency")
    await c.subscribe(frames_hz=30.0, signals=["throttle_cmd"], events=False, alarms=False)
    out = []
    for k in range(samples):
        value = 0.2 + 0.001 * (k % 100)
        t0 = time.perf_counter()
        await c.command("controls", throttle=[value])
        while True:
            f = await c.next_frame()
            if abs(f["signals"]["throttle_cmd"] - value) < 1e-12:
                out.append(time.perf_counter() - t0)
                break
        await asyncio.sleep(0.05)
    await c.command("controls", release=True)
    await c.close()
    return out


def pct(xs: list[float], q: float) -> float:
    s = sorted(xs)
    return s[min(len(s) - 1, int(q * len(s)))]


async def main_async(args: argparse.Namespace) -> None:
    tmp = Path(tempfile.mkdtemp(prefix="ftelab-bench-"))
    sock = tmp / "d.sock"
    proc = start_daemon(sock)
    pid = proc.pid
    try:
        print(f"ftelab daemon benchmark: F-16 in real time, 120 Hz physics, frames at 30 Hz (pid {pid})")
        rss0 = rss_mb(pid)
        for n in (1, 8):
            share, frames = await clients_window(sock, n, args.window, pid)
            print(
                f"  {n} client{'s' if n > 1 else ' '} at 30 Hz: daemon CPU {100 * share:5.1f} % of one "
                f"core over {args.window:.0f} s ({frames / args.window / n:.1f} frames/s per client)"
            )
        with Client.connect(sock, role="instructor") as c:
            c.command(
                "weather",
                weather={
                    "surface": {"from_deg": 220, "speed_kt": 10},
                    "layers": [{"alt_ft": 30000, "from_deg": 250, "speed_kt": 40}],
                    "turbulence": {"intensity": "moderate", "seed": 1},
                },
            )
            c.command("fail", id="pitot", mode="blocked")
        share, frames = await clients_window(sock, 1, args.window, pid)
        print(
            "  1 client, moderate turbulence + wind shear + a failure active: daemon "
            f"CPU {100 * share:5.1f} % of one core (the per-step weather/failure path)"
        )
        with Client.connect(sock, role="instructor") as c:
            c.command("failure_clear_all")
            c.command("weather_preset", name="calm")
        lat = await latency(sock, args.samples)
        print(
            f"  command -> first frame showing it: p50 {1e3 * pct(lat, 0.5):.1f} ms, p99 "
            f"{1e3 * pct(lat, 0.99):.1f} ms over {len(lat)} commands (two publish intervals = 66.7 ms)"
        )
        with Client.connect(sock) as c:
            p = c.command("status")["pacing"]
        print(
            f"  pacing so far: {p['overruns']} overruns in {p['ticks']} ticks, jitter "
            f"p50 {p['jitter_p50_ms']:.2f} ms, p99 {p['jitter_p99_ms']:.2f} ms"
        )
        c8 = [await AsyncClient.connect(sock, client=f"long{i}") for i in range(8)]
        for c in c8:
            await c.subscribe(frames_hz=30.0, events=False, alarms=False)
        mem = []
        t_end = time.monotonic() + 60.0 * args.long_min
        while time.monotonic() < t_end:
            for c in c8:
                await c.next_frame()
            if not mem or time.monotonic() - mem[-1][0] > 60.0:
                mem.append((time.monotonic(), rss_mb(pid)))
                print(f"  ... {len(mem) - 1} of {args.long_min:g} min, RSS {mem[-1][1]:.1f} MB", flush=True)
        with Client.connect(sock) as c:
            p = c.command("status")["pacing"]
        print(
            f"  after {args.long_min:g} min with 8 clients: RSS {rss0:.1f} MB at start, "
            f"{mem[1][1] if len(mem) > 1 else mem[0][1]:.1f} MB after 1 min, {rss_mb(pid):.1f} MB at the end"
        )
        print(
            f"  pacing over the whole run: {p['overruns']} overruns in {p['ticks']} ticks, "
            f"jitter p50 {p['jitter_p50_ms']:.2f} ms, p99 {p['jitter_p99_ms']:.2f} ms"
        )
        for c in c8:
            await c.close()
    finally:
        proc.terminate()
        proc.wait(10)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--window", type=float, default=60.0, help="CPU measurement window per client count, s")
    ap.add_argument("--long-min", type=float, default=10.0, help="length of the memory run, minutes")
    ap.add_argument("--samples", type=int, default=200, help="commands for the latency figure")
    ap.add_argument("--quick", action="store_true", help="15 s windows, a 1-minute long run, 60 latency samples")
    args = ap.parse_args()
    if args.quick:
        args.window, args.long_min, args.samples = 15.0, 1.0, 60
    asyncio.run(main_async(args))


if __name__ == "__main__":
    main()
