"""Headless commands: ``ftelab run``, ``ftelab trim``, ``ftelab profiles`` and the demo flight."""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from sim_core.units import KG_PER_LB, M_PER_FT, MPS_PER_KT


def add_run_parser(sub: Any) -> None:
    p = sub.add_parser(
        "run",
        help="fly a profile headless, faster than real time, and write a CSV",
        description="Fly PROFILE for --duration seconds (trimmed at its cruise condition unless a scenario says otherwise) "
        "and write every step's signals to --out (CSV, signal names as headers, SI units) plus a JSON sidecar.",
    )
    p.add_argument("profile", metavar="PROFILE", help="profile path or bundled name (see 'ftelab profiles')")
    p.add_argument("--duration", type=float, required=True, metavar="S", help="simulated time, seconds")
    p.add_argument("--dt", type=float, metavar="S", help="physics time step, s (default 1/120)")
    p.add_argument("--scenario", metavar="FILE.toml", help="scenario: initial condition, environment, loading, scripted inputs")
    p.add_argument("--trim", action="store_true", help="trim at the initial condition even if the scenario gives the state")
    p.add_argument("--tas-mps", type=float, metavar="V", help="initial true airspeed, m/s")
    p.add_argument("--alt-m", type=float, metavar="H", help="initial altitude above MSL, m")
    p.add_argument("--cg-x-mac", type=float, metavar="F", help="move the CG to this fraction of the MAC")
    p.add_argument("--attitude", choices=("euler", "quaternion"), help="attitude variant of the EOM (default: the scenario's, else euler)")
    p.add_argument("--integrator", choices=("rk4", "adaptive"), help="fixed-step RK4 (default) or scipy's adaptive DOP853 (verification)")
    p.add_argument("--out", required=True, metavar="FILE.csv", help="CSV file to write (a .json sidecar is written beside it)")
    p.add_argument("--out-rate-hz", type=float, metavar="HZ", help="thin the CSV to this rate (default: every step)")
    p.set_defaults(handler=cmd_run, exit_at_once=True)  # see ftelab.cli.entry


def add_trim_parser(sub: Any) -> None:
    p = sub.add_parser(
        "trim",
        help="print the trim solution at a flight condition",
        description="Solve for the equilibrium of PROFILE at a true airspeed and altitude (straight, climbing/descending "
        "at --gamma-deg, or a coordinated turn) and print it.",
    )
    p.add_argument("profile", metavar="PROFILE")
    p.add_argument("--tas-mps", type=float, required=True, metavar="V", help="true airspeed, m/s")
    p.add_argument("--alt-m", type=float, required=True, metavar="H", help="altitude above MSL, m")
    p.add_argument("--gamma-deg", type=float, default=0.0, metavar="G", help="air-relative flight-path angle, deg (+ climb)")
    turn = p.add_mutually_exclusive_group()
    turn.add_argument("--turn-rate-dps", type=float, metavar="R", help="coordinated turn rate, deg/s (+ right)")
    turn.add_argument("--bank-deg", type=float, metavar="B", help="coordinated turn at this bank angle, deg")
    p.add_argument("--cg-x-mac", type=float, metavar="F", help="CG position as a fraction of the MAC")
    p.add_argument("--mass-kg", type=float, metavar="M", help="total mass, reached by scaling the fuel load")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(handler=cmd_trim, exit_at_once=True)  # see ftelab.cli.entry


def add_profiles_parser(sub: Any) -> None:
    p = sub.add_parser("profiles", help="list the bundled aircraft profiles")
    p.set_defaults(handler=cmd_profiles, exit_at_once=True)  # see ftelab.cli.entry


# --- ftelab profiles ------------------------------------------------------------------------
def cmd_profiles(args: argparse.Namespace) -> int:
    from sim_core.aircraft.loader import bundled_profiles, load_profile

    for name in bundled_profiles():
        p = load_profile(name)
        print(f"{name:14s} {p.title}  ({len(p.engines)} engine{'s' if len(p.engines) != 1 else ''}, {p.aero.kind} aero)")
    return 0


# --- ftelab run -------------------------------------------------------------------------------
def _scenario(args: argparse.Namespace) -> Any:
    from sim_core.scenario import Scenario, load_scenario

    sc = load_scenario(args.scenario) if args.scenario else Scenario()
    ic = sc.initial
    changes: dict[str, Any] = {}
    if getattr(args, "trim", False):
        changes["trim"] = True
    if args.tas_mps is not None:
        changes["tas_mps"] = args.tas_mps
    if args.alt_m is not None:
        changes["alt_m"] = args.alt_m
    if changes:
        ic = replace(ic, **changes)
    loading = replace(sc.loading, cg_x_mac=args.cg_x_mac) if args.cg_x_mac is not None else sc.loading
    return replace(sc, initial=ic, loading=loading)


def _check_finite(args: argparse.Namespace, *names: str) -> None:
    from sim_core.errors import SimError

    for name in names:
        v = getattr(args, name, None)
        if v is not None and not math.isfinite(v):
            raise SimError(f"--{name.replace('_', '-')} must be a finite number, got {v!r}")


def _csv_path(out: str) -> Path:
    from sim_core.errors import SimError

    path = Path(out)
    if path.suffix.lower() == ".json":
        raise SimError(f"--out {out}: give the CSV file name; its JSON sidecar is written beside it as {path.stem}.json")
    if path.is_dir():
        raise SimError(f"--out {out} is a directory; give a file name such as {path / 'run.csv'}")
    return path


@dataclass
class RunOutcome:
    """What one headless flight produced."""

    rows: int
    wall_s: float
    start: dict[str, float]
    end: dict[str, float]
    extremes: dict[str, float] = field(default_factory=dict)
    stopped: str | None = None
    sidecar: Path | None = None


def fly_to_csv(sim: Any, *, duration_s: float, out: Path, every: int, meta: dict[str, Any], progress: bool = True) -> RunOutcome:
    """Fly ``sim`` for ``duration_s`` writing every ``every``-th step to ``out`` (CSV) and the
    sidecar beside it.  A run that diverges keeps every row up to the stop and says why in the
    sidecar; nothing already computed is lost."""
    from ftelab.recording import CsvRecorder, write_sidecar
    from sim_core.errors import DivergenceError

    names = sim.signal_names
    watch = {n: names.index(n) for n in ("nz_g", "cas_mps", "mach", "alpha_rad")}
    start = sim.signals()
    ext = {f"{n}_max": start[n] for n in watch} | {"nz_g_min": start["nz_g"]}
    n_total = int(round(duration_s / sim.dt))
    one_s = max(every, (max(1, int(round(1.0 / sim.dt))) // every) * every)  # about 1 s simulated, whole rows
    chunk = one_s
    stopped = None
    t_wall = time.perf_counter()
    bar = _Progress(duration_s) if progress else None
    events: list[dict[str, Any]] = list(meta.get("events", []))

    def take_events() -> None:
        for ev in sim.pop_events():
            kind = "failure" if ev["kind"].startswith("failure") else ev["kind"]
            events.append(
                {
                    "t_s": ev["t_s"],
                    "kind": kind,
                    "what": ev["kind"],
                    "message": ev["text"],
                    **{k: v for k, v in ev.items() if k not in ("t_s", "kind", "text")},
                }
            )

    with CsvRecorder(out, names) as rec:
        rec.write(sim.signal_vector()[None, :])
        take_events()
        done = 0
        try:
            while done < n_total and stopped is None:
                n = min(chunk, n_total - done)
                t_chunk = time.perf_counter()
                try:
                    rows = sim.advance(n, record_every=every)
                except DivergenceError as exc:
                    rows, stopped = exc.rows, str(exc)
                done += n
                chunk = _next_chunk(chunk, time.perf_counter() - t_chunk, one_s)
                take_events()
                if rows is not None and rows.size:
                    rec.write(rows)
                    for name, i in watch.items():
                        ext[f"{name}_max"] = max(ext[f"{name}_max"], float(rows[:, i].max()))
                    ext["nz_g_min"] = min(ext["nz_g_min"], float(rows[:, watch["nz_g"]].min()))
                if bar:
                    bar.update(sim.time_s)
        finally:
            if bar:
                bar.close()
            rows_written = rec.rows
            meta = dict(meta, rows=rows_written, duration_s=sim.time_s, events=events)
            if stopped:
                meta["events"] = events + [{"t_s": sim.time_s, "kind": "sim", "message": stopped}]
                meta["stopped"] = stopped
            sidecar = write_sidecar(out, meta)
    return RunOutcome(rows_written, time.perf_counter() - t_wall, start, sim.signals(), ext, stopped, sidecar)


def cmd_run(args: argparse.Namespace) -> int:
    from sim_core.aircraft.loader import load_profile
    from sim_core.errors import SimError
    from sim_core.simulation import Simulation

    _check_finite(args, "duration", "dt", "tas_mps", "alt_m", "cg_x_mac", "out_rate_hz")
    if args.duration <= 0.0:
        raise SimError(f"--duration must be a positive number of seconds, got {args.duration:g}")
    out = _csv_path(args.out)
    scenario = _scenario(args)
    profile = load_profile(args.profile)  # a bad name or file is reported before any compiling
    _warm_kernel()
    sim = Simulation(profile, scenario, dt=args.dt, attitude=args.attitude, integrator=args.integrator)
    every = 1
    if args.out_rate_hz is not None:
        if not args.out_rate_hz > 0.0:
            raise SimError(f"--out-rate-hz must be positive, got {args.out_rate_hz:g}")
        if args.out_rate_hz * sim.dt > 1.0 + 1e-9:
            raise SimError(f"--out-rate-hz {args.out_rate_hz:g} is faster than the physics rate {1 / sim.dt:g} Hz")
        every = max(1, round(1.0 / (args.out_rate_hz * sim.dt)))
    result = fly_to_csv(sim, duration_s=args.duration, out=out, every=every, meta=_run_metadata(sim, scenario, every))
    _print_run_summary(sim, scenario, result, out=out, columns=len(sim.signal_names), every=every)
    if result.stopped:
        print(f"ftelab: error: {result.stopped} (the rows up to the stop are in {out})", file=sys.stderr)
        return 1
    return 0


CHUNK_WALL_S = 0.1
"""The wall time one call into the engine aims at in ``ftelab run``: short enough for a live
progress line, long enough that the calls cost nothing (a call per simulated second cost 0.3 s
of a 600 s flight that flies in 0.5 s)."""


def _next_chunk(chunk: int, wall_s: float, one_s: int) -> int:
    """The next call's step count: scaled towards CHUNK_WALL_S of wall time, at most doubling,
    between one simulated second and a simulated minute, in whole output rows (``one_s`` is a
    multiple of the output interval)."""
    scale = 2.0 if wall_s <= 0.0 else min(2.0, CHUNK_WALL_S / wall_s)
    seconds = min(60, max(1, int(scale * chunk / one_s)))
    return seconds * one_s


class _Progress:
    """A progress line on stderr for runs that take more than a second of wall time."""

    def __init__(self, duration_s: float) -> None:
        self.duration = duration_s
        self.t0 = time.perf_counter()
        self.shown = False
        self.tty = sys.stderr.isatty()

    def update(self, t_sim: float) -> None:
        if time.perf_counter() - self.t0 < 1.0:
            return
        pct = 100.0 * t_sim / self.duration
        if self.tty:
            print(f"\rftelab run: {pct:5.1f} % ({t_sim:.0f} of {self.duration:.0f} s simulated)", end="", file=sys.stderr, flush=True)
            self.shown = True

    def close(self) -> None:
        if self.shown:
            print(file=sys.stderr)


def _warm_kernel() -> None:
    """Compile the physics kernel, saying so when it is the first time on this machine."""
    from ftelab.warmup import ensure_compiled

    ensure_compiled(lambda msg: print(msg, file=sys.stderr, flush=True))


def _run_metadata(sim: Any, scenario: Any, every: int) -> dict[str, Any]:
    from sim_core.environment.weather import weather_to_mapping
    from sim_core.failures.catalogue import failure_to_mapping
    from sim_core.signals import signal_table

    p = sim.profile
    check = sim.loading_check()
    trim = sim.last_trim.as_dict() if sim.last_trim is not None else None
    return {
        "command": "ftelab run",
        "profile": {"name": p.name, "title": p.title, "path": p.path, "source": p.source},
        "scenario": {"name": scenario.name, "path": scenario.path, "description": scenario.description},
        "dt_s": sim.dt,
        "integrator": sim.integrator,
        "attitude": sim.attitude,
        "out_rate_hz": 1.0 / (every * sim.dt),
        "trim": trim,
        "loading_at_end": {
            "mass_kg": check.mass_kg,
            "cg_x_mac": check.cg_x_mac,
            "fuel_kg": {t.name: float(v) for t, v in zip(p.tanks, sim._fuel)},
            "payload_kg": {s.name: float(v) for s, v in zip(p.stations, sim._payload)},
            "violations": list(check.violations),
        },
        "units": {s.name: s.unit for s in signal_table(sim.n_engines)},
        "weather": weather_to_mapping(sim.weather.spec),
        "failures_scheduled": [failure_to_mapping(f) for f in sim._scenario_failures],
        "events": [],
    }


def heading_deg(psi_rad: float) -> float:
    """A heading for display: 0..359.9 deg (never 360.0)."""
    h = round(math.degrees(psi_rad) % 360.0, 1)
    return 0.0 if h >= 360.0 else h


def _print_run_summary(sim: Any, scenario: Any, r: RunOutcome, *, out: Path, columns: int, every: int) -> None:
    p = sim.profile
    how = "trimmed" if sim.last_trim is not None else "from the scenario's state"
    print(f"ftelab run: {p.name} ({p.title}), scenario {scenario.name!r}, {how}")
    factor = sim.time_s / r.wall_s if r.wall_s > 0 else math.inf
    print(
        f"  {sim.time_s:.1f} s simulated in {r.wall_s:.2f} s ({factor:.0f}x real "
        f"time); dt {sim.dt:.6g} s, {sim.integrator}, {sim.attitude} attitude"
    )
    for label, s in (("start", r.start), ("end  ", r.end)):
        print(
            f"  {label}: alt {s['alt_msl_m'] / M_PER_FT:8.0f} ft  TAS {s['tas_mps'] / MPS_PER_KT:6.1f} kt  "
            f"CAS {s['cas_mps'] / MPS_PER_KT:6.1f} kt  heading {heading_deg(s['psi_rad']):05.1f} deg  "
            f"pitch {math.degrees(s['theta_rad']):+6.2f} deg  bank {math.degrees(s['phi_rad']):+6.1f} deg"
        )
    fuel_used = r.start["fuel_kg"] - r.end["fuel_kg"]
    e = r.extremes
    print(
        f"  nz {e['nz_g_min']:.2f} .. {e['nz_g_max']:.2f} g, alpha up to {math.degrees(e['alpha_rad_max']):.1f} deg, CAS "
        f"up to {e['cas_mps_max'] / MPS_PER_KT:.0f} kt; fuel used {fuel_used:.2f} kg ({fuel_used / KG_PER_LB:.1f} lb)"
    )
    lim = p.limits
    if e["cas_mps_max"] > lim.vne_mps:
        print(f"  warning: CAS reached {e['cas_mps_max'] / MPS_PER_KT:.0f} kt, above the profile's Vne {lim.vne_mps / MPS_PER_KT:.0f} kt")
    if e["mach_max"] > lim.mmo:
        print(f"  warning: Mach reached {e['mach_max']:.2f}, above the profile's Mmo {lim.mmo:.2f}")
    if e["alpha_rad_max"] > lim.stall_alpha_rad:
        print(
            f"  warning: alpha reached {math.degrees(e['alpha_rad_max']):.1f} deg, beyond "
            f"the profile's stall angle {math.degrees(lim.stall_alpha_rad):.1f} deg"
        )
    for v in sim.loading_check().violations:
        print(f"  warning: {v}")
    print(f"  wrote {out} ({r.rows} rows x {columns} columns at {1.0 / (every * sim.dt):g} Hz) and {r.sidecar}")


# --- ftelab trim --------------------------------------------------------------------------------
def cmd_trim(args: argparse.Namespace) -> int:
    from sim_core.aircraft.loader import load_profile
    from sim_core.analysis.trim import TrimTarget
    from sim_core.scenario import InitialCondition, Scenario
    from sim_core.simulation import Simulation

    _check_finite(args, "tas_mps", "alt_m", "gamma_deg", "turn_rate_dps", "bank_deg", "cg_x_mac", "mass_kg")
    profile = load_profile(args.profile)
    _warm_kernel()
    # build without trimming, set the loading, then trim at the requested condition
    sim = Simulation(profile, Scenario(initial=InitialCondition(trim=False, tas_mps=max(args.tas_mps, 0.0), alt_m=args.alt_m)))
    if args.mass_kg is not None:
        _set_mass(sim, args.mass_kg)
    if args.cg_x_mac is not None:
        sim.set_loading(cg_x_mac=args.cg_x_mac)
    target = TrimTarget(
        tas_mps=args.tas_mps,
        alt_m=args.alt_m,
        gamma_rad=math.radians(args.gamma_deg),
        turn_rate_radps=math.radians(args.turn_rate_dps) if args.turn_rate_dps else None,
        bank_rad=math.radians(args.bank_deg) if args.bank_deg else None,
    )
    res = sim.trim(target)
    check = sim.loading_check()
    if args.json:
        doc = res.as_dict()
        doc.update(
            {
                "profile": sim.profile.name,
                "tas_mps": args.tas_mps,
                "alt_m": args.alt_m,
                "mass_kg": check.mass_kg,
                "cg_x_mac": check.cg_x_mac,
                "loading_violations": list(check.violations),
            }
        )
        print(json.dumps(doc))
        return 0
    d = math.degrees
    kind = "straight" if not (target.turn_rate_radps or target.bank_rad) else f"coordinated turn at {d(res.turn_rate_radps):.2f} deg/s"
    print(
        f"{sim.profile.name} trim at {args.tas_mps:.2f} m/s TAS ({args.tas_mps / MPS_PER_KT:.1f} kt), "
        f"{args.alt_m:.0f} m ({args.alt_m / M_PER_FT:.0f} ft), gamma {args.gamma_deg:.2f} deg, {kind}"
    )
    print(f"  alpha    {d(res.alpha_rad):9.4f} deg    theta {d(res.theta_rad):9.4f} deg")
    print(f"  beta     {d(res.beta_rad):9.4f} deg    phi   {d(res.phi_rad):9.4f} deg")
    print(f"  elevator {d(res.elevator_rad):9.4f} deg    aileron {d(res.aileron_rad):8.4f} deg    rudder {d(res.rudder_rad):8.4f} deg")
    for i, (thr, pw) in enumerate(zip(res.throttle, res.power_pct)):
        print(f"  throttle {thr:9.4f} (engine {i + 1}, power {pw:.2f} %)")
    print(
        f"  mass {check.mass_kg:.1f} kg ({check.mass_kg / KG_PER_LB:.0f} lb), CG "
        f"{check.cg_x_mac * 100:.2f} % MAC; largest residual {res.residual:.2g}"
    )
    for w in list(res.warnings) + list(check.violations):
        print(f"  warning: {w}")
    return 0


def _set_mass(sim: Any, mass_kg: float) -> None:
    """Reach a total mass by scaling the fuel in every tank."""
    from sim_core.errors import LoadingError

    p = sim.profile
    check = sim.loading_check()
    dry = check.mass_kg - check.fuel_kg
    cap = sum(t.capacity_kg for t in p.tanks)
    need = mass_kg - dry
    if not p.tanks or need < -1e-9 or need > cap + 1e-9:
        raise LoadingError(
            f"mass {mass_kg:.1f} kg cannot be reached by fuel alone: {dry:.1f} .. {dry + cap:.1f} kg with the current payload"
        )
    sim.set_loading(fuel_kg={t.name: t.capacity_kg * need / cap for t in p.tanks})
