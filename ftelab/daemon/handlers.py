"""The handlers of the daemon's commands (registered in :mod:`ftelab.daemon.commands`).

Each validates what the schema cannot (names of stations, state of the run), changes the state or
raises :class:`CommandError` having changed nothing, and returns a result for the reply.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ftelab import wire
from ftelab.daemon.commands import Arg, CommandError, command
from sim_core.analysis.trim import TrimTarget
from sim_core.errors import LoadingError, SimError, TrimError
from sim_core.scenario import CONTROLS, SHAPES

if TYPE_CHECKING:
    from ftelab.daemon.app import Daemon

NAME = Arg("name", "string", "snapshot name", required=True)


def _engine(d: "Daemon") -> Any:
    return d.source  # an EngineSource (the registry checked the capability)


# ---------------------------------------------------------------- observation
@command(
    "status",
    "run state, time, pacing, recording, clients, alarms, snapshots, loading (payload per station, fuel per tank, mass, CG)",
    role="observer",
)
def status(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    return d.status()


@command("catalogue", "profile, stations, tanks, engines, surfaces, limits, signals with units, commands, failures", role="observer")
def catalogue(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    return d.catalogue()


@command("events", "the most recent events (newest last)", Arg("count", "integer", "how many", lo=1, hi=2000), role="observer")
def events(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    return {"events": d.events[-a.get("count", 100) :]}


# ---------------------------------------------------------------- run control
@command("freeze", "stop the clock (frames keep coming)", needs="step")
def freeze(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    d.pacer.running = False
    return {"state": d.run_state(), "t_s": d.source.time_s()}


@command("run", "restart the clock", needs="step")
def run(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    if "sim_stopped" in d.alarms:
        raise CommandError(
            wire.UNAVAILABLE, f"the simulation stopped ({d.alarms['sim_stopped']['message']}); reset, recall a snapshot or trim first"
        )
    d.pacer.running = True
    d.discontinuity()
    return {"state": d.run_state(), "t_s": d.source.time_s()}


@command(
    "step", "advance N physics steps while frozen", Arg("n", "integer", "number of steps", required=True, lo=1, hi=1_000_000), needs="step"
)
def step(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    if d.pacer.running:
        raise CommandError(wire.UNAVAILABLE, "step needs the clock frozen: freeze first")
    if "sim_stopped" in d.alarms:
        raise CommandError(wire.UNAVAILABLE, "the simulation stopped; reset, recall a snapshot or trim first")
    d._advance(a["n"])
    d._request_frames()
    return {"t_s": d.source.time_s(), "steps": a["n"]}


@command(
    "time_scale",
    "simulated seconds per wall second (1 = real time), or as fast as possible",
    Arg("scale", "number", "time scale", lo=0.01, hi=1000.0),
    Arg("max", "bool", "as fast as possible"),
    needs="step",
)
def time_scale(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    if a.get("max"):
        d.pacer.set_scale(None, d._loop.time() if d._loop else 0.0)
    elif "scale" in a:
        d.pacer.set_scale(a["scale"], d._loop.time() if d._loop else 0.0)
    else:
        raise CommandError(wire.BAD_ARGS, "time_scale: give scale (a number) or max = true")
    return {"time_scale": "max" if d.pacer.max_mode else d.pacer.scale}


@command("shutdown", "stop the daemon (flushes the recording, tells the clients)")
def shutdown(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    d.request_stop("shutdown command")
    return {}


# ---------------------------------------------------------------- state changes
def _after_jump(d: "Daemon") -> None:
    d.clear_alarm("sim_stopped")
    d.discontinuity()


@command("reset", "back to the scenario's initial condition", needs="reset")
def reset(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    _engine(d).reset()
    d.controls.clear()
    d.apply_controls()
    _after_jump(d)
    return {"t_s": d.source.time_s()}


def _trim(d: "Daemon", target: TrimTarget) -> dict[str, Any]:
    try:
        res = _engine(d).trim(target)
    except TrimError as exc:
        raise CommandError(wire.TRIM_FAILED, str(exc)) from None
    d.controls.clear()
    d.apply_controls()
    _after_jump(d)
    return res.as_dict()


def _current(d: "Daemon") -> dict[str, float]:
    names = d.source.signal_names
    return dict(zip(names, d.source.current().tolist()))


@command(
    "trim",
    "trim now (at the current airspeed, altitude, position and heading unless given)",
    Arg("tas_mps", "number", "true airspeed, m/s", lo=1.0, hi=1500.0),
    Arg("alt_m", "number", "altitude, m", lo=-400.0, hi=80000.0),
    Arg("gamma_rad", "number", "flight-path angle, rad", lo=-1.5, hi=1.5),
    Arg("turn_rate_radps", "number", "coordinated turn rate, rad/s", lo=-1.0, hi=1.0),
    Arg("bank_rad", "number", "coordinated turn bank, rad", lo=-1.5, hi=1.5),
    needs="trim",
)
def trim(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    if "turn_rate_radps" in a and "bank_rad" in a:
        raise CommandError(wire.BAD_ARGS, "trim: give turn_rate_radps or bank_rad, not both")
    s = _current(d)
    return _trim(d, TrimTarget(
        tas_mps=a.get("tas_mps", s["tas_mps"]), alt_m=a.get("alt_m", s["alt_msl_m"]), gamma_rad=a.get("gamma_rad", 0.0),
        turn_rate_radps=a.get("turn_rate_radps"), bank_rad=a.get("bank_rad"), heading_rad=s["psi_rad"],
        flap_rad=s["flap_rad"], north_m=s["north_m"], east_m=s["east_m"],
    ))  # fmt: skip


@command(
    "reposition",
    "move the aircraft (altitude, speed, heading) and trim it there, wings level",
    Arg("alt_m", "number", "altitude, m", lo=-400.0, hi=80000.0),
    Arg("tas_mps", "number", "true airspeed, m/s", lo=1.0, hi=1500.0),
    Arg("heading_rad", "number", "true heading, rad", lo=-2 * math.pi, hi=4 * math.pi),
    Arg("north_m", "number", "north position, m"),
    Arg("east_m", "number", "east position, m"),
    needs="reposition",
)
def reposition(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    s = _current(d)
    return _trim(d, TrimTarget(
        tas_mps=a.get("tas_mps", s["tas_mps"]), alt_m=a.get("alt_m", s["alt_msl_m"]),
        heading_rad=a.get("heading_rad", s["psi_rad"]) % (2 * math.pi), flap_rad=s["flap_rad"],
        north_m=a.get("north_m", s["north_m"]), east_m=a.get("east_m", s["east_m"]),
    ))  # fmt: skip


@command("snapshot_save", "save the full state under a name", NAME, needs="snapshot")
def snapshot_save(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    if a["name"] not in d.snapshots and len(d.snapshots) >= 100:
        raise CommandError(wire.BAD_ARGS, "at most 100 snapshots: delete one first")
    d.snapshots[a["name"]] = (_engine(d).snapshot(), dict(d.controls.command))
    return {"name": a["name"], "t_s": d.source.time_s(), "snapshots": sorted(d.snapshots)}


@command("snapshot_recall", "restore a saved state", NAME, needs="snapshot")
def snapshot_recall(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    if a["name"] not in d.snapshots:
        raise CommandError(wire.NOT_FOUND, f"no snapshot {a['name']!r}; snapshots: {', '.join(sorted(d.snapshots)) or 'none'}")
    snap, ctl = d.snapshots[a["name"]]
    _engine(d).restore(snap)
    d.controls.command = dict(ctl)
    d.apply_controls()
    _after_jump(d)
    return {"name": a["name"], "t_s": d.source.time_s()}


@command("snapshot_list", "names of the saved snapshots", role="observer")
def snapshot_list(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    return {"snapshots": [{"name": n, "t_s": s.steps * s.dt} for n, (s, _) in sorted(d.snapshots.items())]}


@command("snapshot_delete", "forget a snapshot", NAME, needs="snapshot")
def snapshot_delete(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    if d.snapshots.pop(a["name"], None) is None:
        raise CommandError(wire.NOT_FOUND, f"no snapshot {a['name']!r}")
    return {"snapshots": sorted(d.snapshots)}


@command(
    "loading",
    "payload per station, fuel per tank (kg), CG shift; out-of-limit loadings need confirm = true",
    Arg("payload_kg", "mass_map", "station name -> kg"),
    Arg("fuel_kg", "mass_map", "tank name -> kg"),
    Arg("cg_x_mac", "number", "move the CG to this fraction of the MAC", lo=-1.0, hi=2.0),
    Arg("confirm", "bool", "apply even if outside the profile's limits"),
    Arg("preview", "bool", "only compute mass, CG and violations"),
    needs="loading",
)
def loading(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    kw = {"payload_kg": a.get("payload_kg"), "fuel_kg": a.get("fuel_kg"), "cg_x_mac": a.get("cg_x_mac")}
    if not any(v is not None for v in kw.values()):
        raise CommandError(wire.BAD_ARGS, "loading: give payload_kg, fuel_kg or cg_x_mac")
    src = _engine(d)
    try:
        check = src.preview_loading(**kw)
    except LoadingError as exc:
        raise CommandError(wire.BAD_ARGS, str(exc)) from None
    result = {
        "mass_kg": check.mass_kg,
        "cg_x_mac": check.cg_x_mac,
        "fuel_kg": check.fuel_kg,
        "violations": list(check.violations),
        "applied": False,
    }
    if a.get("preview"):
        return result
    if check.violations and not a.get("confirm"):
        raise CommandError(wire.OUT_OF_LIMITS, "; ".join(check.violations) + " (send confirm = true to apply it anyway)")
    src.set_loading(**kw)
    result["applied"] = True
    if check.violations:
        d.raise_alarm("loading_limits", "warning", "; ".join(check.violations))
        d.emit_event("limit", "loading outside the profile's limits: " + "; ".join(check.violations), violations=list(check.violations))
    else:
        d.clear_alarm("loading_limits")
    return result


# ---------------------------------------------------------------- controls
@command(
    "controls",
    "pilot inputs for scripted use (joystick axes take precedence while a device is connected)",
    Arg("stick_pitch", "number", "-1..1, pull positive", lo=-1.0, hi=1.0),
    Arg("stick_roll", "number", "-1..1, right positive", lo=-1.0, hi=1.0),
    Arg("pedal", "number", "-1..1, right pedal positive", lo=-1.0, hi=1.0),
    Arg("throttle", "numbers", "throttle lever 0..1 (one value, or one per engine)", lo=0.0, hi=1.0),
    Arg("release", "bool", "forget the command inputs (back to the trim and the joystick)"),
    needs="controls",
)
def controls(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    n_eng = getattr(_engine(d).sim, "n_engines", 0)
    if "throttle" in a and len(a["throttle"]) not in (1, n_eng):
        raise CommandError(wire.BAD_ARGS, f"controls: throttle needs 1 or {n_eng} values, got {len(a['throttle'])}")
    if a.get("release"):
        d.controls.clear()
    for k in ("stick_pitch", "stick_roll", "pedal", "throttle"):
        if k in a:
            d.controls.command[k] = a[k]
    if a.get("release"):
        _engine(d).sim.set_pilot(stick_pitch=0.0, stick_roll=0.0, pedal=0.0)
    d.apply_controls()
    values, sources = d.controls.effective()
    return {"controls": values, "sources": sources}


@command(
    "trim_surfaces",
    "the hands-off (trim) deflection of surfaces, rad",
    *(Arg(f"{s}_rad", "number", f"{s} trim, rad", lo=-1.0, hi=1.0) for s in ("elevator", "aileron", "rudder", "flap")),
    needs="controls",
)
def trim_surfaces(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    if not a:
        raise CommandError(wire.BAD_ARGS, "trim_surfaces: give at least one of elevator_rad, aileron_rad, rudder_rad, flap_rad")
    sim = _engine(d).sim
    sim.set_trim_surfaces(**{k[:-4]: v for k, v in a.items()})
    _engine(d).refresh()
    return {k: v for k, v in zip(("elevator_rad", "aileron_rad", "rudder_rad", "flap_rad"), sim._trim_surf.tolist())}


@command(
    "manoeuvre",
    "inject a handling-qualities test input (step, pulse, doublet, 3211, ramp) on a control",
    Arg("control", "string", "which control", required=True, choices=CONTROLS),
    Arg("shape", "string", "input shape", required=True, choices=SHAPES),
    Arg("amplitude", "number", "rad for surfaces, fraction for throttle and stick inputs", required=True, lo=-2.0, hi=2.0),
    Arg("width_s", "number", "one unit of the shape, s", lo=0.01, hi=600.0),
    Arg("delay_s", "number", "start after this delay, s", lo=0.0, hi=3600.0),
    needs="manoeuvre",
)
def manoeuvre(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    try:
        si = _engine(d).sim.inject_input(
            a["control"], a["shape"], a["amplitude"], width_s=a.get("width_s", 1.0), delay_s=a.get("delay_s", 0.0)
        )
    except SimError as exc:
        raise CommandError(wire.BAD_ARGS, str(exc)) from None
    return {"control": si.control, "shape": si.shape, "amplitude": si.amplitude, "width_s": si.width_s, "starts_at_t_s": si.start_s}


# ---------------------------------------------------------------- recording and replay
@command(
    "record_start",
    "record every physics frame (or at rate_hz) to CSV with a JSON sidecar",
    Arg("path", "string", "CSV file (default: recordings/<profile>-<time>.csv)"),
    Arg("rate_hz", "number", "rows per second (default: every physics step)", lo=0.01, hi=10000.0),
)
def record_start(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    path = Path(a["path"]).expanduser() if "path" in a else None
    return d.start_recording(path, a.get("rate_hz"))


@command("record_stop", "stop recording; returns the file and its row count")
def record_stop(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    return d.stop_recording()


@command("seek", "jump to a time of the recording (replay)", Arg("t_s", "number", "time, s", required=True), needs="seek")
def seek(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    t = d.source.seek(a["t_s"])  # type: ignore[attr-defined]
    _after_jump(d)
    return {"t_s": t}


from ftelab.daemon import handlers_env  # noqa: E402,F401 - the failure and weather commands register too
