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
from typing import Literal, Sequence, TypedDict

import numpy as np

from sim_core.environment.gust import CosineGust
from sim_core.environment.microburst import Microburst
from sim_core.environment.turbulence import DOCUMENTS, INTENSITIES, MAX_W20_MPS, POE_VALUES, Dryden, TurbulenceSpec
from sim_core.environment.validate import in_range, one_of, tuple_field
from sim_core.environment.vector import ISA_DEV_RANGE_K as ISA_DEV_RANGE_K  # re-exported (xplane.fake reads it here)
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
from sim_core.tomlread import UNITS, Kind, Reader, TomlTable, TomlValue, load_toml, spelling
from sim_core.tomlwrite import dump_toml
from sim_core.units import P_SL

Precipitation = Literal["none", "light", "moderate", "heavy"]
PrecipitationType = Literal["rain", "snow"]
CloudCover = Literal["few", "scattered", "broken", "overcast"]
PRECIPITATIONS: tuple[Precipitation, ...] = ("none", "light", "moderate", "heavy")
PRECIPITATION_TYPES: tuple[PrecipitationType, ...] = ("rain", "snow")
CLOUD_COVERS: tuple[CloudCover, ...] = ("few", "scattered", "broken", "overcast")
THUNDERSTORMS: tuple[str, ...] = ("none", "light", "moderate", "severe")  # index = level 0..3

QNH_RANGE_PA = (85000.0, 110000.0)  # records: 870 hPa (Typhoon Tip, 1979), 1084.8 hPa (Tosontsengel, 2001)
VISIBILITY_RANGE_M = (0.0, 100000.0)
CLOUD_RANGE_M = (-1000.0, 30000.0)
MAX_CLOUD_LAYERS = 3  # X-Plane 10, 11 and 12 all have three cloud layers
STANDARD_QNH_PA = P_SL
"""The standard altimeter setting: the standard sea-level pressure (U.S. Standard Atmosphere 1976)."""
DEFAULT_VISIBILITY_M = 40000.0
PRESETS_RESOURCE = "environment/data/weather_presets.toml"
_NAME = re.compile(r"^[A-Za-z0-9_-]+$")


def is_preset_name(name: str) -> bool:
    """Whether ``name`` can name a preset (ASCII letters, digits, '_' or '-'): the one check for
    the presets file and for whoever saves into it."""
    return bool(_NAME.match(name))


@dataclass(frozen=True)
class CloudLayer:
    """One cloud layer, MSL base and tops (m) and its cover."""

    base_m: float
    tops_m: float
    cover: CloudCover

    def __post_init__(self) -> None:
        for name in ("base_m", "tops_m"):
            in_range("cloud layer", name, getattr(self, name), CLOUD_RANGE_M, "m")
        if not self.tops_m > self.base_m:
            raise WeatherError(f"cloud layer: tops {self.tops_m:g} m are not above the base {self.base_m:g} m")
        one_of("cloud layer", "cover", self.cover, CLOUD_COVERS)


@dataclass(frozen=True)
class WeatherSpec:
    """Everything a user sets about the weather (SI)."""

    wind: WindProfile = field(default_factory=WindProfile)
    turbulence: TurbulenceSpec = field(default_factory=TurbulenceSpec)
    isa_dev_k: float = 0.0
    qnh_pa: float = STANDARD_QNH_PA
    visibility_m: float = DEFAULT_VISIBILITY_M
    precipitation: Precipitation = "none"
    precipitation_type: PrecipitationType = "rain"
    clouds: tuple[CloudLayer, ...] = ()
    thunderstorm: int = 0
    """0 none, 1 light, 2 moderate, 3 severe (state only)."""

    def __post_init__(self) -> None:
        if not isinstance(self.wind, WindProfile) or not isinstance(self.turbulence, TurbulenceSpec):
            raise WeatherError("weather: wind must be a WindProfile and turbulence a TurbulenceSpec")
        in_range("weather", "isa_dev_k", self.isa_dev_k, ISA_DEV_RANGE_K, "K")
        in_range("weather", "qnh_pa", self.qnh_pa, QNH_RANGE_PA, "Pa")
        in_range("weather", "visibility_m", self.visibility_m, VISIBILITY_RANGE_M, "m")
        one_of("weather", "precipitation", self.precipitation, PRECIPITATIONS)
        one_of("weather", "precipitation_type", self.precipitation_type, PRECIPITATION_TYPES)
        if isinstance(self.thunderstorm, bool) or not isinstance(self.thunderstorm, int) or not 0 <= self.thunderstorm <= 3:
            raise WeatherError(f"weather: thunderstorm must be an integer 0..3 (none, light, moderate, severe), got {self.thunderstorm!r}")
        for i, c in enumerate(tuple_field(self, "clouds", most=MAX_CLOUD_LAYERS, label="weather", what="cloud layers")):
            if not isinstance(c, CloudLayer):
                raise WeatherError(f"weather: cloud layer {i} is not a CloudLayer")
            if i > 0 and not c.base_m > self.clouds[i - 1].base_m:
                raise WeatherError(f"cloud layer {i}: base {c.base_m:g} m is not above layer {i - 1}'s {self.clouds[i - 1].base_m:g} m")


# --- the mapping form -------------------------------------------------------------------------
def weather_from_mapping(data: object, where: str) -> WeatherSpec:
    """Read a weather mapping (unit-suffixed keys); ``where`` prefixes every error message."""
    return _read(Reader(data, "", where or "weather", WeatherError))


def _layer(r: Reader, *, surface: bool) -> WindLayer:
    alt = SURFACE_REF_AGL_M if surface else r.quantity("alt", "length", lo=ALT_RANGE_M[0], hi=ALT_RANGE_M[1])
    wfrom = r.quantity("from", "angle", lo=0.0, hi=TWO_PI * (1.0 + 1e-12))
    speed = r.quantity("speed", "speed", lo=0.0, hi=MAX_WIND_MPS)
    r.done()
    return WindLayer(alt_m=alt, from_rad=wfrom, speed_mps=speed)


def _turbulence(r: Reader) -> TurbulenceSpec:
    spec = r.choice("spec", DOCUMENTS, "8785c")
    intensity = r.choice("intensity", INTENSITIES, "none")
    seed = r.int("seed", 0, lo=0)
    w20 = r.optional_quantity("w20", "speed", lo=0.0, hi=MAX_W20_MPS)
    poe = r.number("poe") if r.has("poe") else None
    if poe is not None and not any(math.isclose(poe, v, rel_tol=1e-9) for v in POE_VALUES):
        r.fail(f"{poe:g} is not one of {', '.join(f'{v:g}' for v in POE_VALUES)}", "poe")
    try:
        out = TurbulenceSpec(spec=spec, intensity=intensity, w20_mps=w20, poe=poe, seed=seed)
    except WeatherError as exc:  # the combination is wrong (intensity and w20/poe, or only one of w20/poe)
        r.fail(str(exc).removeprefix("turbulence: "))
    r.done()
    return out


def _read(r: Reader) -> WeatherSpec:
    isa = r.quantity("isa_dev", "temperature_delta", 0.0, lo=ISA_DEV_RANGE_K[0], hi=ISA_DEV_RANGE_K[1])
    qnh = r.quantity("qnh", "pressure", STANDARD_QNH_PA, lo=QNH_RANGE_PA[0], hi=QNH_RANGE_PA[1])
    vis = r.quantity("visibility", "distance", DEFAULT_VISIBILITY_M, lo=VISIBILITY_RANGE_M[0], hi=VISIBILITY_RANGE_M[1])
    precip = r.choice("precipitation", PRECIPITATIONS, "none")
    ptype = r.choice("precipitation_type", PRECIPITATION_TYPES, "rain")
    thunder = r.int("thunderstorm", 0, lo=0)
    if thunder > 3:
        r.fail(f"must be 0..3 (none, light, moderate, severe), got {thunder}", "thunderstorm")
    surface = r.read_optional("surface", _surface_layer, None)
    layers = _layers(r)
    turbulence = r.read_optional("turbulence", _turbulence, TurbulenceSpec())
    clouds = _clouds(r)
    r.done()
    try:
        return WeatherSpec(
            wind=WindProfile(layers=layers, surface=surface),
            turbulence=turbulence,
            isa_dev_k=isa,
            qnh_pa=qnh,
            visibility_m=vis,
            precipitation=precip,
            precipitation_type=ptype,
            clouds=clouds,
            thunderstorm=thunder,
        )
    except WeatherError as exc:  # unreachable when the checks above are complete; keeps the path
        r.fail(str(exc))


def _surface_layer(r: Reader) -> WindLayer:
    return _layer(r, surface=True)


def _layers(r: Reader) -> tuple[WindLayer, ...]:
    """The wind layers aloft, strictly increasing in altitude."""
    readers = r.tables("layers", most=MAX_LAYERS, what="layers")
    layers: list[WindLayer] = []
    for i, lr in enumerate(readers):
        layer = _layer(lr, surface=False)
        if layers and not layer.alt_m > layers[-1].alt_m:
            lr.fail(
                f"wind layer {i}: altitude {layer.alt_m:g} m is not above layer {i - 1}'s {layers[-1].alt_m:g} m",
                lr.unit_key("alt", "length")[0],
            )
        layers.append(layer)
    return tuple(layers)


def _clouds(r: Reader) -> tuple[CloudLayer, ...]:
    """The cloud layers, bases strictly increasing."""
    readers = r.tables("clouds", most=MAX_CLOUD_LAYERS, what="cloud layers")
    clouds: list[CloudLayer] = []
    for i, cr in enumerate(readers):
        base = cr.quantity("base", "length", lo=CLOUD_RANGE_M[0], hi=CLOUD_RANGE_M[1])
        tops = cr.quantity("tops", "length", lo=CLOUD_RANGE_M[0], hi=CLOUD_RANGE_M[1])
        cover = cr.choice("cover", CLOUD_COVERS)
        if not tops > base:
            cr.fail(f"tops ({tops:g} m) must be above the base ({base:g} m)", cr.unit_key("tops", "length")[0])
        if clouds and not base > clouds[-1].base_m:
            cr.fail(f"base {base:g} m is not above cloud layer {i - 1}'s {clouds[-1].base_m:g} m", cr.unit_key("base", "length")[0])
        cr.done()
        clouds.append(CloudLayer(base_m=base, tops_m=tops, cover=cover))
    return tuple(clouds)


def weather_to_mapping(spec: WeatherSpec) -> TomlTable:
    """The mapping form of ``spec`` with SI keys; ``weather_from_mapping`` of it gives ``spec`` back."""
    w, t = spec.wind, spec.turbulence
    turb: TomlTable = {"spec": t.spec, "intensity": t.intensity, "seed": int(t.seed)}
    if t.w20_mps is not None:
        turb["w20_mps"] = float(t.w20_mps)
    if t.poe is not None:
        turb["poe"] = float(t.poe)
    out: TomlTable = {
        "isa_dev_k": float(spec.isa_dev_k),
        "qnh_pa": float(spec.qnh_pa),
        "visibility_m": float(spec.visibility_m),
        "precipitation": spec.precipitation,
        "precipitation_type": spec.precipitation_type,
        "thunderstorm": int(spec.thunderstorm),
    }
    if w.surface is not None:
        out["surface"] = {"from_rad": float(w.surface.from_rad), "speed_mps": float(w.surface.speed_mps)}
    out["layers"] = [_layer_mapping(x) for x in w.layers]
    out["turbulence"] = turb
    out["clouds"] = [{"base_m": float(c.base_m), "tops_m": float(c.tops_m), "cover": c.cover} for c in spec.clouds]
    return out


def _layer_mapping(x: WindLayer) -> TomlValue:
    return {"alt_m": float(x.alt_m), "from_rad": float(x.from_rad), "speed_mps": float(x.speed_mps)}


class CatalogueEntry(TypedDict):
    """One weather parameter of the mapping form, as :func:`catalogue` lists it (for the wire)."""

    name: str
    key: str
    unit: str
    units: list[str]
    min: float | None
    max: float | None
    choices: list[str | float] | None
    default: str | float | None
    max_items: int | None
    help: str


def _entry(
    name: str,
    kind: Kind | None,
    help_: str,
    *,
    bounds: tuple[float, float] | None = None,
    default: str | float | None = None,
    choices: Sequence[str | float] | None = None,
    max_items: int | None = None,
) -> CatalogueEntry:
    units = UNITS[kind] if kind is not None else {}
    unit = next((u for u, factor in units.items() if factor == 1.0), "")  # the SI one
    return {
        "name": name,
        "key": spelling(name.rsplit(".", 1)[-1], unit),
        "unit": unit,
        "units": list(units),
        "min": bounds[0] if bounds is not None else None,
        "max": bounds[1] if bounds is not None else None,
        "choices": list(choices) if choices is not None else None,
        "default": default,
        "max_items": max_items,
        "help": help_,
    }


def catalogue() -> list[CatalogueEntry]:
    """Every weather parameter of the mapping form: ``name`` (dotted path; ``[]`` marks an item of
    a list of at most ``max_items``), ``key`` (its SI spelling), ``unit`` (SI suffix), ``units``
    (every accepted suffix), ``min``/``max`` (SI), ``choices``, ``default`` and ``help``."""
    direction = (0.0, TWO_PI)
    return [
        _entry("isa_dev", "temperature_delta", "ISA temperature deviation", bounds=ISA_DEV_RANGE_K, default=0.0),
        _entry("qnh", "pressure", "altimeter setting (QNH)", bounds=QNH_RANGE_PA, default=STANDARD_QNH_PA),
        _entry("visibility", "distance", "visibility (state only)", bounds=VISIBILITY_RANGE_M, default=DEFAULT_VISIBILITY_M),
        _entry("precipitation", None, "precipitation intensity (state only)", default="none", choices=PRECIPITATIONS),
        _entry("precipitation_type", None, "precipitation type (state only)", default="rain", choices=PRECIPITATION_TYPES),
        _entry(
            "thunderstorm",
            None,
            "thunderstorm level: 0 none, 1 light, 2 moderate, 3 severe (state only)",
            bounds=(0, len(THUNDERSTORMS) - 1),
            default=0,
            choices=range(len(THUNDERSTORMS)),
        ),
        _entry("surface.from", "angle", "surface wind (at 20 ft AGL): direction it blows FROM, true", bounds=direction),
        _entry("surface.speed", "speed", "surface wind (at 20 ft AGL) speed; log profile below", bounds=(0.0, MAX_WIND_MPS)),
        _entry("layers[].alt", "length", "wind layer altitude (MSL), strictly increasing", bounds=ALT_RANGE_M, max_items=MAX_LAYERS),
        _entry("layers[].from", "angle", "wind layer: direction it blows FROM, true", bounds=direction, max_items=MAX_LAYERS),
        _entry("layers[].speed", "speed", "wind layer speed", bounds=(0.0, MAX_WIND_MPS), max_items=MAX_LAYERS),
        _entry("turbulence.spec", None, "document for the scale lengths (same turbulence)", default="8785c", choices=DOCUMENTS),
        _entry("turbulence.intensity", None, "category (or give w20 and poe instead)", default="none", choices=INTENSITIES),
        _entry("turbulence.w20", "speed", "wind at 20 ft setting the low-altitude intensity (with poe)", bounds=(0.0, MAX_W20_MPS)),
        _entry("turbulence.poe", "dimensionless", "probability of exceedance, high-altitude row (with w20)", choices=POE_VALUES),
        _entry("turbulence.seed", None, "random seed (same seed, same turbulence)", bounds=(0, 2**63 - 1), default=0),
        _entry("clouds[].base", "length", "cloud base (MSL), increasing (state only)", bounds=CLOUD_RANGE_M, max_items=MAX_CLOUD_LAYERS),
        _entry(
            "clouds[].tops", "length", "cloud tops (MSL), above the base (state only)", bounds=CLOUD_RANGE_M, max_items=MAX_CLOUD_LAYERS
        ),
        _entry("clouds[].cover", None, "cloud cover (state only)", choices=CLOUD_COVERS, max_items=MAX_CLOUD_LAYERS),
    ]


# --- presets -----------------------------------------------------------------------------------
def load_presets(path: str | Path) -> dict[str, WeatherSpec]:
    """Read a presets file strictly: every top-level table is a preset in the mapping form."""
    path = Path(path)
    return _presets_from(load_toml(path, WeatherError), str(path))


def _presets_from(data: TomlTable, source: str) -> dict[str, WeatherSpec]:
    top = Reader(data, "", source, WeatherError)
    out: dict[str, WeatherSpec] = {}
    for name, r in top.subtables():
        if not _NAME.match(name):
            top.fail(f"preset name {name!r} must be ASCII letters, digits, '_' or '-'")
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
        raise WeatherError(f"preset name {name!r} must be ASCII letters, digits, '_' or '-'")
    data: TomlTable = load_toml(path, WeatherError) if path.exists() else {}
    _presets_from(data, str(path))
    data[name] = weather_to_mapping(spec)
    text = "# ftelab weather presets (one table per preset; see sim_core/environment/weather.py)\n" + dump_toml(data, WeatherError)
    tmp = path.with_name(path.name + ".tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    except OSError as exc:
        raise WeatherError(f"{path}: cannot write: {exc}") from None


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
        self._gust_ended: CosineGust | None = None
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
        self._gust_ended = None  # replaced or cancelled: its end is not news any more

    def pop_gust_ended(self) -> CosineGust | None:
        """The gust that ended by itself (a ``"full"`` one flown through) since the last call, for
        the executive to say so: whoever shows "gust in progress" must learn that it is over."""
        ended, self._gust_ended = self._gust_ended, None
        return ended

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
                self._gust_ended = gust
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
