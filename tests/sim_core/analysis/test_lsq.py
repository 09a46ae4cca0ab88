"""The trim's bounded least-squares solver on problems whose answers are known in closed form."""

from __future__ import annotations

import numpy as np
import pytest

from sim_core.analysis.lsq import solve


def rosenbrock(z: np.ndarray) -> np.ndarray:
    """Rosenbrock's function as residuals: |r|^2 = 100 (y - x^2)^2 + (1 - x)^2."""
    return np.array([10.0 * (z[1] - z[0] ** 2), 1.0 - z[0]])


def test_unconstrained_minimum_of_rosenbrock() -> None:
    """Oracle: the only zero of Rosenbrock's residuals is (1, 1) (first principles); from the
    classical start (-1.2, 1) the solver must reach it to 1e-10."""
    sol = solve(
        rosenbrock, np.array([-1.2, 1.0]), np.array([-5.0, -5.0]), np.array([5.0, 5.0]), done=lambda r: bool(np.max(np.abs(r)) < 1e-12)
    )
    assert sol.converged
    assert sol.x == pytest.approx([1.0, 1.0], abs=1e-10)


def test_minimum_on_a_bound_holds_the_variable_there() -> None:
    """Oracle: with x <= 0.5 the minimum of Rosenbrock's |r|^2 is on the bound: at x = 0.5 the
    best y is x^2 = 0.25 (dr/dy = 0), and d|r|^2/dx = -2 (1 - x) < 0 there pushes x outwards, so
    x stays at 0.5; the residual left is 1 - x = 0.5.  ``done`` is never met (no zero exists).
    The solver stops when the cost (0.125 here) changes by less than 1e-14 of itself, which leaves
    the other residual 10 (y - x^2) below sqrt(2 * 0.125 * 1e-14) ~ 5e-8."""
    sol = solve(
        rosenbrock, np.array([-1.2, 1.0]), np.array([-5.0, -5.0]), np.array([0.5, 5.0]), done=lambda r: bool(np.max(np.abs(r)) < 1e-12)
    )
    assert not sol.converged
    assert sol.x[0] == 0.5 and sol.x[1] == pytest.approx(0.25, abs=1e-8)
    assert sol.residuals == pytest.approx([0.0, 0.5], abs=1e-7)


def test_fixed_unknowns_do_not_move_and_evaluations_are_bounded() -> None:
    """Oracle: a linear system r = A z - b with z[1] held at 2 has the least-squares solution of
    the reduced system (numpy's lstsq, an independent solver); the budget of evaluations is kept."""
    a = np.array([[2.0, 1.0, 0.0], [1.0, 3.0, 1.0], [0.0, 1.0, 4.0], [1.0, 0.0, 1.0]])
    b = np.array([1.0, 2.0, 3.0, 4.0])
    z0 = np.array([0.0, 2.0, 0.0])
    fixed = np.array([False, True, False])
    sol = solve(lambda z: a @ z - b, z0, np.full(3, -10.0), np.full(3, 10.0), done=lambda r: False, fixed=fixed, max_evaluations=60)
    ref = np.linalg.lstsq(a[:, [0, 2]], b - a[:, 1] * 2.0, rcond=None)[0]
    assert sol.x[1] == 2.0
    assert sol.x[[0, 2]] == pytest.approx(ref, abs=1e-9)
    assert sol.evaluations <= 60
