"""The Earth's figure and gravitational constants, and the local tangent plane on the ellipsoid.

WGS-84 (NIMA TR8350.2, 3rd ed., 2000, Table 3.1): semi-major axis ``a``, flattening ``f``, the
gravitational constant GM.  The mean radius is the IUGG's R1 = (2a + b)/3 (Moritz, *Geodetic
Reference System 1980*, Bulletin Geodesique 54, 1980).

A flat-Earth run flies in north/east metres from an origin; :func:`lat_lon_from_north_east` and
:func:`north_east_from_lat_lon` map between those and latitude/longitude with the ellipsoid's local
radii of curvature at the origin (meridian ``M`` and prime vertical ``N``, TR8350.2 eqs. 4-18 and
4-19), which is what a flat-Earth model can honestly claim over a few hundred kilometres.
"""

from __future__ import annotations

import math

from sim_core.dynamics.jit import kernel

WGS84_A = 6_378_137.0  # m
WGS84_F = 1.0 / 298.257223563
WGS84_E2 = WGS84_F * (2.0 - WGS84_F)  # first eccentricity squared
EARTH_MU = 3.986004418e14  # m^3/s^2, WGS-84 GM (atmosphere included)
EARTH_RADIUS = 6_371_008.8  # m, IUGG mean radius R1
MIN_COS_LAT = 1e-9  # east/west spacing is undefined at a pole; keep the formulas finite there


@kernel
def radii_of_curvature(lat_rad: float) -> tuple[float, float]:
    """(M, N): the meridian and prime-vertical radii of curvature at geodetic latitude ``lat_rad`` (m)."""
    s2 = math.sin(lat_rad) ** 2
    w = 1.0 - WGS84_E2 * s2
    return WGS84_A * (1.0 - WGS84_E2) / w**1.5, WGS84_A / math.sqrt(w)


@kernel
def lat_lon_from_north_east(lat0_rad: float, lon0_rad: float, north_m: float, east_m: float) -> tuple[float, float]:
    """Latitude and longitude (rad) of a point ``north_m``/``east_m`` from the origin (lat0, lon0)."""
    m, n = radii_of_curvature(lat0_rad)
    return lat0_rad + north_m / m, lon0_rad + east_m / (n * max(math.cos(lat0_rad), MIN_COS_LAT))


@kernel
def north_east_from_lat_lon(lat0_rad: float, lon0_rad: float, lat_rad: float, lon_rad: float) -> tuple[float, float]:
    """Inverse of :func:`lat_lon_from_north_east`: north and east (m) of (lat, lon) from the origin."""
    m, n = radii_of_curvature(lat0_rad)
    return (lat_rad - lat0_rad) * m, (lon_rad - lon0_rad) * n * max(math.cos(lat0_rad), MIN_COS_LAT)
