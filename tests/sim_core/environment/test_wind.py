"""The mean wind: meteorological directions, layer interpolation, the MIL-F-8785C log profile."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_core.environment.wind import SURFACE_REF_AGL_M, WindLayer, WindProfile, mean_wind_ned
from sim_core.errors import WeatherError

FT = 0.3048
DEG = math.pi / 180.0


@pytest.mark.parametrize("wfrom, direction", [(270.0, (0.0, 1.0)), (0.0, (-1.0, 0.0)), (90.0, (0.0, -1.0)), (45.0, (-0.70711, -0.70711))])
def test_from_direction_is_meteorological(wfrom: float, direction: tuple[float, float]) -> None:
    """Oracle: the meteorological convention (WMO): a wind from the west (270 deg) blows towards the
    east; the vector points where the air goes (docs/signals.md)."""
    n, e, d = WindLayer(1000.0, wfrom * DEG, 10.0).ned()
    assert (n / 10.0, e / 10.0) == pytest.approx(direction, abs=1e-5) and d == 0.0


def test_midpoint_of_two_layers_is_the_mean_vector() -> None:
    """Oracle: linear interpolation of the NED vector in altitude: halfway between two layers the
    wind is the mean of their vectors (here a 90-degree veer: not the mean of speeds/directions)."""
    lo, hi = WindLayer(1000.0, 270.0 * DEG, 10.0), WindLayer(2000.0, 0.0, 20.0)
    prof = WindProfile(layers=(lo, hi))
    mid = mean_wind_ned(prof, 1500.0, 0.0)
    assert mid == pytest.approx(tuple((np.array(lo.ned()) + np.array(hi.ned())) / 2.0), abs=1e-12)
    assert mean_wind_ned(prof, 1250.0, 0.0) == pytest.approx(tuple(0.75 * np.array(lo.ned()) + 0.25 * np.array(hi.ned())), abs=1e-12)


def test_holds_outside_the_layers() -> None:
    """Oracle: the specified rule: above the top layer its wind holds; with no surface wind the
    lowest layer's wind holds below it (down to and below the terrain)."""
    lo, hi = WindLayer(1000.0, 200.0 * DEG, 8.0), WindLayer(3000.0, 250.0 * DEG, 30.0)
    prof = WindProfile(layers=(lo, hi))
    assert mean_wind_ned(prof, 9000.0, 0.0) == hi.ned()
    assert mean_wind_ned(prof, 3000.0, 0.0) == pytest.approx(hi.ned())
    assert mean_wind_ned(prof, 10.0, 0.0) == lo.ned() == mean_wind_ned(prof, 1000.0, 0.0)
    assert mean_wind_ned(WindProfile(), 500.0, 0.0) == (0.0, 0.0, 0.0)


def test_log_profile_below_20_ft() -> None:
    """Oracle: MIL-F-8785C §3.7.3: u(h) = W20 ln(h/z0)/ln(20/z0), z0 = 0.15 ft; at 10 ft that is
    0.8583 W20, and the independent MIL-DTL-9490E 3.1.3.7.3.2 form 0.46 log10(h) + 0.4 gives
    0.86 (within 0.5 %).  W20 itself at 20 ft, zero at and below z0, over raised terrain too."""
    w20 = 10.0
    prof = WindProfile(surface=WindLayer(0.0, 270.0 * DEG, w20))
    for terrain in (0.0, 1500.0):
        n, e, d = mean_wind_ned(prof, terrain + 10.0 * FT, terrain)
        assert n == pytest.approx(0.0, abs=1e-12) and d == 0.0
        assert e == pytest.approx(w20 * math.log(10.0 / 0.15) / math.log(20.0 / 0.15), rel=1e-12)
        assert e / w20 == pytest.approx(0.8583, abs=5e-5)
        assert e / w20 == pytest.approx(0.46 * math.log10(10.0) + 0.4, rel=5e-3)
        assert mean_wind_ned(prof, terrain + 20.0 * FT, terrain)[1] == pytest.approx(w20, rel=1e-12)
        assert mean_wind_ned(prof, terrain + 0.149 * FT, terrain) == (0.0, 0.0, 0.0)
        assert mean_wind_ned(prof, terrain - 3.0, terrain) == (0.0, 0.0, 0.0)


def test_shear_from_surface_to_layer() -> None:
    """Oracle: the specified rule: from the surface wind at terrain + 20 ft to the first layer the
    NED vector is interpolated linearly (the midpoint is the mean vector); above 20 ft with no
    layers the surface wind holds; layers at or below terrain + 20 ft are ignored."""
    terrain = 200.0
    sfc = WindLayer(0.0, 220.0 * DEG, 5.0)
    aloft = WindLayer(terrain + SURFACE_REF_AGL_M + 300.0, 250.0 * DEG, 13.0)
    prof = WindProfile(layers=(WindLayer(100.0, 0.0, 40.0), aloft), surface=sfc)
    mid = mean_wind_ned(prof, terrain + SURFACE_REF_AGL_M + 150.0, terrain)
    want = (np.array(WindLayer(0.0, sfc.from_rad, sfc.speed_mps).ned()) + np.array(aloft.ned())) / 2.0
    assert mid == pytest.approx(tuple(want), abs=1e-12)
    assert mean_wind_ned(prof, terrain + SURFACE_REF_AGL_M, terrain) == pytest.approx(sfc.ned(), abs=1e-12)
    only_sfc = WindProfile(surface=sfc)
    assert mean_wind_ned(only_sfc, 5000.0, 0.0) == sfc.ned()


def test_surface_altitude_is_normalised() -> None:
    """Oracle: the surface wind is defined at 20 ft AGL (8785C W20); its alt_m carries no meaning
    and is set to 6.096 m so that equal winds compare equal."""
    a = WindProfile(surface=WindLayer(0.0, 1.0, 5.0))
    b = WindProfile(surface=WindLayer(123.0, 1.0, 5.0))
    assert a == b and a.surface is not None and a.surface.alt_m == pytest.approx(6.096)


def test_uniform() -> None:
    """Oracle: definition: uniform means the same vector at every altitude: no wind, one layer, or
    equal layers; a surface wind (log profile) or a shear is not uniform."""
    assert WindProfile().uniform()
    assert WindProfile(layers=(WindLayer(1000.0, 1.0, 10.0),)).uniform()
    assert WindProfile(layers=(WindLayer(1000.0, 1.0, 10.0), WindLayer(2000.0, 1.0, 10.0))).uniform()
    assert not WindProfile(layers=(WindLayer(1000.0, 1.0, 10.0), WindLayer(2000.0, 1.0, 12.0))).uniform()
    assert not WindProfile(surface=WindLayer(0.0, 1.0, 3.0)).uniform()
    assert WindProfile(surface=WindLayer(0.0, 1.0, 0.0)).uniform()


@pytest.mark.parametrize(
    "layers, message",
    [
        ([(500.0, 0.0, 5.0), (1500.0, 0.0, 5.0), (900.0, 0.0, 5.0)], "wind layer 2: altitude 900 m is not above layer 1's 1500 m"),
        ([(500.0, 0.0, 5.0), (500.0, 0.0, 5.0)], "wind layer 1: altitude 500 m is not above layer 0's 500 m"),
        ([(500.0, 0.0, -1.0)], "wind layer 0: speed -1 m/s"),
        ([(500.0, 0.0, 151.0)], "wind layer 0: speed 151 m/s"),
        ([(500.0, float("nan"), 5.0)], "wind layer 0: from_rad must be a finite number"),
        ([(500.0, 7.0, 5.0)], "wind layer 0: direction"),
        ([(100.0 * (i + 1), 0.0, 1.0) for i in range(14)], "14 layers; at most 13"),
    ],
)
def test_bad_layers(layers: list[tuple[float, float, float]], message: str) -> None:
    """Oracle: the documented contract (docs/weather.md): a bad value is refused with a message
    naming the item (the layer index) and what is wrong."""
    with pytest.raises(WeatherError, match=message.replace("(", r"\(")):
        WindProfile(layers=tuple(WindLayer(*x) for x in layers))


def test_bad_surface() -> None:
    """Oracle: the documented contract (docs/weather.md): validated like a layer, named as the
    surface wind."""
    with pytest.raises(WeatherError, match="surface wind: speed"):
        WindProfile(surface=WindLayer(0.0, 0.0, -2.0))
