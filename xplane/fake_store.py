"""The fake X-Plane's datarefs: what exists in that version, what is writable, their values.

:class:`DatarefStore` holds scalars and arrays by base path (``sim/weather/wind_speed_kt``), read
and written by element (``sim/weather/wind_speed_kt[1]``); it is a read-only mapping of the base
paths for tests and the server.  :func:`fill` declares every dataref of the version's catalogue
(signals, aux, loading, failure and weather datarefs) with the aircraft's starting values;
:func:`publish` writes the flight model's signals into it each frame, in X-Plane's units.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterator, Mapping, Sequence

from sim_core.environment.weather import weather_to_mapping
from sim_core.simulation import Simulation
from xplane.catalogue import Catalogue, SignalRef

Value = float | list[float]

POSE = ("lat_deg", "lon_deg", "alt_msl_m", "alt_agl_m", "phi_rad", "theta_rad", "psi_rad")
SURFACE_SIGNALS = ("elevator_rad", "aileron_rad", "rudder_rad", "flap_rad")
MAX_TANKS = 9  # X-Plane's tank arrays
_ELEMENT = re.compile(r"^(?P<base>[^\[\]]+)\[(?P<i>[0-9]+)\]$")


def split(path: str) -> tuple[str, int | None]:
    """``("base", i)`` for ``base[i]``, ``(path, None)`` for a plain path."""
    m = _ELEMENT.match(path)
    return (m.group("base"), int(m.group("i"))) if m else (path, None)


class DatarefStore(Mapping[str, Value]):
    """Datarefs by base path (see the module docstring)."""

    def __init__(self) -> None:
        self._values: dict[str, Value] = {}
        self._writable: dict[str, bool] = {}
        self._ints: set[str] = set()

    def __getitem__(self, base: str) -> Value:
        return self._values[base]

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def clear(self) -> None:
        self._values.clear()
        self._writable.clear()
        self._ints.clear()

    def declare(self, base: str, length: int | None, *, writable: bool, kind: str = "float") -> None:
        """A dataref of that version (an array of ``length`` when given); writable if any entry says so."""
        if kind == "int":
            self._ints.add(base)
        if base not in self._values:
            self._values[base] = [0.0] * length if length else 0.0
        self._writable[base] = self._writable.get(base, False) or writable

    def exists(self, base: str) -> bool:
        return base in self._writable

    def writable(self, base: str) -> bool:
        return self._writable.get(base, False)

    def is_int(self, base: str) -> bool:
        return base in self._ints

    def read(self, path: str) -> float | None:
        """The value at ``path`` (an element past an array's end reads 0.0); None: no such dataref."""
        base, i = split(path)
        v = self._values.get(base)
        if v is None:
            return None
        if isinstance(v, list):
            return v[i or 0] if (i or 0) < len(v) else 0.0
        return v if not i else 0.0

    def write(self, path: str, value: float) -> None:
        """Set ``path`` (a whole array's first element for a bare array path; past the end: ignored)."""
        base, i = split(path)
        v = self._values.get(base)
        if isinstance(v, list):
            if i is None:
                v[0] = value
            elif i < len(v):
                v[i] = value
        else:
            self._values[base] = value


def failure_paths(cat: Catalogue) -> set[str]:
    """Every failure dataref the catalogue writes."""
    return {p for p, _ in cat.failure_clear_all_writes(cat.max_engines)}


def weather_paths(cat: Catalogue) -> set[str]:
    """Every weather dataref the catalogue writes (base paths of the arrays)."""
    wm = cat.weather
    out = {r.dataref for r in (wm.visibility, wm.rain, wm.sealevel_pressure, wm.sealevel_temperature)}
    out |= {p for p, _ in wm.before + wm.after} | ({wm.thunderstorm.dataref} if wm.thunderstorm else set())
    return out | {r.dataref for r in wm.wind.values()} | {r.dataref for r in wm.cloud.values()}


def fill(store: DatarefStore, cat: Catalogue, sim: Simulation, *, internal_version: int) -> None:
    """Declare every dataref of ``cat`` and set the aircraft's starting values."""
    store.clear()
    for e in list(cat.signals.values()) + list(cat.aux.values()):
        store.declare(e.dataref, e.length, writable=e.writable, kind=e.type)
    lm = cat.loading
    for e in (lm.fuel_tanks, lm.payload, lm.cg_offset):
        store.declare(e.dataref, e.length, writable=True)
    for p in failure_paths(cat):
        store.declare(p, None, writable=True, kind="int")
    wm = cat.weather
    for r in wm.wind.values():
        store.declare(r.dataref, wm.wind_layers, writable=True)
    for r in wm.cloud.values():
        store.declare(r.dataref, wm.cloud_layers, writable=True)
    for p in weather_paths(cat):
        store.declare(p, None, writable=True)
    sig = sim.signals()
    for path, v in cat.weather_writes(weather_to_mapping(sim.weather.spec), ground_msl_m=sig["alt_msl_m"] - sig["alt_agl_m"]):
        store.write(path, v)
    if "xplane_version" in cat.aux:
        store.write(cat.aux_path("xplane_version"), float(internal_version))
    store.write(cat.aux_path("engine_count"), float(sim.n_engines))
    tanks = sim.profile.tanks
    total = sum(t.capacity_kg for t in tanks) or 1.0
    for i, t in enumerate(tanks[:MAX_TANKS]):
        store.write(cat.aux_path("tank_ratio", i), t.capacity_kg / total)
    if "fuel_capacity" in cat.aux:
        store.write(cat.aux_path("fuel_capacity"), total)
    if "max_mass" in cat.aux and math.isfinite(sim.profile.limits.max_mass_kg):
        store.write(cat.aux_path("max_mass"), sim.profile.limits.max_mass_kg)


def publish(store: DatarefStore, cat: Catalogue, sim: Simulation, published: Sequence[SignalRef], *, run_time_s: float) -> None:
    """The flight model's signals (those ``published``: ``cat.subscriptions(n_engines)``) into the
    store, in X-Plane's units; what X-Plane's overrides hold (the pose in visual mode, the surfaces
    under ``override_control_surfaces``) stays."""
    sig = sim.signals()
    visual = store.read(cat.aux_path("override_planepath")) != 0.0
    surfaces = store.read(cat.aux_path("override_control_surfaces")) != 0.0
    for ref in published:
        if (visual and ref.signal in POSE) or (surfaces and ref.signal in SURFACE_SIGNALS):
            continue
        store.write(ref.path, ref.from_si(sig[ref.signal]))
    store.write(cat.signal("t_s").path, run_time_s)  # X-Plane's clock is its own, not the flight's
    gs, track = sig["gs_mps"], sig["track_rad"]
    store.write(cat.aux_path("local_vx_mps"), gs * math.sin(track))
    store.write(cat.aux_path("local_vz_mps"), -gs * math.cos(track))
    store.write(cat.aux_path("heading_ind_mag_rad"), math.degrees(sig["psi_ind_rad"]))
    loading = sim.current_loading()
    lm = cat.loading
    for i, kg in enumerate(list(loading["fuel_kg"].values())[:MAX_TANKS]):
        store.write(lm.fuel_tanks.path(i), lm.fuel_tanks.from_si(kg))
    store.write(lm.payload.path(), lm.payload.from_si(sum(loading["payload_kg"].values())))


__all__ = ["DatarefStore", "fill", "failure_paths", "publish", "split", "weather_paths"]
