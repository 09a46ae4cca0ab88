"""The discrete 1-cosine gust (MIL-F-8785C §3.7.4)."""

from __future__ import annotations

import math
from typing import Any

import pytest

from sim_core.environment.gust import CosineGust, GustShape
from sim_core.errors import WeatherError


@pytest.mark.parametrize("shape", ["full", "hold"])
def test_rise_matches_8785c(shape: GustShape) -> None:
    """Oracle: MIL-F-8785C §3.7.4 as implemented by MATLAB's Discrete Wind Gust Model block:
    v(x) = (vm/2)(1 - cos(pi x/dm)) on 0..dm; 0 before; the peak is vm at x = dm; vm/2 at dm/2;
    (1 - cos(pi/4))/2 = 0.14645 vm at dm/4."""
    g = CosineGust(amplitude_mps=6.0, length_m=120.0, axis="w", shape=shape)
    assert g.value(-1.0) == 0.0 and g.value(0.0) == 0.0
    assert g.value(120.0) == pytest.approx(6.0, rel=1e-15)
    assert g.value(60.0) == pytest.approx(3.0, rel=1e-12)
    assert g.value(30.0) == pytest.approx(6.0 * 0.5 * (1.0 - math.cos(math.pi / 4.0)), rel=1e-12)
    assert g.value(30.0) / 6.0 == pytest.approx(0.14645, abs=1e-5)
    assert max(g.value(x) for x in range(0, 241)) == pytest.approx(6.0)


def test_hold_holds() -> None:
    """Oracle: 8785C: after dm the gust holds vm and does not end by itself."""
    g = CosineGust(amplitude_mps=-4.0, length_m=80.0, axis="u", shape="hold")
    assert g.value(80.0) == -4.0 and g.value(1e6) == -4.0 and not g.done(1e6)


def test_full_falls_back_and_ends() -> None:
    """Oracle: the full 1-cosine over 2 dm (14 CFR 25.341(a)): symmetric about dm, zero
    and done at 2 dm."""
    g = CosineGust(amplitude_mps=5.0, length_m=100.0, axis="v")
    for x in (10.0, 37.0, 80.0):
        assert g.value(200.0 - x) == pytest.approx(g.value(x), abs=1e-12)
    assert g.value(150.0) == pytest.approx(2.5)
    assert g.value(200.0) == 0.0 and g.value(300.0) == 0.0
    assert not g.done(199.9) and g.done(200.0)


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"amplitude_mps": 51.0, "length_m": 100.0, "axis": "w"}, "amplitude"),
        ({"amplitude_mps": -51.0, "length_m": 100.0, "axis": "w"}, "amplitude"),
        ({"amplitude_mps": 5.0, "length_m": 0.5, "axis": "w"}, "length"),
        ({"amplitude_mps": 5.0, "length_m": 2500.0, "axis": "w"}, "length"),
        ({"amplitude_mps": float("inf"), "length_m": 100.0, "axis": "w"}, "finite"),
        ({"amplitude_mps": 5.0, "length_m": 100.0, "axis": "x"}, "axis"),
        ({"amplitude_mps": 5.0, "length_m": 100.0, "axis": "w", "shape": "half"}, "shape"),
    ],
)
def test_bad_gusts(kwargs: dict[str, Any], words: str) -> None:  # deliberately ill-typed values
    """Oracle: the documented contract (docs/weather.md): a bad value is refused with a message
    naming what is wrong."""
    with pytest.raises(WeatherError, match=words):
        CosineGust(**kwargs)
