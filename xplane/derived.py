"""Signals the link derives from what X-Plane sends (the catalogues' ``[unmapped]`` reasons), pure.

* ``eas_mps`` = TAS sqrt(rho / rho0) and ``qbar_pa`` = rho TAS^2 / 2, from the true airspeed and
  the ambient density (rho0, the standard sea-level density of U.S. Standard Atmosphere 1976);
* ``track_rad`` = atan2(vx, -vz) and ``gamma_rad`` = atan2(vy, hypot(vx, vz)) from X-Plane's
  local (OpenGL: x east, y up, z south) velocity, aux ``local_v[xyz]_mps`` (``vs_mps`` stands in
  for vy when that one is not read);
* ``north_m``, ``east_m`` from lat/lon about a reference origin: the WGS-84 local tangent plane of
  :func:`sim_core.environment.earth.north_east_from_lat_lon`, the same as ``sim_core``'s own;
* ``n_engines``: X-Plane's engine count (aux ``engine_count``), not a signal.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Mapping, MutableMapping

from sim_core.environment.earth import north_east_from_lat_lon
from sim_core.units import RHO_SL

RHO_SL_KGPM3 = RHO_SL  # standard sea-level density (U.S. Standard Atmosphere 1976, sim_core.units)

DERIVED: dict[str, tuple[str, ...]] = {
    "eas_mps": ("tas_mps", "rho_kgpm3"),
    "qbar_pa": ("tas_mps", "rho_kgpm3"),
    "track_rad": (),
    "gamma_rad": (),
    "north_m": ("lat_deg", "lon_deg"),
    "east_m": ("lat_deg", "lon_deg"),
}
"""Each derived signal and the signals it needs (track and gamma need the aux local velocity)."""
NEEDS_ORIGIN = ("north_m", "east_m")
NEEDS_LOCAL_VELOCITY = ("track_rad", "gamma_rad")


def derive(
    values: MutableMapping[str, float], aux: Mapping[str, float], wanted: Collection[str], origin_lat_lon_deg: tuple[float, float] | None
) -> None:
    """Add the ``wanted`` derived signals to ``values`` (SI), as far as their inputs have arrived."""
    if "engine_count" in aux:
        values["n_engines"] = aux["engine_count"]
    tas, rho = values.get("tas_mps"), values.get("rho_kgpm3")
    if tas is not None and rho is not None:
        if "eas_mps" in wanted:
            values["eas_mps"] = tas * math.sqrt(max(rho, 0.0) / RHO_SL_KGPM3)
        if "qbar_pa" in wanted:
            values["qbar_pa"] = 0.5 * rho * tas * tas
    vx, vy, vz = aux.get("local_vx_mps"), aux.get("local_vy_mps", values.get("vs_mps")), aux.get("local_vz_mps")
    if vx is not None and vz is not None:
        if "track_rad" in wanted:
            values["track_rad"] = math.atan2(vx, -vz) % (2.0 * math.pi)
        if "gamma_rad" in wanted and vy is not None:
            values["gamma_rad"] = math.atan2(vy, math.hypot(vx, vz))
    if origin_lat_lon_deg is not None and "lat_deg" in values and "lon_deg" in values:
        lat0, lon0 = (math.radians(x) for x in origin_lat_lon_deg)
        lat, lon = math.radians(values["lat_deg"]), math.radians(values["lon_deg"])
        values["north_m"], values["east_m"] = north_east_from_lat_lon(lat0, lon0, lat, lon)


__all__ = ["DERIVED", "NEEDS_LOCAL_VELOCITY", "NEEDS_ORIGIN", "RHO_SL_KGPM3", "derive"]
