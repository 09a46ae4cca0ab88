"""The FTE display units of the signals (``sim_core.fte_units``) and the texts built from them."""

from __future__ import annotations

import math

import pytest

from sim_core.failures.catalogue import FailureSpec, Trigger
from sim_core.fte_units import beyond_text, fte_text, fte_unit
from sim_core.signals import signal_names

FT_PER_M = 1.0 / 0.3048  # NIST SP 811: 1 ft = 0.3048 m exactly
KT_PER_MPS = 3600.0 / 1852.0  # 1 kt = 1 nmi/h, 1 nmi = 1852 m exactly
FPM_PER_MPS = 60.0 / 0.3048
DEG_PER_RAD = 180.0 / math.pi
LBF_PER_N = 1.0 / (0.45359237 * 9.80665)  # 1 lbf = 1 lb x g0 (NIST SP 811 B.8)


@pytest.mark.parametrize("name", signal_names(2))
def test_every_signal_has_an_fte_unit_named_after_it(name: str) -> None:
    """Oracle: design.md's naming rule (the unit in the name): the FTE name is the signal's with
    its SI unit suffix swapped for the FTE unit's, and a signal already in FTE units keeps its name."""
    u = fte_unit(name)
    assert u.signal == name
    if u.changed:
        stem = next(name[: -len(s)] for s in ("_radps", "_mps", "_rad", "_m", "_n", "_pa", "_k", "_x_mac") if name.endswith(s))
        assert u.name.startswith(stem.replace("cg", "cg_pct") if name == "cg_x_mac" else stem)
        assert u.name != name and u.unit


@pytest.mark.parametrize(
    "name,si,fte,unit",
    [
        ("alt_msl_m", 1000.0, 1000.0 * FT_PER_M, "ft"),
        ("north_m", 1.0, FT_PER_M, "ft"),
        ("cas_mps", 100.0, 100.0 * KT_PER_MPS, "kt"),
        ("wind_e_mps", 10.0, 10.0 * KT_PER_MPS, "kt"),
        ("vs_mps", 5.08, 5.08 * FPM_PER_MPS, "fpm"),
        ("theta_rad", 0.1, 0.1 * DEG_PER_RAD, "deg"),
        ("q_radps", 0.2, 0.2 * DEG_PER_RAD, "deg/s"),
        ("cg_x_mac", 0.33, 33.0, "% MAC"),
        ("temp_k", 288.15, 15.0, "degC"),
        ("thrust_1_n", 1000.0, 1000.0 * LBF_PER_N, "lbf"),
        ("mass_kg", 2000.0, 2000.0, "kg"),
    ],
)
def test_the_factors_are_the_unit_definitions(name: str, si: float, fte: float, unit: str) -> None:
    """Oracle: the exact definitions of the foot, the knot, the foot per minute, the degree, the
    pound-force (NIST SP 811) and the Celsius scale (0 degC = 273.15 K)."""
    u = fte_unit(name)
    assert u.value(si) == pytest.approx(fte, rel=1e-12) and u.unit == unit


def test_texts_carry_the_unit_and_the_display_precision() -> None:
    """Oracle: the issue's examples: 2429.26 m reads 7970 ft (7969.97), 2.0 deg, 164.5 kt."""
    assert fte_text("alt_msl_m", 2429.26) == "7970 ft"
    assert fte_text("rudder_rad", math.radians(2.0)) == "2.0 deg"
    assert fte_text("cas_mps", 84.6019588) == "164.5 kt"
    assert fte_text("vs_mps", math.nan) == "----"
    with pytest.raises(KeyError):
        fte_unit("alt_msl_ft")


def test_a_value_past_its_limit_never_reads_equal_to_it() -> None:
    """Oracle: the issue's complaint ("15.0 deg beyond the stall angle 15.0 deg"): a value just
    past the limit is printed with the decimals it takes to differ from it; one equal to it at
    three more decimals reads "at" the limit."""
    vne = 200.0 / KT_PER_MPS
    assert beyond_text("cas_mps", vne + 0.02 / KT_PER_MPS, vne, over="above Vne", at="Vne") == "CAS 200.02 kt, above Vne 200.0 kt"
    assert beyond_text("cas_mps", vne + 3.0 / KT_PER_MPS, vne, over="above Vne", at="Vne") == "CAS 203.0 kt, above Vne 200.0 kt"
    stall = math.radians(15.0)
    assert beyond_text("alpha_rad", stall + 1e-9, stall, over="beyond the stall angle", at="the stall angle") == (
        "angle of attack at the stall angle 15.0 deg"
    )
    text = beyond_text("alpha_rad", stall + math.radians(0.04), stall, over="beyond the stall angle", at="the stall angle")
    assert text == "angle of attack 15.04 deg, beyond the stall angle 15.0 deg"


def test_failure_texts_are_in_fte_units() -> None:
    """Oracle: the issue's example ("falls below 2429.26" should read in feet) and the unit
    definitions: a crossing of 2429.0 m reads 7969 ft; a jam position of 0.05 rad reads 2.9 deg."""
    t = Trigger(signal="alt_msl_m", value=2429.0, sense="falling")
    assert t.describe() == "when altitude MSL falls below 7969 ft"
    assert Trigger(signal="cas_mps", value=50.0).describe() == "when CAS rises above 97.2 kt"
    assert FailureSpec("elevator", "jam", {"position_rad": 0.05}).describe() == "elevator jam (at 2.9 deg)"
    assert FailureSpec("engine.1", "power_loss", {"percent": 40.0}).describe() == "engine.1 power_loss (40 %)"
