"""The mean wind: a surface wind with the MIL-F-8785C logarithmic profile, and layers aloft.

Conventions (``docs/signals.md``): SI, NED, the wind vector points where the air goes, and a
meteorological direction ``from_rad`` is where the wind blows FROM (true), so a wind from 270 deg
blows towards the east: ``wind_ned = (-s cos(from), -s sin(from), 0)``.

The profile, by altitude:

* the surface wind is given at 20 ft (6.096 m) above the terrain (MIL-F-8785C's W20).  Below that
  it follows the MIL-F-8785C §3.7.3 logarithmic profile ``u(h) = W20 ln(h/z0) / ln(20 ft/z0)``
  with ``z0 = 0.15 ft`` (Category C, terminal flight phases; the form and value the MathWorks
  Aerospace Blockset "Wind Shear Model" implements from 8785C), and it is zero at and below
  ``z0``.  The direction does not change below 20 ft;
* between the surface wind (at terrain + 20 ft) and the layers, and between layers, the NED wind
  *vector* is interpolated linearly in altitude (a shear; interpolating the vector, not speed and
  direction, keeps a reversal through calm well defined);
* above the top layer the top layer's wind holds; with no surface wind, the lowest layer's wind
  holds below it;
* layers (altitudes MSL) at or below terrain + 20 ft are under the surface wind and are ignored
  while a surface wind is given.
"""

from __future__ import annotations

import bisect
import dataclasses
import math
from dataclasses import dataclass, field

from sim_core.environment.validate import finite_fields, tuple_field, within
from sim_core.errors import WeatherError
from sim_core.units import M_PER_FT

SURFACE_REF_AGL_M = 20.0 * M_PER_FT
"""Height of the surface wind W20 above the terrain: 20 ft (MIL-F-8785C §3.7.3)."""
Z0_M = 0.15 * M_PER_FT
"""Surface roughness length of the log profile, 0.15 ft for Category C (MIL-F-8785C §3.7.3)."""
MAX_LAYERS = 13
"""At most 13 layers aloft: X-Plane 12's ``sim/weather/region`` has 13 wind levels."""
MAX_WIND_MPS = 150.0
"""Upper bound on a layer's wind speed (about 290 kt, above any jet-stream core on record)."""
ALT_RANGE_M = (-1000.0, 30000.0)
"""Accepted layer altitudes (MSL)."""
TWO_PI = 2.0 * math.pi

_LOG_DEN = math.log(SURFACE_REF_AGL_M / Z0_M)


@dataclass(frozen=True)
class WindLayer:
    """Wind at one altitude (MSL): where it blows FROM (true, rad) and its speed (m/s)."""

    alt_m: float
    from_rad: float
    speed_mps: float

    def ned(self) -> tuple[float, float, float]:
        """The wind vector (where the air goes), NED, m/s."""
        return (-self.speed_mps * math.cos(self.from_rad), -self.speed_mps * math.sin(self.from_rad), 0.0)


def _check_layer(layer: WindLayer, label: str) -> None:
    finite_fields(layer, ("alt_m", "from_rad", "speed_mps"), label)
    within(label, "speed", layer.speed_mps, (0.0, MAX_WIND_MPS), "m/s")
    if not 0.0 <= layer.from_rad <= TWO_PI * (1.0 + 1e-12):
        raise WeatherError(f"{label}: direction {math.degrees(layer.from_rad):g} deg is outside 0..360 deg")


@dataclass(frozen=True)
class WindProfile:
    """Layers aloft (MSL, strictly increasing altitude) and an optional surface wind at 20 ft AGL.

    The surface layer's ``alt_m`` has no meaning (it sits at terrain + 20 ft wherever the terrain
    is); it is normalised to :data:`SURFACE_REF_AGL_M`."""

    layers: tuple[WindLayer, ...] = ()
    surface: WindLayer | None = None
    _alts: tuple[float, ...] = field(init=False, repr=False, compare=False)
    _vecs: tuple[tuple[float, float, float], ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for i, layer in enumerate(tuple_field(self, "layers", most=MAX_LAYERS, label="wind", what="layers")):
            if not isinstance(layer, WindLayer):
                raise WeatherError(f"wind layer {i}: expected a WindLayer, got {type(layer).__name__}")
            _check_layer(layer, f"wind layer {i}")
            within(f"wind layer {i}", "altitude", layer.alt_m, ALT_RANGE_M, "m")
            if i > 0 and not layer.alt_m > self.layers[i - 1].alt_m:
                raise WeatherError(
                    f"wind layer {i}: altitude {layer.alt_m:g} m is not above layer {i - 1}'s {self.layers[i - 1].alt_m:g} m"
                )
        if self.surface is not None:
            if not isinstance(self.surface, WindLayer):
                raise WeatherError(f"surface wind: expected a WindLayer, got {type(self.surface).__name__}")
            _check_layer(dataclasses.replace(self.surface, alt_m=SURFACE_REF_AGL_M), "surface wind")
            if self.surface.alt_m != SURFACE_REF_AGL_M:
                object.__setattr__(self, "surface", dataclasses.replace(self.surface, alt_m=SURFACE_REF_AGL_M))
        object.__setattr__(self, "_alts", tuple(layer.alt_m for layer in self.layers))
        object.__setattr__(self, "_vecs", tuple(layer.ned() for layer in self.layers))

    def uniform(self) -> bool:
        """True when the wind is the same at every altitude (no layers, or identical layers and no
        surface log profile), so a caller may sample it once."""
        if self.surface is not None and self.surface.speed_mps > 0.0:
            return False
        vecs = self._vecs + (((0.0, 0.0, 0.0),) if self.surface is not None else ())
        return all(v == vecs[0] for v in vecs)


def _lerp(z: float, z0: float, v0: tuple[float, float, float], z1: float, v1: tuple[float, float, float]) -> tuple[float, float, float]:
    f = (z - z0) / (z1 - z0)
    return (v0[0] + f * (v1[0] - v0[0]), v0[1] + f * (v1[1] - v0[1]), 0.0)


def mean_wind_ned(profile: WindProfile, alt_msl_m: float, terrain_m: float) -> tuple[float, float, float]:
    """The mean wind (where the air goes), NED, m/s, at ``alt_msl_m`` over terrain at ``terrain_m``
    (both MSL).  The vertical component is 0."""
    alts, vecs = profile._alts, profile._vecs
    surface = profile.surface
    if surface is not None:
        z_s = terrain_m + SURFACE_REF_AGL_M
        sv = surface.ned()
        if alt_msl_m <= z_s:
            h = alt_msl_m - terrain_m
            if h <= Z0_M:
                return (0.0, 0.0, 0.0)
            f = math.log(h / Z0_M) / _LOG_DEN  # MIL-F-8785C §3.7.3 log profile
            return (f * sv[0], f * sv[1], 0.0)
        k = bisect.bisect_right(alts, z_s)  # first layer above the surface wind
        if k == len(alts):
            return sv
        if alt_msl_m <= alts[k]:
            return _lerp(alt_msl_m, z_s, sv, alts[k], vecs[k])
    elif not alts:
        return (0.0, 0.0, 0.0)
    elif alt_msl_m <= alts[0]:
        return vecs[0]
    j = bisect.bisect_left(alts, alt_msl_m)  # alts[j-1] < alt <= alts[j]
    if j >= len(alts):
        return vecs[-1]
    return _lerp(alt_msl_m, alts[j - 1], vecs[j - 1], alts[j], vecs[j])
