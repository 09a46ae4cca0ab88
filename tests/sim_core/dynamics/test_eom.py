"""The rigid-body equations of motion, against first principles and an independent formulation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_core.dynamics.eom import derivatives
from sim_core.dynamics.frames import dcm_body_from_ned
from sim_core.dynamics.state import ATT, P, Q, R, U, V, W
from sim_core.errors import DivergenceError
from sim_core.scenario import InitialCondition, Scenario
from sim_core.simulation import Simulation
from sim_core.units import STANDARD_GRAVITY_MPS2 as G0
from tests.sim_core.conftest import make_engine, make_profile


def _xdot(sim: Simulation) -> np.ndarray:
    out = np.zeros_like(sim._x)
    derivatives(sim._x, sim.mode, sim._surf, sim._power, sim._running, sim._massp, sim._env, sim.model, sim._scr, out)
    return out


def _free(profile, **ic) -> Simulation:  # type: ignore[no-untyped-def]
    return Simulation(profile, Scenario(initial=InitialCondition(trim=False, alt_m=1000.0, tas_mps=0.0, **ic)))


def test_gravity_terms_at_an_attitude() -> None:
    """Oracle: first principles: a body at rest with no forces but gravity accelerates at g
    straight down, whose body components are (-g sin theta, g sin phi cos theta, g cos phi cos theta)."""
    phi, theta = math.radians(20.0), math.radians(30.0)
    sim = _free(make_profile(), roll_rad=phi, pitch_rad=theta, heading_rad=math.radians(70.0), velocity_body_mps=(0.0, 0.0, 0.0))
    xd = _xdot(sim)
    assert xd[U] == pytest.approx(-G0 * math.sin(theta), abs=1e-12)
    assert xd[V] == pytest.approx(G0 * math.sin(phi) * math.cos(theta), abs=1e-12)
    assert xd[W] == pytest.approx(G0 * math.cos(phi) * math.cos(theta), abs=1e-12)
    assert xd[ATT + 5] == 0.0  # at rest: no altitude rate yet


def test_rotational_terms_against_stevens_lewis_coefficients() -> None:
    """Oracle: the independent scalar form of Stevens, Lewis & Johnson (2016) eq. 1.7-24 with
    Gamma = Ixx Izz - Ixz^2 and c1..c9, including the engine angular momentum h along x
    (M - r h, N + q h), for an asymmetric body with a product of inertia."""
    ixx, iyy, izz, ixz = 1200.0, 5500.0, 6300.0, 140.0
    h = 300.0
    prof = make_profile(inertia=(ixx, iyy, izz, ixz), engines=(make_engine(h_rotor=h),), tanks=())
    sim = _free(prof, velocity_body_mps=(0.0, 0.0, 0.0), rates_radps=(0.7, -0.4, 0.9))
    p, q, r = 0.7, -0.4, 0.9
    gam = ixx * izz - ixz**2
    c1 = ((iyy - izz) * izz - ixz**2) / gam
    c2 = (ixx - iyy + izz) * ixz / gam
    c4 = ixz / gam
    c5 = (izz - ixx) / iyy
    c6 = ixz / iyy
    c7 = 1.0 / iyy
    c8 = (ixx * (ixx - iyy) + ixz**2) / gam
    c9 = ixx / gam
    l, m, n = 0.0, -r * h, q * h
    xd = _xdot(sim)
    assert xd[P] == pytest.approx((c1 * r + c2 * p) * q + izz / gam * l + c4 * n, rel=1e-12)
    assert xd[Q] == pytest.approx(c5 * p * r - c6 * (p * p - r * r) + c7 * m, rel=1e-12)
    assert xd[R] == pytest.approx((c8 * p - c2 * r) * q + c4 * l + c9 * n, rel=1e-12)


def _tumble(attitude: str, dt: float, t_end: float, rates=(0.3, 1.1, -0.6)) -> Simulation:  # type: ignore[no-untyped-def]
    prof = make_profile(inertia=(1200.0, 5500.0, 6300.0, 140.0))
    sim = Simulation(
        prof,
        Scenario(
            initial=InitialCondition(
                trim=False, alt_m=5000.0, tas_mps=0.0, velocity_body_mps=(0.0, 0.0, 0.0), rates_radps=rates, pitch_rad=0.2, roll_rad=-0.3
            )
        ),
        dt=dt,
        attitude=attitude,
    )  # type: ignore[arg-type]
    sim.advance(int(round(t_end / dt)))
    return sim


def _momentum_and_energy(sim: Simulation) -> tuple[np.ndarray, float]:
    from sim_core.aircraft.mass import M_J

    s = sim.signals()
    j = sim._massp[M_J : M_J + 9].reshape(3, 3)
    w = np.array([s["p_radps"], s["q_radps"], s["r_radps"]])
    c = dcm_body_from_ned(s["phi_rad"], s["theta_rad"], s["psi_rad"])
    return c.T @ (j @ w), 0.5 * float(w @ j @ w)


@pytest.mark.parametrize("attitude", ["euler", "quaternion"])
def test_torque_free_conservation(attitude: str) -> None:
    """Oracle: first principles: with no moments, the angular momentum in the (inertial) NED
    frame and the rotational kinetic energy are constant (Goldstein, Classical Mechanics, ch. 5)."""
    h0, e0 = _momentum_and_energy(_tumble(attitude, 1.0 / 120.0, 0.0 + 1.0 / 120.0))
    h1, e1 = _momentum_and_energy(_tumble(attitude, 1.0 / 120.0, 20.0))
    assert np.allclose(h1, h0, rtol=0.0, atol=1e-6 * np.linalg.norm(h0))
    assert e1 == pytest.approx(e0, rel=1e-8)


def test_rk4_error_falls_sixteenfold_when_dt_halves() -> None:
    """Oracle: RK4 is fourth order: the global error scales as dt^4, so halving dt divides it by
    about 16 (reference: the same motion at dt/16)."""
    ref = _tumble("euler", 0.0025, 4.0).state
    e1 = np.abs(_tumble("euler", 0.04, 4.0).state - ref).max()
    e2 = np.abs(_tumble("euler", 0.02, 4.0).state - ref).max()
    assert 12.0 < e1 / e2 < 20.0, e1 / e2


def test_euler_and_quaternion_variants_agree() -> None:
    """Oracle: cross-formulation: the same tumbling body integrated with Euler-angle and
    quaternion kinematics gives the same attitude (to integration error)."""
    a, b = _tumble("euler", 1.0 / 240.0, 10.0).signals(), _tumble("quaternion", 1.0 / 240.0, 10.0).signals()
    for k in ("phi_rad", "theta_rad", "psi_rad", "p_radps", "q_radps", "r_radps"):
        assert a[k] == pytest.approx(b[k], abs=1e-7), k


def test_quaternion_variant_loops_through_the_vertical() -> None:
    """Oracle: first principles: a body pitching at a constant q = 0.5 rad/s about its principal
    y axis turns by q t; after 4 s (115 deg) the Euler angles read theta = 180 - 114.6 deg with
    phi = psi = 180 deg.  The Euler variant stops at 89.9 deg with a clear error."""
    prof = make_profile()
    ic = InitialCondition(trim=False, alt_m=5000.0, tas_mps=0.0, velocity_body_mps=(0.0, 0.0, 0.0), rates_radps=(0.0, 0.5, 0.0))
    sim = Simulation(prof, Scenario(initial=ic), attitude="quaternion")
    sim.advance(480)
    s = sim.signals()
    assert math.degrees(s["theta_rad"]) == pytest.approx(180.0 - math.degrees(2.0), abs=1e-6)
    assert abs(math.degrees(s["phi_rad"])) == pytest.approx(180.0, abs=1e-6)
    assert math.degrees(s["psi_rad"]) == pytest.approx(180.0, abs=1e-6)
    euler = Simulation(prof, Scenario(initial=ic), attitude="euler")
    with pytest.raises(DivergenceError, match=r"89.9 deg.*quaternion"):
        euler.advance(480)


def test_wind_moves_the_air_not_the_aircraft() -> None:
    """Oracle: air-relative velocity = ground velocity - wind: a sphere at rest in a 20 m/s wind
    feels the drag 0.5 rho V^2 S CD along the wind (first principles), with alpha/beta of the
    relative wind."""
    from sim_core.aircraft.aero import ALPHA  # noqa: F401  (documentation of the variable set)
    from sim_core.aircraft.loader import load_profile
    from sim_core.environment.vector import Environment

    wind = (12.0, -16.0, 0.0)  # 20 m/s towards the north-north-west
    prof = load_profile("nesc_sphere")
    sim = Simulation(
        prof,
        Scenario(
            initial=InitialCondition(trim=False, alt_m=0.0, tas_mps=0.0, velocity_body_mps=(0.0, 0.0, 0.0)),
            environment=Environment(wind_ned_mps=wind),
        ),
    )
    xd = _xdot(sim)
    s = sim.signals()
    assert s["tas_mps"] == pytest.approx(20.0)
    drag = 0.5 * s["rho_kgpm3"] * 400.0 * prof.geometry.wing_area_m2 * 0.1
    m = sim._massp[0]
    assert xd[U] == pytest.approx(drag / m * 12.0 / 20.0, rel=1e-12)
    assert xd[V] == pytest.approx(drag / m * -16.0 / 20.0, rel=1e-12)
    assert xd[W] == pytest.approx(G0, rel=1e-12)


def test_moment_transfer_to_the_cg() -> None:
    """Oracle: Stevens & Lewis's F-16 pitching moment about the CG, Cm + CZ (xcg_ref - xcg)
    (their aero model's transfer term), against the pitch acceleration q_dot = M / Iyy at zero
    p and r, with the CG moved aft of the 35 % moment reference."""
    from sim_core.aircraft.aero import evaluate
    from sim_core.aircraft.mass import M_J

    sim = Simulation("f16")
    sim.set_loading(cg_x_mac=0.38)
    st = sim.signals()
    c = evaluate(sim.profile.aero, span_m=sim.profile.geometry.span_m, mac_m=sim.profile.geometry.mac_m, tas_mps=st["tas_mps"],
                 alpha_rad=st["alpha_rad"], beta_rad=st["beta_rad"], elevator_rad=st["elevator_rad"], mach=st["mach"])  # fmt: skip
    cm_cg = c[4] + c[2] * (0.35 - 0.38)
    qs_c = st["qbar_pa"] * sim.profile.geometry.wing_area_m2 * sim.profile.geometry.mac_m
    iyy = sim._massp[M_J + 4]
    assert _xdot(sim)[Q] == pytest.approx(cm_cg * qs_c / iyy, rel=1e-9)


def test_alphadot_is_solved_consistently() -> None:
    """Oracle: the definition alpha_dot = (u_a w_dot - w_a u_dot) / (u_a^2 + w_a^2): the alpha-dot
    the EOM solved for (with CL_alphadot, Cm_alphadot terms) equals the one its own derivatives
    imply (a fixed point, not a lagged estimate)."""
    from sim_core.aircraft.model import A_ALPHADOT

    sim = Simulation("c310")  # Roskam: CL_alphadot 5.3, Cm_alphadot -12.7
    sim._x[Q] = 0.05
    sim._x[W] += 2.0
    xd = _xdot(sim)
    u, w = sim._x[U], sim._x[W]
    implied = (u * xd[W] - w * xd[U]) / (u * u + w * w)
    assert abs(sim._scr.aux[A_ALPHADOT]) > 1e-3
    assert sim._scr.aux[A_ALPHADOT] == pytest.approx(implied, rel=1e-10)


def test_quaternion_and_euler_dcms_agree() -> None:
    """Oracle: frames.py's stated equivalence: the quaternion of a 3-2-1 attitude gives the same
    direction-cosine matrix, and Euler angles round-trip through both."""
    from sim_core.dynamics.frames import dcm_body_from_quat, euler_from_dcm, euler_from_quat, quat_from_euler

    rng = np.random.default_rng(3)
    for _ in range(50):
        phi, psi = rng.uniform(-math.pi, math.pi, 2)
        theta = rng.uniform(-1.5, 1.5)
        q = quat_from_euler(phi, theta, psi)
        assert np.allclose(dcm_body_from_quat(*q), dcm_body_from_ned(phi, theta, psi), atol=1e-12)
        assert np.allclose(euler_from_quat(*q), (phi, theta, psi), atol=1e-9)
        assert np.allclose(euler_from_dcm(dcm_body_from_ned(phi, theta, psi)), (phi, theta, psi), atol=1e-9)
