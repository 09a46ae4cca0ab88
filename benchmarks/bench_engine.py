"""Engine benchmark: the F-16 trimmed in cruise, 60 s of simulated time at dt = 1/120.

Prints (does not judge) the single-aircraft real-time factor, the batch throughput in
aircraft-steps per second at N = 1000, the memory of an N = 10 000 batch and, when the optional
``jsbsim`` package is installed (``pip install -e '.[bench]'``, or ``make bench``), JSBSim's own
f16 flying the same 60 s in the same run, with the ratios.  Goals (from the engine issue): single
aircraft at least as fast as JSBSim, batch at least 20x JSBSim's steps per second, N = 10 000 in
under 1 GB, ``ftelab trim f16`` under 2 s once warm.

Run: ``python benchmarks/bench_engine.py [--quick]``.
"""

from __future__ import annotations

import argparse
import resource
import subprocess
import sys
import time

import numpy as np

DT = 1.0 / 120.0
DURATION = 60.0
STEPS = int(round(DURATION / DT))


def best_of(n: int, fn) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def bench_single() -> tuple[float, object]:
    from sim_core.simulation import Simulation

    sim = Simulation("f16")
    snap = sim.snapshot()
    sim.advance(10)  # compile / load the cached kernel

    def run() -> None:
        sim.restore(snap)
        sim.advance(STEPS)

    return best_of(5, run), sim


def bench_batch(n: int, duration: float) -> tuple[float, int]:
    from sim_core.batch import simulate_batch
    from sim_core.simulation import Simulation

    sim = Simulation("f16")
    tr = sim.last_trim
    assert tr is not None
    surf = np.array([tr.elevator_rad, tr.aileron_rad, tr.rudder_rad, 0.0])
    x0 = np.tile(sim.state, (n, 1))
    simulate_batch("f16", x0[:2], duration_s=0.1, surfaces_rad=surf, throttle=tr.throttle[0])  # warm
    t0 = time.perf_counter()
    res = simulate_batch("f16", x0, duration_s=duration, surfaces_rad=surf, throttle=tr.throttle[0])
    wall = time.perf_counter() - t0
    failed = int(np.count_nonzero(res.status))
    return wall, failed


def peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def batch_in_fresh_process(n: int, duration: float) -> tuple[float, float]:
    """Run one batch in a new interpreter (kernel already cached) and report its wall time and
    the process's peak resident memory, so compilation in this process does not count."""
    code = (
        "import sys; sys.path.insert(0, 'benchmarks'); import bench_engine as b; "
        f"t, _ = b.bench_batch({n}, {duration}); print(t, b.peak_rss_mb())"
    )
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True).stdout.split()
    return float(out[0]), float(out[1])


def bench_jsbsim() -> float | None:
    try:
        import jsbsim  # type: ignore[import-not-found]
    except ImportError:
        return None
    fdm = jsbsim.FGFDMExec(None)
    fdm.set_debug_level(0)
    fdm.load_model("f16")
    fdm.set_dt(DT)
    fdm["ic/h-sl-ft"] = 15000.0
    fdm["ic/vt-fps"] = 600.0
    fdm["ic/gamma-deg"] = 0.0
    fdm.run_ic()
    fdm["propulsion/engine/set-running"] = 1
    try:
        fdm["simulation/do_simple_trim"] = 1
    except Exception as exc:  # noqa: BLE001 - JSBSim raises its own TrimFailureError
        print(f"  (JSBSim's trim failed: {exc}; timing the untrimmed flight)")
    t0 = time.perf_counter()
    for _ in range(STEPS):
        fdm.run()
    return time.perf_counter() - t0


def bench_trim_cli() -> float:
    cmd = [sys.executable, "-m", "ftelab", "trim", "f16", "--tas-mps", "153.01", "--alt-m", "0", "--cg-x-mac", "0.35", "--json"]
    subprocess.run(cmd, check=True, capture_output=True)  # warm the cache
    return best_of(3, lambda: subprocess.run(cmd, check=True, capture_output=True))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="shorter batch runs (10 s simulated)")
    args = ap.parse_args()
    batch_s = 10.0 if args.quick else DURATION

    print(f"ftelab engine benchmark: F-16 trimmed at its cruise condition, dt = 1/120 s, {DURATION:.0f} s simulated")
    t_single, sim = bench_single()
    print(
        f"  single aircraft: {t_single * 1e3:8.1f} ms for {STEPS} steps  -> "
        f"{DURATION / t_single:8.0f}x real time ({STEPS / t_single:,.0f} steps/s)"
    )
    t_batch, failed = bench_batch(1000, batch_s)
    batch_rate = 1000 * batch_s / DT / t_batch
    print(
        f"  batch N=1000:    {t_batch:8.2f} s  for {batch_s:.0f} s simulated -> {batch_rate:,.0f} aircraft-steps/s ({failed} stopped early)"
    )
    t_big, rss_big = batch_in_fresh_process(10_000, 1.0)
    print(
        f"  batch N=10000:   {t_big:8.2f} s  for 1 s simulated; peak memory "
        f"of that whole process {rss_big:.0f} MB (kernel loaded from cache)"
    )
    t_trim = bench_trim_cli()
    print(f"  'ftelab trim f16' (warm cache): {t_trim:.2f} s wall, whole process")

    t_jsb = bench_jsbsim()
    if t_jsb is None:
        print("  JSBSim: not installed (pip install -e '.[bench]' to compare in the same run)")
        return
    jsb_rate = STEPS / t_jsb
    print(f"  JSBSim f16:      {t_jsb * 1e3:8.1f} ms for {STEPS} steps  -> {DURATION / t_jsb:8.0f}x real time ({jsb_rate:,.0f} steps/s)")
    print(
        f"  ratios: single / JSBSim = {t_jsb / t_single:.1f}x (goal >= 1); "
        f"batch / JSBSim = {batch_rate / jsb_rate:.1f}x steps/s (goal >= 20)"
    )
    _ = sim


if __name__ == "__main__":
    main()
