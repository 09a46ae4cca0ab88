"""The executive: every profile flies, snapshots restore everything, divergence is reported."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_core.errors import DivergenceError, SimError
from sim_core.scenario import InitialCondition, Scenario, ScriptedInput
from sim_core.signals import SIGNALS, signal_names
from sim_core.simulation import Simulation


@pytest.mark.parametrize("name", ["f16", "navion", "c310"])
def test_every_aircraft_holds_its_trim_for_60_s(name: str) -> None:
    """Oracle: the definition of a trim: from an equilibrium, 60 s of hands-off flight stays near
    it (altitude within 15 m, airspeed within 1 %, attitude within 1 deg): no divergence."""
    sim = Simulation(name)
    s0 = sim.signals()
    rec = sim.advance(7200, record_every=120)
    names = sim.signal_names
    col = {n: rec[:, names.index(n)] for n in ("alt_msl_m", "tas_mps", "theta_rad", "phi_rad")}
    assert np.abs(col["alt_msl_m"] - s0["alt_msl_m"]).max() < 15.0
    assert np.abs(col["tas_mps"] / s0["tas_mps"] - 1.0).max() < 0.01
    assert np.degrees(np.abs(col["theta_rad"] - s0["theta_rad"])).max() < 1.0
    assert np.degrees(np.abs(col["phi_rad"])).max() < 1.0


def test_snapshot_restore_replays_exactly() -> None:
    """Oracle: determinism: restoring a snapshot (state, actuators, engines, fuel, loading,
    commands) and flying the same inputs reproduces the trajectory bit for bit."""
    doublet = ScriptedInput("elevator", "doublet", start_s=0.5, amplitude=math.radians(3.0))
    sim = Simulation("c310", Scenario(inputs=(doublet,)))
    sim.advance(30)
    snap = sim.snapshot()
    a = sim.advance(300, record_every=1)
    sim.restore(snap)
    b = sim.advance(300, record_every=1)
    assert np.array_equal(a, b)
    assert sim.time_s == pytest.approx(330 / 120)


def test_reset_returns_to_the_initial_condition() -> None:
    """Oracle: determinism: reset() gives back the same initial signals."""
    sim = Simulation("navion")
    s0 = sim.signal_vector()
    sim.set_pilot(stick_pitch=0.3)
    sim.advance(500)
    sim.reset()
    assert np.array_equal(sim.signal_vector(), s0)


def test_divergence_stops_with_time_and_state() -> None:
    """Oracle: the executive's contract: an absurd state (here a 60 rad/s spin) stops the run
    with a SimError naming the time and the state."""
    sim = Simulation(
        "nesc_brick",
        Scenario(
            initial=InitialCondition(trim=False, alt_m=1000.0, tas_mps=0.0, velocity_body_mps=(0.0, 0.0, 0.0), rates_radps=(60.0, 0.0, 0.0))
        ),
    )
    with pytest.raises(DivergenceError, match=r"t = 0.0083 s: an angular rate exceeded 50 rad/s; state: u_mps=.*p_radps=60"):
        sim.advance(10)


def test_ground_impact_is_out_of_range() -> None:
    """Oracle: the atmosphere model's range: falling below -5 km is reported, not extrapolated."""
    sim = Simulation(
        "nesc_sphere", Scenario(initial=InitialCondition(trim=False, alt_m=-4990.0, tas_mps=0.0, velocity_body_mps=(0.0, 0.0, 100.0)))
    )
    with pytest.raises(DivergenceError, match="altitude left the atmosphere model"):
        sim.advance(120)


def test_signals_are_the_design_vocabulary() -> None:
    """Oracle: the signal table of docs/signals.md: every listed name is published, plus per-engine
    throttle_i / thrust_i_n."""
    design = """t_s north_m east_m alt_msl_m alt_agl_m lat_deg lon_deg u_mps v_mps w_mps p_radps q_radps
    r_radps phi_rad theta_rad psi_rad tas_mps cas_mps eas_mps mach qbar_pa alpha_rad beta_rad gs_mps
    track_rad gamma_rad vs_mps nx_g ny_g nz_g elevator_rad aileron_rad rudder_rad flap_rad stick_pitch
    stick_roll pedal throttle_cmd mass_kg cg_x_mac fuel_kg rho_kgpm3 temp_k pressure_pa wind_n_mps
    wind_e_mps wind_d_mps""".split()
    names = signal_names(2)
    assert set(design) <= set(names)
    assert names[-4:] == ("throttle_1", "thrust_1_n", "throttle_2", "thrust_2_n")
    assert len(set(s.name for s in SIGNALS)) == len(SIGNALS)


def test_level_flight_signals() -> None:
    """Oracle: first principles for a trimmed level flight: nz = cos(theta) (the body-z specific
    force balances gravity's body-z component), gamma = vs = 0, ground speed = TAS in calm air,
    CAS < TAS at altitude, lat/lon at the origin."""
    s = Simulation("f16").signals()
    assert s["nz_g"] == pytest.approx(math.cos(s["theta_rad"]), rel=1e-6)
    assert abs(s["gamma_rad"]) < 1e-9 and abs(s["vs_mps"]) < 1e-7
    assert s["gs_mps"] == pytest.approx(s["tas_mps"], rel=1e-12)
    assert s["cas_mps"] < s["tas_mps"]
    assert s["lat_deg"] == 0.0 and s["lon_deg"] == 0.0


def test_trim_signals_follow_the_trimmed_and_set_deflections() -> None:
    """Oracle: hands off, the surface equals its trim; the trim signals report that deflection, in
    the snapshot and in recorded rows, and follow set_trim_surfaces."""
    sim = Simulation("f16")
    s = sim.signals()
    assert s["elevator_trim_rad"] == pytest.approx(s["elevator_rad"], abs=1e-12)
    sim.set_trim_surfaces(elevator=-0.02, rudder=0.01)
    rows = sim.advance(12, record_every=6)
    idx = [sim.signal_names.index(n) for n in ("elevator_trim_rad", "rudder_trim_rad")]
    s = sim.signals()
    assert s["elevator_trim_rad"] == -0.02 and s["rudder_trim_rad"] == 0.01
    assert len(rows) == 2
    assert np.all(rows[:, idx[0]] == -0.02) and np.all(rows[:, idx[1]] == 0.01)


def test_pilot_inputs_move_the_surfaces_the_right_way() -> None:
    """Oracle: the sign conventions of docs/signals.md (Etkin's surface signs): pull (stick_pitch > 0) = trailing edge up
    (negative elevator) and nose up; right stick = negative aileron, right roll; right pedal =
    negative rudder, nose right."""
    sim = Simulation("navion")
    base = sim.signals()
    sim.set_pilot(stick_pitch=0.2, stick_roll=0.2, pedal=0.2)
    sim.advance(60)
    s = sim.signals()
    assert s["elevator_rad"] < base["elevator_rad"] and s["q_radps"] > 0.0
    assert s["aileron_rad"] < 0.0 and s["p_radps"] > 0.0
    assert s["rudder_rad"] < 0.0
    assert s["stick_pitch"] == 0.2
    with pytest.raises(SimError, match="outside -1..1"):
        sim.set_pilot(pedal=1.5)
    with pytest.raises(SimError, match="outside 0..1"):
        sim.set_throttle(1.2)


def test_latitude_and_longitude_away_from_the_origin() -> None:
    """Oracle: the WGS-84 meridian arc: at 45 deg N one degree of latitude is 111 132 m and one
    degree of longitude 78 847 m (NIMA TR8350.2 radii; standard geodesy tables)."""
    from sim_core.environment.vector import Environment

    ic = InitialCondition(trim=False, alt_m=1000.0, tas_mps=0.0, velocity_body_mps=(0.0, 0.0, 0.0), north_m=111_132.0, east_m=78_847.0)
    env = Environment(origin_lat_rad=math.radians(45.0), origin_lon_rad=math.radians(7.0))
    s = Simulation("nesc_brick", Scenario(initial=ic, environment=env)).signals()
    assert s["lat_deg"] == pytest.approx(46.0, abs=2e-3)
    assert s["lon_deg"] == pytest.approx(8.0, abs=2e-3)


def test_bad_arguments_change_nothing() -> None:
    """Oracle: the design's bad-input rule: a refused call applies none of its arguments."""
    sim = Simulation("navion")
    before = sim.snapshot()
    with pytest.raises(SimError):
        sim.set_pilot(stick_pitch=0.3, pedal=1.5)
    with pytest.raises(SimError):
        sim.set_trim_surfaces(elevator=0.05, spoiler=0.1)
    with pytest.raises(SimError):
        sim.set_trim_surfaces(elevator=float("nan"))
    with pytest.raises(SimError, match="one per engine"):
        sim.set_throttle([0.5, 0.5, 0.5])
    from sim_core.errors import LoadingError

    with pytest.raises(LoadingError, match="outside -1..2"):
        sim.set_loading(cg_x_mac=float("nan"))
    after = sim.snapshot()
    for name in ("x", "trim_surf", "pilot", "lever", "massp", "cg_shift"):
        assert np.array_equal(getattr(before, name), getattr(after, name)), name


@pytest.mark.parametrize(
    "kw, text", [({"dt": 0.0}, "time step"), ({"attitude": "quat"}, "attitude variant"), ({"integrator": "euler"}, "integrator")]
)
def test_bad_simulation_options(kw: dict, text: str) -> None:
    """Oracle: the constructor's contract: options are checked, with a message naming them."""
    with pytest.raises(SimError, match=text):
        Simulation("navion", **kw)


def test_scripted_throttle_shows_in_the_signals() -> None:
    """Oracle: one value per concept: signals() reports the same throttle as the recorded rows
    (lever plus scripted input)."""
    sim = Simulation("c310", Scenario(inputs=(ScriptedInput("throttle", "step", 0.0, 0.1),)))
    s = sim.signals()
    rows = sim.advance(1, record_every=1)
    assert s["throttle_cmd"] == pytest.approx(rows[0, sim.signal_names.index("throttle_cmd")])
    assert s["throttle_1"] == pytest.approx(s["throttle_cmd"])


def test_diverging_run_keeps_its_rows() -> None:
    """Oracle: "lose no data": the DivergenceError carries the rows recorded before the stop."""
    ic = InitialCondition(trim=False, alt_m=-4000.0, tas_mps=0.0, velocity_body_mps=(0.0, 0.0, 300.0))
    sim = Simulation("nesc_sphere", Scenario(initial=ic))
    with pytest.raises(DivergenceError) as err:
        sim.advance(1200, record_every=1)
    rows = err.value.rows
    assert rows.shape[0] == 400 and rows[-1, 0] == pytest.approx(400 / 120)
