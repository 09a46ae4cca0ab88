"""Unit conversions and the standard sea-level atmosphere of ``sim_core.units``."""

from __future__ import annotations

import pytest

from sim_core import units
from sim_core.environment.atmosphere import air, air_data


def test_sea_level_constants_are_the_published_values() -> None:
    """Oracle: U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), Table 2 (T0 = 288.15 K,
    P0 = 101325 Pa) and Table I at 0 m (rho = 1.2250 kg/m^3, a = 340.29 m/s, to the printed five
    digits); R = R*/M0 = 8.31432/0.0289644 = 287.053 J/(kg K)."""
    assert units.T_SL == 288.15 and units.P_SL == 101325.0
    assert abs(units.RHO_SL - 1.2250) <= 5e-5
    assert abs(units.A_SL - 340.29) <= 5e-3
    assert units.R_AIR == pytest.approx(287.053, abs=5e-4)


def test_the_atmosphere_model_starts_from_the_same_sea_level() -> None:
    """Oracle: one formula, one place: the 1976 model evaluated at 0 m gives exactly these
    constants, and air data at sea level give CAS = EAS = TAS (the definition of the standard
    sea-level reference)."""
    a = air(0.0)
    assert a.temp_k == pytest.approx(units.T_SL, rel=1e-15)
    assert a.pressure_pa == pytest.approx(units.P_SL, rel=1e-15)
    assert a.rho_kgpm3 == pytest.approx(units.RHO_SL, rel=1e-15)
    assert a.speed_of_sound_mps == pytest.approx(units.A_SL, rel=1e-15)
    d = air_data(100.0, 0.0)
    assert d.cas_mps == pytest.approx(100.0, rel=1e-12) and d.eas_mps == pytest.approx(100.0, rel=1e-12)


def test_conversions_are_the_nist_definitions() -> None:
    """Oracle: NIST SP 811 (2008), appendix B: 1 ft = 0.3048 m, 1 lb = 0.45359237 kg,
    g0 = 9.80665 m/s^2 (so 1 lbf = 4.4482216152605 N), 1 kt = 1852/3600 m/s."""
    assert units.M_PER_FT == 0.3048 and units.KG_PER_LB == 0.45359237
    assert units.N_PER_LBF == pytest.approx(4.4482216152605, rel=1e-15)
    assert units.MPS_PER_KT == pytest.approx(1852.0 / 3600.0, rel=1e-15)
