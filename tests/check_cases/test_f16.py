"""Stevens & Lewis F-16 through the ``f16`` profile: the DAVE-ML check cases and the published trim."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from sim_core.aircraft.aero import evaluate
from sim_core.aircraft.loader import load_profile
from sim_core.aircraft.profile import Profile
from sim_core.aircraft.propulsion import evaluate_thrust
from tests.helpers import DATA, M_PER_FT, ftelab

LBF = 4.4482216152605


@pytest.fixture(scope="module")
def f16() -> Profile:
    return load_profile("f16")


def _rows(name: str) -> list[dict[str, str]]:
    with open(DATA / name, newline="") as f:
        return list(csv.DictReader(f))


@pytest.mark.parametrize("row", _rows("F16_aero_dml_checkcases.csv"), ids=lambda r: r["name"])
def test_aero_check_cases(f16: Profile, row: dict[str, str]) -> None:
    """Oracle: the 16 check cases embedded in NESC F16_aero.dml (total CX..Cn about the moment
    reference); NESC's tolerance, 1e-6."""
    g = lambda k: float(row["in:" + k])  # noqa: E731
    c = evaluate(
        f16.aero, span_m=f16.geometry.span_m, mac_m=f16.geometry.mac_m, tas_mps=g("trueAirspeed") * M_PER_FT,
        alpha_rad=math.radians(g("angleOfAttack")), beta_rad=math.radians(g("angleOfSideslip")),
        p_radps=g("bodyAngularRate_Roll"), q_radps=g("bodyAngularRate_Pitch"), r_radps=g("bodyAngularRate_Yaw"),
        elevator_rad=math.radians(g("elevatorDeflection")), aileron_rad=math.radians(g("aileronDeflection")),
        rudder_rad=math.radians(g("rudderDeflection")),
    )  # fmt: skip
    names = ("aeroBodyForceCoefficient_X", "aeroBodyForceCoefficient_Y", "aeroBodyForceCoefficient_Z",
             "aeroBodyMomentCoefficient_Roll", "aeroBodyMomentCoefficient_Pitch", "aeroBodyMomentCoefficient_Yaw")  # fmt: skip
    for k, name in enumerate(names):
        assert abs(c[k] - float(row["out:" + name])) <= float(row["tol:" + name]), name
    assert f16.geometry.mac_m / M_PER_FT == pytest.approx(float(row["out:referenceWingChord"]), abs=1e-6)
    assert f16.geometry.span_m / M_PER_FT == pytest.approx(float(row["out:referenceWingSpan"]), abs=1e-6)
    assert f16.geometry.wing_area_m2 / M_PER_FT**2 == pytest.approx(float(row["out:referenceWingArea"]), abs=1e-6)


@pytest.mark.parametrize("row", _rows("F16_prop_dml_checkcases.csv"), ids=lambda r: r["name"])
def test_thrust_check_cases(f16: Profile, row: dict[str, str]) -> None:
    """Oracle: the 9 check cases embedded in NESC F16_prop.dml, with their own tolerances (the
    power lever angle is the profile's power setting)."""
    t = evaluate_thrust(
        f16.engines[0],
        power_pct=float(row["in:powerLeverAngle"]),
        alt_m=float(row["in:altitudeMSL"]) * M_PER_FT,
        mach=float(row["in:mach"]),
    )
    assert abs(t / LBF - float(row["out:thrustBodyForce_X"])) <= float(row["tol:thrustBodyForce_X"])


@pytest.mark.live  # the ftelab command in a subprocess
def test_published_trim_through_the_cli() -> None:
    """Oracle: Stevens & Lewis (3rd ed.) published trim, sea level, 502 ft/s, CG 0.35 cbar,
    wings level, gamma = 0: alpha 2.115 deg (0.03691 rad), throttle 0.1385, elevator -0.7588 deg.
    Tolerances from the issue: alpha 0.01 deg, elevator 0.02 deg, throttle 0.002."""
    out = ftelab("trim", "f16", "--tas-mps", "153.01", "--alt-m", "0", "--cg-x-mac", "0.35", "--json").stdout
    doc = json.loads(out)
    for key in ("alpha_rad", "theta_rad", "phi_rad", "beta_rad", "elevator_rad", "aileron_rad", "rudder_rad", "throttle", "residual"):
        assert key in doc
    assert abs(math.degrees(doc["alpha_rad"]) - 2.115) < 0.01
    assert abs(math.degrees(doc["elevator_rad"]) - (-0.7588)) < 0.02
    assert len(doc["throttle"]) == 1 and abs(doc["throttle"][0] - 0.1385) < 0.002
    assert doc["residual"] < 1e-6
    assert abs(doc["cg_x_mac"] - 0.35) < 1e-12


def test_profile_reproduces_the_published_mass_properties(f16: Profile) -> None:
    """Oracle: F16_inertia.dml / Stevens & Lewis: 637.1595 slug, Ixx 9496, Iyy 55814, Izz 63100,
    Ixz 982 slug ft^2 at the default loading (the profile backs the empty aircraft out of them)."""
    from sim_core.aircraft.mass import M_J, M_MASS
    from sim_core.simulation import Simulation

    sim = Simulation(f16)
    slugft2 = 14.59390293720636 * M_PER_FT**2
    j = sim._massp[M_J : M_J + 9].reshape(3, 3) / slugft2
    assert sim._massp[M_MASS] / 14.59390293720636 == pytest.approx(637.1595, rel=1e-12)
    assert np.allclose(j, [[9496.0, 0.0, -982.0], [0.0, 55814.0, 0.0], [-982.0, 0.0, 63100.0]], atol=1e-8)
