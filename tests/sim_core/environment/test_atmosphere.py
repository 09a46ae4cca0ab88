"""U.S. Standard Atmosphere 1976 and air data."""

from __future__ import annotations

import math

import pytest

from sim_core.environment.atmosphere import (
    A_SL,
    RHO_SL,
    air,
    air_data,
    cas_from_impact_pressure,
    geopotential_height,
    impact_pressure,
    tas_from_cas,
)

# U.S. Standard Atmosphere 1976 (NOAA-S/T 76-1562), Table I, geometric altitude: T (K), p (Pa),
# rho (kg/m^3), speed of sound (m/s), dynamic viscosity (kg/(m s)); as quoted to 5 significant
# digits in the tests of COESA.jl (danielmatz/COESA.jl, test/runtests.jl).  None = not quoted to
# 5 digits there.
TABLE_1976 = [
    (-5_000.0, 320.676, 1.7776e5, 1.9311, 358.99, None),
    (0.0, 288.150, 101325.0, 1.2250, 340.29, 1.7894e-5),
    (5_000.0, 255.676, 5.4048e4, 7.3643e-1, 320.55, 1.6282e-5),
    (15_000.0, 216.650, None, 1.9476e-1, 295.07, 1.4216e-5),
    (25_000.0, 221.552, 2.5492e3, 4.0084e-2, 298.39, 1.4484e-5),
    (40_000.0, 250.350, 2.8714e2, 3.9957e-3, 317.19, 1.6009e-5),
    (50_000.0, 270.650, 7.9779e1, 1.0269e-3, 329.80, 1.7037e-5),
    (60_000.0, 247.021, None, 3.0968e-4, 315.07, 1.5837e-5),
    (75_000.0, 208.399, 2.3881, 3.9921e-5, 289.40, 1.3759e-5),
    (86_000.0, 186.87, 3.7338e-1, None, 274.10, None),
]


def _five_digits(got: float, want: float) -> bool:
    """Equal to the table's 5 significant digits (half a unit in the last printed digit)."""
    unit = 10.0 ** (math.floor(math.log10(abs(want))) - 4)
    return abs(got - want) <= 0.5 * unit * (1 + 1e-9)


@pytest.mark.parametrize("z, t, p, rho, a, mu", TABLE_1976, ids=[f"{row[0]:.0f}m" for row in TABLE_1976])
def test_against_the_1976_tables(z: float, t: float, p: float | None, rho: float | None, a: float, mu: float | None) -> None:
    """Oracle: published U.S. Standard Atmosphere 1976 Table I values (5 significant digits)."""
    s = air(z)
    assert _five_digits(s.temp_k, t)
    assert _five_digits(s.speed_of_sound_mps, a)
    if p is not None:
        assert _five_digits(s.pressure_pa, p)
    if rho is not None:
        assert _five_digits(s.rho_kgpm3, rho)
    if mu is not None:
        assert _five_digits(s.viscosity_pas, mu)


def test_15_and_60_km_pressure_to_four_digits() -> None:
    """Oracle: Table I pressures 1.2111e4 Pa (15 km) and 2.1958e1 Pa (60 km), quoted to 4 digits."""
    assert air(15_000.0).pressure_pa == pytest.approx(1.2111e4, rel=5e-4)
    assert air(60_000.0).pressure_pa == pytest.approx(2.1958e1, rel=5e-4)


def test_geopotential_height() -> None:
    """Oracle: eq. 18 of the 1976 standard, H = r0 Z / (r0 + Z), r0 = 6,356,766 m; -5 km -> -5,004 m',
    85.5 km -> 84,365 m' (COESA.jl's values, rounded to the metre)."""
    assert round(geopotential_height(-5000.0)) == -5004
    assert round(geopotential_height(85_500.0)) == 84_365


def test_isa_deviation_keeps_pressure_and_warms_the_air() -> None:
    """Oracle: the ISA+dT convention (pressure-height relation unchanged): T = T_std + dT,
    p = p_std, rho = p / (R T), a = sqrt(gamma R T)."""
    std, hot = air(3000.0), air(3000.0, 15.0)
    assert hot.temp_k == pytest.approx(std.temp_k + 15.0)
    assert hot.pressure_pa == pytest.approx(std.pressure_pa)
    assert hot.rho_kgpm3 == pytest.approx(std.rho_kgpm3 * std.temp_k / hot.temp_k)
    assert hot.speed_of_sound_mps == pytest.approx(std.speed_of_sound_mps * math.sqrt(hot.temp_k / std.temp_k))


def test_out_of_range_is_an_error() -> None:
    """Oracle: the model's stated range, -5 km .. 86 km."""
    with pytest.raises(ValueError, match="86 km"):
        air(90_000.0)


def test_isentropic_and_pitot_pressure_ratios() -> None:
    """Oracle: NACA Report 1135 (1953) tables: isentropic p0/p = 1/0.52828 = 1.8929 at Mach 1;
    behind a normal shock the pitot ratio p02/p1 = 5.6404 at Mach 2 (Rayleigh pitot formula)."""
    assert impact_pressure(1.0, 1.0) + 1.0 == pytest.approx(1.0 / 0.52828, rel=2e-5)
    assert impact_pressure(1.0, 2.0) + 1.0 == pytest.approx(5.6404, rel=2e-5)
    assert impact_pressure(1.0, 1.0 - 1e-9) == pytest.approx(impact_pressure(1.0, 1.0 + 1e-9), rel=1e-6)


def test_airspeeds_at_standard_sea_level() -> None:
    """Oracle: definitions; at standard sea level CAS = EAS = TAS (subsonic and supersonic), and
    q = rho V^2 / 2."""
    for v in (30.0, 150.0, 300.0, 500.0):
        d = air_data(v, 0.0)
        assert d.cas_mps == pytest.approx(v, rel=1e-9)
        assert d.eas_mps == pytest.approx(v, rel=1e-12)
        assert d.mach == pytest.approx(v / A_SL)
        assert d.qbar_pa == pytest.approx(0.5 * RHO_SL * v * v)


def test_cas_inversion_round_trip() -> None:
    """Oracle: TAS -> CAS -> TAS is the identity (independent bisection inverse)."""
    for z in (0.0, 5000.0, 11000.0):
        for cas in (50.0, 120.0, 250.0):
            tas = tas_from_cas(cas, z)
            assert air_data(tas, z).cas_mps == pytest.approx(cas, rel=1e-8)
    assert cas_from_impact_pressure(0.0) == 0.0


def test_cas_at_altitude_from_published_values() -> None:
    """Oracle: NACA Report 1135 eq. (52) with the 1976 Table I values at 5 km (p = 54048 Pa,
    a = 320.55 m/s) and the standard sea level (p0 = 101325 Pa, a0 = 340.29 m/s), evaluated
    here from those printed numbers: 200 m/s TAS at 5 km is 158.39 m/s CAS; EAS from the printed
    density ratio.  Tolerance 1e-4: the table's five digits.  A CAS formula using the local instead
    of the sea-level pressure, or TAS instead of the impact pressure, fails this."""
    mach = 200.0 / 320.55
    qc = 54048.0 * ((1.0 + 0.2 * mach**2) ** 3.5 - 1.0)
    cas = 340.29 * math.sqrt(5.0 * ((qc / 101325.0 + 1.0) ** (2.0 / 7.0) - 1.0))
    d = air_data(200.0, 5000.0)
    assert d.cas_mps == pytest.approx(cas, rel=1e-4)
    assert d.eas_mps == pytest.approx(200.0 * math.sqrt(7.3643e-1 / 1.2250), rel=1e-4)
    assert d.mach == pytest.approx(mach, rel=1e-4)
