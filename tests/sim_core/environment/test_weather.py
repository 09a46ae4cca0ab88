"""The weather specification, its mapping form and presets, and the runtime field."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from sim_core.dynamics.frames import dcm_body_from_ned
from sim_core.environment.gust import CosineGust
from sim_core.environment.microburst import Microburst
from sim_core.environment.turbulence import Dryden, TurbulenceSpec
from sim_core.environment.weather import (
    CloudLayer,
    WeatherSpec,
    WeatherState,
    catalogue,
    load_presets,
    presets,
    save_preset,
    weather_from_mapping,
    weather_to_mapping,
)
from sim_core.environment.wind import WindLayer, WindProfile, mean_wind_ned
from sim_core.errors import WeatherError
from sim_core.scenario import Scenario
from sim_core.units import P_SL

FT = 0.3048
KT = 1852.0 / 3600.0
DEG = math.pi / 180.0
EXAMPLE = {
    "isa_dev_k": 5,
    "qnh_hpa": 1013,
    "visibility_m": 8000,
    "surface": {"from_deg": 270, "speed_kt": 20},
    "layers": [{"alt_ft": 3000, "from_deg": 280, "speed_kt": 30}],
    "turbulence": {"intensity": "moderate", "spec": "8785c", "seed": 1},
    "clouds": [{"base_ft": 2000, "tops_ft": 4000, "cover": "broken"}],
    "precipitation": "light",
    "thunderstorm": 0,
}
LEVEL = dcm_body_from_ned(0.0, 0.0, 0.0)


def test_example_mapping() -> None:
    """Oracle: the documented mapping form with unit suffixes, converted with the exact NIST SP 811
    factors (ft = 0.3048 m, kt = 1852/3600 m/s, hPa = 100 Pa)."""
    w = weather_from_mapping(EXAMPLE, "example")
    assert w.isa_dev_k == 5.0 and w.qnh_pa == 101300.0 and w.visibility_m == 8000.0
    assert w.wind.surface == WindLayer(20.0 * FT, 270.0 * DEG, 20.0 * KT)
    assert w.wind.layers == (WindLayer(3000.0 * FT, 280.0 * DEG, 30.0 * KT),)
    assert w.turbulence == TurbulenceSpec(spec="8785c", intensity="moderate", seed=1)
    assert w.clouds == (CloudLayer(2000.0 * FT, 4000.0 * FT, "broken"),)
    assert w.precipitation == "light" and w.precipitation_type == "rain" and w.thunderstorm == 0
    assert weather_from_mapping({}, "empty") == WeatherSpec()


def test_round_trip_is_exact() -> None:
    """Oracle: the inverse: weather_from_mapping(weather_to_mapping(s)) == s for every bundled preset
    and for awkward floats (SI keys, factor 1, no rounding)."""
    odd = WeatherSpec(
        wind=WindProfile(
            layers=(WindLayer(0.1 + 0.2, 1.0 / 3.0, math.pi), WindLayer(1234.5678901234, 6.0, 0.0)), surface=WindLayer(0.0, 2.0 / 7.0, 1e-7)
        ),
        turbulence=TurbulenceSpec(spec="1797", w20_mps=1.0 / 3.0, poe=1e-6, seed=2**62 + 1),
        isa_dev_k=-12.345678901234567,
        qnh_pa=P_SL / 3.0 * 3.0,
        visibility_m=1.0 / 7.0,
        precipitation="moderate",
        precipitation_type="snow",
        clouds=(CloudLayer(100.1, 200.2, "few"), CloudLayer(300.3, 9000.9, "overcast")),
        thunderstorm=2,
    )
    for spec in [odd, *presets().values()]:
        assert weather_from_mapping(weather_to_mapping(spec), "rt") == spec


def test_presets_file_round_trip(tmp_path: Path) -> None:
    """Oracle: the TOML specification (toml.io v1.0): the writer's output parses (tomllib) back to
    the same presets; saving a name again replaces it, other presets stay."""
    path = tmp_path / "mine.toml"
    bundled = presets()
    for name, spec in bundled.items():
        save_preset(path, name, spec)
    assert load_presets(path) == bundled
    save_preset(path, "storm", bundled["calm"])
    again = load_presets(path)
    assert again["storm"] == bundled["calm"] and again["crosswind_20kt"] == bundled["crosswind_20kt"]


def test_bad_presets_file_is_left_alone(tmp_path: Path) -> None:
    """Oracle: the documented contract (docs/weather.md): bad input is refused with a message naming
    the key, and nothing changes."""
    path = tmp_path / "bad.toml"
    path.write_text("[x]\nvisibility_m = -5\n")
    with pytest.raises(WeatherError, match=r"x\.visibility_m"):
        save_preset(path, "y", WeatherSpec())
    assert path.read_text() == "[x]\nvisibility_m = -5\n"
    with pytest.raises(WeatherError, match="preset name"):
        save_preset(tmp_path / "ok.toml", "has space", WeatherSpec())
    with pytest.raises(WeatherError, match="no such file"):
        load_presets(tmp_path / "missing.toml")


def test_bundled_presets() -> None:
    """Oracle: the presets' own descriptions (sim_core/data/weather_presets.toml): a 20-kt wind from
    270 deg blows towards the east (WMO); the storm is severe; the shear approach veers with height."""
    p = presets()
    assert set(p) == {"calm", "moderate_turbulence", "crosswind_20kt", "wind_shear_approach", "storm"}
    assert p["calm"] == WeatherSpec()
    assert p["moderate_turbulence"].turbulence.intensity == "moderate"
    n, e, _ = mean_wind_ned(p["crosswind_20kt"].wind, 20.0 * FT, 0.0)
    assert n == pytest.approx(0.0, abs=1e-12) and e == pytest.approx(20.0 * KT)
    shear = p["wind_shear_approach"].wind
    assert shear.surface is not None and shear.layers[0].from_rad > shear.surface.from_rad  # veering
    assert shear.layers[0].alt_m == pytest.approx(1000.0 * FT) and p["wind_shear_approach"].turbulence.intensity == "light"
    storm = p["storm"]
    assert (storm.turbulence.intensity, storm.thunderstorm, storm.precipitation, storm.visibility_m) == ("severe", 3, "heavy", 3000.0)
    assert storm.clouds[0].base_m < 1000.0 * FT


@pytest.mark.parametrize(
    "patch, where",
    [
        ({"turbulence": {"w20_kt": -3, "poe": 1e-3}}, r"turbulence\.w20_kt: must be >= 0"),
        ({"turbulence": {"intensity": "extreme"}}, r"turbulence\.intensity: 'extreme' is not one of"),
        ({"turbulence": {"intensity": "light", "w20_kt": 10, "poe": 1e-3}}, r"turbulence: give an intensity or w20 and poe"),
        ({"turbulence": {"w20_kt": 10, "poe": 0.003}}, r"turbulence\.poe: 0\.003 is not one of"),
        ({"turbulence": {"seed": -1}}, r"turbulence\.seed"),
        (
            {"layers": [{"alt_ft": 5000, "from_deg": 0, "speed_kt": 5}, {"alt_ft": 3000, "from_deg": 0, "speed_kt": 5}]},
            r"layers\[1\]\.alt_ft: wind layer 1: altitude 914\.4 m is not above layer 0's 1524 m",
        ),
        ({"layers": [{"alt_ft": 5000, "from_deg": 0, "speed_kt": 5, "gust_kt": 3}]}, r"layers\[0\]: unknown key\(s\): gust_kt"),
        ({"layers": [{"alt_ft": 5000, "from_deg": 0}]}, r"layers\[0\]: missing \(required; one of speed_mps"),
        ({"surface": {"from_deg": 400, "speed_kt": 5}}, r"surface\.from_deg: must be <= 360"),
        ({"surface": {"from_deg": 90, "speed_kt": 5, "alt_ft": 20}}, r"surface: unknown key\(s\): alt_ft"),
        ({"fog": True}, r"example: \(top level\): unknown key\(s\): fog"),
        ({"qnh_hpa": 1013, "qnh_inhg": 29.92}, r"give qnh once"),
        ({"qnh_hpa": 700}, r"qnh_hpa: must be >= 850"),
        ({"thunderstorm": 4}, r"thunderstorm: must be 0\.\.3"),
        ({"precipitation": "drizzle"}, r"precipitation: 'drizzle' is not one of"),
        ({"clouds": [{"base_ft": 4000, "tops_ft": 2000, "cover": "few"}]}, r"clouds\[0\]\.tops_ft: tops"),
        ({"clouds": [{"base_ft": 1000, "tops_ft": 2000, "cover": "lots"}]}, r"clouds\[0\]\.cover"),
    ],
)
def test_errors_name_the_key_path(patch: dict[str, object], where: str) -> None:
    """Oracle: the documented contract (docs/weather.md): the reader is strict; an unknown key, a
    missing key or a bad value is an error naming the key path."""
    data = {k: v for k, v in EXAMPLE.items() if k not in patch} | patch
    with pytest.raises(WeatherError, match=where):
        weather_from_mapping(data, "example")


def test_catalogue_covers_the_mapping() -> None:
    """Oracle: the mapping form itself: every key weather_to_mapping writes (and every nested key)
    is described, with its unit, bounds or choices; the defaults are those of WeatherSpec()."""
    cat = {e["name"]: e for e in catalogue()}
    for e in cat.values():
        assert set(e) >= {"name", "key", "unit", "units", "min", "max", "choices", "default", "help"}
        assert e["choices"] is not None or e["min"] is not None or e["name"] == "turbulence.poe"
    spec = WeatherSpec(
        wind=WindProfile(layers=(WindLayer(1000.0, 1.0, 3.0),), surface=WindLayer(0.0, 1.0, 1.0)),
        turbulence=TurbulenceSpec(w20_mps=5.0, poe=1e-3),
        clouds=(CloudLayer(100.0, 200.0, "few"),),
    )
    keys = set()
    for k, v in weather_to_mapping(spec).items():
        if isinstance(v, dict):
            keys |= {f"{k}.{kk}" for kk in v}
        elif isinstance(v, list) and isinstance(v[0], dict):
            keys |= {f"{k}[].{kk}" for kk in v[0]}
        else:
            keys.add(k)
    described = {e["name"].rsplit(".", 1)[0] + "." + e["key"] if "." in e["name"] else e["key"] for e in cat.values()}
    assert keys <= described
    assert cat["qnh"]["default"] == WeatherSpec().qnh_pa and "hpa" in cat["qnh"]["units"]
    assert cat["layers[].alt"]["max_items"] == 13


# --- the runtime field ----------------------------------------------------------------------------
def _sample(
    ws: WeatherState,
    *,
    north_m: float = 0.0,
    east_m: float = 0.0,
    alt_msl_m: float = 500.0,
    terrain_m: float = 0.0,
    dcm_body_from_ned: np.ndarray = LEVEL,
) -> tuple[np.ndarray, np.ndarray]:
    """One 10-ms sample at 60 m/s true airspeed."""
    where = {"north_m": north_m, "east_m": east_m, "alt_msl_m": alt_msl_m, "terrain_m": terrain_m}
    return ws.sample(1 / 100, t_s=0.0, tas_mps=60.0, dcm_body_from_ned=dcm_body_from_ned, **where)


def test_active() -> None:
    """Oracle: definition: the field is inactive only when uniform in space and time."""
    assert not WeatherState(WeatherSpec(), 10.0).active()
    steady = WeatherSpec(wind=WindProfile(layers=(WindLayer(1000.0, 1.0, 8.0),)))
    ws = WeatherState(steady, 10.0)
    assert not ws.active()
    wind, omega = _sample(ws)
    assert np.array_equal(wind, np.array(WindLayer(0.0, 1.0, 8.0).ned())) and not np.any(omega)
    assert WeatherState(presets()["crosswind_20kt"], 10.0).active()  # log profile
    assert WeatherState(presets()["moderate_turbulence"], 10.0).active()
    ws.place_storm(Microburst(0.0, 0.0, 1000.0, 20.0))
    assert ws.active()
    ws.place_storm(None)
    ws.trigger_gust(CosineGust(3.0, 50.0, "w"))
    assert ws.active()


def test_turbulence_is_rotated_to_ned() -> None:
    """Oracle: frames.py: v_ned = C_bn^T v_body; with the aircraft heading east (psi = 90 deg) the
    body-x turbulence is the east wind.  The rates come out in body axes unchanged."""
    spec = WeatherSpec(turbulence=TurbulenceSpec(intensity="moderate", seed=4))
    c = dcm_body_from_ned(0.1, 0.05, math.pi / 2)
    ws, ref = WeatherState(spec, 10.0), Dryden(spec.turbulence, 10.0)
    for _ in range(50):
        wind, omega = _sample(ws, dcm_body_from_ned=c, alt_msl_m=300.0)
        turb = ref.step(1 / 100, 60.0, 300.0)
        assert np.allclose(wind, c.T @ turb[:3], rtol=0, atol=1e-12) and np.array_equal(omega, turb[3:])
    heading_east = dcm_body_from_ned(0.0, 0.0, math.pi / 2)
    assert heading_east.T @ np.array([1.0, 0.0, 0.0]) == pytest.approx([0.0, 1.0, 0.0], abs=1e-12)


def test_gust_flown_through() -> None:
    """Oracle: 8785C §3.7.4: the gust is a function of the distance flown (TAS integrated): at
    60 m/s a dm = 120 m gust peaks after 2 s; a body 'w' gust on a level aircraft is +down in NED;
    after 2 dm it is over and the field inactive again."""
    ws = WeatherState(WeatherSpec(), 10.0)
    ws.trigger_gust(CosineGust(amplitude_mps=4.0, length_m=120.0, axis="w"))
    downs = [_sample(ws)[0][2] for _ in range(410)]
    assert downs[199] == pytest.approx(4.0, rel=1e-9)  # 200 steps x 0.6 m = 120 m
    assert downs[99] == pytest.approx(2.0, rel=1e-9)
    assert max(downs) == pytest.approx(4.0) and downs[-1] == 0.0
    assert ws.gust is None and not ws.active()


def test_storm_adds_the_downburst() -> None:
    """Oracle: superposition as specified: wind = mean + downburst at the aircraft's position."""
    wind_spec = WeatherSpec(wind=WindProfile(layers=(WindLayer(100.0, 0.5, 5.0),)))
    mb = Microburst(north_m=300.0, east_m=-200.0, radius_m=1000.0, u_max_mps=20.0)
    ws = WeatherState(wind_spec, 10.0)
    ws.place_storm(mb)
    wind, _ = _sample(ws, north_m=1000.0, east_m=100.0, alt_msl_m=650.0, terrain_m=500.0)
    want = np.array(mean_wind_ned(wind_spec.wind, 650.0, 500.0)) + np.array(mb.wind_ned(1000.0, 100.0, 150.0))
    assert np.allclose(wind, want, rtol=0, atol=1e-12)


def test_snapshot_restore_reproduces() -> None:
    """Oracle: determinism: restoring a snapshot (spec, storm, gust progress, turbulence state) makes
    the continuation identical bit for bit."""
    ws = WeatherState(presets()["storm"], 11.0)
    ws.trigger_gust(CosineGust(5.0, 300.0, "v", "hold"))
    for _ in range(300):
        _sample(ws)
    snap = ws.snapshot()
    first = [_sample(ws, alt_msl_m=200.0 + k) for k in range(5000)]
    ws.restore(snap)
    again = [_sample(ws, alt_msl_m=200.0 + k) for k in range(5000)]
    assert all(np.array_equal(a[0], b[0]) and np.array_equal(a[1], b[1]) for a, b in zip(first, again))


def test_set_spec_keeps_the_turbulence_going() -> None:
    """Oracle: linearity in sigma (8785C Fig. 11, sigma proportional to W20): with the same seed a
    change of intensity mid-run scales the turbulence from the next step (state kept); a new seed
    restarts it."""
    spec30 = WeatherSpec(turbulence=TurbulenceSpec(w20_mps=30.0 * KT, poe=1e-3, seed=9))
    spec45 = WeatherSpec(turbulence=TurbulenceSpec(w20_mps=45.0 * KT, poe=1e-3, seed=9))
    a, b = WeatherState(spec30, 10.0), WeatherState(spec30, 10.0)
    for _ in range(100):
        _sample(a, alt_msl_m=100.0)
        _sample(b, alt_msl_m=100.0)
    b.set_spec(spec45)
    wa, _ = _sample(a, alt_msl_m=100.0)
    wb, _ = _sample(b, alt_msl_m=100.0)
    assert np.allclose(wb, 1.5 * wa, rtol=1e-12)


def test_weather_in_the_executive_review_cases() -> None:
    """Oracle: the wind is part of the trim's equilibrium: trimmed in a 20 kt crosswind, the first
    step shows no sideslip jump; a cleared storm leaves no wind behind; a held gust ends when the
    weather is set."""
    from sim_core.environment.gust import CosineGust
    from sim_core.environment.microburst import Microburst
    from sim_core.simulation import Simulation

    crosswind = weather_from_mapping({"surface": {"from_deg": 270, "speed_kt": 20}}, "w")
    sim = Simulation("f16", Scenario(weather=crosswind))
    b0 = sim.signals()["beta_rad"]
    sim.advance(1)
    assert abs(sim.signals()["beta_rad"] - b0) < 1e-4 and abs(sim.signals()["wind_e_mps"] - 10.2889) < 1e-3
    s = sim.signals()
    sim.place_storm(Microburst(s["north_m"], s["east_m"], 1000.0, 20.0))
    assert sim.signals()["wind_d_mps"] > 1.0
    sim.place_storm(None)
    sim.advance(5)
    assert sim.signals()["wind_d_mps"] == 0.0
    sim.trigger_gust(CosineGust(5.0, 50.0, "w", "hold"))
    sim.advance(240)
    assert sim.signals()["wind_d_mps"] != 0.0
    sim.set_weather(crosswind)
    sim.advance(2)
    assert sim.signals()["wind_d_mps"] == 0.0 and sim.weather.gust is None


def test_a_gust_that_ends_by_itself_is_said_once() -> None:
    """Oracle: 8785C §3.7.4 ("full" shape): the gust is over after 2 dm flown; the executive says
    so once, with a ``gust`` event ("gust ended"), at the step where the field has no gust any more;
    a "hold" gust never ends, and a cancelled one is not said to have ended."""
    from sim_core.simulation import Simulation

    ws = WeatherState(WeatherSpec(), 10.0)
    ws.trigger_gust(CosineGust(amplitude_mps=4.0, length_m=120.0, axis="w"))
    ended = []
    for _ in range(410):
        _sample(ws)
        ended.append(ws.pop_gust_ended())
    (at,) = [i for i, g in enumerate(ended) if g is not None]  # once
    assert at in (399, 400) and ended[at] == CosineGust(4.0, 120.0, "w")  # 400 x 0.6 m = 2 dm (to rounding)
    assert ws.gust is None
    ws.trigger_gust(CosineGust(4.0, 1.0, "u"))
    _sample(ws)
    ws.trigger_gust(None)
    assert ws.pop_gust_ended() is None

    sim = Simulation("c310")
    sim.trigger_gust(CosineGust(3.0, 30.0, "w"))  # 60 m at about 80 m/s: over in under a second
    sim.advance(240)
    gusts = [e for e in sim.pop_events() if e["kind"] == "gust"]
    assert len(gusts) == 1 and str(gusts[0]["text"]).startswith("gust ended")
    assert sim.weather.gust is None and 0.0 < float(gusts[0]["t_s"]) < 2.0
