"""U.S. Standard Atmosphere 1976, 0-86 km geometric (evaluated at geopotential height), and air data.

Reference: *U.S. Standard Atmosphere, 1976*, NOAA-S/T 76-1562 (NOAA, NASA, USAF, 1976), Part 1:
eq. 18 (geopotential height), Table 4 (the seven layers below 84.852 km' with their lapse rates),
eqs. 33a/33b (hydrostatic pressure), eq. 42 (density), eq. 50 (speed of sound) and eq. 51 (dynamic
viscosity, Sutherland's law), with the constants of its Table 2.

An ISA temperature deviation ``isa_dev_k`` shifts the temperature at every height and keeps the
standard pressure-height relation (the usual "ISA+dT" convention of performance manuals and of
JSBSim's ``atmosphere/delta-T``): pressure altitude is unchanged, density follows the warmer air.

Air data (CAS, EAS) use the standard sea-level values and the isentropic / Rayleigh pitot formulas
(e.g. Gracey, *Measurement of Aircraft Speed and Altitude*, NASA RP-1046, 1980, ch. 3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from sim_core.dynamics.jit import kernel
from sim_core.errors import AltitudeError
from sim_core.units import A_SL, GAMMA, M0, P_SL, R_AIR, R_STAR, RHO_SL, STANDARD_GRAVITY_MPS2, T_SL

# --- constants of U.S. Standard Atmosphere 1976, Table 2 (the sea-level ones in sim_core.units) --
G0 = STANDARD_GRAVITY_MPS2  # m/s^2, and the geopotential metre's g0' (m^2 s^-2 m'^-1)
R0_EARTH = 6_356_766.0  # m, effective Earth radius for geopotential height (eq. 18)
SUTHERLAND_BETA = 1.458e-6  # kg/(s m K^1/2)
SUTHERLAND_S = 110.4  # K

# Rayleigh pitot formula for gamma = 1.4: p02/p = K M^7 / (7 M^2 - 1)^2.5, K = 1.2^3.5 6^2.5
RAYLEIGH_K = 1.2**3.5 * 6.0**2.5  # 166.9216
_CAS_C = math.sqrt(7.0**2.5 / RAYLEIGH_K)  # 0.881285, the constant of the supersonic CAS formula
Z_MAX = 86_000.0  # m geometric: the top of the model's validity
Z_MIN = -5_000.0  # m geometric: the 1976 tables start at -5 km

# Table 4: base geopotential height (m'), molecular-scale temperature lapse rate (K/m').
_H_BASE = np.array([0.0, 11_000.0, 20_000.0, 32_000.0, 47_000.0, 51_000.0, 71_000.0, 84_852.0])
_LAPSE = np.array([-6.5e-3, 0.0, 1.0e-3, 2.8e-3, 0.0, -2.8e-3, -2.0e-3, 0.0])
# Table 8: molecular-weight ratio M/M0 from 80 to 86 km geometric, every 0.5 km.  Only the kinetic
# temperature (T = T_M * M/M0) and the viscosity feel it; pressure, density and speed of sound use
# the molecular-scale temperature T_M (eqs. 33, 42, 50).
_MW_Z0 = 80_000.0
_MW_DZ = 500.0
_MW_RATIO = np.array(
    [1.0, 0.999996, 0.999989, 0.999971, 0.999941, 0.999909, 0.999870, 0.999829, 0.999786, 0.999741, 0.999694, 0.999641, 0.999579]
)


def _layer_bases() -> tuple[np.ndarray, np.ndarray]:
    """Base temperatures and pressures of each layer, by integrating up from sea level (in plain
    Python, with the very formula the kernel uses: importing the module compiles nothing)."""
    t_base = np.empty_like(_H_BASE)
    p_base = np.empty_like(_H_BASE)
    t_base[0], p_base[0] = T_SL, P_SL
    in_python = getattr(_pressure_in_layer, "py_func", _pressure_in_layer)  # NUMBA_DISABLE_JIT=1: already Python
    for i in range(1, len(_H_BASE)):
        dh = _H_BASE[i] - _H_BASE[i - 1]
        t_base[i] = t_base[i - 1] + _LAPSE[i - 1] * dh
        p_base[i] = in_python(p_base[i - 1], t_base[i - 1], _LAPSE[i - 1], dh)
    return t_base, p_base


@kernel
def _pressure_in_layer(p_b: float, t_b: float, lapse: float, dh: float) -> float:
    """Eq. 33a (lapse != 0) and eq. 33b (isothermal) of the 1976 standard."""
    k = G0 * M0 / R_STAR
    if lapse != 0.0:
        p: float = p_b * (t_b / (t_b + lapse * dh)) ** (k / lapse)
        return p
    return p_b * math.exp(-k * dh / t_b)


_T_BASE, _P_BASE = _layer_bases()


@kernel
def geopotential_height(z_m: float) -> float:
    """Geopotential height (m') of a geometric altitude (m), eq. 18."""
    return R0_EARTH * z_m / (R0_EARTH + z_m)


@kernel
def standard_atmosphere(z_m: float, isa_dev_k: float) -> tuple[float, float, float, float, float]:
    """``(temp_k, pressure_pa, density_kgpm3, speed_of_sound_mps, viscosity_pas)`` at geometric
    altitude ``z_m``.  Heights outside -5..86 km are clamped to the model's range (the executive
    stops a run that leaves it)."""
    z = min(max(z_m, Z_MIN), Z_MAX)
    h = geopotential_height(z)
    i = 0
    while i < _H_BASE.shape[0] - 2 and h >= _H_BASE[i + 1]:
        i += 1
    dh = h - _H_BASE[i]
    temp_molecular = _T_BASE[i] + _LAPSE[i] * dh + isa_dev_k
    pressure = _pressure_in_layer(_P_BASE[i], _T_BASE[i], _LAPSE[i], dh)
    density = pressure / (R_AIR * temp_molecular)
    sound = math.sqrt(GAMMA * R_AIR * temp_molecular)
    temp = temp_molecular
    if z > _MW_Z0:
        x = (z - _MW_Z0) / _MW_DZ
        j = min(int(x), _MW_RATIO.shape[0] - 2)
        f = x - j
        temp = temp_molecular * (_MW_RATIO[j] + f * (_MW_RATIO[j + 1] - _MW_RATIO[j]))
    viscosity = SUTHERLAND_BETA * temp**1.5 / (temp + SUTHERLAND_S)
    return temp, pressure, density, sound, viscosity


@kernel
def impact_pressure(pressure_pa: float, mach: float) -> float:
    """Pitot impact pressure q_c: isentropic below Mach 1, Rayleigh pitot formula above."""
    m2 = mach * mach
    qc: float
    if mach <= 1.0:
        qc = pressure_pa * ((1.0 + 0.2 * m2) ** 3.5 - 1.0)
    else:
        qc = pressure_pa * (RAYLEIGH_K * m2**3 * mach / (7.0 * m2 - 1.0) ** 2.5 - 1.0)
    return qc


@kernel
def cas_from_impact_pressure(qc_pa: float) -> float:
    """Calibrated airspeed (m/s) that gives impact pressure ``qc_pa`` at standard sea level."""
    if qc_pa <= 0.0:
        return 0.0
    ratio = qc_pa / P_SL + 1.0
    if ratio <= 1.2**3.5:  # subsonic CAS
        return A_SL * math.sqrt(5.0 * (ratio ** (2.0 / 7.0) - 1.0))
    # supersonic CAS: solve ratio = K M^7 / (7 M^2 - 1)^2.5 for M by fixed-point iteration
    m = 1.0
    for _ in range(200):
        m_new = _CAS_C * math.sqrt(ratio * (1.0 - 1.0 / (7.0 * m * m)) ** 2.5)
        if abs(m_new - m) < 1e-14:
            m = m_new
            break
        m = m_new
    return A_SL * m


@dataclass(frozen=True, slots=True)
class AirState:
    """Ambient air at one altitude (SI)."""

    temp_k: float
    pressure_pa: float
    rho_kgpm3: float
    speed_of_sound_mps: float
    viscosity_pas: float


def check_altitude(z_m: float, what: str = "altitude") -> None:
    """Raise :class:`~sim_core.errors.AltitudeError` unless ``z_m`` is within -5..86 km."""
    if not Z_MIN <= z_m <= Z_MAX:  # also refuses NaN
        raise AltitudeError(f"{what} {z_m:.1f} m is outside the 1976 atmosphere's -5..86 km range")


def air(z_m: float, isa_dev_k: float = 0.0) -> AirState:
    """Ambient air at geometric altitude ``z_m`` (m); raises :class:`~sim_core.errors.AltitudeError`
    (a ``ValueError``) outside -5..86 km."""
    check_altitude(z_m)
    return AirState(*standard_atmosphere(float(z_m), float(isa_dev_k)))


@dataclass(frozen=True, slots=True)
class AirData:
    """Air data derived from true airspeed at one altitude."""

    tas_mps: float
    cas_mps: float
    eas_mps: float
    mach: float
    qbar_pa: float


def air_data(tas_mps: float, z_m: float, isa_dev_k: float = 0.0) -> AirData:
    """TAS -> CAS (compressible), EAS, Mach and dynamic pressure at ``z_m``."""
    a = air(z_m, isa_dev_k)
    mach = tas_mps / a.speed_of_sound_mps
    qc = impact_pressure(a.pressure_pa, mach)
    return AirData(
        tas_mps=tas_mps,
        cas_mps=cas_from_impact_pressure(qc),
        eas_mps=tas_mps * math.sqrt(a.rho_kgpm3 / RHO_SL),
        mach=mach,
        qbar_pa=0.5 * a.rho_kgpm3 * tas_mps**2,
    )


def tas_from_cas(cas_mps: float, z_m: float, isa_dev_k: float = 0.0) -> float:
    """Invert :func:`air_data` for TAS (m/s) given CAS (m/s), by bisection on the impact pressure."""
    from scipy.optimize import brentq

    if cas_mps <= 0.0:
        return 0.0
    return float(brentq(lambda v: air_data(v, z_m, isa_dev_k).cas_mps - cas_mps, 1e-6, 3000.0, xtol=1e-9))
