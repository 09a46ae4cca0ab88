"""The daemon's failure and weather handlers (declared in :mod:`ftelab.daemon.commands`).

Failures are given as the same plain map a scenario's ``[[failures]]`` entry holds (id, mode,
parameters, trigger); weather as the ``[weather]`` map, validated whole and applied at once (the
console stages its edits and sends them in one command).  Every refusal changes nothing.  Each
handler takes the source as the capability its command needs, and nothing of the daemon.
"""

from __future__ import annotations

import math

from ftelab import wire
from ftelab.daemon import commands as c
from ftelab.daemon.capabilities import Failures, Gusts, Storms, Weather, WireMap
from ftelab.daemon.dispatch import on_source, refusing
from ftelab.daemon.handlers import current
from ftelab.daemon.schema import Args, CommandError
from ftelab.paths import user_weather_presets
from sim_core.environment.gust import CosineGust, GustAxis, GustShape
from sim_core.environment.microburst import Microburst
from sim_core.environment.weather import (
    WeatherSpec,
    is_preset_name,
    load_presets,
    presets,
    save_preset,
    weather_from_mapping,
    weather_to_mapping,
)
from sim_core.errors import SimError


# ---------------------------------------------------------------- failures
@on_source(c.FAIL)
def fail(src: Failures, a: Args) -> WireMap:
    spec = {k: v for k, v in a.given().items() if k != "replace"}
    with refusing(wire.BAD_ARGS):
        listing = src.fail(spec, replace=a.flag("replace"))
    uid = listing["uid"]
    armed = listing.get("armed")
    entry = next((e for e in armed if isinstance(e, dict) and e.get("uid") == uid), None) if isinstance(armed, list) else None
    if entry is None:  # it fired at once: it is active
        active = listing.get("active")
        entry = next((e for e in active if isinstance(e, dict) and e.get("uid") == uid), None) if isinstance(active, list) else None
        return {**listing, "fires_at_t_s": entry.get("since_s") if entry else src.time_s()}
    return {**listing, "fires_at_t_s": entry.get("fires_at_t_s")}


@on_source(c.FAILURE_CLEAR)
def failure_clear(src: Failures, a: Args) -> WireMap:
    with refusing(wire.NOT_FOUND):
        return src.clear_failure(a.string("id"))


@on_source(c.FAILURE_CLEAR_ALL)
def failure_clear_all(src: Failures, a: Args) -> WireMap:
    return src.clear_failure(None)


@on_source(c.FAILURE_DISARM)
def failure_disarm(src: Failures, a: Args) -> WireMap:
    with refusing(wire.NOT_FOUND):
        return src.disarm_failure(a.integer("uid"))


@on_source(c.FAILURES)
def failures(src: Failures, a: Args) -> WireMap:
    return src.failure_listing()


# ---------------------------------------------------------------- weather
def _presets() -> dict[str, WeatherSpec]:
    """The bundled presets and the user's own (which may replace a bundled one's name)."""
    out = dict(presets())
    path = user_weather_presets()
    if path.exists():
        try:
            out.update(load_presets(path))
        except SimError as exc:
            raise CommandError(wire.SIM_ERROR, f"your presets file is unreadable: {exc}") from None
    return out


@on_source(c.WEATHER)
def weather(src: Weather, a: Args) -> WireMap:
    with refusing(wire.BAD_ARGS):
        spec = weather_from_mapping(a.mapping("weather"), "weather")
    if a.flag("preview"):
        return {"weather": weather_to_mapping(spec), "applied": False}
    src.set_weather(spec)
    return {"weather": weather_to_mapping(spec), "applied": True}


@on_source(c.WEATHER_GET)
def weather_get(src: Weather, a: Args) -> WireMap:
    return {**src.weather_state(), "presets": sorted(_presets())}


@on_source(c.WEATHER_PRESET)
def weather_preset(src: Weather, a: Args) -> WireMap:
    name = a.string("name")
    known = _presets()
    if name not in known:
        raise CommandError(wire.NOT_FOUND, f"no weather preset {name!r}; presets: {', '.join(sorted(known))}")
    src.set_weather(known[name])
    return {"name": name, "weather": weather_to_mapping(known[name])}


@on_source(c.WEATHER_SAVE)
def weather_save(src: Weather, a: Args) -> WireMap:
    name = a.string("name")
    if not is_preset_name(name):
        raise CommandError(wire.BAD_ARGS, f"weather_save: preset names use ASCII letters, digits, _ and - only, got {name!r}")
    if name in presets():
        raise CommandError(wire.BAD_ARGS, f"weather_save: {name!r} is a bundled preset; choose another name")
    path = user_weather_presets()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        save_preset(path, name, src.weather_spec())
    except (OSError, SimError) as exc:
        raise CommandError(wire.SIM_ERROR, f"cannot save the preset to {path}: {exc}") from None
    return {"name": name, "path": str(path)}


_AXES: dict[str, GustAxis] = {"u": "u", "v": "v", "w": "w"}
_SHAPES: dict[str, GustShape] = {"full": "full", "hold": "hold"}


@on_source(c.GUST)
def gust(src: Gusts, a: Args) -> WireMap:
    if a.flag("clear"):
        src.trigger_gust(None)
        return {"gust": None}
    missing = [k for k in ("amplitude_mps", "length_m", "axis") if k not in a]
    if missing:
        raise CommandError(wire.BAD_ARGS, f"gust: missing argument(s) {', '.join(missing)} (or clear = true)")
    with refusing(wire.BAD_ARGS):
        g = CosineGust(a.number("amplitude_mps"), a.number("length_m"), _AXES[a.string("axis")], _SHAPES[a.string("shape")])
    src.trigger_gust(g)
    return {"amplitude_mps": g.amplitude_mps, "length_m": g.length_m, "axis": g.axis, "shape": g.shape}


@on_source(c.STORM)
def storm(src: Storms, a: Args) -> WireMap:
    if a.flag("clear"):
        src.place_storm(None)
        return {"storm": None}
    s = current(src)
    north_m, east_m = a.get_number("north_m"), a.get_number("east_m")
    if "ahead_m" in a and (north_m is not None or east_m is not None):
        raise CommandError(wire.BAD_ARGS, "storm: give ahead_m or north_m/east_m, not both")
    if north_m is not None or east_m is not None:
        north = s["north_m"] if north_m is None else north_m
        east = s["east_m"] if east_m is None else east_m
    else:
        ahead = a.number("ahead_m")
        north = s["north_m"] + ahead * math.cos(s["track_rad"])
        east = s["east_m"] + ahead * math.sin(s["track_rad"])
    with refusing(wire.BAD_ARGS):
        m = Microburst(north, east, a.number("radius_m"), a.number("u_max_mps"), a.number("z_star_m"), a.number("eps_m"))
    src.place_storm(m)
    return {"storm": {"north_m": m.north_m, "east_m": m.east_m, "radius_m": m.radius_m, "u_max_mps": m.u_max_mps}}
