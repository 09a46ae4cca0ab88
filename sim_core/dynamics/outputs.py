"""The published signals of one aircraft state (names and layout in :mod:`sim_core.signals`).

Latitude and longitude come from the flat-earth north/east offsets on the WGS-84 ellipsoid's local
radii of curvature at the origin (meridian M and prime vertical N; NIMA TR8350.2 eqs. 4-18, 4-19),
which is what a flat-earth model can honestly claim over a few hundred kilometres.
"""

from __future__ import annotations

import math

import numpy as np

from sim_core import signals as sg
from sim_core.aircraft.mass import M_CG, M_MASS
from sim_core.aircraft.model import (
    A_ALPHA,
    A_BETA,
    A_FX,
    A_FY,
    A_FZ,
    A_MACH,
    A_PRESSURE,
    A_QBAR,
    A_RHO,
    A_TAS,
    A_TEMP,
    A_WIND_D,
    A_WIND_E,
    A_WIND_N,
    S_AILERON,
    S_ELEVATOR,
    S_FLAP,
    S_RUDDER,
    KernelModel,
    Scratch,
)
from sim_core.dynamics.eom import derivatives
from sim_core.dynamics.frames import euler_from_quat
from sim_core.dynamics.jit import kernel_function
from sim_core.dynamics.state import ATT, POS, P, Q, R, U, V, W
from sim_core.environment.atmosphere import cas_from_impact_pressure, impact_pressure
from sim_core.environment.earth import lat_lon_from_north_east
from sim_core.environment.vector import E_LAT0, E_LON0, E_TERRAIN
from sim_core.units import RHO_SL, STANDARD_GRAVITY_MPS2

TWO_PI = 2.0 * math.pi


@kernel_function
def compute_signals(
    x: np.ndarray,
    mode: int,
    surf: np.ndarray,
    power: np.ndarray,
    running: np.ndarray,
    fuel: np.ndarray,
    massp: np.ndarray,
    throttle_cmd: np.ndarray,
    env: np.ndarray,
    model: KernelModel,
    scr: Scratch,
    t: float,
    out: np.ndarray,
) -> None:
    """Write every kernel-side signal of the state into ``out`` (pilot inputs are left alone)."""
    xdot = scr.k[0]
    derivatives(x, mode, surf, power, running, massp, env, model, scr, xdot)
    aux = scr.aux
    pos = POS + mode
    out[sg.T_S] = t
    north, east, alt = x[pos], x[pos + 1], x[pos + 2]
    out[sg.NORTH] = north
    out[sg.EAST] = east
    out[sg.ALT_MSL] = alt
    out[sg.ALT_AGL] = alt - env[E_TERRAIN]
    lat, lon = lat_lon_from_north_east(env[E_LAT0], env[E_LON0], north, east)
    out[sg.LAT] = math.degrees(lat)
    out[sg.LON] = math.degrees(lon)
    out[sg.S_U] = x[U]
    out[sg.S_V] = x[V]
    out[sg.S_W] = x[W]
    out[sg.S_P] = x[P]
    out[sg.S_Q] = x[Q]
    out[sg.S_R] = x[R]
    if mode == 0:
        phi, theta, psi = x[ATT], x[ATT + 1], x[ATT + 2]
        phi = math.atan2(math.sin(phi), math.cos(phi))
    else:
        phi, theta, psi = euler_from_quat(x[ATT], x[ATT + 1], x[ATT + 2], x[ATT + 3])
    out[sg.S_PHI] = phi
    out[sg.S_THETA] = theta
    out[sg.S_PSI] = psi % TWO_PI
    tas = aux[A_TAS]
    out[sg.TAS] = tas
    out[sg.CAS] = cas_from_impact_pressure(impact_pressure(aux[A_PRESSURE], aux[A_MACH]))
    out[sg.EAS] = tas * math.sqrt(aux[A_RHO] / RHO_SL)
    out[sg.MACH] = aux[A_MACH]
    out[sg.QBAR] = aux[A_QBAR]
    out[sg.ALPHA] = aux[A_ALPHA]
    out[sg.BETA] = aux[A_BETA]
    vn, ve, vd = xdot[pos], xdot[pos + 1], -xdot[pos + 2]
    gs = math.sqrt(vn * vn + ve * ve)
    out[sg.GS] = gs
    out[sg.TRACK] = math.atan2(ve, vn) % TWO_PI
    out[sg.GAMMA] = math.atan2(-vd, gs) if (gs > 0.0 or vd != 0.0) else 0.0
    out[sg.VS] = -vd
    mg = massp[M_MASS] * STANDARD_GRAVITY_MPS2
    out[sg.NX] = aux[A_FX] / mg
    out[sg.NY] = aux[A_FY] / mg
    out[sg.NZ] = -aux[A_FZ] / mg
    out[sg.ELEVATOR] = surf[S_ELEVATOR]
    out[sg.AILERON] = surf[S_AILERON]
    out[sg.RUDDER] = surf[S_RUDDER]
    out[sg.FLAP] = surf[S_FLAP]
    out[sg.MASS] = massp[M_MASS]
    out[sg.CG_X_MAC] = (model.mac_le_x - massp[M_CG]) / model.mac
    total = 0.0
    for k in range(fuel.shape[0]):
        total += fuel[k]
    out[sg.FUEL] = total
    out[sg.RHO] = aux[A_RHO]
    out[sg.TEMP] = aux[A_TEMP]
    out[sg.PRESSURE] = aux[A_PRESSURE]
    out[sg.WIND_N] = aux[A_WIND_N]
    out[sg.WIND_E] = aux[A_WIND_E]
    out[sg.WIND_D] = aux[A_WIND_D]
    # healthy instruments show the true values (no position or altimetry errors modelled);
    # sim_core.failures.manager replaces them while a pitot, static or gyro failure is active
    out[sg.IAS_IND] = out[sg.CAS]
    out[sg.ALT_IND] = alt
    out[sg.VS_IND] = -vd
    out[sg.PHI_IND] = phi
    out[sg.THETA_IND] = theta
    out[sg.PSI_IND] = psi % TWO_PI
    for i in range(model.engines.n):
        out[sg.N_FIXED + 2 * i] = throttle_cmd[i]
        out[sg.N_FIXED + 2 * i + 1] = scr.thrust[i]
