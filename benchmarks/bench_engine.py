"""Engine benchmark: start-up, the whole-process race against JSBSim, one aircraft, batches.

Prints (does not judge), each figure beside its goal:

* start-up: ``ftelab --help`` and a warm ``ftelab trim f16`` as whole processes (best of 3);
* the race: ``ftelab run f16 --trim --tas-mps 190 --alt-m 3048 --duration 600 --out o.csv
  --out-rate-hz 1`` against JSBSim's own f16 doing the same in a Python process of its own
  (``run_ic``, its trim, 72 000 steps at 1/120 s, a 1 Hz CSV of 20 properties), whole processes,
  best of 3 each, interleaved, with the ratio;
* one aircraft in this process: steps/s of the F-16 trimmed in cruise (60 s at 1/120 s);
* batches at N = 1000: aircraft-steps/s on every core and on one thread, so the parallel
  speed-up and the batch path's own cost show separately: the batch's rate over the single
  aircraft's (goal >= 1.8 on 2 cores) = (one-thread batch / single) x (all-thread / one-thread);
* the batch's rate over JSBSim's steps/s measured in this run (goal >= 20), and the memory of an
  N = 10 000 batch (whole process);
* with ``--compile``: the first compile of the whole kernel into an empty cache (about 1.5 min).

The optional ``jsbsim`` package is in the project's lock (``make bench`` runs this file).
Run: ``python benchmarks/bench_engine.py [--quick] [--compile]``.
"""

from __future__ import annotations

import argparse
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Callable

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
DT = 1.0 / 120.0
DURATION = 60.0
STEPS = int(round(DURATION / DT))
RACE_S = 600.0
RACE_TAS_MPS = 190.0
RACE_ALT_M = 3048.0
M_PER_FT = 0.3048  # exact (international foot); the JSBSim side speaks feet


def best_of(n: int, fn: Callable[[], object]) -> float:
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def run(cmd: list[str]) -> None:
    subprocess.run(cmd, check=True, capture_output=True, cwd=ROOT)


# --- start-up and the race ------------------------------------------------------------------------
def ftelab_cmd(*args: str) -> list[str]:
    return [sys.executable, "-m", "ftelab", *args]


def race(out_dir: Path) -> tuple[float, float | None]:
    """(ftelab, JSBSim) whole-process seconds, best of 3, interleaved."""
    ours = ftelab_cmd(
        "run", "f16", "--trim", "--tas-mps", str(RACE_TAS_MPS), "--alt-m", str(RACE_ALT_M), "--duration", str(RACE_S),
        "--out", str(out_dir / "race.csv"), "--out-rate-hz", "1",
    )  # fmt: skip
    theirs = [sys.executable, __file__, "--jsbsim-race", str(out_dir / "race_jsbsim.csv")]
    run(ours)  # the kernel cache and the file cache warm
    have_jsbsim = _has_jsbsim()
    t_ours, t_theirs = [], []
    for _ in range(3):
        t0 = time.perf_counter()
        run(ours)
        t_ours.append(time.perf_counter() - t0)
        if have_jsbsim:
            t0 = time.perf_counter()
            run(theirs)
            t_theirs.append(time.perf_counter() - t0)
    return min(t_ours), (min(t_theirs) if t_theirs else None)


def jsbsim_race(csv_path: str) -> None:
    """JSBSim's side of the race, run as a process of its own: its f16 at the race condition,
    trimmed by JSBSim, flown 600 s at 1/120 s, with a 1 Hz CSV."""
    import jsbsim

    props = [
        "simulation/sim-time-sec", "position/h-sl-ft", "position/lat-gc-deg", "position/long-gc-deg",
        "velocities/vt-fps", "velocities/vc-kts", "velocities/mach", "velocities/u-fps", "velocities/v-fps",
        "velocities/w-fps", "velocities/p-rad_sec", "velocities/q-rad_sec", "velocities/r-rad_sec",
        "attitude/phi-rad", "attitude/theta-rad", "attitude/psi-rad", "aero/alpha-rad", "aero/beta-rad",
        "fcs/elevator-pos-rad", "propulsion/engine/thrust-lbs",
    ]  # fmt: skip
    fdm = jsbsim.FGFDMExec(None)
    fdm.set_debug_level(0)
    fdm.load_model("f16")
    fdm.set_dt(DT)
    fdm["ic/h-sl-ft"] = RACE_ALT_M / M_PER_FT
    fdm["ic/vt-fps"] = RACE_TAS_MPS / M_PER_FT
    fdm["ic/gamma-deg"] = 0.0
    fdm.run_ic()
    fdm["propulsion/engine/set-running"] = 1
    fdm["simulation/do_simple_trim"] = 1
    every = int(round(1.0 / DT))
    with open(csv_path, "w") as f:
        f.write(",".join(props) + "\n")
        for k in range(1, int(round(RACE_S / DT)) + 1):
            fdm.run()
            if k % every == 0:
                f.write(",".join(f"{fdm[p]:.9g}" for p in props) + "\n")


def _has_jsbsim() -> bool:
    try:
        import jsbsim  # noqa: F401
    except ImportError:
        return False
    return True


# --- in-process speed ------------------------------------------------------------------------------
def bench_single() -> float:
    """Seconds for 60 s of the F-16 from trim, best of 5."""
    from sim_core.simulation import Simulation

    sim = Simulation("f16")
    snap = sim.snapshot()
    sim.advance(10)

    def fly() -> None:
        sim.restore(snap)
        sim.advance(STEPS)

    return best_of(5, fly)


def bench_batch(n: int, duration: float, *, threads: int | None = None) -> tuple[float, int]:
    """(wall seconds, aircraft stopped early) of an N-aircraft batch of the trimmed F-16."""
    import numba

    from sim_core.batch import simulate_batch
    from sim_core.simulation import Simulation

    sim = Simulation("f16")
    tr = sim.last_trim
    assert tr is not None
    surf = np.array([tr.elevator_rad, tr.aileron_rad, tr.rudder_rad, 0.0])
    x0 = np.tile(sim.state, (n, 1))
    previous = numba.get_num_threads()
    numba.set_num_threads(threads or numba.config.NUMBA_NUM_THREADS)
    try:
        simulate_batch("f16", x0[:2], duration_s=0.1, surfaces_rad=surf, throttle=tr.throttle[0])  # load the kernel
        t0 = time.perf_counter()
        res = simulate_batch("f16", x0, duration_s=duration, surfaces_rad=surf, throttle=tr.throttle[0])
        wall = time.perf_counter() - t0
    finally:
        numba.set_num_threads(previous)
    return wall, int(np.count_nonzero(res.status))


def peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def batch_in_fresh_process(n: int, duration: float) -> tuple[float, float]:
    """One batch in a new interpreter (kernel cached): its wall time and the process's peak memory."""
    code = (
        "import sys; sys.path.insert(0, 'benchmarks'); import bench_engine as b; "
        f"t, _ = b.bench_batch({n}, {duration}); print(t, b.peak_rss_mb())"
    )
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True, cwd=ROOT).stdout.split()
    return float(out[0]), float(out[1])


def independent_processes_rate(n: int, duration: float, processes: int) -> float:
    """Aircraft-steps/s of ``processes`` one-thread batches of ``n`` aircraft each, run at the same
    time in separate processes (nothing shared but the machine): the scaling this machine allows
    this work, against which the parallel batch's is judged."""
    code = (
        "import sys; sys.path.insert(0, 'benchmarks'); import bench_engine as b; "
        f"t, _ = b.bench_batch({n}, {duration}, threads=1); print(t)"
    )
    procs = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True, cwd=ROOT) for _ in range(processes)]
    walls = [float(p.communicate()[0].split()[0]) for p in procs]
    return sum(n * duration / DT / w for w in walls)


def bench_jsbsim_steps() -> float | None:
    """JSBSim f16 steps/s in this process (60 s at 1/120 s from its trim), or None without jsbsim."""
    if not _has_jsbsim():
        return None
    import jsbsim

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
    return STEPS / (time.perf_counter() - t0)


def first_compile() -> float:
    """Seconds of ``python -m ftelab.warmup`` into an empty kernel cache (every part)."""
    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, FTELAB_CACHE_DIR=tmp)
        t0 = time.perf_counter()
        subprocess.run([sys.executable, "-m", "ftelab.warmup"], check=True, capture_output=True, cwd=ROOT, env=env)
        return time.perf_counter() - t0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="shorter batch runs (10 s simulated)")
    ap.add_argument("--compile", action="store_true", help="also time the first compile into an empty cache")
    ap.add_argument("--jsbsim-race", metavar="CSV", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.jsbsim_race:
        jsbsim_race(args.jsbsim_race)
        return
    batch_s = 10.0 if args.quick else DURATION

    print(f"ftelab engine benchmark ({os.cpu_count()} cores); whole processes are best of 3")
    t_help = best_of(3, lambda: run(ftelab_cmd("--help")))
    print(f"  'ftelab --help':            {t_help:6.2f} s (goal < 0.3 s)")
    trim = ftelab_cmd("trim", "f16", "--tas-mps", "153.01", "--alt-m", "0", "--cg-x-mac", "0.35", "--json")
    run(trim)
    t_trim = best_of(3, lambda: run(trim))
    print(f"  'ftelab trim f16' (warm):   {t_trim:6.2f} s (goal < 0.8 s)")
    with tempfile.TemporaryDirectory() as tmp:
        t_ours, t_jsb = race(Path(tmp))
    print(f"  race, 600 s of the F-16 from trim, 1 Hz CSV: ftelab {t_ours:.2f} s", end="")
    if t_jsb is None:
        print("; JSBSim not installed (it is in the lock: make bench)")
    else:
        print(f", JSBSim {t_jsb:.2f} s -> ftelab takes {t_ours / t_jsb:.2f} of JSBSim's time (goal < 1)")

    t_single = bench_single()
    single_rate = STEPS / t_single
    print(
        f"  one aircraft:   {t_single * 1e3:7.1f} ms for {STEPS} steps -> {DURATION / t_single:6.0f}x real time, {single_rate:,.0f} steps/s"
    )
    t_batch, failed = bench_batch(1000, batch_s)
    t_batch1, _ = bench_batch(1000, batch_s, threads=1)
    steps = 1000 * batch_s / DT
    rate, rate1 = steps / t_batch, steps / t_batch1
    print(f"  batch N=1000:   {rate:,.0f} aircraft-steps/s on {os.cpu_count()} threads, {rate1:,.0f} on 1 ({failed} stopped early)")
    print(
        f"  batch / single = {rate / single_rate:.2f} (goal >= 1.8 on 2 cores) = {rate1 / single_rate:.2f} (the batch path on one thread) "
        f"x {rate / rate1:.2f} (the parallel speed-up)"
    )
    cores = os.cpu_count() or 1
    if cores > 1:
        free = independent_processes_rate(1000 // cores, batch_s, cores)
        print(
            f"  {cores} one-thread batches in {cores} processes at once: {free:,.0f} aircraft-steps/s = {free / single_rate:.2f} x one "
            f"aircraft (the machine's own limit for this work; the parallel batch reaches {rate / free:.2f} of it)"
        )
    t_big, rss_big = batch_in_fresh_process(10_000, 1.0)
    print(f"  batch N=10000:  {t_big:6.2f} s for 1 s simulated; peak memory of that whole process {rss_big:.0f} MB (goal < 1 GB)")
    jsb_rate = bench_jsbsim_steps()
    if jsb_rate is not None:
        print(f"  JSBSim f16:     {jsb_rate:,.0f} steps/s in this process")
        print(
            f"  ratios: one aircraft / JSBSim = {single_rate / jsb_rate:.1f}x (goal >= 1); "
            f"batch / JSBSim = {rate / jsb_rate:.1f}x (goal >= 20)"
        )
    if args.compile:
        print(f"  first compile of the whole kernel into an empty cache: {first_compile():.0f} s")


if __name__ == "__main__":
    main()
