"""Actuators (travel, rate, lag), engine spool, asymmetric thrust, gyroscopic coupling."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_core.aircraft.profile import Profile, Surface, Tank
from sim_core.dynamics.state import P, Q, R
from sim_core.scenario import InitialCondition, Scenario, ScriptedInput
from sim_core.simulation import Simulation
from tests.sim_core.conftest import make_engine, make_profile


def _sim(profile: Profile, inputs: tuple[ScriptedInput, ...] = ()) -> Simulation:
    ic = InitialCondition(trim=False, alt_m=3000.0, tas_mps=0.0, velocity_body_mps=(0.0, 0.0, 0.0))
    return Simulation(profile, Scenario(initial=ic, inputs=inputs), dt=0.01)


def test_rate_limit_and_travel() -> None:
    """Oracle: a pure rate limiter moves at its rate: a 0.5 rad step at 0.2 rad/s takes 2.5 s
    (position 0.2 t), and commands beyond the travel stop at the travel limit."""
    surf = {
        "elevator": Surface(-0.4, 0.3, 0.2, 0.0),
        "aileron": Surface(-0.5, 0.5, 1.0),
        "rudder": Surface(-0.5, 0.5, 1.0),
        "flap": Surface(0.0, 0.0, 1.0),
    }
    sim = _sim(make_profile(surfaces=surf), inputs=(ScriptedInput("elevator", "step", 0.0, 0.5),))
    rec = sim.advance(300, record_every=10)
    i = sim.signal_names.index("elevator_rad")
    t = rec[:, 0]
    expected = np.minimum(0.2 * t, 0.3)
    assert np.allclose(rec[:, i], expected, atol=1e-12)


def test_first_order_lag() -> None:
    """Oracle: first-order lag, exact discretisation: a small step of size a reaches
    a (1 - exp(-t / tau)) (rate limit not reached)."""
    surf = {
        "elevator": Surface(-0.4, 0.4, 100.0, 0.05),
        "aileron": Surface(-0.5, 0.5, 1.0),
        "rudder": Surface(-0.5, 0.5, 1.0),
        "flap": Surface(0.0, 0.0, 1.0),
    }
    sim = _sim(make_profile(surfaces=surf), inputs=(ScriptedInput("elevator", "step", 0.0, 0.01),))
    rec = sim.advance(30, record_every=1)
    i = sim.signal_names.index("elevator_rad")
    assert np.allclose(rec[:, i], 0.01 * (1.0 - np.exp(-rec[:, 0] / 0.05)), atol=1e-15)


def _twin() -> Profile:
    engines = (make_engine(name="L", y=-2.0, thrust_n=1000.0), make_engine(name="R", y=2.0, thrust_n=1000.0))
    tanks = (Tank("t", np.zeros(3), 100.0, 100.0),)
    return make_profile(engines=engines, tanks=tanks, inertia=(1000.0, 2000.0, 2500.0, 0.0))


def test_one_engine_out_yaws_towards_the_dead_engine() -> None:
    """Oracle: first principles: with only the right engine (1000 N at y = +2 m) running, the
    yawing moment is -y T = -2000 N m, so r_dot = -2000 / Izz (nose left, towards the dead left
    engine); both running: no yaw.  u_dot = total thrust / mass (1000 kg + 100 kg of fuel at the CG)."""
    from sim_core.dynamics.eom import derivatives

    for left, expected in ((True, 0.0), (False, -2000.0 / 2500.0)):
        sim = _sim(_twin())
        sim.set_throttle(1.0)
        sim._settle_engines()
        if not left:
            sim._running[0] = 0.0
        xd = np.zeros_like(sim._x)
        derivatives(sim._x, 0, sim._surf, sim._power, sim._running, sim._massp, sim._env, sim.model, sim._scr, xd)
        assert xd[R] == pytest.approx(expected, abs=1e-12)
        assert xd[0] == pytest.approx((2000.0 if left else 1000.0) / 1100.0, rel=1e-12)


def test_spool_lag() -> None:
    """Oracle: first-order spool: thrust after a throttle step from 0 to 1 follows
    T_max (1 - exp(-t / tau)), tau = 2 s (exact discretisation, one step of delay)."""
    prof = make_profile(engines=(make_engine(thrust_n=1000.0, tau=2.0),), tanks=(Tank("t", np.zeros(3), 100.0, 100.0),))
    sim = _sim(prof)
    sim.set_throttle(1.0)
    rec = sim.advance(500, record_every=50)
    thrust = rec[:, sim.signal_names.index("thrust_1_n")]
    assert np.allclose(thrust, 1000.0 * (1.0 - np.exp(-rec[:, 0] / 2.0)), rtol=1e-9)


def test_fuel_starvation_stops_the_engines() -> None:
    """Oracle: first principles: no fuel, no thrust: a tank of 0.05 kg at a TSFC of 1e-4 kg/(N s)
    and 1000 N lasts 0.5 s; after it the thrust decays to zero."""
    eng = make_engine(thrust_n=1000.0, tsfc=1e-4)
    prof = make_profile(engines=(eng,), tanks=(Tank("t", np.zeros(3), 1.0, 0.05),))
    sim = _sim(prof)
    sim.set_throttle(1.0)
    sim._settle_engines()
    sim.advance(40)
    assert sim.signals()["fuel_kg"] == pytest.approx(0.05 - 1e-4 * 1000.0 * 0.4, rel=1e-6)
    sim.advance(60)
    assert sim.signals()["fuel_kg"] == 0.0
    assert sim.signals()["thrust_1_n"] == 0.0


def test_gyroscopic_coupling_of_the_rotor() -> None:
    """Oracle: first principles: a rotor with angular momentum h along x, pitching at q, gives
    the yawing moment +q h: r_dot = q h / Izz (no aero, no products of inertia)."""
    from sim_core.dynamics.eom import derivatives

    prof = make_profile(engines=(make_engine(h_rotor=500.0),), tanks=(Tank("t", np.zeros(3), 1.0, 1.0),))
    sim = Simulation(
        prof,
        Scenario(
            initial=InitialCondition(trim=False, alt_m=3000.0, tas_mps=0.0, velocity_body_mps=(0.0, 0.0, 0.0), rates_radps=(0.0, 0.3, 0.0))
        ),
    )
    xd = np.zeros_like(sim._x)
    derivatives(sim._x, 0, sim._surf, sim._power, sim._running, sim._massp, sim._env, sim.model, sim._scr, xd)
    assert xd[R] == pytest.approx(0.3 * 500.0 / 2500.0, rel=1e-12)
    assert xd[P] == pytest.approx(0.0, abs=1e-15) and xd[Q] == pytest.approx(0.0, abs=1e-15)


def test_c310_engine_out_in_flight_yaws_left() -> None:
    """Oracle: first principles on the shipped twin: after the left engine of the trimmed
    Cessna 310 stops, the aircraft yaws towards it (r < 0 at first), sideslips right (beta > 0,
    the nose swings left of the flight path) and, through the dihedral effect, banks left and
    turns left."""
    sim = Simulation("c310")
    sim._running[0] = 0.0
    sim.advance(60)
    s = sim.signals()
    assert s["r_radps"] < -0.02 and s["beta_rad"] > 0.005
    sim.advance(180)
    s = sim.signals()
    assert math.degrees(s["phi_rad"]) < -2.0
    assert math.degrees(s["psi_rad"]) % 360.0 > 355.0 and math.degrees(s["psi_rad"]) % 360.0 < 359.5
    assert s["thrust_1_n"] == 0.0 and s["thrust_2_n"] > 900.0


def test_f16_stops_when_its_tanks_run_dry() -> None:
    """Oracle: first principles: no fuel, no thrust and no rotor momentum: with empty tanks the
    F-16's thrust is 0 (not its idle table value) and the engine relights when fuel is loaded."""
    sim = Simulation("f16")
    sim.set_loading(fuel_kg={"left_wing": 0.0, "right_wing": 0.0})
    sim.advance(120)
    s = sim.signals()
    assert s["thrust_1_n"] == 0.0 and s["fuel_kg"] == 0.0 and sim._running[0] == 0.0
    sim.set_loading(fuel_kg={"left_wing": 500.0})
    sim.advance(240)
    assert sim.signals()["thrust_1_n"] > 1000.0
