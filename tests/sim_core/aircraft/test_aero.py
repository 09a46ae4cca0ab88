"""Aerodynamic models: the derivative expansion, the axes, Mach tables."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_core.aircraft import aero
from sim_core.aircraft.aero import AeroModel, ForceAxes, Term, derivative_terms, evaluate
from sim_core.aircraft.tables import Axis, Table
from sim_core.dynamics.eom import derivatives
from sim_core.scenario import InitialCondition, Scenario
from sim_core.simulation import Simulation
from tests.sim_core.conftest import make_profile


def _eval(model: AeroModel, **kw: float) -> np.ndarray:
    return evaluate(model, span_m=10.0, mac_m=2.0, tas_mps=50.0, **kw)


def test_derivatives_are_deviations_from_the_reference() -> None:
    """Oracle: hand algebra: C = C_ref + C_a (a - a_ref) + C_aa (a - a_ref)^2 + C_q qhat, with
    a_ref = 0.1 rad, evaluated at a = 0.3, qhat = q cbar / 2V."""
    terms = derivative_terms(
        {"CL": {(): 0.5, (aero.ALPHA,): 4.0, (aero.ALPHA, aero.ALPHA): 2.0, (aero.QHAT,): 3.0}}, {aero.ALPHA: 0.1}, "stability"
    )
    m = AeroModel("derivatives", "stability", "stability", terms)
    c = _eval(m, alpha_rad=0.3, q_radps=0.5)
    qhat = 0.5 * 2.0 / (2 * 50.0)
    assert c[2] == pytest.approx(0.5 + 4.0 * 0.2 + 2.0 * 0.04 + 3.0 * qhat, rel=1e-14)


def test_mach_table_term() -> None:
    """Oracle: linear interpolation by hand: a Mach table 0.02 -> 0.05 between Mach 0.6 and 0.9
    gives 0.035 at Mach 0.75, times the sideslip factor."""
    t = Table((Axis(aero.MACH, np.array([0.6, 0.9])),), np.array([0.02, 0.05]))
    m = AeroModel("tables", "body", "body", (Term(5, t, (aero.BETA,), 1.0),))
    assert _eval(m, alpha_rad=0.0, beta_rad=0.1, mach=0.75)[5] == pytest.approx(0.0035)


@pytest.mark.parametrize("axes", ["stability", "wind"])
def test_drag_and_lift_directions(axes: ForceAxes) -> None:
    """Oracle: first principles: drag acts against the relative wind's x-z projection (stability)
    or the relative wind itself (wind axes); lift is perpendicular to it in the x-z plane.  A body
    at rest in a wind from ahead-below (alpha = 10 deg, beta = 5 deg) with CD = 0.1, CL = 0.5."""
    lift = "CL"
    terms = derivative_terms({"CD": {(): 0.1}, lift: {(): 0.5}}, {}, axes)
    prof = make_profile(terms=terms, force_axes=axes, moment_axes="body")
    a, b = math.radians(10.0), math.radians(5.0)
    v_air = 40.0 * np.array([math.cos(a) * math.cos(b), math.sin(b), math.sin(a) * math.cos(b)])
    sim = Simulation(prof, Scenario(initial=InitialCondition(trim=False, alt_m=0.0, tas_mps=0.0, velocity_body_mps=tuple(v_air))))
    xd = np.zeros_like(sim._x)
    derivatives(sim._x, 0, sim._surf, sim._power, sim._running, sim._massp, sim._env, sim.model, sim._scr, xd)
    s = sim.signals()
    qs = s["qbar_pa"] * prof.geometry.wing_area_m2
    f_body = (np.array(xd[:3]) - np.array([0.0, 0.0, 9.80665])) * 1000.0  # remove gravity (level attitude), times mass
    f_body += 1000.0 * np.cross(sim.state[3:6], sim.state[0:3])
    if axes == "wind":
        x_w = v_air / np.linalg.norm(v_air)
        drag_dir = -x_w
    else:
        drag_dir = -np.array([math.cos(a), 0.0, math.sin(a)])
    lift_dir = np.array([math.sin(a), 0.0, -math.cos(a)])
    expected = qs * (0.1 * drag_dir + 0.5 * lift_dir)
    assert np.allclose(f_body, expected, rtol=1e-10, atol=1e-9)


def test_stability_axis_moments_are_rotated() -> None:
    """Oracle: the stability-to-body rotation by alpha: a pure stability-axis roll coefficient
    Cl_s gives body (Cl_s cos a, 0, Cl_s sin a) (Stevens, Lewis & Johnson 2016, sec. 2.3)."""
    from sim_core.dynamics.eom import _to_body

    c = np.array([0.0, 0.0, 0.0, 0.2, 0.0, 0.0])
    a = 0.3
    fx, fy, fz, mx, my, mz = _to_body(1, 1, c, math.cos(a), math.sin(a), 1.0, 0.0)
    assert (mx, my, mz) == pytest.approx((0.2 * math.cos(a), 0.0, 0.2 * math.sin(a)))
