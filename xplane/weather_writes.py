"""Weather into X-Plane: the weather part of a dataref catalogue (which datarefs, their units, how
our categories map onto X-Plane's scales) and :func:`weather_writes`, which turns the daemon's
weather map (``sim_core.environment.weather.weather_to_mapping``: SI keys) into DREFs.

XP10/11 have three wind layers (``sim/weather/wind_*[0..2]``) and three cloud layers; XP12 writes
the 13-level ``sim/weather/region/*`` arrays.  Our surface wind (20 ft AGL) becomes X-Plane's
lowest layer at the terrain elevation + 20 ft; unused X-Plane layers repeat the top layer higher up
(the wind holds above the top layer, as ours does); the shear ("gust") speed is written 0.  What a
version cannot carry (too many layers, snow, a thunderstorm level on XP12, turbulence given as
w20/poe) raises "X-Plane N cannot ...".
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from sim_core.environment.wind import SURFACE_REF_AGL_M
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


# ------------------------------------------------------------------------------------- writing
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
        w = f"layers[{i}]."
        layers.append((_num(w, layer, "alt_m"), _num(w, layer, "from_rad"), _num(w, layer, "speed_mps")))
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
