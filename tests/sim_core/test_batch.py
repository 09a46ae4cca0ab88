"""N aircraft at once: the same physics as one."""

from __future__ import annotations

import numpy as np
import pytest

from sim_core.batch import simulate_batch
from sim_core.errors import SimError
from sim_core.simulation import Simulation


def test_batch_equals_single_aircraft_bit_for_bit() -> None:
    """Oracle: cross-formulation: one physics implementation: each aircraft of a batch flies
    exactly like a Simulation with the same initial state, controls and loading (fuel burn and
    mass properties included)."""
    sim = Simulation("f16")
    tr = sim.last_trim
    assert tr is not None
    surf = np.array([tr.elevator_rad, tr.aileron_rad, tr.rudder_rad, 0.0])
    res = simulate_batch("f16", np.tile(sim.state, (5, 1)), duration_s=2.0, surfaces_rad=surf, throttle=tr.throttle[0])
    sim.advance(240)
    assert not res.failures()
    for i in range(5):
        assert np.array_equal(res.states[i], sim.state)
        assert np.array_equal(res.fuel_kg[i], sim._fuel)


def test_per_aircraft_parameters_give_per_aircraft_results() -> None:
    """Oracle: first principles: moving the CG aft (here by 0.5 m) makes the trimmed F-16 pitch
    up (the lift acts ahead of the new CG); the unchanged aircraft stays trimmed."""
    sim = Simulation("f16")
    tr = sim.last_trim
    assert tr is not None
    surf = np.array([tr.elevator_rad, 0.0, 0.0, 0.0])
    shift = np.array([[0.0, 0.0, 0.0], [-0.5, 0.0, 0.0]])
    res = simulate_batch("f16", np.tile(sim.state, (2, 1)), duration_s=1.0, surfaces_rad=surf, throttle=tr.throttle[0], cg_shift_m=shift)
    assert abs(res.states[0, 4]) < 1e-5  # only the fuel burnt in 1 s upsets it (lighter: a little lift to spare)
    assert res.states[1, 4] > 1e-2


def test_a_diverging_aircraft_stops_alone() -> None:
    """Oracle: the executive's status codes: one absurd aircraft is reported, the others finish."""
    x0 = np.zeros((3, 12))
    x0[:, 11] = 1000.0
    x0[1, 3] = 80.0  # 80 rad/s roll rate
    res = simulate_batch("nesc_brick", x0, duration_s=1.0)
    assert list(res.status != 0) == [False, True, False]
    assert "aircraft 1: stopped at t = 0.008 s: an angular rate exceeded 50 rad/s" in res.failures()[0]


def test_bad_shapes_are_refused() -> None:
    """Oracle: the API contract: shapes are checked with a message naming the argument."""
    with pytest.raises(SimError, match=r"x0 must be \(N, 12\)"):
        simulate_batch("nesc_brick", np.zeros((3, 13)), duration_s=1.0)
    with pytest.raises(SimError, match="throttle: shape"):
        simulate_batch("c310", np.zeros((3, 12)), duration_s=1.0, throttle=np.zeros((3, 3)))
    from sim_core.errors import LoadingError

    with pytest.raises(LoadingError, match="outside 0"):
        simulate_batch("c310", np.zeros((2, 12)), duration_s=1.0, fuel_kg=np.full((2, 4), -5.0))
    with pytest.raises(SimError, match="attitude"):
        simulate_batch("c310", np.zeros((2, 12)), duration_s=1.0, attitude="quaternions")  # type: ignore[arg-type]
    with pytest.raises(SimError, match="g0 must be positive"):
        from sim_core.environment.vector import N_ENV

        simulate_batch("nesc_brick", np.zeros((2, 12)), duration_s=1.0, environment=np.zeros((2, N_ENV)))
