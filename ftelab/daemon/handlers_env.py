"""The daemon's failure and weather commands (registered in :mod:`ftelab.daemon.commands`).

Failures are given as the same plain map a scenario's ``[[failures]]`` entry holds (id, mode,
parameters, trigger); weather as the ``[weather]`` map, validated whole and applied at once (the
console stages its edits and sends them in one command).  Every refusal changes nothing.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from ftelab import wire
from ftelab.daemon.commands import Arg, CommandError, command
from ftelab.paths import user_weather_presets
from sim_core.environment.gust import CosineGust
from sim_core.environment.microburst import Microburst
from sim_core.environment.weather import load_presets, presets, save_preset, weather_from_mapping, weather_to_mapping
from sim_core.errors import SimError
from sim_core.failures.catalogue import CROSSING_SIGNALS

if TYPE_CHECKING:
    from ftelab.daemon.app import Daemon

FAILURE_ARGS = (
    Arg("id", "string", "failure id from the catalogue (engine.1, elevator, pitot, ...)", required=True),
    Arg("mode", "string", "failure mode of that id (flameout, jam, blocked, ...)", required=True),
    Arg("percent", "number", "power_loss / loss_of_effectiveness: how much is lost, %", lo=0.0, hi=100.0),
    Arg("position", "number", "stuck_throttle: lever position 0..1 (default: where it is)", lo=0.0, hi=1.0),
    Arg("position_rad", "number", "jam: surface position, rad (default: where it is)", lo=-1.6, hi=1.6),
    Arg("direction", "number", "hardover: +1 to the positive travel limit, -1 to the negative", lo=-1.0, hi=1.0),
    Arg("rate_radps", "number", "runaway_trim / drift: rate, rad/s", lo=-0.5, hi=0.5),
    Arg("at_s", "number", "start at this sim time, s", lo=0.0, hi=1e7),
    Arg("after_s", "number", "start after this delay, s", lo=0.0, hi=1e7),
    Arg("signal", "string", "start when this signal crosses value", choices=CROSSING_SIGNALS),
    Arg("value", "number", "the crossing value, SI unit of the signal"),
    Arg("sense", "string", "crossing while the signal rises or falls", choices=("rising", "falling")),
    Arg("mtbf_s", "number", "start at random, mean time between failures, s", lo=1.0, hi=1e9),
    Arg("seed", "integer", "random start: seed", lo=0, hi=2**31),
    Arg("until_s", "number", "end at this sim time, s", lo=0.0, hi=1e7),
    Arg("for_s", "number", "end this long after it starts, s", lo=0.0, hi=1e7),
)


def _src(d: "Daemon") -> Any:
    return d.source  # the registry checked the capability


def _sim_error(exc: SimError) -> CommandError:
    return CommandError(wire.BAD_ARGS, str(exc))


# ---------------------------------------------------------------- failures
@command(
    "fail",
    "arm a failure: now, at a time, after a delay, on a crossing or at random; until a time or for a duration",
    *FAILURE_ARGS,
    needs="failures",
)
def fail(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    try:
        return _src(d).fail(dict(a))
    except SimError as exc:
        raise _sim_error(exc) from None


@command(
    "failure_clear",
    "end the active failure of an id (and disarm its armed ones)",
    Arg("id", "string", "failure id", required=True),
    needs="failures",
)
def failure_clear(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    try:
        return _src(d).clear_failure(a["id"])
    except SimError as exc:
        raise CommandError(wire.NOT_FOUND, str(exc)) from None


@command("failure_clear_all", "end every active failure and disarm every armed one", needs="failures")
def failure_clear_all(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    return _src(d).clear_failure(None)


@command(
    "failure_disarm",
    "disarm one armed failure by its number",
    Arg("uid", "integer", "its number (from failures)", required=True, lo=1),
    needs="failures",
)
def failure_disarm(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    try:
        return _src(d).disarm_failure(a["uid"])
    except SimError as exc:
        raise CommandError(wire.NOT_FOUND, str(exc)) from None


@command("failures", "armed failures (with the time to go) and active ones", role="observer", needs="failures")
def failures(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    return _src(d).failure_listing()


# ---------------------------------------------------------------- weather
def _presets() -> dict[str, Any]:
    out = dict(presets())
    path = user_weather_presets()
    if path.exists():
        try:
            out.update(load_presets(path))
        except SimError as exc:
            raise CommandError(wire.SIM_ERROR, f"your presets file is unreadable: {exc}") from None
    return out


@command(
    "weather",
    "replace the whole weather at once (the map of docs/weather.md: wind layers, turbulence, visibility, ...)",
    Arg("weather", "map", "the weather map", required=True),
    Arg("preview", "bool", "only validate it"),
    needs="weather",
)
def weather(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    try:
        spec = weather_from_mapping(a["weather"], "weather")
    except SimError as exc:
        raise _sim_error(exc) from None
    if a.get("preview"):
        return {"weather": weather_to_mapping(spec), "applied": False}
    _src(d).set_weather(spec)
    return {"weather": weather_to_mapping(spec), "applied": True}


@command("weather_get", "the weather now and the preset names", role="observer", needs="weather")
def weather_get(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    return {**_src(d).weather_state(), "presets": sorted(_presets())}


@command(
    "weather_preset", "apply a named preset (bundled or your own)", Arg("name", "string", "preset name", required=True), needs="weather"
)
def weather_preset(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    known = _presets()
    if a["name"] not in known:
        raise CommandError(wire.NOT_FOUND, f"no weather preset {a['name']!r}; presets: {', '.join(sorted(known))}")
    spec = known[a["name"]]
    _src(d).set_weather(spec)
    return {"name": a["name"], "weather": weather_to_mapping(spec)}


@command(
    "weather_save",
    "save the weather now as your own preset",
    Arg("name", "string", "preset name (letters, digits, _ and -)", required=True),
    needs="weather",
)
def weather_save(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    name = a["name"]
    if not all(c.isalnum() or c in "_-" for c in name):
        raise CommandError(wire.BAD_ARGS, f"weather_save: preset names use letters, digits, _ and - only, got {name!r}")
    if name in presets():
        raise CommandError(wire.BAD_ARGS, f"weather_save: {name!r} is a bundled preset; choose another name")
    path = user_weather_presets()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        save_preset(path, name, _src(d).sim.weather.spec)
    except (OSError, SimError) as exc:
        raise CommandError(wire.SIM_ERROR, f"cannot save the preset to {path}: {exc}") from None
    return {"name": name, "path": str(path)}


@command(
    "gust",
    "trigger a MIL-F-8785C 1-cosine gust along a body axis (clear = true cancels one in progress)",
    Arg("amplitude_mps", "number", "peak gust velocity, m/s (+ along the axis)", lo=-50.0, hi=50.0),
    Arg("length_m", "number", "distance over which it builds up, m", lo=1.0, hi=2000.0),
    Arg("axis", "string", "u (along x), v (along y) or w (along z, + down)", choices=("u", "v", "w")),
    Arg("shape", "string", "full: up and back down over 2 lengths; hold: up then hold", choices=("full", "hold")),
    Arg("clear", "bool", "cancel the gust in progress"),
    needs="weather",
)
def gust(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    if a.get("clear"):
        _src(d).trigger_gust(None)
        return {"gust": None}
    missing = [k for k in ("amplitude_mps", "length_m", "axis") if k not in a]
    if missing:
        raise CommandError(wire.BAD_ARGS, f"gust: missing argument(s) {', '.join(missing)} (or clear = true)")
    try:
        g = CosineGust(a["amplitude_mps"], a["length_m"], a["axis"], a.get("shape", "full"))
    except SimError as exc:
        raise _sim_error(exc) from None
    _src(d).trigger_gust(g)
    return {"amplitude_mps": g.amplitude_mps, "length_m": g.length_m, "axis": g.axis, "shape": g.shape}


@command(
    "storm",
    "place an Oseguera-Bowles microburst (downdraft and outflow) ahead of the aircraft or at a position; clear = true removes it",
    Arg("ahead_m", "number", "centre this far ahead along the ground track, m", lo=0.0, hi=100_000.0),
    Arg("north_m", "number", "centre north position, m"),
    Arg("east_m", "number", "centre east position, m"),
    Arg("radius_m", "number", "downdraft radius, m", lo=100.0, hi=10_000.0),
    Arg("u_max_mps", "number", "peak outflow, m/s", lo=0.0, hi=60.0),
    Arg("z_star_m", "number", "depth of the outflow, m", lo=50.0, hi=5000.0),
    Arg("eps_m", "number", "boundary-layer depth, m (less than z_star_m)", lo=1.0, hi=2000.0),
    Arg("clear", "bool", "remove the storm cell"),
    needs="weather",
)
def storm(d: "Daemon", a: dict[str, Any]) -> dict[str, Any]:
    if a.get("clear"):
        _src(d).place_storm(None)
        return {"storm": None}
    s = dict(zip(d.source.signal_names, d.source.current().tolist()))
    if "ahead_m" in a and ("north_m" in a or "east_m" in a):
        raise CommandError(wire.BAD_ARGS, "storm: give ahead_m or north_m/east_m, not both")
    if "north_m" in a or "east_m" in a:
        north, east = a.get("north_m", s["north_m"]), a.get("east_m", s["east_m"])
    else:
        import math

        ahead = a.get("ahead_m", 3000.0)
        north = s["north_m"] + ahead * math.cos(s["track_rad"])
        east = s["east_m"] + ahead * math.sin(s["track_rad"])
    try:
        m = Microburst(north, east, a.get("radius_m", 1000.0), a.get("u_max_mps", 20.0), a.get("z_star_m", 600.0), a.get("eps_m", 60.0))
    except SimError as exc:
        raise _sim_error(exc) from None
    _src(d).place_storm(m)
    return {"storm": {"north_m": m.north_m, "east_m": m.east_m, "radius_m": m.radius_m, "u_max_mps": m.u_max_mps}}
