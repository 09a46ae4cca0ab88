"""Soak benchmark: a real ``ftelab daemon`` for minutes under 8 consoles, a churning client and a
stalled reader.

Prints (does not judge), every minute and at the end:

* the frame rate each of the 8 consoles receives (subscribed at 30 Hz, as the console is) and the
  largest gap between two of its frames;
* frame overruns of the physics loop (the daemon's own pacing monitor) and its jitter;
* the daemon's resident memory: after the first minute (everything warmed up) and at the end;
* how many churning clients came and went (connect, subscribe, a few frames, a command, leave);
* what became of the stalled reader (a client that subscribes at 60 Hz and never reads).

Goals (issue 11): no overrun, the consoles at their 30 Hz with no gap much above two frame
intervals, memory flat after the first minute.  Run: ``python benchmarks/bench_soak.py
[--minutes M]`` (default 10; ``--minutes 1`` for a quick look).
"""

from __future__ import annotations

import argparse
import asyncio
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_daemon import rss_mb, start_daemon  # noqa: E402

from ftelab.client import AsyncClient, Client, ClientError  # noqa: E402

CONSOLES = 8
CONSOLE_HZ = 30.0


@dataclass
class Reader:
    """What one console received."""

    frames: int = 0
    gaps: list[float] = field(default_factory=list)
    last: float | None = None

    def saw_frame(self, now: float) -> None:
        if self.last is not None:
            self.gaps.append(now - self.last)
        self.last = now
        self.frames += 1


async def console(sock: Path, i: int, out: Reader) -> None:
    c = await AsyncClient.connect(sock, client=f"soak-console-{i}")
    await c.subscribe(frames_hz=CONSOLE_HZ, events=True, alarms=True)
    try:
        while True:
            await c.next_frame()
            out.saw_frame(time.monotonic())
    finally:
        await c.close()


async def churn(sock: Path, counts: dict[str, int]) -> None:
    """A client that keeps arriving and leaving: connect, subscribe, three frames, status, close."""
    while True:
        try:
            c = await AsyncClient.connect(sock, client="soak-churn")
            await c.subscribe(frames_hz=60.0)
            for _ in range(3):
                await c.next_frame()
            await c.command("status")
            await c.close()
            counts["ok"] += 1
        except (ClientError, OSError) as exc:
            counts["failed"] += 1
            print(f"  churn client failed: {exc}", flush=True)
        await asyncio.sleep(0.2)


async def stalled(sock: Path, state: dict[str, str]) -> None:
    """Subscribe at 60 Hz, then never read: the daemon must shed it without slowing the others."""
    try:
        c = await AsyncClient.connect(sock, client="soak-stalled")
        await c.subscribe(frames_hz=60.0)
        state["state"] = "subscribed, not reading"
        await asyncio.Event().wait()  # holds the connection open; asyncio stops reading once its buffer is full
    except (ClientError, OSError) as exc:
        state["state"] = f"dropped by the daemon: {exc}"


def pacing(sock: Path) -> dict[str, float]:
    with Client.connect(sock, client="soak-status") as c:
        p: dict[str, float] = c.command("status")["pacing"]
    return p


def summary(readers: list[Reader], since: list[int], seconds: float) -> str:
    rates = [(r.frames - s) / seconds for r, s in zip(readers, since)]
    worst_gap = max((max(r.gaps) for r in readers if r.gaps), default=float("nan"))
    return f"consoles {min(rates):.2f}..{max(rates):.2f} frames/s, largest gap {1e3 * worst_gap:.0f} ms"


async def main_async(minutes: float) -> None:
    tmp = Path(tempfile.mkdtemp(prefix="ftelab-soak-"))
    sock = tmp / "d.sock"
    proc = start_daemon(sock)
    pid = proc.pid
    readers = [Reader() for _ in range(CONSOLES)]
    counts = {"ok": 0, "failed": 0}
    stall = {"state": "connecting"}
    print(f"ftelab soak: F-16 daemon (pid {pid}), {CONSOLES} consoles at {CONSOLE_HZ:g} Hz, churn, a stalled reader, {minutes:g} min")
    tasks = [asyncio.create_task(console(sock, i, r)) for i, r in enumerate(readers)]
    tasks += [asyncio.create_task(churn(sock, counts)), asyncio.create_task(stalled(sock, stall))]
    try:
        t0 = time.monotonic()
        p0 = pacing(sock)
        rss_warm = None
        minute = 0
        since = [0] * CONSOLES
        t_mark = t0
        while time.monotonic() - t0 < 60.0 * minutes:
            await asyncio.sleep(min(60.0, 60.0 * minutes - (time.monotonic() - t0)))
            minute += 1
            now = time.monotonic()
            p = pacing(sock)
            rss = rss_mb(pid)
            if rss_warm is None:
                rss_warm = rss
            print(
                f"  minute {minute}: {summary(readers, since, now - t_mark)}; overruns {p['overruns'] - p0['overruns']:g} "
                f"in {p['ticks'] - p0['ticks']:g} ticks; RSS {rss:.1f} MB; churn {counts['ok']} ok, {counts['failed']} failed; "
                f"stalled reader: {stall['state']}",
                flush=True,
            )
            since = [r.frames for r in readers]
            for r in readers:
                r.gaps.clear()
            t_mark = now
        p = pacing(sock)
        total = time.monotonic() - t0
        print(
            f"  over {total / 60:.1f} min: {p['overruns'] - p0['overruns']:g} overruns in {p['ticks'] - p0['ticks']:g} ticks "
            f"(jitter p50 {p['jitter_p50_ms']:.2f} ms, p99 {p['jitter_p99_ms']:.2f} ms); consoles "
            f"{min(r.frames for r in readers) / total:.2f}..{max(r.frames for r in readers) / total:.2f} frames/s on average; "
            f"RSS {rss_warm:.1f} MB after the first minute, {rss_mb(pid):.1f} MB at the end; "
            f"{counts['ok']} churning clients came and went ({counts['failed']} failed); stalled reader: {stall['state']}"
        )
    finally:
        for t in tasks:
            t.cancel()
        await asyncio.gather(*tasks, return_exceptions=True)
        proc.terminate()
        proc.wait(10)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--minutes", type=float, default=10.0, help="how long to soak (default 10)")
    args = ap.parse_args()
    if not args.minutes > 0:
        ap.error("--minutes must be positive")
    asyncio.run(main_async(args.minutes))


if __name__ == "__main__":
    main()
