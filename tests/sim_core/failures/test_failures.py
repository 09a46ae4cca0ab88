"""Failures: engines, surfaces, split surfaces, instruments; triggers; bad specifications."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sim_core.aircraft.mass import M_CG, M_J
from sim_core.aircraft.model import S_AILERON, S_ELEVATOR
from sim_core.dynamics.eom import derivatives
from sim_core.dynamics.state import P, Q, R
from sim_core.errors import FailureError, ScenarioError
from sim_core.failures.catalogue import failure_from_mapping
from sim_core.scenario import InitialCondition, Scenario
from sim_core.simulation import Simulation
from sim_core.units import A_SL, P_SL


def _moments(sim: Simulation) -> np.ndarray:
    """Body moments about the CG (N m) at the simulation's current state, from J * omega_dot
    (exact when the body rates are zero: no gyroscopic or inertia-coupling terms)."""
    xdot = np.zeros_like(sim._x)
    derivatives(sim._x, sim.mode, sim._surf, sim._power, sim._running, sim._massp, sim._env, sim.model, sim._scr, xdot)
    j = sim._massp[M_J : M_J + 9].reshape(3, 3)
    return j @ xdot[[P, Q, R]]


def _thrust(sim: Simulation) -> np.ndarray:
    xdot = np.zeros_like(sim._x)
    derivatives(sim._x, sim.mode, sim._surf, sim._power, sim._running, sim._massp, sim._env, sim.model, sim._scr, xdot)
    return sim._scr.thrust[: sim.n_engines].copy()


def test_engine_out_yaws_towards_the_dead_engine_by_thrust_times_arm() -> None:
    """Oracle: first principles.  Losing the left engine of the twin removes its thrust T and adds
    its windmilling drag D = qbar * A_wm, both acting at the engine's lateral arm y: the yawing
    moment changes by -(T + D) |y| (nose left, towards the dead engine); roll and pitch do not change
    from thrust along x at zero rates except through the engine's height (pitch only)."""
    sim = Simulation("c310")
    assert sim.signals()["alt_msl_m"] > 0
    t_left = _thrust(sim)[0]
    m0 = _moments(sim)
    qbar = sim.signals()["qbar_pa"]
    sim.fail({"id": "engine.1", "mode": "flameout"})
    m1 = _moments(sim)
    e = sim.profile.engines[0]
    arm = abs(e.position_m[1] - sim._massp[M_CG + 1])  # engine y minus CG y
    drag = qbar * e.windmill_drag_area_m2
    assert t_left > 500.0 and drag > 0.0
    assert m1[2] - m0[2] == pytest.approx(-(t_left + drag) * arm, rel=1e-9)
    assert m1[0] - m0[0] == pytest.approx(0.0, abs=1e-6 * abs(m0[2] - m1[2]) + 1e-6)
    assert sim.signals()["thrust_1_n"] == 0.0 and sim.signals()["thrust_2_n"] > 500.0


def test_partial_power_loss_scales_the_thrust() -> None:
    """Oracle: definition: a 40 % power loss leaves 60 % of the engine's thrust at the same state."""
    sim = Simulation("c310")
    t0 = _thrust(sim)
    sim.fail({"id": "engine.2", "mode": "power_loss", "percent": 40.0})
    t1 = _thrust(sim)
    assert t1[1] == pytest.approx(0.6 * t0[1], rel=1e-12)
    assert t1[0] == pytest.approx(t0[0], rel=1e-12)


def _lift(sim: Simulation) -> float:
    """Aerodynamic lift increment source: the body-z force (N, up positive) at the current state."""
    from sim_core.aircraft.model import A_FZ

    xdot = np.zeros_like(sim._x)
    derivatives(sim._x, sim.mode, sim._surf, sim._power, sim._running, sim._massp, sim._env, sim.model, sim._scr, xdot)
    return -float(sim._scr.aux[A_FZ])


def test_split_elevator_makes_the_rolling_moment_of_half_a_tail() -> None:
    """Oracle: first principles.  Deflecting the whole elevator by d (trailing edge down) adds the
    tail lift dL (the body-z force change).  With the left half alone at trim + d, half of that
    lift acts at the left half's centroid y_t = 4/(3 pi) b_t/2 (elliptic loading): the rolling
    moment is +dL/2 * y_t (lift up on the left rolls right), and the pitching moment is that of the
    mean deflection d/2.  Tolerance 3 %: the gain is linearised at the trim, the tables are not
    linear over 4 deg."""
    sim = Simulation("f16")
    d = math.radians(4.0)
    m0, l0 = _moments(sim), _lift(sim)
    surf0 = sim._surf.copy()
    sim._surf[S_ELEVATOR] = surf0[S_ELEVATOR] + d / 2.0  # the whole elevator at the mean deflection
    m_half = _moments(sim)
    sim._surf[S_ELEVATOR] = surf0[S_ELEVATOR] + d
    d_lift = _lift(sim) - l0
    sim._surf[:] = surf0
    sim.fail({"id": "elevator.left", "mode": "jam", "position_rad": float(surf0[S_ELEVATOR] + d)})
    m_split = _moments(sim)
    y_t = 4.0 / (3.0 * math.pi) * sim.profile.geometry.htail_span_m / 2.0
    assert d_lift > 0.0  # trailing edge down: more tail lift
    assert m_split[0] - m0[0] == pytest.approx(0.5 * d_lift * y_t, rel=0.03)
    assert m_split[0] - m0[0] > 0.0  # left half trailing edge down: rolls right
    assert m_split[1] - m0[1] == pytest.approx(m_half[1] - m0[1], rel=1e-6)


def test_a_jammed_surface_holds_its_position_against_full_stick() -> None:
    """Oracle: definition: a jammed elevator stays where it jammed whatever the pilot commands;
    the healthy one moves to its travel limit."""
    sim = Simulation("navion")
    jam = sim.signals()["elevator_rad"]
    sim.fail({"id": "elevator", "mode": "jam"})
    sim.set_pilot(stick_pitch=1.0)
    rows = sim.advance(240, record_every=1)
    el = rows[:, sim.signal_names.index("elevator_rad")]
    assert np.all(el == jam)
    healthy = Simulation("navion")
    healthy.set_pilot(stick_pitch=1.0)
    healthy.advance(240)
    assert abs(healthy.signals()["elevator_rad"] - jam) > math.radians(5.0)


def test_hardover_runs_at_the_actuator_rate_to_the_limit() -> None:
    """Oracle: the actuator model: a hard-over rudder moves at its rate limit and stops at its
    travel limit."""
    sim = Simulation("c310")
    s = sim.profile.surfaces["rudder"]
    sim.fail({"id": "rudder", "mode": "hardover", "direction": 1})
    rows = sim.advance(240, record_every=1)
    rud = rows[:, sim.signal_names.index("rudder_rad")]
    assert rud[-1] == pytest.approx(s.max_rad)
    assert np.max(np.diff(rud)) <= s.rate_radps * sim.dt * (1 + 1e-9)


def test_loss_of_effectiveness_halves_the_aileron_rolling_moment() -> None:
    """Oracle: linear aerodynamics (Navion derivatives): with 50 % effectiveness the aileron's
    rolling moment at the same deflection is half."""
    sim = Simulation("navion")
    m0 = _moments(sim)
    sim._surf[S_AILERON] += math.radians(5.0)
    full = _moments(sim)[0] - m0[0]
    sim.fail({"id": "aileron", "mode": "loss_of_effectiveness", "percent": 50.0})
    half = _moments(sim)[0] - m0[0]
    assert abs(full) > 100.0
    assert half == pytest.approx(0.5 * full, rel=1e-3)


def test_runaway_trim_runs_at_its_rate() -> None:
    """Oracle: definition: the trim moves at rate * time (until its travel limit)."""
    sim = Simulation("navion")
    t0 = sim.signals()["elevator_trim_rad"]
    sim.fail({"id": "elevator", "mode": "runaway_trim", "rate_radps": 0.01})
    sim.advance(120)
    assert sim.signals()["elevator_trim_rad"] - t0 == pytest.approx(0.01 * 1.0, rel=0.02)


def _st_venant_cas(qc: float) -> float:
    """CAS from impact pressure, subsonic (St Venant / the Bernoulli compressible relation)."""
    return A_SL * math.sqrt(5.0 * ((qc / P_SL + 1.0) ** (2.0 / 7.0) - 1.0))


def test_blocked_pitot_makes_the_airspeed_indicator_an_altimeter() -> None:
    """Oracle: the pitot-static relation: with the total pressure frozen at pt0, the indicator
    shows CAS(pt0 - ps) with the ambient static pressure ps, so in a climb (ps falling) it rises
    while the true CAS does not; the true signals stay untouched."""
    sim = Simulation("c310", Scenario(initial=InitialCondition(gamma_rad=math.radians(3.0), tas_mps=60.0, alt_m=1000.0)))
    s0 = sim.signals()
    pt0 = s0["pressure_pa"] + (P_SL * ((1 + 0.2 * (s0["cas_mps"] / A_SL) ** 2) ** 3.5 - 1))
    sim.fail({"id": "pitot", "mode": "blocked"})
    rows = sim.advance(30 * 120, record_every=120)
    n = sim.signal_names
    ias, cas, ps = (rows[:, n.index(k)] for k in ("ias_ind_mps", "cas_mps", "pressure_pa"))
    alt = rows[:, n.index("alt_msl_m")]
    assert alt[-1] - alt[0] > 50.0  # it climbed
    assert ias[-1] - ias[0] > 2.0  # the indicator rose
    assert abs(cas[-1] - cas[0]) < 2.0
    # pt0 from the healthy indication at the start: CAS is defined at sea level, so
    # qc = P_SL ((1 + 0.2 (cas/a0)^2)^3.5 - 1) subsonic
    pt_start = s0["pressure_pa"] + P_SL * ((1 + 0.2 * (s0["cas_mps"] / A_SL) ** 2) ** 3.5 - 1)
    for k in (0, len(ias) - 1):
        assert ias[k] == pytest.approx(_st_venant_cas(pt_start - ps[k]), rel=2e-3)
    assert pt0 == pytest.approx(pt_start)


def test_blocked_static_freezes_the_altimeter_and_vsi() -> None:
    """Oracle: definition: with the static port blocked the altimeter keeps its reading and the
    vertical-speed indicator shows zero, while the true altitude changes."""
    sim = Simulation("c310", Scenario(initial=InitialCondition(gamma_rad=math.radians(3.0), tas_mps=60.0, alt_m=1000.0)))
    a0 = sim.signals()["alt_ind_m"]
    sim.fail({"id": "static", "mode": "blocked"})
    sim.advance(1200)
    s = sim.signals()
    assert s["alt_ind_m"] == a0 and s["vs_ind_mps"] == 0.0
    assert s["alt_msl_m"] - a0 > 20.0


def test_attitude_and_heading_freeze_and_drift() -> None:
    """Oracle: definition: a frozen indication keeps its value; a drifting one moves at its rate."""
    sim = Simulation("navion")
    sim.fail({"id": "heading", "mode": "drift", "rate_radps": 0.01})
    sim.fail({"id": "attitude", "mode": "frozen"})
    phi0 = sim.signals()["phi_ind_rad"]
    sim.set_pilot(stick_roll=0.3)
    sim.advance(240)
    s = sim.signals()
    assert s["phi_ind_rad"] == phi0 and abs(s["phi_rad"] - phi0) > math.radians(2.0)
    assert (s["psi_ind_rad"] - s["psi_rad"]) % (2 * math.pi) == pytest.approx(0.02, abs=1e-3)


def test_triggers_at_time_crossing_until_and_random() -> None:
    """Oracle: the trigger definitions: an at-time failure fires on the first step at or after its
    time; a rising altitude crossing fires when the altitude passes the value; until ends it (the
    engine gives thrust again); a seeded random trigger fires at the same time on every run."""
    scen = Scenario(initial=InitialCondition(gamma_rad=math.radians(3.0), tas_mps=60.0, alt_m=1000.0))
    sim = Simulation("c310", scen)
    alt0 = sim.signals()["alt_msl_m"]
    sim.fail({"id": "engine.1", "mode": "flameout", "at_s": 1.0, "until_s": 2.0})
    sim.fail({"id": "pitot", "mode": "blocked", "signal": "alt_msl_m", "value": alt0 + 5.0})
    sim.advance(115)
    assert not sim.failures.active
    sim.advance(10)
    assert "engine.1" in sim.failures.active and sim.signals()["thrust_1_n"] == 0.0
    sim.advance(125)
    assert "engine.1" not in sim.failures.active and sim.signals()["thrust_1_n"] > 0.0
    sim.advance(1200)
    ev = [e for e in sim.pop_events() if e["kind"] == "failure_active"]
    assert [e["failure"]["id"] for e in ev] == ["engine.1", "pitot"]
    assert ev[0]["t_s"] == pytest.approx(1.0, abs=sim.dt)
    fired = []
    for _ in range(2):
        s2 = Simulation("navion")
        s2.fail({"id": "rudder", "mode": "float", "mtbf_s": 5.0, "seed": 7})
        s2.advance(4000)
        fired.append(s2.failures.active["rudder"].on_s)
    assert fired[0] == fired[1]


def test_scenario_failures_and_bad_specs() -> None:
    """Oracle: the strict-input rule: unknown ids, modes, keys and out-of-range values are refused
    with a message naming them."""
    sim = Simulation("navion")
    known = sim.failure_defs
    assert "engine.1" in known and "elevator.left" not in known  # the Navion profile has no tail geometry
    for bad, words in (
        ({"id": "engine.3", "mode": "flameout"}, "engine.3"),
        ({"id": "engine.1", "mode": "explode"}, "mode"),
        ({"id": "engine.1", "mode": "power_loss", "percent": 150}, "percent"),
        ({"id": "engine.1", "mode": "flameout", "colour": 1}, "colour"),
        ({"id": "engine.1", "mode": "flameout", "at_s": 5, "until_s": 2}, "until_s"),
        ({"id": "engine.1", "mode": "flameout", "at_s": 5, "after_s": 2}, "one start"),
    ):
        with pytest.raises(FailureError, match=words):
            failure_from_mapping(bad, known)
    n_before = len(sim.failures.armed)
    with pytest.raises(FailureError):
        sim.fail({"id": "engine.1", "mode": "power_loss", "percent": -1})
    assert len(sim.failures.armed) == n_before
    scen = Scenario(failures=(({"id": "nope", "mode": "jam"}, "failures[0]"),), path="card.toml")
    with pytest.raises(ScenarioError, match=r"card.toml: failures\[0\].id"):
        Simulation("navion", scen)


def test_snapshot_restores_failures() -> None:
    """Oracle: determinism: a snapshot taken with a failure armed replays the same activation."""
    sim = Simulation("navion")
    sim.fail({"id": "engine.1", "mode": "flameout", "at_s": 0.5})
    snap = sim.snapshot()
    a = sim.advance(120, record_every=1)
    sim.restore(snap)
    b = sim.advance(120, record_every=1)
    np.testing.assert_array_equal(a, b)
    assert "engine.1" in sim.failures.active


def test_failure_edge_cases_found_in_review() -> None:
    """Oracle: the trigger and combination rules of docs/failures.md: a crossing armed late
    compares only values seen since arming; both halves of a surface cannot be failed at once; an
    end before the start is refused; a time on a step boundary fires at that step; a trim is
    refused while a surface is jammed; a stuck lever shows in the signals; random failures without
    a seed do not fire together; every arming is an event."""
    sim = Simulation("c310")
    sim.set_throttle(1.0)
    sim.advance(600)  # accelerating: tas rises well above its start
    tas = sim.signals()["tas_mps"]
    sim.fail({"id": "engine.1", "mode": "flameout", "signal": "tas_mps", "value": tas - 1.0})
    sim.advance(10)
    assert not sim.failures.active  # it was already above: no crossing since arming
    sim.clear_failures()
    sim.fail({"id": "elevator.left", "mode": "jam"})
    with pytest.raises(FailureError, match="cannot be combined"):
        sim.fail({"id": "elevator.right", "mode": "jam"})
    with pytest.raises(FailureError, match="cannot be combined"):
        sim.fail({"id": "elevator", "mode": "float"})
    sim.clear_failures()
    with pytest.raises(FailureError, match="after its end"):
        sim.fail({"id": "rudder", "mode": "jam", "after_s": 5.0, "until_s": sim.time_s + 1.0})
    t_fire = round(sim.time_s + 3.7, 6)
    sim.fail({"id": "pitot", "mode": "blocked", "at_s": t_fire})
    sim.pop_events()
    sim.advance(500)
    fired = [e for e in sim.pop_events() if e["kind"] == "failure_active"]
    assert fired and abs(fired[0]["t_s"] - t_fire) < 0.5 * sim.dt
    sim.fail({"id": "elevator", "mode": "jam"})
    from sim_core.analysis.trim import TrimTarget
    from sim_core.errors import SimError

    with pytest.raises(SimError, match="cannot trim"):
        sim.trim(TrimTarget(tas_mps=80.0, alt_m=1500.0))
    sim.clear_failures()
    sim.fail({"id": "engine.2", "mode": "stuck_throttle", "position": 0.3})
    sim.set_throttle(0.9)
    assert sim.signals()["throttle_2"] == pytest.approx(0.3) and sim.signals()["throttle_1"] == pytest.approx(0.9)
    sim.clear_failures()
    sim.pop_events()
    sim.fail({"id": "rudder", "mode": "float", "mtbf_s": 100.0})
    sim.fail({"id": "aileron", "mode": "float", "mtbf_s": 100.0})
    armed = [e for e in sim.pop_events() if e["kind"] == "failure_armed"]
    assert len(armed) == 2
    times = [a.fire_s for a in sim.failures.armed]
    assert times[0] != times[1]


def test_runaway_trim_does_not_depend_on_how_the_run_is_chunked() -> None:
    """Oracle: determinism: a runaway trim that ends inside one advance() call leaves the same
    trajectory as the same steps taken one at a time (before the fix, the commands snapped back
    to the old trim: a 0.3 rad pitch difference after 3 s)."""
    runs = []
    for chunks in ((360,), (1,) * 360):
        sim = Simulation("navion")
        sim.fail({"id": "elevator", "mode": "runaway_trim", "rate_radps": 0.02, "for_s": 1.0})
        rows = [sim.advance(n, record_every=1) for n in chunks]
        runs.append(np.vstack(rows))
    np.testing.assert_allclose(runs[0], runs[1], rtol=1e-9, atol=1e-12)  # the same up to rounding


def test_failure_numbers_go_on_after_a_snapshot_recall() -> None:
    """Oracle: docs/failures.md: a failure number names one failure for the session; a failure
    armed after recalling a snapshot taken before uid 1 and 2 were armed gets 3, never 1 again."""
    sim = Simulation("navion")
    snap = sim.snapshot()
    first = sim.fail({"id": "engine.1", "mode": "flameout", "at_s": 100.0})
    second = sim.fail({"id": "rudder", "mode": "jam"})
    sim.restore(snap)
    assert not sim.failures.armed and not sim.failures.active  # the snapshot's failures: none
    third = sim.fail({"id": "engine.1", "mode": "flameout", "at_s": 100.0})
    assert (first, second, third) == (1, 2, 3)


def _active(sim: Simulation) -> dict[str, dict[str, object]]:
    return {str(e["id"]): e for e in sim.failure_listing()["active"]}


def test_position_rad_is_where_the_failed_surface_is() -> None:
    """Oracle: the mode definitions of docs/failures.md: a jam holds its position, so it lists
    that; a hardover runs to its travel limit and a floating surface trails at neutral, so each
    lists the surface's position now (rudder_rad, aileron_rad), which after 2 s is the limit
    (the rate limit brings it there in well under 2 s) and zero, not where they were at the onset;
    a loss of effectiveness and a runaway trim hold no position, so they list none."""
    sim = Simulation("c310")
    s = sim.signals
    sim.set_pilot(stick_roll=0.6)
    sim.advance(120)
    onset_aileron = s()["aileron_rad"]
    assert abs(onset_aileron) > math.radians(2.0)
    sim.fail({"id": "elevator", "mode": "jam", "position_rad": 0.02})
    sim.fail({"id": "rudder", "mode": "hardover", "direction": 1})
    sim.fail({"id": "aileron", "mode": "float"})
    sim.advance(240)
    listing = _active(sim)
    assert listing["elevator"]["position_rad"] == pytest.approx(0.02)
    assert listing["rudder"]["position_rad"] == s()["rudder_rad"] == pytest.approx(sim.profile.surfaces["rudder"].max_rad)
    assert listing["aileron"]["position_rad"] == s()["aileron_rad"] == pytest.approx(0.0, abs=1e-9)
    other = Simulation("c310")
    other.fail({"id": "elevator", "mode": "loss_of_effectiveness", "percent": 50.0})
    other.fail({"id": "rudder", "mode": "runaway_trim", "rate_radps": 0.01})
    other.advance(60)
    assert [("position_rad" in e) for e in _active(other).values()] == [False, False]


def test_a_failure_kept_over_a_reset_says_so_and_does_not_fire_again() -> None:
    """Oracle: docs/protocol.md (a failure a reset kept active): its event is a failure_active
    with why = kept and the text "<id> <mode> kept over the reset", at the reset's time 0; it is
    still active afterwards under its own number."""
    sim = Simulation("c310")
    uid = sim.fail({"id": "engine.1", "mode": "flameout"})
    sim.advance(60)
    sim.pop_events()
    sim.reset(keep=("failures",))
    (kept,) = [e for e in sim.pop_events() if e["kind"] == "failure_active"]
    assert (kept["why"], kept["text"], kept["t_s"], kept["uid"]) == ("kept", "engine.1 flameout kept over the reset", 0.0, uid)
    assert sim.failures.active["engine.1"].uid == uid
