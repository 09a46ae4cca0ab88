"""Linearisation and modes, against the Navion's published modes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_core.analysis.linearise import linearise
from sim_core.simulation import Simulation

# NASA CR-96008 (Teper 1969), Navion at sea level, 176 ft/s: Tables X-F (longitudinal) and
# X-G/X-H (lateral) as transcribed in OksigeniaSL/oga-veve src/flight/referencia.ts ("MODOS").
SHORT_PERIOD = (3.6083, 0.6957)
PHUGOID_WN = 0.2137
DUTCH_ROLL = (2.385, 0.204)
ROLL_INV_T = 8.435
SPIRAL_INV_T = 0.00876


@pytest.fixture(scope="module")
def navion_modes() -> dict[str, object]:
    return {m.name: m for m in linearise(Simulation("navion")).modes()}


def test_short_period_dutch_roll_and_roll(navion_modes) -> None:  # type: ignore[no-untyped-def]
    """Oracle: NASA CR-96008's Navion modes from the same derivatives (our model is the full
    nonlinear 6-DOF linearised numerically): short period wn 3.608 rad/s, zeta 0.696; Dutch roll
    wn 2.385 rad/s, zeta 0.204; roll subsidence 1/T = 8.435 1/s.  Within 1 % (2 % for damping)."""
    sp, dr, roll = navion_modes["short period"], navion_modes["Dutch roll"], navion_modes["roll"]
    assert sp.natural_frequency_radps == pytest.approx(SHORT_PERIOD[0], rel=0.01)
    assert sp.damping_ratio == pytest.approx(SHORT_PERIOD[1], rel=0.02)
    assert dr.natural_frequency_radps == pytest.approx(DUTCH_ROLL[0], rel=0.01)
    assert dr.damping_ratio == pytest.approx(DUTCH_ROLL[1], rel=0.02)
    assert -roll.eigenvalue.real == pytest.approx(ROLL_INV_T, rel=0.01)


def test_spiral(navion_modes) -> None:  # type: ignore[no-untyped-def]
    """Oracle: CR-96008: a slowly convergent spiral, 1/T = 0.00876 1/s (within 15 %: the mode
    is a small difference of large terms)."""
    sp = navion_modes["spiral"]
    assert sp.eigenvalue.real < 0.0
    assert -sp.eigenvalue.real == pytest.approx(SPIRAL_INV_T, rel=0.15)


def test_phugoid(navion_modes) -> None:  # type: ignore[no-untyped-def]
    """Oracles: the phugoid frequency of CR-96008 (0.2137 rad/s, within 2 %); its damping follows
    the Lanchester approximation for *constant-power* propulsion (our propeller's thrust falls
    as 1/V, so X_u = -3D/(mV)): zeta = 3/(2 sqrt 2) CD/CL = 0.129 (within 10 %).  CR-96008's 0.080
    assumes constant thrust (X_u = -2D/(mV), zeta = CD/(sqrt 2 CL) = 0.086)."""
    ph = navion_modes["phugoid"]
    assert ph.natural_frequency_radps == pytest.approx(PHUGOID_WN, rel=0.02)
    assert ph.damping_ratio == pytest.approx(3.0 / (2.0 * math.sqrt(2.0)) * 0.05 / 0.41, rel=0.10)


def test_jacobian_has_the_kinematic_entries() -> None:
    """Oracle: first principles: in wings-level flight d(theta_dot)/dq = 1, d(phi_dot)/dp = 1,
    d(alt_dot)/d(theta) = V cos(alpha)-ish (= u); the elevator mostly drives q_dot (negative for
    trailing edge down)."""
    sim = Simulation("navion")
    lm = linearise(sim)
    ix = {n: i for i, n in enumerate(lm.state_names)}
    a = lm.a
    assert a[ix["theta_rad"], ix["q_radps"]] == pytest.approx(1.0, abs=1e-6)
    assert a[ix["phi_rad"], ix["p_radps"]] == pytest.approx(1.0, abs=1e-6)
    assert a[ix["alt_msl_m"], ix["theta_rad"]] == pytest.approx(sim.state[0], rel=1e-4)
    assert lm.b[ix["q_radps"], lm.input_names.index("elevator_rad")] < 0.0
    assert np.all(np.isfinite(a))


def test_a_quaternion_simulation_linearises_to_the_same_model() -> None:
    """Oracle: an independent path to the same point: the daemon flies quaternions, and the
    quaternion of Euler angles (phi, theta, psi) is the same attitude, so the linear model of a
    quaternion simulation at its initial trim equals the Euler one's (to the differencing error)."""
    euler = linearise(Simulation("navion", attitude="euler"))
    quat = linearise(Simulation("navion", attitude="quaternion"))
    assert quat.state_names == euler.state_names
    np.testing.assert_allclose(quat.a, euler.a, rtol=1e-5, atol=1e-7)
    np.testing.assert_allclose(quat.b, euler.b, rtol=1e-5, atol=1e-7)
