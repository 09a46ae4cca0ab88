"""NESC 6-DOF check cases 2 and 4 (NASA/TM-2015-218675), flown through ``ftelab run`` with the
scenario files beside this test, as a user would; compared with SIM 05's reference trajectories
(``tests/data``) mapped onto our flat, non-rotating Earth: case 4 (over a round, non-rotating Earth)
is exactly a vertical fall with g = mu/(R + h)^2; in case 2 only the rotation is compared, after
turning our attitude into the reference's Earth-fixed NED frame (TM Vol. I: a rotating Earth)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from sim_core.dynamics.frames import dcm_body_from_ned, euler_from_dcm
from tests.helpers import CHECK_CASES, DATA, M_PER_FT, ftelab, read_csv

EARTH_RATE = 7.292115e-5  # rad/s, the reference simulations' Earth rotation rate (TM Vol. II)


@pytest.fixture(scope="module")
def case04(tmp_path_factory: pytest.TempPathFactory) -> dict[str, np.ndarray]:
    out = tmp_path_factory.mktemp("case04") / "case04.csv"
    ftelab(
        "run",
        "nesc_sphere",
        "--scenario",
        str(CHECK_CASES / "nesc_case04.toml"),
        "--duration",
        "30",
        "--out",
        str(out),
        "--out-rate-hz",
        "1",
    )
    return read_csv(out)


@pytest.fixture(scope="module")
def case02(tmp_path_factory: pytest.TempPathFactory) -> dict[str, np.ndarray]:
    out = tmp_path_factory.mktemp("case02") / "case02.csv"
    ftelab(
        "run",
        "nesc_brick",
        "--scenario",
        str(CHECK_CASES / "nesc_case02.toml"),
        "--duration",
        "30",
        "--out",
        str(out),
        "--out-rate-hz",
        "1",
    )
    return read_csv(out)


def test_case04_sphere_altitude_and_down_velocity(case04: dict[str, np.ndarray]) -> None:
    """Oracle: NESC case 4, SIM 05 (sphere with drag over a round non-rotating Earth, which
    reduces exactly to a vertical fall with g = mu / (R + h)^2).  Tolerances from the issue:
    altitude within 0.05 ft, down velocity within 0.01 ft/s, every second for 30 s."""
    ref = read_csv(DATA / "case04_sphere_drag_round_nonrotating_earth_sim05_1p0s.csv")
    assert np.allclose(case04["t_s"], ref["time"])
    alt_err = np.abs(case04["alt_msl_m"] / M_PER_FT - ref["altitudeMsl_ft"])
    vdown_err = np.abs(-case04["vs_mps"] / M_PER_FT - ref["feVelocity_ft_s_Z"])
    assert alt_err.max() < 0.05, alt_err.max()
    assert vdown_err.max() < 0.01, vdown_err.max()


def test_case04_atmosphere_along_the_fall(case04: dict[str, np.ndarray]) -> None:
    """Oracle: the reference's own US 1976 density and temperature (at geopotential height) and
    its dynamic pressure along the same trajectory, to 1e-5 relative (the trajectories agree to
    1e-3 ft, so the comparison is at almost the same altitudes)."""
    ref = read_csv(DATA / "case04_sphere_drag_round_nonrotating_earth_sim05_1p0s.csv")
    slug_ft3 = 14.59390293720636 / M_PER_FT**3
    assert np.allclose(case04["rho_kgpm3"], ref["airDensity_slug_ft3"] * slug_ft3, rtol=1e-5)
    assert np.allclose(case04["temp_k"], ref["ambientTemperature_dgR"] * 5.0 / 9.0, rtol=1e-5)
    psf = 4.4482216152605 / M_PER_FT**2
    assert np.allclose(case04["qbar_pa"][1:], ref["dynamicPressure_lbf_ft2"][1:] * psf, rtol=1e-4)


def test_case02_tumbling_brick_rates_and_attitude(case02: dict[str, np.ndarray]) -> None:
    """Oracle: NESC case 2, SIM 05 (torque-free tumbling brick).  Body rates within 1e-3 deg/s;
    Euler angles within 0.01 deg after turning our flat-earth attitude into the reference's
    Earth-fixed NED frame, which rotates by omega t about the local north axis (the reference sims fly
    over the rotating Earth of NASA/TM-2015-218675; at the equator its axis is the local north)."""
    ref = read_csv(DATA / "case02_tumbling_brick_no_damping_sim05_1p0s.csv")
    for ours, theirs in (("p_radps", "Roll"), ("q_radps", "Pitch"), ("r_radps", "Yaw")):
        err = np.abs(np.degrees(case02[ours]) - ref[f"bodyAngularRateWrtEi_deg_s_{theirs}"])
        assert err.max() < 1e-3, (ours, err.max())
    worst = 0.0
    for k, t in enumerate(ref["time"]):
        c_body_ned0 = dcm_body_from_ned(case02["phi_rad"][k], case02["theta_rad"][k], case02["psi_rad"][k])
        a = EARTH_RATE * t
        ned0_from_ned = np.array([[1.0, 0.0, 0.0], [0.0, math.cos(a), -math.sin(a)], [0.0, math.sin(a), math.cos(a)]])
        phi, theta, psi = euler_from_dcm(c_body_ned0 @ ned0_from_ned)
        for ours, theirs in ((phi, "Roll"), (theta, "Pitch"), (psi, "Yaw")):
            d = (math.degrees(ours) - ref[f"eulerAngle_deg_{theirs}"][k] + 180.0) % 360.0 - 180.0
            worst = max(worst, abs(d))
    assert worst < 0.01, worst


@pytest.mark.live  # the ftelab command in a subprocess
def test_case04_adaptive_integrator_agrees(tmp_path: Path) -> None:
    """Oracle: NESC case 4 again, with scipy's adaptive DOP853 between 0.1 s steps (the
    verification-run option): altitude within 0.05 ft, down velocity within 0.01 ft/s."""
    out = tmp_path / "case04_adaptive.csv"
    ftelab(
        "run",
        "nesc_sphere",
        "--scenario",
        str(CHECK_CASES / "nesc_case04.toml"),
        "--duration",
        "30",
        "--dt",
        "0.1",
        "--integrator",
        "adaptive",
        "--out",
        str(out),
        "--out-rate-hz",
        "1",
    )
    got = read_csv(out)
    ref = read_csv(DATA / "case04_sphere_drag_round_nonrotating_earth_sim05_1p0s.csv")
    assert np.abs(got["alt_msl_m"] / M_PER_FT - ref["altitudeMsl_ft"]).max() < 0.05
    assert np.abs(-got["vs_mps"] / M_PER_FT - ref["feVelocity_ft_s_Z"]).max() < 0.01
