"""What a reset keeps and what it discards, said in FTE units.

A reset puts the aircraft back to the scenario's initial condition; the instructor chooses
whether the loading, the weather and the failures of the moment survive it (as on an IOS).
Before choosing, the reset dialog asks what a reset would discard (``reset`` with ``preview``):
each part that differs from the initial condition, with a text such as
``2087 kg, CG 33.0 % MAC (initial 1941 kg, 35.0 % MAC)``.  :class:`Standing` is one reading of
those parts (taken at the start, and now); :func:`discards` compares two.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

from sim_core.environment.weather import DEFAULT_VISIBILITY_M, STANDARD_QNH_PA, WeatherSpec, weather_to_mapping
from sim_core.units import MPS_PER_KT

if TYPE_CHECKING:
    from sim_core.simulation import Simulation

Part = Literal["loading", "weather", "failures"]
PARTS: tuple[Part, ...] = ("loading", "weather", "failures")

MASS_TOLERANCE_KG = 0.05
"""Masses closer than this are the same loading (a tenth of the 0.1 kg a form shows)."""
CG_TOLERANCE = 5e-5
"""CG positions (fractions of the MAC) closer than this are the same (half the 0.01 % MAC shown)."""


@dataclass(frozen=True)
class Standing:
    """The loading, weather and failures of a simulation at one moment, for comparing and saying."""

    payload_kg: dict[str, float]
    fuel_kg: dict[str, float]
    mass_kg: float
    cg_x_mac: float
    weather: Mapping[str, object]
    storm: bool
    gust: bool
    weather_text: str
    failures: tuple[tuple[str, str, str], ...]
    """(id, mode, ``armed``/``active``), sorted."""

    @classmethod
    def of(cls, sim: Simulation) -> Standing:
        loading = sim.current_loading()
        check = sim.loading_check()
        w = sim.weather
        fm = sim.failures
        failures = sorted(
            [(a.spec.id, a.spec.mode, "armed") for a in fm.armed] + [(f.spec.id, f.spec.mode, "active") for f in fm.active.values()]
        )
        return cls(
            payload_kg=dict(loading["payload_kg"]), fuel_kg=dict(loading["fuel_kg"]), mass_kg=check.mass_kg, cg_x_mac=check.cg_x_mac,
            weather=weather_to_mapping(w.spec), storm=w.storm is not None, gust=w.gust is not None,
            weather_text=weather_text(w.spec, storm=w.storm is not None, gust=w.gust is not None), failures=tuple(failures),
        )  # fmt: skip

    def loading_text(self) -> str:
        return f"{self.mass_kg:.0f} kg, CG {self.cg_x_mac * 100:.1f} % MAC"

    def failures_text(self) -> str:
        return ", ".join(f"{fid} {mode} {state}" for fid, mode, state in self.failures) or "none"

    def same(self, other: Standing, part: Part) -> bool:
        if part == "loading":
            return (
                _close(self.payload_kg, other.payload_kg)
                and _close(self.fuel_kg, other.fuel_kg)
                and abs(self.cg_x_mac - other.cg_x_mac) < CG_TOLERANCE
            )
        if part == "weather":
            return (self.weather, self.storm, self.gust) == (other.weather, other.storm, other.gust)
        return self.failures == other.failures

    def text(self, part: Part) -> str:
        return self.loading_text() if part == "loading" else self.weather_text if part == "weather" else self.failures_text()


def _close(a: dict[str, float], b: dict[str, float]) -> bool:
    return a.keys() == b.keys() and all(abs(a[k] - b[k]) < MASS_TOLERANCE_KG for k in a)


def detail(part: Part, now: Standing, initial: Standing) -> str:
    """``2087 kg, CG 33.0 % MAC (initial 1941 kg, 35.0 % MAC)``: the part now and at the start."""
    sep = " " if part == "loading" else ": "
    return f"{now.text(part)} (initial{sep}{initial.text(part)})"


def discards(keep: frozenset[str], now: Standing, initial: Standing) -> list[dict[str, object]]:
    """What a reset keeping ``keep`` would put back to the initial condition: each other part that
    differs from it, ``{"what", "detail"}``."""
    return [{"what": p, "detail": detail(p, now, initial)} for p in PARTS if p not in keep and not now.same(initial, p)]


def weather_text(spec: WeatherSpec, *, storm: bool = False, gust: bool = False) -> str:
    """``sfc 270°/20 kt, 2 wind layers, moderate turbulence, ISA+10 K, gust in progress``, or ``calm``."""
    parts = []
    s = spec.wind.surface
    if s is not None and s.speed_mps > 0.0:
        parts.append(f"sfc {math.degrees(s.from_rad) % 360.0:03.0f}°/{s.speed_mps / MPS_PER_KT:.0f} kt")
    layers = [layer for layer in spec.wind.layers if layer.speed_mps > 0.0]
    if layers:
        parts.append(f"{len(layers)} wind layer{'s' if len(layers) > 1 else ''}")
    t = spec.turbulence
    if t.active:
        parts.append(f"{t.intensity if t.intensity != 'none' else 'custom'} turbulence")
    if spec.isa_dev_k:
        parts.append(f"ISA{spec.isa_dev_k:+g} K")
    if spec.clouds:
        parts.append(f"{len(spec.clouds)} cloud layer{'s' if len(spec.clouds) > 1 else ''}")
    if spec.visibility_m != DEFAULT_VISIBILITY_M:
        parts.append(f"visibility {spec.visibility_m / 1000.0:g} km")
    if spec.qnh_pa != STANDARD_QNH_PA:
        parts.append(f"QNH {spec.qnh_pa / 100.0:.0f} hPa")
    if spec.thunderstorm:
        parts.append("thunderstorm")
    if storm:
        parts.append("microburst placed")
    if gust:
        parts.append("gust in progress")
    return ", ".join(parts) or "calm"
