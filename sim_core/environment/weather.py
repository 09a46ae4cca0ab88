"""The weather: a validated specification, its mapping form (TOML, wire, presets), and the runtime
field that the simulation samples every step.

:class:`WeatherSpec` bundles the mean wind (:mod:`sim_core.environment.wind`), the turbulence
(:mod:`sim_core.environment.turbulence`), the ISA temperature deviation and QNH, and the visibility, clouds,
precipitation and thunderstorm level, which are carried as state only (for X-Plane and the console;
no physics uses them).  :class:`WeatherState` adds the runtime events (a 1-cosine gust,
:mod:`sim_core.environment.gust`; a downburst, :mod:`sim_core.environment.microburst`) and sums everything:

    wind_ned = mean(h) + downburst(n, e, h) + gust (frozen in NED at its trigger) + C_bn^T turbulence_body

The mapping form uses unit-suffixed keys (``speed_kt``, ``alt_ft``, ``qnh_hpa``) read by the strict
:class:`~sim_core.tomlread.Reader`; :func:`weather_to_mapping` writes SI keys, and the round trip is
exact.  A presets file holds one table per preset name, each in the mapping form.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any, Literal

import numpy as np

from sim_core.environment.gust import CosineGust
from sim_core.environment.microburst import Microburst
from sim_core.environment.turbulence import DOCUMENTS, INTENSITIES, MAX_W20_MPS, POE_VALUES, Dryden, TurbulenceSpec
from sim_core.environment.wind import (
    ALT_RANGE_M,
    MAX_LAYERS,
    MAX_WIND_MPS,
    SURFACE_REF_AGL_M,
    TWO_PI,
    WindLayer,
    WindProfile,
    mean_wind_ned,
)
from sim_core.errors import WeatherError
from sim_core.tomlread import UNITS, Reader, load_toml

Precipitation = Literal["none", "light", "moderate", "heavy"]
PrecipitationType = Literal["rain", "snow"]
CloudCover = Literal["few", "scattered", "broken", "overcast"]
PRECIPITATIONS: tuple[str, ...] = ("none", "light", "moderate", "heavy")
PRECIPITATION_TYPES: tuple[str, ...] = ("rain", "snow")
CLOUD_COVERS: tuple[str, ...] = ("few", "scattered", "broken", "overcast")
THUNDERSTORMS: tuple[str, ...] = ("none", "light", "moderate", "severe")  # index = level 0..3

ISA_DEV_RANGE_K = (-100.0, 100.0)  # as environment.check_environment
QNH_RANGE_PA = (85000.0, 110000.0)  # records: 870 hPa (Typhoon Tip, 1979), 1084.8 hPa (Tosontsengel, 2001)
VISIBILITY_RANGE_M = (0.0, 100000.0)
CLOUD_RANGE_M = (-1000.0, 30000.0)
MAX_CLOUD_LAYERS = 3  # X-Plane 10, 11 and 12 all have three cloud layers
STANDARD_QNH_PA = 101325.0  # ISO 2533:1975 sea-level pressure
PRESETS_RESOURCE = "environment/data/weather_presets.toml"
_NAME = re.compile(r"^[A-Za-z0-9_-]+$")


@dataclass(frozen=True)
class CloudLayer:
    """One cloud layer, MSL base and tops (m) and its cover."""

    base_m: float
    tops_m: float
    cover: CloudCover

    def __post_init__(self) -> None:
        for name in ("base_m", "tops_m"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not CLOUD_RANGE_M[0] <= v <= CLOUD_RANGE_M[1]:
                raise WeatherError(f"cloud layer: {name} must be within {CLOUD_RANGE_M[0]:g}..{CLOUD_RANGE_M[1]:g} m, got {v!r}")
        if not self.tops_m > self.base_m:
            raise WeatherError(f"cloud layer: tops {self.tops_m:g} m are not above the base {self.base_m:g} m")
        if self.cover not in CLOUD_COVERS:
            raise WeatherError(f"cloud layer: cover {self.cover!r} is not one of {', '.join(map(repr, CLOUD_COVERS))}")


def _in(name: str, v: Any, lo: float, hi: float, unit: str) -> None:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not lo <= v <= hi:
        raise WeatherError(f"weather: {name} must be within {lo:g}..{hi:g} {unit}, got {v!r}")


@dataclass(frozen=True)
class WeatherSpec:
    """Everything a user sets about the weather (SI)."""

    wind: WindProfile = field(default_factory=WindProfile)
    turbulence: TurbulenceSpec = field(default_factory=TurbulenceSpec)
    isa_dev_k: float = 0.0
    qnh_pa: float = STANDARD_QNH_PA
    visibility_m: float = 40000.0
    precipitation: Precipitation = "none"
    precipitation_type: PrecipitationType = "rain"
    clouds: tuple[CloudLayer, ...] = ()
    thunderstorm: int = 0
    """0 none, 1 light, 2 moderate, 3 severe (state only)."""

    def __post_init__(self) -> None:
        if not isinstance(self.wind, WindProfile) or not isinstance(self.turbulence, TurbulenceSpec):
            raise WeatherError("weather: wind must be a WindProfile and turbulence a TurbulenceSpec")
        _in("isa_dev_k", self.isa_dev_k, *ISA_DEV_RANGE_K, "K")
        _in("qnh_pa", self.qnh_pa, *QNH_RANGE_PA, "Pa")
        _in("visibility_m", self.visibility_m, *VISIBILITY_RANGE_M, "m")
        if self.precipitation not in PRECIPITATIONS:
            raise WeatherError(f"weather: precipitation {self.precipitation!r} is not one of {', '.join(map(repr, PRECIPITATIONS))}")
        if self.precipitation_type not in PRECIPITATION_TYPES:
            raise WeatherError(
                f"weather: precipitation_type {self.precipitation_type!r} is not one of {', '.join(map(repr, PRECIPITATION_TYPES))}"
            )
        if isinstance(self.thunderstorm, bool) or not isinstance(self.thunderstorm, int) or not 0 <= self.thunderstorm <= 3:
            raise WeatherError(f"weather: thunderstorm must be an integer 0..3 (none, light, moderate, severe), got {self.thunderstorm!r}")
        if not isinstance(self.clouds, tuple):
            object.__setattr__(self, "clouds", tuple(self.clouds))
        if len(self.clouds) > MAX_CLOUD_LAYERS:
            raise WeatherError(f"weather: {len(self.clouds)} cloud layers; at most {MAX_CLOUD_LAYERS} are allowed")
        for i, c in enumerate(self.clouds):
            if not isinstance(c, CloudLayer):
                raise WeatherError(f"weather: cloud layer {i} is not a CloudLayer")
            if i > 0 and not c.base_m > self.clouds[i - 1].base_m:
                raise WeatherError(f"cloud layer {i}: base {c.base_m:g} m is not above layer {i - 1}'s {self.clouds[i - 1].base_m:g} m")


# --- the mapping form -------------------------------------------------------------------------
def weather_from_mapping(data: dict[str, Any], where: str) -> WeatherSpec:
    """Read a weather mapping (unit-suffixed keys); ``where`` prefixes every error message."""
    return _read(Reader(data, "", where or "weather", WeatherError))


def _layer(r: Reader, *, surface: bool) -> WindLayer:
    alt = SURFACE_REF_AGL_M if surface else r.quantity("alt", "length", lo=ALT_RANGE_M[0], hi=ALT_RANGE_M[1])
    wfrom = r.quantity("from", "angle", lo=0.0, hi=TWO_PI * (1.0 + 1e-12))
    speed = r.quantity("speed", "speed", lo=0.0, hi=MAX_WIND_MPS)
    r.done()
    return WindLayer(alt_m=alt, from_rad=wfrom, speed_mps=speed)


def _turbulence(r: Reader) -> TurbulenceSpec:
    spec = r.str("spec", "8785c", choices=DOCUMENTS)
    intensity = r.str("intensity", "none", choices=INTENSITIES)
    seed = r.int("seed", 0, lo=0)
    w20 = r.quantity("w20", "speed", lo=0.0, hi=MAX_W20_MPS) if r.unit_key("w20", "speed", required=False) else None
    poe = r.number("poe") if r.has("poe") else None
    if poe is not None and not any(math.isclose(poe, v, rel_tol=1e-9) for v in POE_VALUES):
        r.fail(f"{poe:g} is not one of {', '.join(f'{v:g}' for v in POE_VALUES)}", "poe")
    try:
        out = TurbulenceSpec(spec=spec, intensity=intensity, w20_mps=w20, poe=poe, seed=seed)  # type: ignore[arg-type]
    except WeatherError as exc:  # the combination is wrong (intensity and w20/poe, or only one of w20/poe)
        r.fail(str(exc).removeprefix("turbulence: "))
        raise
    r.done()
    return out


def _read(r: Reader) -> WeatherSpec:
    isa = r.quantity("isa_dev", "temperature_delta", 0.0, lo=ISA_DEV_RANGE_K[0], hi=ISA_DEV_RANGE_K[1])
    qnh = r.quantity("qnh", "pressure", STANDARD_QNH_PA, lo=QNH_RANGE_PA[0], hi=QNH_RANGE_PA[1])
    vis = r.quantity("visibility", "distance", 40000.0, lo=VISIBILITY_RANGE_M[0], hi=VISIBILITY_RANGE_M[1])
    precip = r.str("precipitation", "none", choices=PRECIPITATIONS)
    ptype = r.str("precipitation_type", "rain", choices=PRECIPITATION_TYPES)
    thunder = r.int("thunderstorm", 0, lo=0)
    if thunder > 3:
        r.fail(f"must be 0..3 (none, light, moderate, severe), got {thunder}", "thunderstorm")
    sr = r.table("surface", required=False)
    surface = _layer(sr, surface=True) if sr is not None else None
    layer_readers = r.tables("layers")
    if len(layer_readers) > MAX_LAYERS:
        r.fail(f"{len(layer_readers)} layers; at most {MAX_LAYERS} are allowed", "layers")
    layers = []
    for i, lr in enumerate(layer_readers):
        layer = _layer(lr, surface=False)
        if layers and not layer.alt_m > layers[-1].alt_m:
            key = lr.unit_key("alt", "length")[0]  # type: ignore[index]
            lr.fail(f"wind layer {i}: altitude {layer.alt_m:g} m is not above layer {i - 1}'s {layers[-1].alt_m:g} m", key)
        layers.append(layer)
    tr = r.table("turbulence", required=False)
    turbulence = _turbulence(tr) if tr is not None else TurbulenceSpec()
    clouds = []
    cloud_readers = r.tables("clouds")
    if len(cloud_readers) > MAX_CLOUD_LAYERS:
        r.fail(f"{len(cloud_readers)} cloud layers; at most {MAX_CLOUD_LAYERS} are allowed", "clouds")
    for i, cr in enumerate(cloud_readers):
        base = cr.quantity("base", "length", lo=CLOUD_RANGE_M[0], hi=CLOUD_RANGE_M[1])
        tops = cr.quantity("tops", "length", lo=CLOUD_RANGE_M[0], hi=CLOUD_RANGE_M[1])
        cover = cr.str("cover", choices=CLOUD_COVERS)
        if not tops > base:
            cr.fail(f"tops ({tops:g} m) must be above the base ({base:g} m)", cr.unit_key("tops", "length")[0])  # type: ignore[index]
        if clouds and not base > clouds[-1].base_m:
            cr.fail(f"base {base:g} m is not above cloud layer {i - 1}'s {clouds[-1].base_m:g} m", cr.unit_key("base", "length")[0])  # type: ignore[index]
        cr.done()
        clouds.append(CloudLayer(base_m=base, tops_m=tops, cover=cover))  # type: ignore[arg-type]
    r.done()
    try:
        return WeatherSpec(
            wind=WindProfile(layers=tuple(layers), surface=surface),
            turbulence=turbulence,
            isa_dev_k=isa,
            qnh_pa=qnh,
            visibility_m=vis,
            precipitation=precip,  # type: ignore[arg-type]
            precipitation_type=ptype,  # type: ignore[arg-type]
            clouds=tuple(clouds),
            thunderstorm=thunder,
        )
    except WeatherError as exc:  # unreachable when the checks above are complete; keeps the path
        r.fail(str(exc))
        raise


def weather_to_mapping(spec: WeatherSpec) -> dict[str, Any]:
    """The mapping form of ``spec`` with SI keys; ``weather_from_mapping`` of it gives ``spec`` back."""
    out: dict[str, Any] = {
        "isa_dev_k": float(spec.isa_dev_k),
        "qnh_pa": float(spec.qnh_pa),
        "visibility_m": float(spec.visibility_m),
        "precipitation": spec.precipitation,
        "precipitation_type": spec.precipitation_type,
        "thunderstorm": int(spec.thunderstorm),
    }
    if spec.wind.surface is not None:
        out["surface"] = {"from_rad": float(spec.wind.surface.from_rad), "speed_mps": float(spec.wind.surface.speed_mps)}
    out["layers"] = [{"alt_m": float(x.alt_m), "from_rad": float(x.from_rad), "speed_mps": float(x.speed_mps)} for x in spec.wind.layers]
    t = spec.turbulence
    turb: dict[str, Any] = {"spec": t.spec, "intensity": t.intensity, "seed": int(t.seed)}
    if t.w20_mps is not None:
        turb["w20_mps"] = float(t.w20_mps)
    if t.poe is not None:
        turb["poe"] = float(t.poe)
    out["turbulence"] = turb
    out["clouds"] = [{"base_m": float(c.base_m), "tops_m": float(c.tops_m), "cover": c.cover} for c in spec.clouds]
    return out


def _entry(
    name: str, kind: str | None, lo: Any, hi: Any, default: Any, help_: str, *, choices: Any = None, max_items: int | None = None
) -> dict[str, Any]:
    units = list(UNITS[kind]) if kind is not None else []
    unit = next((u for u in units if UNITS[kind][u] == 1.0), "") if kind is not None else ""  # the SI one
    base = name.rsplit(".", 1)[-1]
    return {
        "name": name,
        "key": f"{base}_{unit}" if unit else base,
        "unit": unit,
        "units": units,
        "min": lo,
        "max": hi,
        "choices": list(choices) if choices is not None else None,
        "default": default,
        "max_items": max_items,
        "help": help_,
    }


def catalogue() -> list[dict[str, Any]]:
    """Every weather parameter of the mapping form: ``name`` (dotted path; ``[]`` marks an item of
    a list of at most ``max_items``), ``key`` (its SI spelling), ``unit`` (SI suffix), ``units``
    (every accepted suffix), ``min``/``max`` (SI), ``choices``, ``default`` and ``help``."""
    seed_max = 2**63 - 1
    return [
        _entry("isa_dev", "temperature_delta", *ISA_DEV_RANGE_K, 0.0, "ISA temperature deviation"),
        _entry("qnh", "pressure", *QNH_RANGE_PA, STANDARD_QNH_PA, "altimeter setting (QNH)"),
        _entry("visibility", "distance", *VISIBILITY_RANGE_M, 40000.0, "visibility (state only)"),
        _entry("precipitation", None, None, None, "none", "precipitation intensity (state only)", choices=PRECIPITATIONS),
        _entry("precipitation_type", None, None, None, "rain", "precipitation type (state only)", choices=PRECIPITATION_TYPES),
        _entry("thunderstorm", None, 0, 3, 0, "thunderstorm level: 0 none, 1 light, 2 moderate, 3 severe (state only)", choices=range(4)),
        _entry("surface.from", "angle", 0.0, TWO_PI, None, "surface wind (at 20 ft AGL): direction it blows FROM, true"),
        _entry("surface.speed", "speed", 0.0, MAX_WIND_MPS, None, "surface wind (at 20 ft AGL) speed; log profile below"),
        _entry("layers[].alt", "length", *ALT_RANGE_M, None, "wind layer altitude (MSL), strictly increasing", max_items=MAX_LAYERS),
        _entry("layers[].from", "angle", 0.0, TWO_PI, None, "wind layer: direction it blows FROM, true", max_items=MAX_LAYERS),
        _entry("layers[].speed", "speed", 0.0, MAX_WIND_MPS, None, "wind layer speed", max_items=MAX_LAYERS),
        _entry("turbulence.spec", None, None, None, "8785c", "document for the scale lengths (same turbulence)", choices=DOCUMENTS),
        _entry("turbulence.intensity", None, None, None, "none", "category (or give w20 and poe instead)", choices=INTENSITIES),
        _entry("turbulence.w20", "speed", 0.0, MAX_W20_MPS, None, "wind at 20 ft setting the low-altitude intensity (with poe)"),
        _entry(
            "turbulence.poe",
            "dimensionless",
            None,
            None,
            None,
            "probability of exceedance, high-altitude row (with w20)",
            choices=POE_VALUES,
        ),
        _entry("turbulence.seed", None, 0, seed_max, 0, "random seed (same seed, same turbulence)"),
        _entry("clouds[].base", "length", *CLOUD_RANGE_M, None, "cloud base (MSL), increasing (state only)", max_items=MAX_CLOUD_LAYERS),
        _entry(
            "clouds[].tops", "length", *CLOUD_RANGE_M, None, "cloud tops (MSL), above the base (state only)", max_items=MAX_CLOUD_LAYERS
        ),
        _entry("clouds[].cover", None, None, None, None, "cloud cover (state only)", choices=CLOUD_COVERS, max_items=MAX_CLOUD_LAYERS),
    ]


# --- presets -----------------------------------------------------------------------------------
def load_presets(path: str | Path) -> dict[str, WeatherSpec]:
    """Read a presets file strictly: every top-level table is a preset in the mapping form."""
    path = Path(path)
    return _presets_from(load_toml(path, WeatherError), str(path))


def _presets_from(data: dict[str, Any], source: str) -> dict[str, WeatherSpec]:
    top = Reader(data, "", source, WeatherError)
    out: dict[str, WeatherSpec] = {}
    for name, r in top.subtables():
        if not _NAME.match(name):
            top.fail(f"preset name {name!r} must be letters, digits, '_' or '-'")
        out[name] = _read(r)
    top.done()
    return out


def presets() -> dict[str, WeatherSpec]:
    """The presets shipped with ftelab (``sim_core/data/weather_presets.toml``)."""
    return load_presets(Path(str(resources.files("sim_core").joinpath(PRESETS_RESOURCE))))


def save_preset(path: str | Path, name: str, spec: WeatherSpec) -> None:
    """Add (or replace) preset ``name`` in the user's presets file, creating it if needed.  The
    file is validated first (a bad file is an error and stays untouched); other presets keep their
    keys, comments are not kept; the write is atomic."""
    path = Path(path)
    if not isinstance(name, str) or not _NAME.match(name):
        raise WeatherError(f"preset name {name!r} must be letters, digits, '_' or '-'")
    data = load_toml(path, WeatherError) if path.exists() else {}
    _presets_from(data, str(path))
    data[name] = weather_to_mapping(spec)
    text = "# ftelab weather presets (one table per preset; see sim_core/environment/weather.py)\n" + _dump_toml(data)
    tmp = path.with_name(path.name + ".tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    except OSError as exc:
        raise WeatherError(f"{path}: cannot write: {exc}") from None


def _toml_key(k: str) -> str:
    return k if _NAME.match(k) else _toml_str(k)


def _toml_str(s: str) -> str:
    out = ['"']
    for ch in s:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ch < " " or ch == "\x7f":
            out.append(f"\\u{ord(ch):04x}")
        else:
            out.append(ch)
    return "".join(out) + '"'


def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise WeatherError(f"cannot write the non-finite number {v!r}")
        return repr(v)  # shortest repr: parses back to the same double
    if isinstance(v, str):
        return _toml_str(v)
    if isinstance(v, list):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    raise WeatherError(f"cannot write a {type(v).__name__} to TOML")


def _is_table_array(v: Any) -> bool:
    return isinstance(v, list) and bool(v) and all(isinstance(x, dict) for x in v)


def _emit(lines: list[str], path: list[str], table: dict[str, Any], header: str) -> None:
    if path:
        lines.append("")
        lines.append(header.format(".".join(_toml_key(p) for p in path)))
    for k, v in table.items():
        if not isinstance(v, dict) and not _is_table_array(v):
            lines.append(f"{_toml_key(k)} = {_toml_value(v)}")
    for k, v in table.items():
        if isinstance(v, dict):
            _emit(lines, path + [k], v, "[{}]")
    for k, v in table.items():
        if _is_table_array(v):
            for item in v:
                _emit(lines, path + [k], item, "[[{}]]")


def _dump_toml(data: dict[str, Any]) -> str:
    lines: list[str] = []
    _emit(lines, [], data, "")
    return "\n".join(lines).lstrip("\n") + "\n"


# --- the runtime field -------------------------------------------------------------------------
@dataclass(frozen=True, eq=False)  # holds an array: compare fields yourself
class WeatherSnapshot:
    """Everything :meth:`WeatherState.restore` needs to continue exactly."""

    spec: WeatherSpec
    storm: Microburst | None
    gust: CosineGust | None
    gust_distance_m: float
    gust_dir_ned: tuple[float, float, float] | None
    turbulence_state: np.ndarray
    t_s: float


class WeatherState:
    """The weather as the simulation samples it, step by step."""

    def __init__(self, spec: WeatherSpec, span_m: float) -> None:
        self._spec = spec
        self._dryden = Dryden(spec.turbulence, span_m)
        self._storm: Microburst | None = None
        self._gust: CosineGust | None = None
        self._gust_distance_m = 0.0
        self._gust_dir_ned: tuple[float, float, float] | None = None
        self._t_s = 0.0

    @property
    def spec(self) -> WeatherSpec:
        return self._spec

    @property
    def storm(self) -> Microburst | None:
        return self._storm

    @property
    def gust(self) -> CosineGust | None:
        """The gust in progress (None when none is, or it is over)."""
        return self._gust

    def set_spec(self, spec: WeatherSpec) -> None:
        """Change the weather (``spec`` is already valid); the turbulence carries on unless its seed changes."""
        if spec.turbulence != self._spec.turbulence:
            self._dryden.set_spec(spec.turbulence)
        self._spec = spec

    def trigger_gust(self, gust: CosineGust | None) -> None:
        """Start ``gust`` now (replacing any in progress; None cancels).  Its axis is frozen in NED
        at the first sample, from that sample's attitude."""
        self._gust = gust
        self._gust_distance_m = 0.0
        self._gust_dir_ned = None

    def place_storm(self, storm: Microburst | None) -> None:
        self._storm = storm

    def active(self) -> bool:
        """False when the field is uniform in space and time (a steady uniform wind or nothing):
        then the caller may sample once and skip the per-step sampling."""
        return self._spec.turbulence.active or self._storm is not None or self._gust is not None or not self._spec.wind.uniform()

    def sample(
        self,
        dt: float,
        *,
        t_s: float,
        north_m: float,
        east_m: float,
        alt_msl_m: float,
        terrain_m: float,
        tas_mps: float,
        dcm_body_from_ned: np.ndarray,
    ) -> tuple[np.ndarray, np.ndarray]:
        """Advance the turbulence and the gust by ``dt`` and return (wind_ned (3,), omega_gust_body (3,)).

        ``t_s`` is recorded only (the field does not depend on absolute time)."""
        self._t_s = t_s
        wn, we, wd = mean_wind_ned(self._spec.wind, alt_msl_m, terrain_m)
        agl = alt_msl_m - terrain_m
        if self._storm is not None:
            sn, se, sd = self._storm.wind_ned(north_m, east_m, agl)
            wn, we, wd = wn + sn, we + se, wd + sd
        gust = self._gust
        if gust is not None:
            if self._gust_dir_ned is None:
                row = dcm_body_from_ned["uvw".index(gust.axis)]  # a body axis, in NED components
                self._gust_dir_ned = (float(row[0]), float(row[1]), float(row[2]))
            self._gust_distance_m += tas_mps * dt
            g = gust.value(self._gust_distance_m)
            d = self._gust_dir_ned
            wn, we, wd = wn + g * d[0], we + g * d[1], wd + g * d[2]
            if gust.done(self._gust_distance_m):
                self._gust = None
        turb = self._dryden.step(dt, tas_mps, agl)
        wind = np.array([wn, we, wd])
        if self._dryden.spec.active:
            wind += dcm_body_from_ned.T @ turb[:3]
        return wind, turb[3:]

    def snapshot(self) -> WeatherSnapshot:
        return WeatherSnapshot(
            spec=self._spec,
            storm=self._storm,
            gust=self._gust,
            gust_distance_m=self._gust_distance_m,
            gust_dir_ned=self._gust_dir_ned,
            turbulence_state=self._dryden.state,
            t_s=self._t_s,
        )

    def restore(self, snap: WeatherSnapshot) -> None:
        self.set_spec(snap.spec)
        self._dryden.set_state(snap.turbulence_state)
        self._storm = snap.storm
        self._gust = snap.gust
        self._gust_distance_m = snap.gust_distance_m
        self._gust_dir_ned = snap.gust_dir_ned
        self._t_s = snap.t_s
