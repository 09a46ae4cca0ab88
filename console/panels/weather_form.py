"""The Environment form's values, without widgets: the daemon's weather (the SI mapping that
``weather_get`` and ``weather`` return) as the texts an FTE edits (ft, kt, deg, hPa), and those
texts back as the weather map the ``weather`` command takes (unit-suffixed keys: ``from_deg``,
``speed_kt``, ``alt_ft``, ``qnh_hpa``; the daemon converts).

Checks here are the ones an FTE should hear about before anything is sent (a number that is not
one, a range, the order of the layers); the daemon validates the whole map again (preview).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from console.units import DEG, FT, KT, parse_number, parse_whole
from console.values import mapping, number
from sim_core.units import M_PER_FT, M_PER_NMI, MPS_PER_KT, P_SL, PA_PER_HPA, RAD_PER_DEG

VIS_UNITS: dict[str, float] = {"m": 1.0, "km": 1000.0, "sm": 5280.0 * M_PER_FT, "nmi": M_PER_NMI}
"""Visibility unit -> m per unit (a statute mile is 5280 ft exactly, NIST SP 811 B.8)."""
INTENSITIES = ("none", "light", "moderate", "severe")
EXPLICIT = "w20/poe"
"""The turbulence 'intensity' choice that gives W20 and a probability of exceedance instead."""
SPECS = ("8785c", "1797")
PRECIPITATIONS = ("none", "light", "moderate", "heavy")
PRECIPITATION_TYPES = ("rain", "snow")
COVERS = ("few", "scattered", "broken", "overcast")
POES = (0.2, 0.1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6)
THUNDERSTORMS = ("none", "light", "moderate", "severe")
MAX_LAYERS = 13
MAX_CLOUDS = 3

Row = tuple[str, str, str]


@dataclass
class FormValues:
    """Every text and choice of the form (FTE units)."""

    surface_from: str = ""
    """deg true, where the surface wind blows from (blank, with the speed blank: no surface wind)"""
    surface_speed: str = ""
    """kt"""
    layers: list[Row] = field(default_factory=list)
    """(altitude ft MSL, from deg, speed kt)"""
    intensity: str = "none"
    """one of :data:`INTENSITIES`, or :data:`EXPLICIT` (then ``w20`` and ``poe``)"""
    spec: str = "8785c"
    seed: str = "0"
    w20: str = ""
    """kt, the wind speed at 20 ft that sets the turbulence intensity"""
    poe: str = ""
    """probability of exceedance, one of :data:`POES`"""
    isa: str = "0"
    """K (the same number in deg C)"""
    qnh: str = f"{P_SL / PA_PER_HPA:g}"
    """hPa"""
    visibility: str = "40"
    """in ``vis_unit``, one of :data:`VIS_UNITS`"""
    vis_unit: str = "km"
    precipitation: str = "none"
    precipitation_type: str = "rain"
    thunderstorm: str = "0"
    """level 0..3"""
    clouds: list[Row] = field(default_factory=list)
    """(base ft MSL, tops ft MSL, cover)"""


def fmt(v: float, digits: int = 3) -> str:
    """A value as a short text: 20, 1013.25, 304.8 (no float noise from unit conversions)."""
    r = round(v, digits)
    return f"{r:.10g}" if r != 0 else "0"


def weather_of(reply: Any) -> dict[str, Any] | None:
    """The SI weather map in a daemon reply (``weather_get``, ``weather``, ``weather_preset``):
    its ``weather`` entry, or the reply itself when it is the map."""
    if not isinstance(reply, dict):
        return None
    w = reply.get("weather")
    if isinstance(w, dict):
        return w
    if any(k in reply for k in ("isa_dev_k", "qnh_pa", "layers", "turbulence")):
        return reply
    return None


def form_from_weather(w: dict[str, Any], vis_unit: str = "km") -> FormValues:
    """The form's texts for the daemon's weather (the SI mapping of ``weather_to_mapping``)."""
    fv = FormValues(vis_unit=vis_unit if vis_unit in VIS_UNITS else "km")
    s = mapping(w.get("surface"))
    if s:
        fv.surface_from = fmt(number(s.get("from_rad"), 0.0) * DEG, 1)
        fv.surface_speed = fmt(number(s.get("speed_mps"), 0.0) * KT, 2)
    for x in w.get("layers") or []:
        x = mapping(x)
        fv.layers.append(
            (
                fmt(number(x.get("alt_m"), 0.0) * FT, 0),
                fmt(number(x.get("from_rad"), 0.0) * DEG, 1),
                fmt(number(x.get("speed_mps"), 0.0) * KT, 2),
            )
        )
    t = mapping(w.get("turbulence"))
    fv.spec = str(t.get("spec", "8785c"))
    fv.seed = str(int(number(t.get("seed"), 0.0)))
    if "w20_mps" in t or "poe" in t:
        fv.intensity = EXPLICIT
        fv.w20 = fmt(number(t.get("w20_mps"), 0.0) * KT, 2)
        fv.poe = f"{number(t.get('poe'), 1e-3):g}"
    else:
        fv.intensity = str(t.get("intensity", "none"))
    fv.isa = fmt(number(w.get("isa_dev_k"), 0.0), 2)
    fv.qnh = fmt(number(w.get("qnh_pa"), P_SL) / PA_PER_HPA, 2)
    fv.visibility = fmt(number(w.get("visibility_m"), 40000.0) / VIS_UNITS[fv.vis_unit], 3)
    fv.precipitation = str(w.get("precipitation", "none"))
    fv.precipitation_type = str(w.get("precipitation_type", "rain"))
    fv.thunderstorm = str(int(number(w.get("thunderstorm"), 0.0)))
    for c in w.get("clouds") or []:
        c = mapping(c)
        fv.clouds.append((fmt(number(c.get("base_m"), 0.0) * FT, 0), fmt(number(c.get("tops_m"), 0.0) * FT, 0), str(c.get("cover", "few"))))
    return fv


class Ranges:
    """Parameter ranges from the daemon's weather catalogue (SI), by dotted name."""

    def __init__(self, catalogue: list[dict[str, Any]] | None) -> None:
        self._by = {str(e.get("name")): e for e in catalogue or [] if isinstance(e, dict)}

    def check(self, name: str, v: float, factor: float, unit: str, what: str) -> None:
        """``v`` (display units, SI = v * factor) within the catalogue's range, else ValueError."""
        e = self._by.get(name, {})
        lo, hi = e.get("min"), e.get("max")
        si = v * factor
        lo_ok = not isinstance(lo, (int, float)) or si >= lo - 1e-9 * max(1.0, abs(lo))
        hi_ok = not isinstance(hi, (int, float)) or si <= hi + 1e-9 * max(1.0, abs(hi))
        if not (lo_ok and hi_ok):
            lo_t = f"{lo / factor:.6g}" if isinstance(lo, (int, float)) else "-inf"
            hi_t = f"{hi / factor:.6g}" if isinstance(hi, (int, float)) else "inf"
            raise ValueError(f"{what}: {v:g} {unit} is outside {lo_t}..{hi_t} {unit}".replace("  ", " "))

    def max_items(self, name: str, default: int) -> int:
        n = self._by.get(name, {}).get("max_items")
        return int(n) if isinstance(n, int) and not isinstance(n, bool) and n > 0 else default

    def choices(self, name: str, default: tuple[Any, ...]) -> tuple[Any, ...]:
        c = self._by.get(name, {}).get("choices")
        return tuple(c) if isinstance(c, list) and c else default


Column = tuple[str, str, float, str]
"""A number column of a layer table: (catalogue name, title, SI per display unit, display unit)."""
WIND_COLUMNS: tuple[Column, ...] = (
    ("layers[].alt", "altitude", M_PER_FT, "ft"),
    ("layers[].from", "direction", RAD_PER_DEG, "deg"),
    ("layers[].speed", "speed", MPS_PER_KT, "kt"),
)
CLOUD_COLUMNS: tuple[Column, ...] = (("clouds[].base", "base", M_PER_FT, "ft"), ("clouds[].tops", "tops", M_PER_FT, "ft"))


def _table(rows: list[Row], columns: tuple[Column, ...], ranges: Ranges, *, what: str, most: int) -> list[tuple[int, list[float], Row]]:
    """The rows with something in them (a row left wholly blank is ignored), numbered from 1, with
    their number columns parsed and within the catalogue's ranges; ValueError names the first bad
    field, or says there are more rows than the catalogue's (else ``most``) limit."""
    filled = [(i, row) for i, row in enumerate(rows, 1) if any(str(c).strip() for c in row)]
    limit = ranges.max_items(columns[0][0], most)
    if len(filled) > limit:
        raise ValueError(f"{len(filled)} {what}s; at most {limit}")
    out = []
    for i, row in filled:
        values = [parse_number(text, f"{what} {i} {title}") for text, (_, title, _, _) in zip(row, columns)]
        for v, (name, title, factor, unit) in zip(values, columns):
            ranges.check(name, v, factor, unit, f"{what} {i} {title}")
        out.append((i, values, row))
    return out


def weather_from_form(fv: FormValues, ranges: Ranges) -> dict[str, Any]:
    """The ``weather`` command's map from the form; ValueError names the first bad field."""
    out = _atmosphere(fv, ranges)
    if fv.surface_from.strip() or fv.surface_speed.strip():
        wfrom = parse_number(fv.surface_from, "surface wind direction")
        speed = parse_number(fv.surface_speed, "surface wind speed")
        ranges.check("surface.from", wfrom, RAD_PER_DEG, "deg", "surface wind direction")
        ranges.check("surface.speed", speed, MPS_PER_KT, "kt", "surface wind speed")
        out["surface"] = {"from_deg": wfrom, "speed_kt": speed}
    layers: list[dict[str, Any]] = []
    last: tuple[int, float] | None = None
    for i, (alt, wfrom, speed), _ in _table(fv.layers, WIND_COLUMNS, ranges, what="wind layer", most=MAX_LAYERS):
        if last is not None and not alt > last[1]:
            raise ValueError(
                f"wind layers out of order: layer {i} at {alt:g} ft is not above "
                f"layer {last[0]} at {last[1]:g} ft (altitudes must increase)"
            )
        last = (i, alt)
        layers.append({"alt_ft": alt, "from_deg": wfrom, "speed_kt": speed})
    out["layers"] = layers
    out["turbulence"] = _turbulence(fv, ranges)
    clouds: list[dict[str, Any]] = []
    prev: tuple[int, float] | None = None
    covers = ranges.choices("clouds[].cover", COVERS)
    for i, (base, tops), row in _table(fv.clouds, CLOUD_COLUMNS, ranges, what="cloud layer", most=MAX_CLOUDS):
        if not tops > base:
            raise ValueError(f"cloud layer {i}: tops {tops:g} ft must be above the base {base:g} ft")
        if prev is not None and not base > prev[1]:
            raise ValueError(f"cloud layers out of order: layer {i} base {base:g} ft is not above layer {prev[0]}'s {prev[1]:g} ft")
        prev = (i, base)
        clouds.append({"base_ft": base, "tops_ft": tops, "cover": _choice(row[2], covers, f"cloud layer {i} cover")})
    out["clouds"] = clouds
    return out


def _atmosphere(fv: FormValues, ranges: Ranges) -> dict[str, Any]:
    """ISA deviation, QNH, visibility, precipitation and thunderstorm of the ``weather`` map."""
    isa = parse_number(fv.isa, "ISA deviation")
    ranges.check("isa_dev", isa, 1.0, "K", "ISA deviation")
    qnh = parse_number(fv.qnh, "QNH")
    ranges.check("qnh", qnh, PA_PER_HPA, "hPa", "QNH")
    if fv.vis_unit not in VIS_UNITS:
        raise ValueError(f"visibility unit {fv.vis_unit!r} is not one of {', '.join(VIS_UNITS)}")
    vis = parse_number(fv.visibility, "visibility")
    ranges.check("visibility", vis, VIS_UNITS[fv.vis_unit], fv.vis_unit, "visibility")
    precipitation = _choice(fv.precipitation, ranges.choices("precipitation", PRECIPITATIONS), "precipitation")
    kind = _choice(fv.precipitation_type, ranges.choices("precipitation_type", PRECIPITATION_TYPES), "precipitation type")
    level = parse_whole(fv.thunderstorm, "thunderstorm level")
    if not 0 <= level <= 3:
        raise ValueError(f"thunderstorm level must be 0..3, got {level}")
    return {
        "isa_dev_k": isa,
        "qnh_hpa": qnh,
        f"visibility_{fv.vis_unit}": vis,
        "precipitation": precipitation,
        "precipitation_type": kind,
        "thunderstorm": level,
    }


def _turbulence(fv: FormValues, ranges: Ranges) -> dict[str, Any]:
    """The ``turbulence`` part of the ``weather`` map: an intensity, or W20 and a probability of exceedance."""
    spec = _choice(fv.spec, ranges.choices("turbulence.spec", SPECS), "turbulence spec")
    seed = parse_whole(fv.seed.strip() or "0", "turbulence seed")
    ranges.check("turbulence.seed", float(seed), 1.0, "", "turbulence seed")
    turb: dict[str, Any] = {"spec": spec, "seed": seed}
    if fv.intensity == EXPLICIT:
        w20 = parse_number(fv.w20, "turbulence W20")
        ranges.check("turbulence.w20", w20, MPS_PER_KT, "kt", "turbulence W20")
        poe = parse_number(fv.poe, "probability of exceedance")
        poes = ranges.choices("turbulence.poe", POES)
        if not any(math.isclose(poe, float(p), rel_tol=1e-6) for p in poes):
            raise ValueError(f"probability of exceedance {poe:g} is not one of {', '.join(f'{float(p):g}' for p in poes)}")
        turb.update(intensity="none", w20_kt=w20, poe=poe)
    else:
        turb["intensity"] = _choice(fv.intensity, ranges.choices("turbulence.intensity", INTENSITIES), "turbulence intensity")
    return turb


def _choice(v: str, choices: tuple[Any, ...], what: str) -> str:
    if v not in [str(c) for c in choices]:
        raise ValueError(f"{what}: choose one of {', '.join(map(str, choices))}")
    return v


def summary(w: dict[str, Any] | None) -> str:
    """One line for the daemon's weather: wind, turbulence, ISA, QNH, visibility."""
    if not w:
        return "unknown"
    parts = []
    s = mapping(w.get("surface"))
    if s:
        parts.append(f"sfc {fmt(number(s.get('from_rad'), 0.0) * DEG, 0)}°/{fmt(number(s.get('speed_mps'), 0.0) * KT, 0)} kt")
    layers = w.get("layers") or []
    if layers:
        parts.append(f"{len(layers)} wind layer{'s' if len(layers) != 1 else ''}")
    if not parts:
        parts.append("no wind")
    t = mapping(w.get("turbulence"))
    if t.get("intensity", "none") != "none":
        parts.append(f"{t['intensity']} turbulence")
    elif "w20_mps" in t:
        parts.append(f"turbulence W20 {fmt(number(t.get('w20_mps'), 0.0) * KT, 0)} kt")
    parts.append(f"ISA{number(w.get('isa_dev_k'), 0.0):+g}")
    parts.append(f"QNH {fmt(number(w.get('qnh_pa'), P_SL) / PA_PER_HPA, 1)}")
    parts.append(f"vis {fmt(number(w.get('visibility_m'), 40000.0) / 1000.0, 1)} km")
    return ", ".join(parts)
