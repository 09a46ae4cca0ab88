"""Gridded tables: multilinear interpolation, clamping, extrapolation, validation."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.interpolate import RegularGridInterpolator

from sim_core.aircraft.tables import Axis, Table, evaluate


def test_matches_scipy_inside_the_grid() -> None:
    """Oracle: scipy's RegularGridInterpolator (an independent multilinear implementation) on
    random 3-D data, uniform and non-uniform axes."""
    rng = np.random.default_rng(7)
    bp = [np.array([0.0, 1.0, 2.5, 4.0]), np.linspace(-1.0, 1.0, 5), np.array([10.0, 20.0, 35.0])]
    data = rng.normal(size=(4, 5, 3))
    table = Table(tuple(Axis(i, b) for i, b in enumerate(bp)), data)
    ref = RegularGridInterpolator(bp, data)
    for _ in range(200):
        x = [rng.uniform(b[0], b[-1]) for b in bp]
        assert evaluate(table, x) == pytest.approx(float(ref(x)[0]), abs=1e-12)


def test_clamps_or_extrapolates_beyond_the_ends() -> None:
    """Oracle: the DAVE-ML definitions: extrapolate="neither" holds the end value; linear
    extrapolation continues the end interval's slope (hand-derived values)."""
    bp = np.array([0.0, 1.0, 2.0])
    clamped = Table((Axis(0, bp, False),), np.array([0.0, 10.0, 30.0]))
    linear = Table((Axis(0, bp, True),), np.array([0.0, 10.0, 30.0]))
    assert evaluate(clamped, [3.0]) == 30.0
    assert evaluate(clamped, [-1.0]) == 0.0
    assert evaluate(linear, [3.0]) == pytest.approx(50.0)
    assert evaluate(linear, [-1.0]) == pytest.approx(-10.0)
    assert evaluate(Table.constant(4.5), []) == 4.5


def test_breakpoints_exactly_hit() -> None:
    """Oracle: a table returns its own data at its breakpoints (uniform axis: index arithmetic)."""
    bp = np.arange(-10.0, 50.0, 5.0)
    data = np.cos(bp)
    t = Table((Axis(0, bp),), data)
    for x, y in zip(bp, data):
        assert evaluate(t, [x]) == pytest.approx(y, abs=1e-14)


@pytest.mark.parametrize(
    "bp, data, message",
    [
        (np.array([0.0, 0.0, 1.0]), np.zeros(3), "strictly increasing"),
        (np.array([1.0]), np.zeros(1), "at least two|>= 2"),
        (np.array([0.0, 1.0]), np.zeros(3), "shape"),
        (np.array([0.0, 1.0]), np.array([0.0, np.nan]), "finite"),
    ],
)
def test_bad_tables_are_rejected(bp: np.ndarray, data: np.ndarray, message: str) -> None:
    """Oracle: the table contract (>= 2 strictly increasing breakpoints, matching finite data)."""
    with pytest.raises(ValueError, match=message):
        Table((Axis(0, bp),), data)
