"""Scenario files and scripted inputs."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from sim_core.errors import ScenarioError
from sim_core.scenario import InputShape, ScriptedInput, load_scenario


@pytest.mark.parametrize(
    "shape, expected",
    [
        ("step", [0, 1, 1, 1, 1, 1, 1, 1, 1]),
        ("pulse", [0, 1, 0, 0, 0, 0, 0, 0, 0]),
        ("doublet", [0, 1, -1, 0, 0, 0, 0, 0, 0]),
        ("3211", [0, 1, 1, 1, -1, -1, 1, -1, 0]),
        ("ramp", [0, 0.5, 1, 1, 1, 1, 1, 1, 1]),
    ],
)
def test_input_shapes(shape: InputShape, expected: list[float]) -> None:
    """Oracle: the textbook definitions of the test inputs (e.g. Klein & Morelli, *Aircraft
    System Identification*, 2006, ch. 9): the 3-2-1-1 is +3, -2, +1, -1 units of width."""
    si = ScriptedInput("elevator", shape, start_s=1.0, amplitude=1.0, width_s=1.0)
    t = (
        np.array([0.5, 1.5, 2.5, 3.5, 4.5, 5.5, 6.5, 7.5, 8.5])
        if shape != "ramp"
        else np.array([0.5, 1.5, 2.0, 3.5, 4.5, 5.5, 6.5, 7.5, 8.5])
    )
    assert np.allclose(si.value(t), expected)


@pytest.mark.parametrize("wfrom, direction", [(270.0, (0.0, 1.0)), (0.0, (-1.0, 0.0)), (45.0, (-0.7071, -0.7071))])
def test_wind_from_is_meteorological(tmp_path: Path, wfrom: float, direction: tuple[float, float]) -> None:
    """Oracle: the meteorological convention (WMO): a wind *from* the west (270 deg) blows towards
    the east; from the north, towards the south; the wind vector points where the air goes."""
    path = tmp_path / "w.toml"
    path.write_text(f"[environment]\nwind_from_deg = {wfrom}\nwind_speed_kt = 10\n")
    n, e, d = load_scenario(path).environment.wind_ned_mps
    speed = 10.0 * 1852.0 / 3600.0
    assert (n / speed, e / speed) == pytest.approx(direction, abs=1e-4) and d == 0.0


def test_full_scenario_file(tmp_path: Path) -> None:
    """Oracle: the documented format (docs/scenarios.md): every section read, units converted."""
    path = tmp_path / "s.toml"
    path.write_text(
        """
[scenario]
name = "engine-out climb"
attitude = "quaternion"
dt_s = 0.005
[initial]
alt_ft = 5000
tas_kt = 120
gamma_deg = 3
heading_deg = 90
[environment]
wind_from_deg = 270
wind_speed_kt = 20
isa_dev_k = 10
[loading]
cg_x_mac = 0.3
[loading.fuel_lb]
left_tip = 100
[[inputs]]
control = "rudder"
shape = "doublet"
start_s = 2
width_s = 1.5
amplitude_deg = 5
"""
    )
    sc = load_scenario(path)
    assert sc.name == "engine-out climb" and sc.attitude == "quaternion" and sc.dt_s == pytest.approx(0.005)
    assert sc.initial.alt_m == pytest.approx(1524.0) and sc.initial.tas_mps == pytest.approx(61.7333, rel=1e-5)
    assert sc.initial.heading_rad == pytest.approx(math.pi / 2)
    assert sc.environment.wind_ned_mps[1] == pytest.approx(20 * 1852 / 3600)
    assert sc.loading.fuel_kg == {"left_tip": pytest.approx(45.359237)}
    assert sc.inputs[0].amplitude == pytest.approx(math.radians(5.0))


@pytest.mark.parametrize(
    "text, message",
    [
        ("[initial]\nalt_ft = 1000\nroll_deg = 10\n", "roll is solved by the trim"),
        ("[initial]\naltitude_ft = 1000\n", r"initial: unknown key\(s\): altitude_ft"),
        ("[[inputs]]\ncontrol = 'spoiler'\nshape = 'step'\nstart_s = 1\namplitude = 1\n", "'spoiler' is not one of"),
        (
            "[[inputs]]\ncontrol = 'elevator'\nshape = 'step'\nstart_s = 1\namplitude = 1\n",
            r"missing \(required; one of amplitude_deg, amplitude_rad\)",
        ),
        ("[environment]\ngravity = 'flat'\n", "'flat' is not one of 'constant', 'inverse_square'"),
        ("[environment]\ng0_mps2 = -9.8\n", "g0 must be positive"),
        ("[environment]\nmu_m3ps2 = 1e14\n", "applies to gravity = 'inverse_square' only"),
        ("[environment]\ngravity = 'inverse_square'\nradius_m = 0\n", "radius must be positive"),
        ("[environment]\nwind_from_deg = 270\n", "needs both wind_from"),
        ("[initial]\ntrim = false\ngamma_deg = 3\n", "gamma is a trim target"),
        ("[initial]\ntas_kt = -50\n", "must not be negative"),
        ("[initial]\nalt_ft = 400000\n", "outside the 1976 atmosphere"),
        ("[initial]\nturn_rate_dps = 3\nbank_deg = 20\n", "turn_rate or bank, not both"),
        ("[loading]\n[loading.fuel_kg]\na = 1\n[loading.fuel_lb]\nb = 2\n", "fuel_kg or fuel_lb, not both"),
    ],
)
def test_bad_scenarios(tmp_path: Path, text: str, message: str) -> None:
    """Oracle: the scenario contract: clear errors naming the file and key."""
    path = tmp_path / "bad.toml"
    path.write_text(text)
    with pytest.raises(ScenarioError, match=message):
        load_scenario(path)


def test_weather_and_failures_in_a_scenario_file(tmp_path: Path) -> None:
    """Oracle: docs/scenarios.md: a scenario carries the weather map and failures with triggers;
    the wind and ISA deviation are given in one place only; a failure id the aircraft lacks is an
    error naming the file and the key path; the test card replays exactly (same seed, same run)."""
    from sim_core.simulation import Simulation

    path = tmp_path / "card.toml"
    path.write_text(
        '[weather]\nsurface = { from_deg = 270, speed_kt = 20 }\nturbulence = { intensity = "light", seed = 4 }\n'
        '[[failures]]\nid = "rudder"\nmode = "jam"\nat_s = 0.5\nuntil_s = 1.0\n'
    )
    scen = load_scenario(path)
    assert scen.weather is not None and scen.weather.turbulence.intensity == "light" and scen.failures[0][0]["id"] == "rudder"
    runs = []
    for _ in range(2):
        sim = Simulation("navion", scen)
        runs.append(sim.advance(180, record_every=1))
        ev = [(e["kind"], e["failure"]["id"]) for e in sim.pop_events() if e["kind"].startswith("failure")]
        assert ev == [("failure_armed", "rudder"), ("failure_active", "rudder"), ("failure_cleared", "rudder")]
    np.testing.assert_array_equal(runs[0], runs[1])
    both = tmp_path / "both.toml"
    both.write_text("[environment]\nwind_from_deg = 90\nwind_speed_kt = 5\n[weather]\nvisibility_m = 5000\n")
    with pytest.raises(ScenarioError, match="not both"):
        load_scenario(both)
    bad = tmp_path / "bad.toml"
    bad.write_text('[[failures]]\nid = "engine.3"\nmode = "flameout"\n')
    with pytest.raises(ScenarioError, match=r"bad.toml: failures\[0\].id: unknown failure id 'engine.3'"):
        Simulation("navion", load_scenario(bad))
    badw = tmp_path / "badw.toml"
    badw.write_text('[weather]\nturbulence = { intensity = "extreme" }\n')
    with pytest.raises(ScenarioError, match="badw.toml: weather"):
        load_scenario(badw)
