"""The Oseguera-Bowles downburst: an axisymmetric stagnation-point flow that satisfies continuity.

Source: R. M. Oseguera and R. L. Bowles, "A simple, analytic 3-dimensional downburst model based
on boundary layer stagnation flow", NASA TM-100632, July 1988 (errata Oct 1988), in the form in
which its equations are commonly reproduced; the pair satisfies continuity, (1/r) d(r u_r)/dr +
dw/dh = 0 (``tests/sim_core/environment/test_microburst.py`` checks it):

* radial outflow  ``u_r(r, h) = (lambda R^2 / (2 r)) [1 - e^(-(r/R)^2)] [e^(-h/z*) - e^(-h/eps)]``;
* vertical (up)   ``w(r, h) = -lambda [eps (e^(-h/eps) - 1) - z* (e^(-h/z*) - 1)] e^(-(r/R)^2)`` (< 0: down).

R is the downdraft radius, z* the depth of the outflow, eps the boundary-layer depth (eps < z*)
and lambda a scale factor, derived here from the wanted peak outflow ``u_max``: the outflow peaks
at ``r = x* R`` where ``(1 - e^(-x^2))/x`` is largest (x* = 1.1209, value 0.6382), and at height
``h_m = eps z* ln(z*/eps) / (z* - eps)`` (where d/dh of the height factor vanishes), so
``u_max = lambda R (0.6382/2) (e^(-h_m/z*) - e^(-h_m/eps))``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from sim_core.environment.validate import finite_fields, within
from sim_core.errors import WeatherError


def _radial_peak() -> tuple[float, float]:
    """x* maximising g(x) = (1 - e^(-x^2))/x, and g(x*): g' = 0 <=> 1 + 2x^2 = e^(x^2) (Newton in y = x^2)."""
    y = 1.25
    for _ in range(50):
        f = 1.0 + 2.0 * y - math.exp(y)
        y_new = y - f / (2.0 - math.exp(y))
        if abs(y_new - y) < 1e-15:
            y = y_new
            break
        y = y_new
    x = math.sqrt(y)
    return x, -math.expm1(-y) / x


R_PEAK_FACTOR, G_PEAK = _radial_peak()
"""r of the peak outflow over R (1.1209), and (1 - e^(-x^2))/x there (0.6382)."""
MAX_U_MPS = 80.0
RADIUS_RANGE_M = (50.0, 20000.0)
DEPTH_RANGE_M = (1.0, 5000.0)


@dataclass(frozen=True)
class Microburst:
    """A downburst centred at (``north_m``, ``east_m``) with peak outflow ``u_max_mps``."""

    north_m: float
    east_m: float
    radius_m: float
    u_max_mps: float
    z_star_m: float = 600.0
    eps_m: float = 60.0
    lambda_ps: float = field(init=False, repr=False)
    """The scale factor lambda (1/s), derived from ``u_max_mps``."""

    def __post_init__(self) -> None:
        finite_fields(self, ("north_m", "east_m", "radius_m", "u_max_mps", "z_star_m", "eps_m"), "microburst")
        within("microburst", "radius", self.radius_m, RADIUS_RANGE_M, "m")
        within("microburst", "peak outflow", self.u_max_mps, (0.0, MAX_U_MPS), "m/s")
        within("microburst", "z_star_m", self.z_star_m, DEPTH_RANGE_M, "m")
        within("microburst", "eps_m", self.eps_m, DEPTH_RANGE_M, "m")
        if not self.eps_m < self.z_star_m:
            raise WeatherError(f"microburst: eps ({self.eps_m:g} m) must be below z* ({self.z_star_m:g} m)")
        hm = self.h_peak_m
        shape = math.exp(-hm / self.z_star_m) - math.exp(-hm / self.eps_m)
        object.__setattr__(self, "lambda_ps", self.u_max_mps / (0.5 * self.radius_m * G_PEAK * shape))

    @property
    def h_peak_m(self) -> float:
        """Height of the peak outflow: eps z* ln(z*/eps) / (z* - eps)."""
        z, e = self.z_star_m, self.eps_m
        return e * z * math.log(z / e) / (z - e)

    @property
    def r_peak_m(self) -> float:
        """Radius of the peak outflow, 1.1209 R."""
        return R_PEAK_FACTOR * self.radius_m

    def radial_vertical(self, r_m: float, h_m: float) -> tuple[float, float]:
        """(u_r outward, w up) in m/s at radius ``r_m`` and height ``h_m`` above the terrain."""
        h = max(h_m, 0.0)
        lam, rad, z, e = self.lambda_ps, self.radius_m, self.z_star_m, self.eps_m
        ez, ee = math.exp(-h / z), math.exp(-h / e)
        x2 = (r_m / rad) ** 2
        ur = 0.0 if r_m <= 0.0 else lam * rad * rad / (2.0 * r_m) * -math.expm1(-x2) * (ez - ee)
        w = -lam * (e * (ee - 1.0) - z * (ez - 1.0)) * math.exp(-x2)
        return ur, w

    def wind_ned(self, north_m: float, east_m: float, alt_agl_m: float) -> tuple[float, float, float]:
        """The downburst's wind (where the air goes), NED, m/s: outflow away from the centre,
        the downdraft as +down."""
        dn, de = north_m - self.north_m, east_m - self.east_m
        r = math.hypot(dn, de)
        ur, w = self.radial_vertical(r, alt_agl_m)
        if r <= 0.0:
            return (0.0, 0.0, -w)
        return (ur * dn / r, ur * de / r, -w)
