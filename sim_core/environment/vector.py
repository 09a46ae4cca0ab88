"""Environment inputs of the kernel: gravity model, ambient-temperature offset and the wind.

The environment vector (layout ``E_*``) is what a scenario sets and what weather commands will
change; the kernel reads it at every derivative evaluation.  Gravity is either constant (the
standard g0 of the 1901 CGPM) or inverse-square, ``g = mu / (R + h)^2`` (the round-Earth model of
NESC check case 4, NASA/TM-2015-218675 Vol. II, Table 73).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from sim_core.dynamics.jit import kernel
from sim_core.environment.earth import EARTH_MU, EARTH_RADIUS
from sim_core.units import STANDARD_GRAVITY_MPS2

E_WIND_N, E_WIND_E, E_WIND_D = 0, 1, 2
E_ISA_DEV = 3
E_GRAVITY_KIND = 4  # 0 constant, 1 inverse square
E_G0 = 5
E_MU = 6
E_RADIUS = 7
E_TERRAIN = 8  # terrain elevation (m MSL) for alt_agl
E_LAT0 = 9  # origin latitude (rad)
E_LON0 = 10  # origin longitude (rad)
# Angular gust rates (body axes, rad/s): the aerodynamics see omega - omega_gust (Etkin's
# convention p_g = dw_g/dy, q_g = -dw_g/dx, r_g = dv_g/dx; the frame of JSBSim's vAeroPQR).
E_GUST_P, E_GUST_Q, E_GUST_R = 11, 12, 13
# Failure hooks, one entry per surface (kernel order of sim_core.aircraft.model.SURFACES):
# the aerodynamics see ``gain * deflection + bias``; an asymmetric (split) surface adds the
# rolling-moment coefficient ``asym_gain * (asym_pos - deflection)``.
E_SURF_GAIN = 14
E_SURF_BIAS = 18
E_ASYM_GAIN = 22
E_ASYM_POS = 26
# Rate of change of the wind (NED, m/s^2) over the last step, for the alpha-dot solution.
E_WIND_RATE = 30
N_ENV = 33

GravityModel = Literal["constant", "inverse_square"]
GRAVITY_MODELS: tuple[GravityModel, ...] = ("constant", "inverse_square")
ISA_DEV_RANGE_K = (-100.0, 100.0)
"""The ISA temperature deviations the physics accepts."""
MAX_ORIGIN_LAT_DEG = 89.0
"""The flat-Earth origin's latitude bound (east/west spacing degenerates at a pole)."""


@dataclass(frozen=True)
class Environment:
    """What the kernel's environment vector holds, in SI."""

    wind_ned_mps: tuple[float, float, float] = (0.0, 0.0, 0.0)
    """Wind velocity (where the air goes), NED."""
    isa_dev_k: float = 0.0
    gravity: GravityModel = "constant"
    g0_mps2: float = STANDARD_GRAVITY_MPS2
    mu_m3ps2: float = EARTH_MU
    radius_m: float = EARTH_RADIUS
    terrain_m: float = 0.0
    origin_lat_rad: float = 0.0
    origin_lon_rad: float = 0.0

    def vector(self) -> np.ndarray:
        e = np.zeros(N_ENV)
        e[E_WIND_N : E_WIND_D + 1] = self.wind_ned_mps
        e[E_ISA_DEV] = self.isa_dev_k
        e[E_GRAVITY_KIND] = 0.0 if self.gravity == "constant" else 1.0
        e[E_G0] = self.g0_mps2
        e[E_MU] = self.mu_m3ps2
        e[E_RADIUS] = self.radius_m
        e[E_TERRAIN] = self.terrain_m
        e[E_LAT0] = self.origin_lat_rad
        e[E_LON0] = self.origin_lon_rad
        e[E_SURF_GAIN : E_SURF_GAIN + 4] = 1.0
        check_environment(e)
        return e


def check_environment(e: np.ndarray) -> None:
    """Refuse an environment vector the physics cannot use (a SimError naming the entry)."""
    from sim_core.errors import SimError

    if not np.all(np.isfinite(e)):
        raise SimError("environment values must be finite")
    if e[E_GRAVITY_KIND] not in (0.0, 1.0):
        raise SimError("environment: unknown gravity model")
    if e[E_GRAVITY_KIND] == 0.0 and not e[E_G0] > 0.0:
        raise SimError(f"environment: g0 must be positive, got {e[E_G0]:g} m/s^2")
    if e[E_GRAVITY_KIND] == 1.0 and not (e[E_MU] > 0.0 and e[E_RADIUS] > 0.0):
        raise SimError(f"environment: inverse-square gravity needs mu > 0 and radius > 0 (got {e[E_MU]:g}, {e[E_RADIUS]:g})")
    lo, hi = ISA_DEV_RANGE_K
    if not lo <= e[E_ISA_DEV] <= hi:
        raise SimError(f"environment: ISA deviation {e[E_ISA_DEV]:g} K is outside {lo:g}..{hi:g} K")
    if abs(e[E_LAT0]) > np.radians(MAX_ORIGIN_LAT_DEG):
        raise SimError(f"environment: the origin latitude must be within +/-{MAX_ORIGIN_LAT_DEG:g} deg")


@kernel
def gravity(env: np.ndarray, alt_m: float) -> float:
    """Magnitude of gravity (m/s^2, along +down) at geometric altitude ``alt_m``."""
    if env[E_GRAVITY_KIND] == 0.0:
        return float(env[E_G0])
    r = env[E_RADIUS] + alt_m
    return float(env[E_MU] / (r * r))
