"""Unit conversion constants, named "a per b" so that ``alt_m = alt_ft * M_PER_FT`` reads correctly,
and the standard sea-level atmosphere.

Exact values are definitions (NIST SP 811, 2008 edition, appendix B); the others are derived here.
Everything inside ``sim_core`` is SI; the conversion constants are used only at the edges (profile
loader, CLI, console display, X-Plane codec).

The sea-level constants (``T_SL``, ``P_SL``, ``RHO_SL``, ``A_SL`` and the gas constants they derive
from) are those of *U.S. Standard Atmosphere, 1976*, NOAA-S/T 76-1562 (NOAA, NASA, USAF, 1976),
Part 1, Table 2 and eqs. 42 and 50 at sea level (the same values as ISO 2533:1975 and the ICAO
standard atmosphere).  They live here, with the units, because the edges need them as much as the
atmosphere model (:mod:`sim_core.environment.atmosphere`) does: the standard altimeter setting, the
air-data reference (EAS, CAS), the X-Plane sea-level temperature.
"""

from __future__ import annotations

import math

M_PER_FT = 0.3048  # exact (international foot)
M_PER_IN = 0.0254  # exact
M_PER_NMI = 1852.0  # exact (international nautical mile)
KG_PER_LB = 0.45359237  # exact (avoirdupois pound)
STANDARD_GRAVITY_MPS2 = 9.80665  # exact (CGPM 1901)
N_PER_LBF = KG_PER_LB * STANDARD_GRAVITY_MPS2
KG_PER_SLUG = N_PER_LBF / M_PER_FT  # 1 slug accelerates at 1 ft/s^2 under 1 lbf
PA_PER_PSF = N_PER_LBF / M_PER_FT**2
PA_PER_INHG = 3386.389  # conventional inch of mercury at 0 degC (NIST SP 811 B.8)
PA_PER_HPA = 100.0
KGM2_PER_SLUGFT2 = KG_PER_SLUG * M_PER_FT**2
MPS_PER_KT = M_PER_NMI / 3600.0
MPS_PER_FPS = M_PER_FT
MPS_PER_FPM = M_PER_FT / 60.0
W_PER_HP = 745.69987158227022  # mechanical horsepower, 550 ft lbf/s
K_PER_R = 5.0 / 9.0  # kelvin per degree Rankine
RAD_PER_DEG = math.pi / 180.0
DEG_PER_RAD = 180.0 / math.pi
S_PER_H = 3600.0

# --- the standard sea-level atmosphere (U.S. Standard Atmosphere 1976, NOAA-S/T 76-1562, Table 2) ---
R_STAR = 8.31432  # J/(mol K): the 1976 universal gas constant, 8.31432e3 N m/(kmol K) (not CODATA's)
M0 = 28.9644e-3  # kg/mol, sea-level mean molecular weight of air
R_AIR = R_STAR / M0  # J/(kg K), 287.0531
GAMMA = 1.4  # ratio of specific heats of air
T_SL = 288.15  # K, sea-level temperature
P_SL = 101_325.0  # Pa, sea-level pressure (the standard altimeter setting, 1013.25 hPa)
RHO_SL = P_SL / (R_AIR * T_SL)  # kg/m^3, 1.2250 (eq. 42 at sea level)
A_SL = math.sqrt(GAMMA * R_AIR * T_SL)  # m/s, 340.294 (eq. 50 at sea level)
