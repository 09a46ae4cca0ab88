"""X-Plane as a visual system, sans-I/O: the messages that turn its flight model off, place the
aircraft and animate its surfaces, and give it its physics back.

* **On.**  ``override_planepath[0]`` = 1 turns X-Plane's flight model off and
  ``override_control_surfaces`` = 1 lets our surface deflections through.
* **Pose.**  One VEHX per pose (float64 lat/lon/elevation m MSL, true heading, pitch, roll in
  degrees; VEHX turns the physics off by itself: fact ``vehx_sets_override_planepath``); the
  surfaces (our signal names, rad) as DREFs at most ``surface_rate_hz`` and only when they change,
  the other side's surface too (fact ``visual_mirror_surfaces``).  Every :data:`REFRESH_S` the
  override flags again (a restarted X-Plane forgot them) and every surface, changed or not (a lost
  DREF is not repeated otherwise).
* **Off.**  Both flags 0, said :data:`RELEASE_REPEATS` times (unconfirmed UDP; fact
  ``release_physics_by_override_planepath``).

Facts ``surface_drefs_under_vehx`` and ``vehx_on_xp10`` are UNVERIFIED.
"""

from __future__ import annotations

import math

from xplane import facts
from xplane.catalogue import Catalogue
from xplane.messages import Dref, Message, Vehx

REFRESH_S = 1.0
RELEASE_REPEATS = 3
SURFACE_CHANGE = 1e-3  # a surface moved by less than this (X-Plane's unit) is not sent again


class VisualMode:
    """What the link sends to drive X-Plane ``cat.version`` as a visual system (see the module docstring)."""

    def __init__(self, cat: Catalogue, *, surface_rate_hz: float, now: float) -> None:
        if not surface_rate_hz > 0.0:
            raise ValueError("surface_rate_hz must be > 0")
        self.active = False
        self._cat = cat
        self._surface_period_s = 1.0 / surface_rate_hz
        self._mirrors: dict[str, tuple[str, float]] = {name: (path, sign) for name, path, sign in facts.fact("visual_mirror_surfaces")}
        self._t_refresh = now
        self._t_surfaces = -math.inf
        self._sent: dict[str, float] = {}

    def start(self) -> list[Message]:
        self.active = True
        return self._overrides(1.0)

    def pose(
        self,
        now: float,
        *,
        lat_deg: float,
        lon_deg: float,
        elev_msl_m: float,
        psi_deg: float,
        theta_deg: float,
        phi_deg: float,
        surfaces: dict[str, float] | None = None,
    ) -> list[Message]:
        """The VEHX for the user's aircraft, then the DREFs due at ``now``."""
        out: list[Message] = [
            Vehx(aircraft=0, lat_deg=lat_deg, lon_deg=lon_deg, ele_msl_m=elev_msl_m, psi_true_deg=psi_deg % 360.0,
                 theta_deg=theta_deg, phi_deg=phi_deg)
        ]  # fmt: skip
        self.active = True
        if now - self._t_refresh >= REFRESH_S:
            self._t_refresh = now
            out += self._overrides(1.0)
            self._sent.clear()
        if surfaces and now - self._t_surfaces >= self._surface_period_s:
            self._t_surfaces = now
            out += self._surfaces(surfaces)
        return out

    def stop(self) -> list[Message]:
        """Give X-Plane its flight model back (nothing when visual mode is not on)."""
        if not self.active:
            return []
        self.active = False
        self._sent.clear()
        release: list[Message] = [
            Dref(value=0.0, dataref=self._cat.aux_path(k)) for k in ("override_control_surfaces", "override_planepath")
        ]
        return release * RELEASE_REPEATS

    def _overrides(self, value: float) -> list[Message]:
        return [Dref(value=value, dataref=self._cat.aux_path(k)) for k in ("override_planepath", "override_control_surfaces")]

    def _surfaces(self, surfaces: dict[str, float]) -> list[Message]:
        out: list[Message] = []
        for name, rad in surfaces.items():
            path, xp = self._cat.signal_write(name, rad)
            changed = abs(self._sent.get(path, math.inf) - xp) > SURFACE_CHANGE
            if not changed:
                continue
            out.append(Dref(value=xp, dataref=path))
            self._sent[path] = xp
            if name in self._mirrors:  # the other side of the aircraft
                mirror, sign = self._mirrors[name]
                out.append(Dref(value=sign * xp, dataref=mirror))
        return out


__all__ = ["VisualMode"]
