"""Compile (or load from numba's on-disk cache) the physics kernel before the real work starts.

The first run on a machine compiles the kernel (about a minute on two cores); later runs load it
from the cache in a fraction of a second.  ``make run`` and ``make test`` compile every entry
point during set-up (``python -m ftelab.warmup``, each part with its time), so that no user
command and no test worker compiles.  A command that finds the cache cold still says what is
happening and counts the seconds (:func:`ensure_compiled`), so a first run never looks hung.
"""

from __future__ import annotations

import sys
import threading
import time
from pathlib import Path
from typing import Callable

_done = False


def _single() -> None:
    """One aircraft: trim, the compiled loop with recorded rows, the signals."""
    from sim_core.simulation import Simulation

    sim = Simulation("f16")
    sim.advance(2, record_every=1)
    sim.signals()


def _stepwise() -> None:
    """One aircraft with a failure active (the step-at-a-time path and the indicated signals)
    and the quaternion attitude."""
    from sim_core.simulation import Simulation

    sim = Simulation("c310", attitude="quaternion")
    sim.fail({"id": "engine.1", "mode": "flameout"})
    sim.advance(2, record_every=1)


def _batch() -> None:
    """Many aircraft at once (the parallel loop)."""
    import numpy as np

    from sim_core.batch import simulate_batch
    from sim_core.simulation import Simulation

    sim = Simulation("f16")
    simulate_batch("f16", np.tile(sim.state, (2, 1)), duration_s=2 * sim.dt, dt=sim.dt)


PARTS: tuple[tuple[str, str, Callable[[], None]], ...] = (
    ("single", "one aircraft (trim, step, signals)", _single),
    ("stepwise", "failures and the quaternion attitude", _stepwise),
    ("batch", "batches of aircraft", _batch),
)
"""Every compiled entry point, reached the way a user's command reaches it."""


def _marker(part: str) -> Path | None:
    """The file that says ``part`` is compiled for the kernel sources of this checkout (the cache
    directory is named after their hash, so a change of the sources means a new directory)."""
    from sim_core.dynamics.jit import CACHE_DIR

    return None if CACHE_DIR is None else CACHE_DIR / f"ready-{part}"


def _mark(part: str) -> None:
    marker = _marker(part)
    if marker is not None:
        try:
            marker.touch()
        except OSError:  # a read-only cache: the next run says "compiling" again, nothing worse
            pass


def ensure_compiled(say: Callable[[str], None]) -> None:
    """Before a command flies one aircraft: if this machine has not compiled the kernel for these
    sources yet, compile it now, saying so and counting the seconds (a first run must not look
    hung).  Once compiled (by ``make``'s set-up or an earlier command) this does nothing: the
    command's own calls load the kernel from the cache."""
    global _done
    marker = _marker("single")
    if _done or (marker is not None and marker.exists()):
        return
    t0 = time.perf_counter()
    stop = threading.Event()
    say("ftelab: compiling the physics kernel (first run of these sources on this machine; it is cached afterwards) ...")

    def ticker() -> None:
        while not stop.wait(5.0):
            say(f"ftelab: ... still compiling, {time.perf_counter() - t0:.0f} s")

    thread = threading.Thread(target=ticker, daemon=True)
    thread.start()
    try:
        _single()
    finally:
        stop.set()
        thread.join()
    _mark("single")
    say(f"ftelab: kernel ready after {time.perf_counter() - t0:.1f} s")
    _done = True


def main() -> int:
    """Compile every part of the kernel, printing each part and its time (set-up step)."""

    def say(text: str) -> None:
        print(text, file=sys.stderr, flush=True)

    t0 = time.perf_counter()
    from sim_core.dynamics.jit import CACHE_DIR

    for i, (name, what, part) in enumerate(PARTS, 1):
        marker = _marker(name)
        if marker is not None and marker.exists():
            say(f"ftelab: kernel [{i}/{len(PARTS)}] {what}: compiled already")
            continue
        t = time.perf_counter()
        done = threading.Event()

        def ticker(label: str = what, start: float = t) -> None:
            while not done.wait(5.0):
                say(f"ftelab:   ... {label}: {time.perf_counter() - start:.0f} s")

        thread = threading.Thread(target=ticker, daemon=True)
        thread.start()
        try:
            part()
        finally:
            done.set()
            thread.join()
        _mark(name)
        say(f"ftelab: kernel [{i}/{len(PARTS)}] {what}: {time.perf_counter() - t:.1f} s")
    say(f"ftelab: physics kernel ready in {time.perf_counter() - t0:.1f} s (cache: {CACHE_DIR})")
    return 0


if __name__ == "__main__":
    sys.exit(main())
