"""Trim: straight, climbing, turning; and the failure messages."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from sim_core.analysis.trim import TrimTarget
from sim_core.errors import TrimError
from sim_core.scenario import Scenario
from sim_core.simulation import Simulation
from sim_core.units import STANDARD_GRAVITY_MPS2 as G0


def _sim(name: str) -> Simulation:
    return Simulation(name)


@pytest.mark.parametrize("name", ["f16", "navion", "c310"])
def test_steady_climb_holds_its_flight_path(name: str) -> None:
    """Oracle: definition of the trim: after trimming for a 1 deg climb, flying 20 s keeps the
    flight-path angle at 1 deg and the speed constant (an equilibrium; small drift from the air
    density change with altitude)."""
    sim = _sim(name)
    tas = sim.profile.cruise.tas_mps
    res = sim.trim(TrimTarget(tas_mps=tas, alt_m=sim.profile.cruise.alt_m, gamma_rad=math.radians(1.0)))
    assert res.residual < 1e-6
    s0 = sim.signals()
    assert math.degrees(s0["gamma_rad"]) == pytest.approx(1.0, abs=1e-6)
    sim.advance(240)
    s = sim.signals()
    assert math.degrees(s["gamma_rad"]) == pytest.approx(1.0, abs=0.05)
    assert s["tas_mps"] == pytest.approx(tas, rel=2e-3)


@pytest.mark.parametrize("name", ["f16", "navion", "c310"])
def test_coordinated_turn(name: str) -> None:
    """Oracle: steady-turn kinematics: at turn rate psidot, body rates are (-psidot sin theta,
    psidot sin phi cos theta, psidot cos phi cos theta), sideslip is zero (coordinated) and the
    bank satisfies tan(phi) ~ psidot V / g for a level turn at small alpha; flying 10 s turns the
    heading by psidot * 10 s."""
    sim = _sim(name)
    rate = math.radians(3.0)
    res = sim.trim(TrimTarget(tas_mps=sim.profile.cruise.tas_mps, alt_m=sim.profile.cruise.alt_m, turn_rate_radps=rate))
    assert abs(res.beta_rad) < 1e-6
    v = sim.profile.cruise.tas_mps
    assert math.tan(res.phi_rad) == pytest.approx(rate * v / G0, rel=0.03)
    psi0 = sim.signals()["psi_rad"]
    sim.advance(1200)
    turned = (sim.signals()["psi_rad"] - psi0) % (2 * math.pi)
    assert turned == pytest.approx(rate * 10.0, rel=0.02)


def test_turn_by_bank_angle() -> None:
    """Oracle: the same level-turn relation the other way: a 30 deg banked coordinated turn at
    speed V turns at about g tan(30 deg) / V."""
    sim = _sim("navion")
    res = sim.trim(TrimTarget(tas_mps=53.6, alt_m=0.0, bank_rad=math.radians(30.0)))
    assert res.phi_rad == pytest.approx(math.radians(30.0))
    assert res.turn_rate_radps == pytest.approx(G0 * math.tan(math.radians(30.0)) / 53.6, rel=0.02)


def test_impossible_climb_says_the_throttle_is_at_its_limit() -> None:
    """Oracle: performance: the Navion (185 hp) cannot climb at 30 deg at cruise speed; the
    failure names the saturated throttle and the remaining residual, within a second."""
    sim = _sim("navion")
    t0 = time.perf_counter()
    with pytest.raises(TrimError, match=r"throttle at its 1 limit.*udot residual"):
        sim.trim(TrimTarget(tas_mps=53.6, alt_m=0.0, gamma_rad=math.radians(30.0)))
    assert time.perf_counter() - t0 < 1.0


def test_too_slow_says_which_control_saturates() -> None:
    """Oracle: the F-16 tables: at 40 m/s the aircraft cannot make its weight in lift inside the
    elevator and alpha ranges; the message names a bound and a residual instead of returning a
    wrong answer."""
    sim = _sim("f16")
    with pytest.raises(TrimError, match=r"no trim at 40.00 m/s.*(limit|bound).*residual"):
        sim.trim(TrimTarget(tas_mps=40.0, alt_m=0.0))


def test_failed_trim_changes_nothing() -> None:
    """Oracle: bad input changes nothing: after a failed trim the simulation is where it was."""
    sim = _sim("navion")
    before = sim.snapshot()
    with pytest.raises(TrimError):
        sim.trim(TrimTarget(tas_mps=53.6, alt_m=0.0, gamma_rad=math.radians(30.0)))
    after = sim.snapshot()
    assert np.array_equal(before.x, after.x) and np.array_equal(before.trim_surf, after.trim_surf)


def test_trim_cannot_start_at_zero_speed() -> None:
    """Oracle: there is no aerodynamic equilibrium at zero airspeed."""
    with pytest.raises(TrimError, match="airspeed"):
        _sim("navion").trim(TrimTarget(tas_mps=0.0, alt_m=0.0))


def test_trim_with_headwind_flies_the_same_airspeed() -> None:
    """Oracle: Galilean invariance: in a steady 10 m/s headwind, the trim (alpha, elevator,
    throttle) equals the calm-air trim and the ground speed is 10 m/s lower."""
    from sim_core.environment.vector import Environment

    calm = Simulation("navion")
    windy = Simulation("navion", Scenario(environment=Environment(wind_ned_mps=(-10.0, 0.0, 0.0))))
    a, b = calm.last_trim, windy.last_trim
    assert a is not None and b is not None
    assert b.alpha_rad == pytest.approx(a.alpha_rad, abs=1e-9)
    assert b.elevator_rad == pytest.approx(a.elevator_rad, abs=1e-9)
    assert b.throttle[0] == pytest.approx(a.throttle[0], abs=1e-9)
    assert windy.signals()["gs_mps"] == pytest.approx(calm.signals()["gs_mps"] - 10.0, abs=1e-9)
