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

from console.units import parse_number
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
KT_PER_MPS = 1.0 / MPS_PER_KT
FT_PER_M = 1.0 / M_PER_FT
DEG_PER_RAD = 1.0 / RAD_PER_DEG

Row = tuple[str, str, str]


@dataclass
class FormValues:
    """Every text and choice of the form (FTE units)."""

    surface_from: str = ""
    surface_speed: str = ""
    layers: list[Row] = field(default_factory=list)
    """(altitude ft MSL, from deg, speed kt)"""
    intensity: str = "none"
    spec: str = "8785c"
    seed: str = "0"
    w20: str = ""
    poe: str = ""
    isa: str = "0"
    qnh: str = f"{P_SL / PA_PER_HPA:g}"
    visibility: str = "40"
    vis_unit: str = "km"
    precipitation: str = "none"
    precipitation_type: str = "rain"
    thunderstorm: str = "0"
    clouds: list[Row] = field(default_factory=list)
    """(base ft MSL, tops ft MSL, cover)"""


def fmt(v: float, digits: int = 3) -> str:
    """A value as a short text: 20, 1013.25, 304.8 (no float noise from unit conversions)."""
    r = round(v, digits)
    return f"{r:.10g}" if r != 0 else "0"


def _f(m: dict[str, Any], key: str, default: float = math.nan) -> float:
    v = m.get(key)
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) else default


def _map(v: Any) -> dict[str, Any]:
    return v if isinstance(v, dict) else {}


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
    s = _map(w.get("surface"))
    if s:
        fv.surface_from = fmt(_f(s, "from_rad", 0.0) * DEG_PER_RAD, 1)
        fv.surface_speed = fmt(_f(s, "speed_mps", 0.0) * KT_PER_MPS, 2)
    for x in w.get("layers") or []:
        x = _map(x)
        fv.layers.append(
            (
                fmt(_f(x, "alt_m", 0.0) * FT_PER_M, 0),
                fmt(_f(x, "from_rad", 0.0) * DEG_PER_RAD, 1),
                fmt(_f(x, "speed_mps", 0.0) * KT_PER_MPS, 2),
            )
        )
    t = _map(w.get("turbulence"))
    fv.spec = str(t.get("spec", "8785c"))
    fv.seed = str(int(_f(t, "seed", 0.0)))
    if "w20_mps" in t or "poe" in t:
        fv.intensity = EXPLICIT
        fv.w20 = fmt(_f(t, "w20_mps", 0.0) * KT_PER_MPS, 2)
        fv.poe = f"{_f(t, 'poe', 1e-3):g}"
    else:
        fv.intensity = str(t.get("intensity", "none"))
    fv.isa = fmt(_f(w, "isa_dev_k", 0.0), 2)
    fv.qnh = fmt(_f(w, "qnh_pa", P_SL) / PA_PER_HPA, 2)
    fv.visibility = fmt(_f(w, "visibility_m", 40000.0) / VIS_UNITS[fv.vis_unit], 3)
    fv.precipitation = str(w.get("precipitation", "none"))
    fv.precipitation_type = str(w.get("precipitation_type", "rain"))
    fv.thunderstorm = str(int(_f(w, "thunderstorm", 0.0)))
    for c in w.get("clouds") or []:
        c = _map(c)
        fv.clouds.append((fmt(_f(c, "base_m", 0.0) * FT_PER_M, 0), fmt(_f(c, "tops_m", 0.0) * FT_PER_M, 0), str(c.get("cover", "few"))))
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


def _rows(rows: list[Row], what: str) -> list[tuple[int, Row]]:
    """The rows with something in them (a row left wholly blank is ignored), numbered from 1."""
    out = []
    for i, row in enumerate(rows, 1):
        if not any(str(c).strip() for c in row[:2]) and not str(row[2]).strip():
            continue
        out.append((i, row))
    return out


def weather_from_form(fv: FormValues, ranges: Ranges) -> dict[str, Any]:
    """The ``weather`` command's map from the form; ValueError names the first bad field."""
    out: dict[str, Any] = {}
    isa = parse_number(fv.isa, "ISA deviation")
    ranges.check("isa_dev", isa, 1.0, "K", "ISA deviation")
    out["isa_dev_k"] = isa
    qnh = parse_number(fv.qnh, "QNH")
    ranges.check("qnh", qnh, PA_PER_HPA, "hPa", "QNH")
    out["qnh_hpa"] = qnh
    if fv.vis_unit not in VIS_UNITS:
        raise ValueError(f"visibility unit {fv.vis_unit!r} is not one of {', '.join(VIS_UNITS)}")
    vis = parse_number(fv.visibility, "visibility")
    ranges.check("visibility", vis, VIS_UNITS[fv.vis_unit], fv.vis_unit, "visibility")
    out[f"visibility_{fv.vis_unit}"] = vis
    out["precipitation"] = _choice(fv.precipitation, ranges.choices("precipitation", PRECIPITATIONS), "precipitation")
    out["precipitation_type"] = _choice(
        fv.precipitation_type, ranges.choices("precipitation_type", PRECIPITATION_TYPES), "precipitation type"
    )
    try:
        level = int(fv.thunderstorm)
    except ValueError:
        raise ValueError(f"thunderstorm level {fv.thunderstorm!r} is not 0..3") from None
    if not 0 <= level <= 3:
        raise ValueError(f"thunderstorm level must be 0..3, got {level}")
    out["thunderstorm"] = level
    if fv.surface_from.strip() or fv.surface_speed.strip():
        wfrom = parse_number(fv.surface_from, "surface wind direction")
        speed = parse_number(fv.surface_speed, "surface wind speed")
        ranges.check("surface.from", wfrom, RAD_PER_DEG, "deg", "surface wind direction")
        ranges.check("surface.speed", speed, MPS_PER_KT, "kt", "surface wind speed")
        out["surface"] = {"from_deg": wfrom, "speed_kt": speed}
    layers = []
    last: tuple[int, float] | None = None
    rows = _rows(fv.layers, "wind layer")
    if len(rows) > ranges.max_items("layers[].alt", MAX_LAYERS):
        raise ValueError(f"{len(rows)} wind layers; at most {ranges.max_items('layers[].alt', MAX_LAYERS)}")
    for i, (alt_t, from_t, speed_t) in rows:
        alt = parse_number(alt_t, f"wind layer {i} altitude")
        wfrom = parse_number(from_t, f"wind layer {i} direction")
        speed = parse_number(speed_t, f"wind layer {i} speed")
        ranges.check("layers[].alt", alt, M_PER_FT, "ft", f"wind layer {i} altitude")
        ranges.check("layers[].from", wfrom, RAD_PER_DEG, "deg", f"wind layer {i} direction")
        ranges.check("layers[].speed", speed, MPS_PER_KT, "kt", f"wind layer {i} speed")
        if last is not None and not alt > last[1]:
            raise ValueError(
                f"wind layers out of order: layer {i} at {alt:g} ft is not above "
                f"layer {last[0]} at {last[1]:g} ft (altitudes must increase)"
            )
        last = (i, alt)
        layers.append({"alt_ft": alt, "from_deg": wfrom, "speed_kt": speed})
    out["layers"] = layers
    spec = _choice(fv.spec, ranges.choices("turbulence.spec", SPECS), "turbulence spec")
    try:
        seed = int(fv.seed.strip() or "0")
    except ValueError:
        raise ValueError(f"turbulence seed {fv.seed!r} is not a whole number") from None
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
    out["turbulence"] = turb
    clouds = []
    prev: tuple[int, float] | None = None
    rows = _rows(fv.clouds, "cloud layer")
    if len(rows) > ranges.max_items("clouds[].base", MAX_CLOUDS):
        raise ValueError(f"{len(rows)} cloud layers; at most {ranges.max_items('clouds[].base', MAX_CLOUDS)}")
    for i, (base_t, tops_t, cover) in rows:
        base = parse_number(base_t, f"cloud layer {i} base")
        tops = parse_number(tops_t, f"cloud layer {i} tops")
        ranges.check("clouds[].base", base, M_PER_FT, "ft", f"cloud layer {i} base")
        ranges.check("clouds[].tops", tops, M_PER_FT, "ft", f"cloud layer {i} tops")
        if not tops > base:
            raise ValueError(f"cloud layer {i}: tops {tops:g} ft must be above the base {base:g} ft")
        if prev is not None and not base > prev[1]:
            raise ValueError(f"cloud layers out of order: layer {i} base {base:g} ft is not above layer {prev[0]}'s {prev[1]:g} ft")
        prev = (i, base)
        clouds.append(
            {"base_ft": base, "tops_ft": tops, "cover": _choice(cover, ranges.choices("clouds[].cover", COVERS), f"cloud layer {i} cover")}
        )
    out["clouds"] = clouds
    return out


def _choice(v: str, choices: tuple[Any, ...], what: str) -> str:
    if v not in [str(c) for c in choices]:
        raise ValueError(f"{what}: choose one of {', '.join(map(str, choices))}")
    return v


def summary(w: dict[str, Any] | None) -> str:
    """One line for the daemon's weather: wind, turbulence, ISA, QNH, visibility."""
    if not w:
        return "unknown"
    parts = []
    s = _map(w.get("surface"))
    if s:
        parts.append(f"sfc {fmt(_f(s, 'from_rad', 0.0) * DEG_PER_RAD, 0)}°/{fmt(_f(s, 'speed_mps', 0.0) * KT_PER_MPS, 0)} kt")
    layers = w.get("layers") or []
    if layers:
        parts.append(f"{len(layers)} wind layer{'s' if len(layers) != 1 else ''}")
    if not parts:
        parts.append("no wind")
    t = _map(w.get("turbulence"))
    if t.get("intensity", "none") != "none":
        parts.append(f"{t['intensity']} turbulence")
    elif "w20_mps" in t:
        parts.append(f"turbulence W20 {fmt(_f(t, 'w20_mps', 0.0) * KT_PER_MPS, 0)} kt")
    parts.append(f"ISA{_f(w, 'isa_dev_k', 0.0):+g}")
    parts.append(f"QNH {fmt(_f(w, 'qnh_pa', P_SL) / PA_PER_HPA, 1)}")
    parts.append(f"vis {fmt(_f(w, 'visibility_m', 40000.0) / 1000.0, 1)} km")
    return ", ".join(parts)
