"""Weather and X-Plane, both ways: the weather part of a dataref catalogue (which datarefs, their
units, how our categories map onto X-Plane's scales), :func:`weather_writes`, which turns the
daemon's weather map (``sim_core.environment.weather.weather_to_mapping``: SI keys) into DREFs, and
:func:`weather_from_datarefs`, its inverse (what the fake X-Plane makes of the weather datarefs
written to it).

XP10/11 have three wind layers (``sim/weather/wind_*[0..2]``) and three cloud layers; XP12 writes
the 13-level ``sim/weather/region/*`` arrays.  Our surface wind (20 ft AGL) becomes X-Plane's
lowest layer at the terrain elevation + 20 ft; unused X-Plane layers repeat the top layer higher up
(the wind holds above the top layer, as ours does); the shear ("gust") speed is written 0.  What a
version cannot carry (too many layers, snow, a thunderstorm level on XP12, turbulence given as
w20/poe) raises "X-Plane N cannot ...".

The inverse reads the layers back, drops the padding (a top layer repeating the one below), takes
a lowest layer at the terrain + 20 ft for the surface wind and the nearest of our levels for the
turbulence, precipitation, thunderstorm and cloud cover; what X-Plane does not carry (the
turbulence model and seed; the thunderstorm level on XP12) is kept from the weather in force.  A
weather map written and read back is the same weather within float32 and the unit conversions
(``tests/xplane/test_weather.py`` derives the bound).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from sim_core.environment.weather import ISA_DEV_RANGE_K, QNH_RANGE_PA, VISIBILITY_RANGE_M
from sim_core.environment.wind import ALT_RANGE_M, SURFACE_REF_AGL_M
from sim_core.units import P_SL, T_SL
from xplane.catalogue_schema import Reader, check_path, parse_unit
from xplane.errors import XPlaneError
from xplane.xpunits import Conversion

ISA_SEA_LEVEL_K = T_SL  # standard sea-level temperature (U.S. Standard Atmosphere 1976, sim_core.units)
COVERS = ("few", "scattered", "broken", "overcast")
TURBULENCE = ("none", "light", "moderate", "severe")
PRECIPITATION = ("none", "light", "moderate", "heavy")
Writes = list[tuple[str, float]]


@dataclass(frozen=True)
class WeatherRef:
    dataref: str
    conversion: Conversion
    facts: tuple[str, ...] = ()


@dataclass(frozen=True)
class WeatherMapping:
    """What a version's weather datarefs are and how our weather map's values land in them."""

    wind_layers: int
    wind_pad_step_m: float
    wind: dict[str, WeatherRef]
    """By TOML key (:data:`WIND_FIELDS`): arrays of ``wind_layers`` elements."""
    turbulence_levels: dict[str, float]
    visibility: WeatherRef
    rain: WeatherRef
    rain_levels: dict[str, float]
    snow_unsupported: str
    thunderstorm: WeatherRef | None
    thunderstorm_levels: tuple[float, ...]
    thunderstorm_unsupported: str | None
    sealevel_pressure: WeatherRef
    sealevel_temperature: WeatherRef
    cloud_layers: int
    cloud: dict[str, WeatherRef]
    """By TOML key (:data:`CLOUD_FIELDS`): arrays of ``cloud_layers`` elements."""
    cloud_covers: dict[str, tuple[int, float]]
    """cover -> (X-Plane cloud type, coverage as a fraction of the sky)."""
    cloud_clear: tuple[int, float]
    before: tuple[tuple[str, float], ...]
    after: tuple[tuple[str, float], ...]


WIND_FIELDS = {"wind_altitude": "m", "wind_from": "rad", "wind_speed": "m/s", "shear_from": "rad", "shear_speed": "m/s", "turbulence": "1"}
CLOUD_FIELDS = {"cloud_type": "1", "cloud_coverage": "1", "cloud_base": "m", "cloud_tops": "m"}


def _wref(r: Reader, key: str, si: str) -> WeatherRef:
    t = r.table(key)
    assert t is not None
    path = check_path(t, "dataref", t.get("dataref", "str"))
    conv = parse_unit(t, t.get("unit", "str"), si)
    used = t.fact_list()
    t.done()
    return WeatherRef(path, conv, used)


def _levels(r: Reader, key: str, names: tuple[str, ...]) -> dict[str, float]:
    t = r.table(key)
    assert t is not None
    out = {n: t.get(n, "float") for n in names}
    for n, v in out.items():
        if not 0.0 <= v <= 1.0:
            t.fail(f"{v!r} is not a fraction 0..1 of X-Plane's full scale", n)
    t.done()
    return out


def _writes(r: Reader, key: str) -> tuple[tuple[str, float], ...]:
    out = []
    for t in r.tables(key):
        out.append((check_path(t, "dataref", t.get("dataref", "str")), t.get("value", "float")))
        t.done()
    return tuple(out)


def _cloud(r: Reader) -> tuple[int, float]:
    out = (r.get("type", "int"), r.get("coverage", "float"))
    if not 0.0 <= out[1] <= 1.0:
        r.fail(f"coverage {out[1]!r} is not a fraction 0..1 of the sky", "coverage")
    r.done()
    return out


def parse_weather(r: Reader) -> WeatherMapping:
    layers = r.get("wind_layers", "int")
    clouds = r.get("cloud_layers", "int")
    step = r.get("wind_pad_step_m", "float")
    if layers < 1 or clouds < 1 or step <= 0.0:
        r.fail("wind_layers and cloud_layers must be >= 1 and wind_pad_step_m > 0")
    wind = {k: _wref(r, k, si) for k, si in WIND_FIELDS.items()}
    thunder = _wref(r, "thunderstorm", "1") if r.has("thunderstorm") else None
    thunder_unsup = r.get("thunderstorm_unsupported", "str", required=thunder is None)
    if (thunder is None) == (thunder_unsup is None):
        r.fail("give exactly one of 'thunderstorm' and 'thunderstorm_unsupported'")
    levels: tuple[float, ...] = ()
    if thunder is not None:
        levels = tuple(r.get("thunderstorm_levels", "float_list"))
        if len(levels) != 4 or not all(0.0 <= v <= 1.0 for v in levels):
            r.fail("four fractions 0..1 (none, light, moderate, severe)", "thunderstorm_levels")
    covers_r = r.table("cloud_covers")
    assert covers_r is not None
    covers = {}
    for c in COVERS:
        covers[c] = _cloud(covers_r.table(c))  # type: ignore[arg-type]
    covers_r.done()
    out = WeatherMapping(
        wind_layers=layers,
        wind_pad_step_m=step,
        wind=wind,
        turbulence_levels=_levels(r, "turbulence_levels", TURBULENCE),
        visibility=_wref(r, "visibility", "m"),
        rain=_wref(r, "rain", "1"),
        rain_levels=_levels(r, "rain_levels", PRECIPITATION),
        snow_unsupported=r.get("snow_unsupported", "str"),
        thunderstorm=thunder,
        thunderstorm_levels=levels,
        thunderstorm_unsupported=thunder_unsup,
        sealevel_pressure=_wref(r, "sealevel_pressure", "Pa"),
        sealevel_temperature=_wref(r, "sealevel_temperature", "K"),
        cloud_layers=clouds,
        cloud={k: _wref(r, k, si) for k, si in CLOUD_FIELDS.items()},
        cloud_covers=covers,
        cloud_clear=_cloud(r.table("cloud_clear")),  # type: ignore[arg-type]
        before=_writes(r, "before"),
        after=_writes(r, "after"),
    )
    r.done()
    return out


# ---------------------------------------------------------------------- our weather -> X-Plane
def _num(where: str, m: Mapping[str, Any], key: str, default: float | None = None) -> float:
    v = m.get(key, default) if isinstance(m, Mapping) else None
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise XPlaneError(f"weather map: {where}{key} must be a finite number, got {v!r}")
    return float(v)


def _array(ref: WeatherRef, i: int) -> str:
    return f"{ref.dataref}[{i}]"


def weather_writes(wm: WeatherMapping, m: Mapping[str, Any], *, version: int, ground_msl_m: float = 0.0) -> Writes:
    """The DREFs that give X-Plane ``version`` the weather map ``m`` (see the module docstring)."""
    xp = f"X-Plane {version}"
    if not isinstance(m, Mapping):
        raise XPlaneError(f"weather map must be a mapping, got {type(m).__name__}")
    out: Writes = list(wm.before)
    # --- winds
    layers: list[tuple[float, float, float]] = []
    surface = m.get("surface")
    if surface is not None:
        layers.append((_num("", {"ground_msl_m": ground_msl_m}, "ground_msl_m") + SURFACE_REF_AGL_M,
                       _num("surface.", surface, "from_rad"), _num("surface.", surface, "speed_mps")))  # fmt: skip
    given = m.get("layers", [])
    if not isinstance(given, (list, tuple)):
        raise XPlaneError(f"weather map: layers must be a list, got {given!r}")
    for i, layer in enumerate(given):
        where = f"layers[{i}]."
        layers.append((_num(where, layer, "alt_m"), _num(where, layer, "from_rad"), _num(where, layer, "speed_mps")))
    alt_ref = wm.wind["wind_altitude"]
    if len(layers) > wm.wind_layers:
        extra = " (the surface wind takes one)" if surface is not None else ""
        raise XPlaneError(
            f"{xp} cannot carry {len(layers)} wind layers{extra}: it has {wm.wind_layers} ({alt_ref.dataref}[0..{wm.wind_layers - 1}])"
        )
    for k, (alt, _f, _s) in enumerate(layers):
        if alt < 0.0:
            raise XPlaneError(f"{xp} cannot place a wind layer below sea level ({alt:g} m MSL)")
        if k and not alt > layers[k - 1][0]:
            below = layers[k - 1][0]
            raise XPlaneError(
                f"wind layer at {alt:g} m MSL is not above the one below ({below:g} m; the surface wind is at terrain + 20 ft)"
            )
    if not layers:
        layers = [(0.0, 0.0, 0.0)]  # calm
    while len(layers) < wm.wind_layers:
        alt, frm, spd = layers[-1]
        layers.append((alt + wm.wind_pad_step_m, frm, spd))
    turb = m.get("turbulence") or {}
    if not isinstance(turb, Mapping):
        raise XPlaneError(f"weather map: turbulence must be a mapping, got {turb!r}")
    if turb.get("w20_mps") is not None or turb.get("poe") is not None:
        raise XPlaneError(
            f"{xp} cannot take turbulence given as w20/poe: its turbulence is one 0..10 level per wind layer;"
            f" give an intensity ({', '.join(TURBULENCE[1:])})"
        )
    intensity = turb.get("intensity", "none")
    if intensity not in wm.turbulence_levels:
        raise XPlaneError(f"weather map: turbulence intensity {intensity!r} is not one of {', '.join(TURBULENCE)}")
    level = wm.wind["turbulence"].conversion.from_si(wm.turbulence_levels[intensity])
    w = wm.wind
    for i, (alt, frm, spd) in enumerate(layers):
        direction = w["wind_from"].conversion.from_si(frm % (2.0 * math.pi))
        out += [
            (_array(w["wind_altitude"], i), w["wind_altitude"].conversion.from_si(alt)),
            (_array(w["wind_from"], i), direction),
            (_array(w["wind_speed"], i), w["wind_speed"].conversion.from_si(spd)),
            (_array(w["shear_from"], i), direction),
            (_array(w["shear_speed"], i), w["shear_speed"].conversion.from_si(0.0)),
            (_array(w["turbulence"], i), level),
        ]
    # --- visibility, precipitation, storms, sea-level pressure and temperature
    out.append((wm.visibility.dataref, wm.visibility.conversion.from_si(_num("", m, "visibility_m"))))
    precipitation = m.get("precipitation", "none")
    if precipitation not in wm.rain_levels:
        raise XPlaneError(f"weather map: precipitation {precipitation!r} is not one of {', '.join(PRECIPITATION)}")
    if precipitation != "none" and m.get("precipitation_type", "rain") == "snow":
        raise XPlaneError(f"{xp} cannot {wm.snow_unsupported}")
    out.append((wm.rain.dataref, wm.rain.conversion.from_si(wm.rain_levels[precipitation])))
    storm = m.get("thunderstorm", 0)
    if isinstance(storm, bool) or not isinstance(storm, int) or not 0 <= storm <= 3:
        raise XPlaneError(f"weather map: thunderstorm must be 0..3, got {storm!r}")
    if wm.thunderstorm is not None:
        out.append((wm.thunderstorm.dataref, wm.thunderstorm.conversion.from_si(wm.thunderstorm_levels[storm])))
    elif storm:
        raise XPlaneError(f"{xp} cannot {wm.thunderstorm_unsupported}")
    out.append((wm.sealevel_pressure.dataref, wm.sealevel_pressure.conversion.from_si(_num("", m, "qnh_pa", P_SL))))
    t_sl = ISA_SEA_LEVEL_K + _num("", m, "isa_dev_k", 0.0)
    out.append((wm.sealevel_temperature.dataref, wm.sealevel_temperature.conversion.from_si(t_sl)))
    # --- clouds
    clouds = m.get("clouds", [])
    if not isinstance(clouds, (list, tuple)):
        raise XPlaneError(f"weather map: clouds must be a list, got {clouds!r}")
    if len(clouds) > wm.cloud_layers:
        raise XPlaneError(f"{xp} cannot carry {len(clouds)} cloud layers: it has {wm.cloud_layers}")
    c = wm.cloud
    for i in range(wm.cloud_layers):
        if i < len(clouds):
            layer = clouds[i]
            cover = layer.get("cover") if isinstance(layer, Mapping) else None
            if cover not in wm.cloud_covers:
                raise XPlaneError(f"weather map: clouds[{i}].cover {cover!r} is not one of {', '.join(COVERS)}")
            ctype, coverage = wm.cloud_covers[cover]
            out += [
                (_array(c["cloud_type"], i), float(ctype)),
                (_array(c["cloud_coverage"], i), c["cloud_coverage"].conversion.from_si(coverage)),
                (_array(c["cloud_base"], i), c["cloud_base"].conversion.from_si(_num(f"clouds[{i}].", layer, "base_m"))),
                (_array(c["cloud_tops"], i), c["cloud_tops"].conversion.from_si(_num(f"clouds[{i}].", layer, "tops_m"))),
            ]
        else:
            ctype, coverage = wm.cloud_clear
            out += [
                (_array(c["cloud_type"], i), float(ctype)),
                (_array(c["cloud_coverage"], i), c["cloud_coverage"].conversion.from_si(coverage)),
            ]
    out += list(wm.after)
    return out


# ---------------------------------------------------------------------- X-Plane -> our weather
Read = Callable[[str], float | None]
"""A dataref's value by path (``path[i]`` for an array element); None when it is not there (read as 0)."""


def _nearest(levels: Mapping[str, float], x: float) -> str:
    return min(levels, key=lambda k: abs(levels[k] - x))


def _clamp(x: float, bounds: tuple[float, float]) -> float:
    return min(max(x, bounds[0]), bounds[1])


def weather_from_datarefs(wm: WeatherMapping, read: Read, *, ground_msl_m: float, unchanged: Mapping[str, Any]) -> dict[str, Any]:
    """The weather map (SI keys, as ``weather_to_mapping`` writes it) that X-Plane's weather datarefs
    hold: the inverse of :func:`weather_writes` (see the module docstring).  ``unchanged`` is the
    weather map in force, for what X-Plane does not carry."""

    def scalar(ref: WeatherRef) -> float:
        return ref.conversion.to_si(read(ref.dataref) or 0.0)

    def column(ref: WeatherRef, n: int) -> list[float]:
        return [ref.conversion.to_si(read(_array(ref, i)) or 0.0) for i in range(n)]

    w, n = wm.wind, wm.wind_layers
    alts, froms, speeds = column(w["wind_altitude"], n), column(w["wind_from"], n), column(w["wind_speed"], n)
    layers = [(a, f % (2.0 * math.pi), max(0.0, s)) for a, f, s in zip(alts, froms, speeds, strict=True)]
    while len(layers) > 1 and abs(layers[-1][1] - layers[-2][1]) < 1e-4 and abs(layers[-1][2] - layers[-2][2]) < 1e-3:
        layers.pop()  # the padding above the top layer
    surface = layers.pop(0) if layers and abs(layers[0][0] - (ground_msl_m + SURFACE_REF_AGL_M)) < 0.5 else None
    if surface is None and all(s == 0.0 for _, _, s in layers):
        layers = []  # calm
    kept: list[tuple[float, float, float]] = []
    for a, f, s in layers:
        if ALT_RANGE_M[0] <= a <= ALT_RANGE_M[1] and (not kept or a > kept[-1][0]):
            kept.append((a, f, s))
    turbulence = max(column(w["turbulence"], n) or [0.0])
    old_turbulence = unchanged.get("turbulence") or {}
    m: dict[str, Any] = {
        "isa_dev_k": _clamp(scalar(wm.sealevel_temperature) - ISA_SEA_LEVEL_K, ISA_DEV_RANGE_K),
        "qnh_pa": _clamp(scalar(wm.sealevel_pressure), QNH_RANGE_PA),
        "visibility_m": _clamp(scalar(wm.visibility), VISIBILITY_RANGE_M),
        "precipitation": _nearest(wm.rain_levels, scalar(wm.rain)),
        "precipitation_type": "rain",
        "thunderstorm": int(unchanged.get("thunderstorm", 0)),
        "layers": [{"alt_m": a, "from_rad": f, "speed_mps": s} for a, f, s in kept],
        "turbulence": {
            "spec": old_turbulence.get("spec", "8785c"),
            "intensity": _nearest(wm.turbulence_levels, turbulence),
            "seed": int(old_turbulence.get("seed", 0)),
        },
    }
    if wm.thunderstorm is not None:
        x = scalar(wm.thunderstorm)
        m["thunderstorm"] = min(range(len(wm.thunderstorm_levels)), key=lambda k: abs(wm.thunderstorm_levels[k] - x))
    if surface is not None:
        m["surface"] = {"from_rad": surface[1], "speed_mps": surface[2]}
    m["clouds"] = _clouds_from_datarefs(wm, read)
    return m


def _clouds_from_datarefs(wm: WeatherMapping, read: Read) -> list[dict[str, Any]]:
    c, k = wm.cloud, wm.cloud_layers

    def column(key: str) -> list[float]:
        ref = c[key]
        return [ref.conversion.to_si(read(_array(ref, i)) or 0.0) for i in range(k)]

    types, cover, base, tops = column("cloud_type"), column("cloud_coverage"), column("cloud_base"), column("cloud_tops")
    out: list[dict[str, Any]] = []
    for i in range(k):
        if cover[i] <= 0.01 or tops[i] <= base[i] or (out and base[i] <= out[-1]["base_m"]):
            continue  # clear, or not a layer our weather can hold

        def mismatch(name: str, i: int = i) -> float:
            ctype, coverage = wm.cloud_covers[name]
            return abs(coverage - cover[i]) + (0.0 if ctype == round(types[i]) else 0.5)

        out.append({"base_m": base[i], "tops_m": tops[i], "cover": min(wm.cloud_covers, key=mismatch)})
    return out
