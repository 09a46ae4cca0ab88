"""Loadings: payload per station, fuel per tank and a CG shift, checked against the profile.

Impossible values (a negative load, more than a station or tank holds, an unknown name) raise
:class:`~sim_core.errors.LoadingError` and change nothing; possible but out-of-limit loadings (too
heavy, CG outside the envelope) are applied by the caller and reported in a :class:`LoadingCheck`,
never clamped.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sim_core.aircraft.mass import M_CG, M_MASS, N_MASS, MassPack, mass_properties
from sim_core.aircraft.profile import Profile
from sim_core.errors import LoadingError
from sim_core.scenario import Loading


@dataclass(frozen=True)
class LoadingCheck:
    """The result of a loading: mass, CG and what (if anything) it violates."""

    mass_kg: float
    cg_x_mac: float
    fuel_kg: float
    violations: tuple[str, ...] = field(default_factory=tuple)

    @property
    def within_limits(self) -> bool:
        return not self.violations


def check_amounts(profile: Profile, payload_kg: np.ndarray, fuel_kg: np.ndarray) -> None:
    """Every station and tank holds between 0 and its maximum (arrays in profile order)."""
    for st, kg in zip(profile.stations, payload_kg):
        if not 0.0 <= kg <= st.max_kg:
            raise LoadingError(f"station {st.name!r}: {kg:.1f} kg is outside 0..{st.max_kg:.1f} kg")
    for tk, kg in zip(profile.tanks, fuel_kg):
        if not 0.0 <= kg <= tk.capacity_kg:
            raise LoadingError(f"tank {tk.name!r}: {kg:.1f} kg is outside 0..{tk.capacity_kg:.1f} kg")


def apply_loading(
    profile: Profile, pack: MassPack, payload: np.ndarray, fuel: np.ndarray, cg_shift: np.ndarray, loading: Loading
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """New (payload, fuel, cg_shift, mass properties) after ``loading``; the inputs are untouched."""
    payload, fuel, shift = payload.copy(), fuel.copy(), cg_shift.copy()
    stations = {s.name: i for i, s in enumerate(profile.stations)}
    tanks = {t.name: i for i, t in enumerate(profile.tanks)}
    for name, kg in loading.payload_kg.items():
        if name not in stations:
            raise LoadingError(f"no payload station {name!r}; stations: {', '.join(stations) or 'none'}")
        payload[stations[name]] = kg
    for name, kg in loading.fuel_kg.items():
        if name not in tanks:
            raise LoadingError(f"no fuel tank {name!r}; tanks: {', '.join(tanks) or 'none'}")
        fuel[tanks[name]] = kg
    check_amounts(profile, payload, fuel)
    if loading.cg_x_mac is not None:
        if not -1.0 <= loading.cg_x_mac <= 2.0:  # also refuses NaN
            raise LoadingError(f"CG position {loading.cg_x_mac!r} (fraction of the MAC) is outside -1..2")
        probe = np.zeros(N_MASS)
        mass_properties(pack, payload, fuel, np.zeros(3), probe)
        target_x = profile.geometry.mac_le_x_m - loading.cg_x_mac * profile.geometry.mac_m
        shift[0] = target_x - probe[M_CG]
    massp = np.zeros(N_MASS)
    mass_properties(pack, payload, fuel, shift, massp)
    return payload, fuel, shift, massp


def limits_check(profile: Profile, massp: np.ndarray, fuel: np.ndarray) -> LoadingCheck:
    """Mass and CG of ``massp`` against the profile's maximum mass and CG envelope."""
    lim = profile.limits
    g = profile.geometry
    m = float(massp[M_MASS])
    cg = float((g.mac_le_x_m - massp[M_CG]) / g.mac_m)
    problems = []
    if m > lim.max_mass_kg:
        problems.append(f"mass {m:.1f} kg exceeds the maximum {lim.max_mass_kg:.1f} kg")
    fwd, aft = lim.cg_envelope.limits_at(m)
    if cg < fwd:
        problems.append(f"CG {cg * 100:.1f} % MAC is forward of the {fwd * 100:.1f} % MAC limit at {m:.0f} kg")
    if cg > aft:
        problems.append(f"CG {cg * 100:.1f} % MAC is aft of the {aft * 100:.1f} % MAC limit at {m:.0f} kg")
    return LoadingCheck(m, cg, float(np.sum(fuel)), tuple(problems))
