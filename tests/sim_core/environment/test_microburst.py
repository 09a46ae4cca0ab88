"""The Oseguera-Bowles downburst (NASA TM-100632, 1988)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from sim_core.environment.microburst import G_PEAK, R_PEAK_FACTOR, Microburst
from sim_core.errors import WeatherError


def test_worked_example() -> None:
    """Oracle: the TM-100632 equations worked by hand: R = 1000 m, z* = 600 m, eps = 60 m and
    u_max = 20 m/s give h_m = eps z* ln(z*/eps)/(z* - eps) = 153.5 m, lambda = u_max / (0.5 R 0.6382
    (e^(-h_m/z*) - e^(-h_m/eps))) = 0.0899 1/s, the peak at r = 1.1209 R = 1121 m, and
    w(0, 300 m) = -lambda (eps (e^-5 - 1) - z* (e^-0.5 - 1)) = -15.9 m/s (a downdraft: +15.9 m/s
    down in NED)."""
    mb = Microburst(north_m=0.0, east_m=0.0, radius_m=1000.0, u_max_mps=20.0)
    assert mb.lambda_ps == pytest.approx(0.0899, abs=5e-5)
    assert mb.h_peak_m == pytest.approx(153.5, abs=0.05)
    assert mb.r_peak_m == pytest.approx(1121.0, abs=0.5)
    assert mb.wind_ned(0.0, 0.0, 300.0)[2] == pytest.approx(15.9, abs=0.05)
    assert R_PEAK_FACTOR == pytest.approx(1.1209, abs=5e-5) and G_PEAK == pytest.approx(0.6382, abs=5e-5)


def test_peak_outflow_is_u_max() -> None:
    """Oracle: first principles (where the derivatives of the TM-100632 outflow vanish): it peaks at
    r = 1.1209 R (where (1 - e^(-x^2))/x is largest) and h_m = eps z* ln(z*/eps)/(z* - eps), with the
    value u_max; a grid search over r and h finds no larger outflow."""
    mb = Microburst(north_m=500.0, east_m=-300.0, radius_m=800.0, u_max_mps=25.0, z_star_m=900.0, eps_m=45.0)
    h_m = 45.0 * 900.0 * math.log(900.0 / 45.0) / (900.0 - 45.0)
    assert mb.h_peak_m == pytest.approx(h_m, rel=1e-12)
    ur, _ = mb.radial_vertical(1.1209 * 800.0, h_m)
    assert ur == pytest.approx(25.0, rel=1e-6)
    r = np.linspace(0.0, 4000.0, 401)
    h = np.linspace(0.0, 1000.0, 201)
    grid = np.array([[mb.radial_vertical(ri, hi)[0] for hi in h] for ri in r])
    assert grid.max() <= 25.0 * (1.0 + 1e-12)
    i, j = np.unravel_index(np.argmax(grid), grid.shape)
    assert abs(r[i] - 1.1209 * 800.0) <= 10.0 and abs(h[j] - h_m) <= 5.0


@pytest.mark.parametrize("r, h", [(50.0, 20.0), (700.0, 150.0), (1500.0, 400.0), (3000.0, 60.0)])
def test_continuity(r: float, h: float) -> None:
    """Oracle: mass continuity of an incompressible axisymmetric flow in cylindrical coordinates,
    (1/r) d(r u_r)/dr + dw/dh = 0 (the model's defining property, TM-100632), by central differences
    (step 0.01 m: truncation ~1e-9 of the terms)."""
    mb = Microburst(north_m=0.0, east_m=0.0, radius_m=1000.0, u_max_mps=20.0)
    d = 0.01
    dr = ((r + d) * mb.radial_vertical(r + d, h)[0] - (r - d) * mb.radial_vertical(r - d, h)[0]) / (2 * d) / r
    dh = (mb.radial_vertical(r, h + d)[1] - mb.radial_vertical(r, h - d)[1]) / (2 * d)
    assert abs(dr + dh) <= 1e-6 * (abs(dr) + abs(dh))
    assert abs(dr) > 1e-8  # the terms are not trivially zero


def test_directions() -> None:
    """Oracle: the model's geometry: the outflow points radially away from the centre, the centre
    has a pure downdraft (+down in NED), and at the ground everything vanishes."""
    mb = Microburst(north_m=1000.0, east_m=2000.0, radius_m=1000.0, u_max_mps=20.0)
    n, e, d = mb.wind_ned(1000.0 + 1121.0, 2000.0, 150.0)
    assert n == pytest.approx(20.0, abs=0.01) and e == pytest.approx(0.0, abs=1e-12)
    n, e, d = mb.wind_ned(1000.0, 2000.0 - 1121.0, 150.0)
    assert e == pytest.approx(-20.0, abs=0.01) and n == pytest.approx(0.0, abs=1e-12)
    n, e, d = mb.wind_ned(1000.0, 2000.0, 300.0)
    assert n == 0.0 and e == 0.0 and d > 0.0
    assert mb.wind_ned(1500.0, 2300.0, 0.0) == pytest.approx((0.0, 0.0, 0.0), abs=1e-12)


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"z_star_m": 60.0, "eps_m": 60.0}, "eps"),
        ({"z_star_m": 50.0, "eps_m": 60.0}, "eps"),
        ({"radius_m": 0.0}, "radius"),
        ({"radius_m": -100.0}, "radius"),
        ({"u_max_mps": -1.0}, "peak outflow"),
        ({"north_m": float("nan")}, "north_m"),
        ({"eps_m": 0.0}, "eps_m"),
    ],
)
def test_bad_microbursts(kwargs: dict[str, Any], words: str) -> None:  # deliberately ill-typed values
    """Oracle: the documented contract (docs/weather.md): a bad value is refused with a message
    naming what is wrong (eps < z*, R > 0, ...)."""
    base = {"north_m": 0.0, "east_m": 0.0, "radius_m": 1000.0, "u_max_mps": 20.0}
    with pytest.raises(WeatherError, match=words):
        Microburst(**{**base, **kwargs})
