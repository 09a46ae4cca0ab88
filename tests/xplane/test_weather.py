"""Weather to X-Plane and back (xplane/weather.py): a weather map written as DREFs, each value
rounded to float32 as X-Plane stores it, and read back from those datarefs is the same weather, for
X-Plane 10, 11 and 12, within the rounding derived below; what X-Plane does not carry comes from
the weather in force.

The bound.  A value v (SI) is written as x = (v - offset) / scale in X-Plane's unit (float64,
relative error <= 2^-53), stored as float32 (round to nearest: |f32(x) - x| <= 2^-24 |x|, or
<= 2^-150, half the smallest subnormal, near zero) and read back as f32(x) * scale + offset.  So
the value read back differs from v by at most 2^-24 |x| |scale| = 2^-24 |v - offset| (or
2^-150 |scale|), plus a few float64 roundings of the terms:
|error| <= 2^-24 |v - offset| + 2^-150 |scale| + 8 * 2^-53 (|v| + |offset|).  Directions pass through degrees and
``% 2 pi`` (kept away from 2 pi so that a rounding cannot wrap them to 0)."""

from __future__ import annotations

import math
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sim_core.environment.turbulence import TurbulenceSpec
from sim_core.environment.weather import CloudLayer, WeatherSpec, weather_to_mapping
from sim_core.environment.wind import SURFACE_REF_AGL_M, WindLayer, WindProfile
from xplane.catalogue import Catalogue, load_catalogue
from xplane.messages import f32
from xplane.weather import COVERS, PRECIPITATION, TURBULENCE, WeatherRef
from xplane.xpunits import Conversion

VERSIONS = (10, 11, 12)
GROUND_MSL_M = 250.0
U32, U64 = 2.0**-24, 2.0**-53


def bound(conv: Conversion, v: float) -> float:
    """The largest difference float32 storage can make to the SI value ``v`` (module docstring)."""
    return U32 * abs(v - conv.offset) + 2.0**-150 * abs(conv.scale) + 8.0 * U64 * (abs(v) + abs(conv.offset))


def near(ref: WeatherRef, got: float, want: float) -> bool:
    return abs(got - want) <= bound(ref.conversion, want)


def round_trip(cat: Catalogue, m: dict[str, Any], unchanged: dict[str, Any]) -> dict[str, Any]:
    stored = {path: f32(v) for path, v in cat.weather_writes(m, ground_msl_m=GROUND_MSL_M)}
    return cat.weather_from_datarefs(stored.get, ground_msl_m=GROUND_MSL_M, unchanged=unchanged)


def assert_same_weather(cat: Catalogue, got: dict[str, Any], want: dict[str, Any], unchanged: dict[str, Any]) -> None:
    wm = cat.weather
    w = wm.wind
    assert near(wm.sealevel_temperature, got["isa_dev_k"] + 288.15, want["isa_dev_k"] + 288.15)
    assert near(wm.sealevel_pressure, got["qnh_pa"], want["qnh_pa"])
    assert near(wm.visibility, got["visibility_m"], want["visibility_m"])
    assert (got["precipitation"], got["precipitation_type"]) == (want["precipitation"], want["precipitation_type"])
    assert got["thunderstorm"] == (want["thunderstorm"] if wm.thunderstorm is not None else unchanged["thunderstorm"])
    assert got["turbulence"] == {**unchanged["turbulence"], "intensity": want["turbulence"]["intensity"]}
    assert ("surface" in got) == ("surface" in want)
    if "surface" in want:
        assert near(w["wind_from"], got["surface"]["from_rad"], want["surface"]["from_rad"])
        assert near(w["wind_speed"], got["surface"]["speed_mps"], want["surface"]["speed_mps"])
    assert len(got["layers"]) == len(want["layers"])
    for a, b in zip(got["layers"], want["layers"], strict=True):
        assert near(w["wind_altitude"], a["alt_m"], b["alt_m"])
        assert near(w["wind_from"], a["from_rad"], b["from_rad"])
        assert near(w["wind_speed"], a["speed_mps"], b["speed_mps"])
    assert [c["cover"] for c in got["clouds"]] == [c["cover"] for c in want["clouds"]]
    for a, b in zip(got["clouds"], want["clouds"], strict=True):
        assert near(wm.cloud["cloud_base"], a["base_m"], b["base_m"]) and near(wm.cloud["cloud_tops"], a["tops_m"], b["tops_m"])


def in_force() -> dict[str, Any]:
    """A weather in force that differs from every written one in all that X-Plane carries."""
    return weather_to_mapping(
        WeatherSpec(
            turbulence=TurbulenceSpec(spec="1797", intensity="severe", seed=42),
            isa_dev_k=-30.0,
            qnh_pa=95000.0,
            visibility_m=100.0,
            thunderstorm=3,
        )
    )


@st.composite
def weathers(draw: st.DrawFn, version: int) -> dict[str, Any]:
    """Weather maps X-Plane ``version`` can carry whole: no more layers than it has, layers above
    the surface wind's height and distinct from the one below (a repeat is X-Plane's padding),
    no snow, a thunderstorm level only where the version has one."""
    wm = load_catalogue(version).weather
    surface = draw(st.booleans())
    n = draw(st.integers(0 if surface else 1, wm.wind_layers - (1 if surface else 0)))
    alts = sorted(draw(st.sets(st.integers(1, 300), min_size=n, max_size=n)))
    angle = st.floats(0.0, 2.0 * math.pi - 1e-3)
    speeds = [draw(st.floats(0.5, 60.0)) for _ in range(n + surface)]
    for k in range(1, len(speeds)):  # each wind distinct from the one below: a repeat is X-Plane's padding
        if abs(speeds[k] - speeds[k - 1]) < 0.01:
            speeds[k] = speeds[k - 1] + 1.0
    winds = [WindLayer(GROUND_MSL_M + 50.0 * a, draw(angle), s) for a, s in zip([0, *alts] if surface else alts, speeds, strict=True)]
    bases = sorted(draw(st.sets(st.integers(1, 99), max_size=wm.cloud_layers)))
    clouds = tuple(CloudLayer(300.0 * b, 300.0 * b + draw(st.floats(50.0, 250.0)), draw(st.sampled_from(COVERS))) for b in bases)
    spec = WeatherSpec(
        wind=WindProfile(layers=tuple(winds[1:] if surface else winds), surface=winds[0] if surface else None),
        turbulence=TurbulenceSpec(intensity=draw(st.sampled_from(TURBULENCE))),
        isa_dev_k=draw(st.floats(-60.0, 60.0)),
        qnh_pa=draw(st.floats(90000.0, 105000.0)),
        visibility_m=draw(st.floats(0.0, 100000.0)),
        precipitation=draw(st.sampled_from(PRECIPITATION)),
        clouds=clouds,
        thunderstorm=draw(st.integers(0, 3)) if wm.thunderstorm is not None else 0,
    )
    return weather_to_mapping(spec)


@pytest.mark.parametrize("version", VERSIONS)
def test_weather_written_and_read_back_is_the_same_weather(version: int) -> None:
    """Oracle: the bound derived in the module docstring (float32 storage and the unit
    conversions of the catalogue), for weather maps drawn at random within what the version can
    carry; the turbulence model and seed, and XP12's thunderstorm level, come from the weather in
    force (X-Plane has no dataref for them)."""
    cat, unchanged = load_catalogue(version), in_force()

    @settings(max_examples=60, deadline=None, database=None)
    @given(weathers(version))
    def check(m: dict[str, Any]) -> None:
        assert_same_weather(cat, round_trip(cat, m, unchanged), m, unchanged)

    check()


@pytest.mark.parametrize("version", VERSIONS)
def test_calm_and_the_surface_wind_survive_the_round_trip(version: int) -> None:
    """Oracle: weather_writes' docstring: calm is written as one still layer at sea level padded
    upwards, and the surface wind (20 ft AGL) as X-Plane's lowest layer at the terrain + 20 ft:
    read back, calm has no layers and no surface, and a surface-only wind is a surface wind."""
    cat = load_catalogue(version)
    calm = round_trip(cat, weather_to_mapping(WeatherSpec()), in_force())
    assert calm["layers"] == [] and "surface" not in calm and calm["clouds"] == []
    surface_only = weather_to_mapping(WeatherSpec(wind=WindProfile(surface=WindLayer(0.0, math.radians(200.0), 7.0))))
    written = dict(cat.weather_writes(surface_only, ground_msl_m=GROUND_MSL_M))
    alt = cat.weather.wind["wind_altitude"]
    assert alt.conversion.to_si(written[f"{alt.dataref}[0]"]) == pytest.approx(GROUND_MSL_M + SURFACE_REF_AGL_M)
    got = round_trip(cat, surface_only, in_force())
    assert got["layers"] == [] and got["surface"]["speed_mps"] == pytest.approx(7.0, rel=U32)


def test_the_bound_is_not_vacuous() -> None:
    """Oracle: arithmetic: float32 keeps 24 bits, so a value such as 0.1 m/s does not survive
    exactly, and the bound admits the difference it makes, and no more than twice it."""
    conv = Conversion("kt", "m/s", 1852.0 / 3600.0, 0.0)
    v = 0.1
    back = conv.to_si(f32(conv.from_si(v)))
    assert back != v and abs(back - v) <= bound(conv, v) <= 2.0 * 2.0**-24 * v
