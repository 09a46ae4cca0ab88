"""Mass, CG and inertia: parallel-axis build-up, published reference values, fuel burn."""

from __future__ import annotations

import numpy as np
import pytest

from sim_core.aircraft.mass import M_CG, M_J, M_JINV, M_MASS, N_MASS, MassModel, inertia_tensor, mass_properties
from sim_core.errors import LoadingError
from sim_core.simulation import Simulation

LB = 0.45359237
SLUGFT2 = 14.59390293720636 * 0.3048**2


def test_parallel_axis_for_two_point_masses() -> None:
    """Oracle: hand-derived: empty body 10 kg (inertia diag 1, 2, 3 at its CG at the origin) plus
    2 kg at (1, 2, 0) and 3 kg at (-1, 0, 2): total 15 kg, CG = (-1/15, 4/15, 6/15), and the full
    tensor about that CG by the parallel-axis theorem, off-diagonals included."""
    pack = MassModel(10.0, np.zeros(3), np.diag([1.0, 2.0, 3.0]), np.array([[1.0, 2.0, 0.0]]), np.array([[-1.0, 0.0, 2.0]])).pack()
    out = np.zeros(N_MASS)
    mass_properties(pack, np.array([2.0]), np.array([3.0]), np.zeros(3), out)
    cg = np.array([-1.0, 4.0, 6.0]) / 15.0
    assert out[M_MASS] == pytest.approx(15.0)
    assert np.allclose(out[M_CG : M_CG + 3], cg)
    j = np.diag([1.0, 2.0, 3.0]).astype(float)
    for m, r in ((10.0, np.zeros(3)), (2.0, np.array([1.0, 2.0, 0.0])), (3.0, np.array([-1.0, 0.0, 2.0]))):
        d = r - cg
        j += m * (d @ d * np.eye(3) - np.outer(d, d))
    got = out[M_J : M_J + 9].reshape(3, 3)
    assert np.allclose(got, j, atol=1e-12)
    assert np.allclose(out[M_JINV : M_JINV + 9].reshape(3, 3) @ got, np.eye(3), atol=1e-12)


def test_inertia_sign_convention() -> None:
    """Oracle: Stevens & Lewis: products of inertia are +integral(xz dm) and enter the tensor
    with a minus sign."""
    assert inertia_tensor(1.0, 2.0, 3.0, ixz=0.5)[0, 2] == -0.5


@pytest.mark.parametrize(
    "name, mass_lb, cg_mac, inertia",
    [
        ("navion", 2750.0, 0.295, (1048.0, 3000.0, 3530.0, 0.0)),
        ("c310", 4600.0, 0.33, (8884.0, 1939.0, 11001.0, 0.0)),
    ],
)
def test_default_loading_reproduces_the_published_values(name: str, mass_lb: float, cg_mac: float, inertia: tuple[float, ...]) -> None:
    """Oracle: the published whole-aircraft values (CR-96008 Table X-A for the Navion, Roskam
    p. 487 for the Cessna 310): the default loading gives them back exactly, although the
    profile's payload and fuel are separate point masses."""
    sim = Simulation(name)
    assert sim._massp[M_MASS] / LB == pytest.approx(mass_lb, rel=1e-12)
    assert sim.cg_x_mac == pytest.approx(cg_mac, abs=1e-12)
    ixx, iyy, izz, ixz = inertia
    assert np.allclose(sim._massp[M_J : M_J + 9].reshape(3, 3) / SLUGFT2, inertia_tensor(ixx, iyy, izz, ixz), atol=1e-8)


def test_loading_changes_mass_cg_and_inertia() -> None:
    """Oracle: first principles: emptying the Cessna 310's tip tanks (225 lb each, 17.48 ft out)
    lowers the mass by 450 lb and Ixx by at least 2 m y^2 about the new CG."""
    sim = Simulation("c310")
    ixx0 = sim._massp[M_J]
    m0 = sim._massp[M_MASS]
    sim.set_loading(fuel_kg={"left_tip": 0.0, "right_tip": 0.0})
    assert m0 - sim._massp[M_MASS] == pytest.approx(450.0 * LB)
    assert ixx0 - sim._massp[M_J] > 2 * 225.0 * LB * (17.4833 * 0.3048) ** 2 * 0.99


def test_impossible_loadings_are_refused_and_change_nothing() -> None:
    """Oracle: the profile's limits: a tank holds 0..capacity, a station 0..max; unknown names
    are errors naming the choices.  The loading stays as it was."""
    sim = Simulation("c310")
    before = sim._massp.copy()
    with pytest.raises(LoadingError, match="left_tip.*outside"):
        sim.set_loading(fuel_kg={"left_tip": 400.0})
    with pytest.raises(LoadingError, match="no fuel tank 'wing'.*left_tip"):
        sim.set_loading(fuel_kg={"wing": 1.0})
    with pytest.raises(LoadingError, match="no payload station"):
        sim.set_loading(payload_kg={"cargo": 1.0})
    assert np.array_equal(sim._massp, before)


def test_out_of_envelope_loading_is_applied_and_reported() -> None:
    """Oracle: the profile's CG envelope (aft limit 36 % MAC for the c310 placeholder): a CG at
    40 % is possible and is applied, but reported, never clamped."""
    sim = Simulation("c310")
    check = sim.set_loading(cg_x_mac=0.40)
    assert sim.cg_x_mac == pytest.approx(0.40)
    assert not check.within_limits and "aft of the 36.0 % MAC limit" in check.violations[0]


def test_fuel_burn_follows_tsfc() -> None:
    """Oracle: first principles: with a constant TSFC c, fuel burnt over t seconds is the
    integral of c T dt; in a near-steady cruise the F-16 (TSFC 0.74 lb/lbf/h below MIL) burns
    c * T * t within a percent."""
    sim = Simulation("f16")
    f0 = float(np.sum(sim._fuel))
    thrust0 = sim.signals()["thrust_1_n"]
    sim.advance(1200)
    burnt = f0 - float(np.sum(sim._fuel))
    tsfc = 0.74 * LB / (4.4482216152605 * 3600.0)
    assert burnt == pytest.approx(tsfc * thrust0 * 10.0, rel=0.01)
    assert sim.signals()["mass_kg"] == pytest.approx(sim._massp[M_MASS])
