"""Mass, CG and inertia about the CG from the empty aircraft plus payload stations and fuel tanks.

The empty aircraft has its own mass, CG and inertia tensor (about the empty CG); stations and tanks
are point masses.  The total inertia about the total CG follows from the parallel-axis theorem
(e.g. Meriam & Kraige, *Engineering Mechanics: Dynamics*, sec. B/2), written for the full tensor
with products of inertia in the ``+integral(xz dm)`` sign convention of Stevens & Lewis:

    J = sum_k [ J_k + m_k (|d_k|^2 I - d_k d_k^T) ],   d_k = r_k - r_cg

whose off-diagonal entries are the *negative* products of inertia (J_xz = -Ixz).  A CG shift (an
FTE's what-if) moves the CG by a given vector without changing mass or inertia.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from sim_core.dynamics.jit import kernel, kernel_function

# --- the mass-properties vector written by :func:`mass_properties` -------------------------
M_MASS = 0
M_CG = 1  # 3 entries
M_J = 4  # 9 entries, row-major inertia tensor about the CG
M_JINV = 13  # 9 entries, its inverse
N_MASS = 22


@dataclass(frozen=True, eq=False)
class MassModel:
    """The aircraft's mass geometry (SI, profile datum frame)."""

    empty_mass_kg: float
    empty_cg_m: np.ndarray
    empty_inertia_kgm2: np.ndarray
    """3x3 tensor about the empty CG (off-diagonals = -products of inertia)."""
    station_position_m: np.ndarray  # (n_stations, 3)
    tank_position_m: np.ndarray  # (n_tanks, 3)

    def pack(self) -> "MassPack":
        return MassPack(
            empty_mass=float(self.empty_mass_kg),
            empty_cg=np.asarray(self.empty_cg_m, dtype=float),
            empty_j=np.asarray(self.empty_inertia_kgm2, dtype=float),
            station_pos=np.asarray(self.station_position_m, dtype=float).reshape(-1, 3),
            tank_pos=np.asarray(self.tank_position_m, dtype=float).reshape(-1, 3),
        )


class MassPack(NamedTuple):
    empty_mass: float
    empty_cg: np.ndarray
    empty_j: np.ndarray
    station_pos: np.ndarray
    tank_pos: np.ndarray


def inertia_tensor(ixx: float, iyy: float, izz: float, ixz: float = 0.0, ixy: float = 0.0, iyz: float = 0.0) -> np.ndarray:
    """Inertia tensor from moments and products of inertia (products as +integral(xz dm))."""
    return np.array([[ixx, -ixy, -ixz], [-ixy, iyy, -iyz], [-ixz, -iyz, izz]], dtype=float)


@kernel
def _add_point(j: np.ndarray, m: float, d0: float, d1: float, d2: float) -> None:
    """Add a point mass ``m`` at offset ``d`` from the CG to the tensor entries j = (xx, yy, zz, xy, xz, yz)."""
    r2 = d0 * d0 + d1 * d1 + d2 * d2
    j[0] += m * (r2 - d0 * d0)
    j[1] += m * (r2 - d1 * d1)
    j[2] += m * (r2 - d2 * d2)
    j[3] -= m * d0 * d1
    j[4] -= m * d0 * d2
    j[5] -= m * d1 * d2


@kernel_function
def mass_properties(pack: MassPack, payload: np.ndarray, fuel: np.ndarray, cg_shift: np.ndarray, out: np.ndarray) -> None:
    """Write mass, CG and inertia (and its inverse) into ``out`` (layout ``M_*``); allocates
    nothing (the six independent tensor entries are accumulated in ``out`` itself)."""
    m = pack.empty_mass
    mx = m * pack.empty_cg[0]
    my = m * pack.empty_cg[1]
    mz = m * pack.empty_cg[2]
    for k in range(payload.shape[0]):
        m += payload[k]
        mx += payload[k] * pack.station_pos[k, 0]
        my += payload[k] * pack.station_pos[k, 1]
        mz += payload[k] * pack.station_pos[k, 2]
    for k in range(fuel.shape[0]):
        m += fuel[k]
        mx += fuel[k] * pack.tank_pos[k, 0]
        my += fuel[k] * pack.tank_pos[k, 1]
        mz += fuel[k] * pack.tank_pos[k, 2]
    cx, cy, cz = mx / m, my / m, mz / m
    e = pack.empty_j
    j = out[M_JINV : M_JINV + 6]  # scratch for (xx, yy, zz, xy, xz, yz) until the inverse is written
    j[0], j[1], j[2], j[3], j[4], j[5] = e[0, 0], e[1, 1], e[2, 2], e[0, 1], e[0, 2], e[1, 2]
    _add_point(j, pack.empty_mass, pack.empty_cg[0] - cx, pack.empty_cg[1] - cy, pack.empty_cg[2] - cz)
    for k in range(payload.shape[0]):
        _add_point(j, payload[k], pack.station_pos[k, 0] - cx, pack.station_pos[k, 1] - cy, pack.station_pos[k, 2] - cz)
    for k in range(fuel.shape[0]):
        _add_point(j, fuel[k], pack.tank_pos[k, 0] - cx, pack.tank_pos[k, 1] - cy, pack.tank_pos[k, 2] - cz)
    a, b, c, d, f, g = j[0], j[1], j[2], j[3], j[4], j[5]  # xx yy zz xy xz yz
    # symmetric 3x3 inverse by cofactors
    c00 = b * c - g * g
    c01 = f * g - d * c
    c02 = d * g - b * f
    c11 = a * c - f * f
    c12 = d * f - a * g
    c22 = a * b - d * d
    det = a * c00 + d * c01 + f * c02
    out[M_MASS] = m
    out[M_CG] = cx + cg_shift[0]
    out[M_CG + 1] = cy + cg_shift[1]
    out[M_CG + 2] = cz + cg_shift[2]
    out[M_J + 0], out[M_J + 1], out[M_J + 2] = a, d, f
    out[M_J + 3], out[M_J + 4], out[M_J + 5] = d, b, g
    out[M_J + 6], out[M_J + 7], out[M_J + 8] = f, g, c
    out[M_JINV + 0], out[M_JINV + 1], out[M_JINV + 2] = c00 / det, c01 / det, c02 / det
    out[M_JINV + 3], out[M_JINV + 4], out[M_JINV + 5] = c01 / det, c11 / det, c12 / det
    out[M_JINV + 6], out[M_JINV + 7], out[M_JINV + 8] = c02 / det, c12 / det, c22 / det
