"""The link's other sans-I/O parts, without sockets and with a fake clock: the read-back
confirmation of writes (what lands, what is sent again, the error naming what did not), visual
mode's messages, and the derived signals."""

from __future__ import annotations

import math

import pytest

from sim_core.environment.earth import north_east_from_lat_lon
from xplane.catalogue import load_catalogue
from xplane.derived import derive
from xplane.messages import Dref, Vehx
from xplane.visual_mode import REFRESH_S, RELEASE_REPEATS, VisualMode
from xplane.writes import BURST, WriteCheck, bursts


def check(drefs: list[Dref], *, timeout_s: float = 0.5) -> WriteCheck:
    """The paths written get the read-back indexes 1, 2, ... in their order."""
    indexes = {p: k + 1 for k, p in enumerate(dict.fromkeys(d.dataref for d in drefs))}
    return WriteCheck(drefs, indexes, rel_tol=1e-3, abs_tol=1e-3, t_sent=0.0, timeout_s=timeout_s, slack_s=0.0)


# ------------------------------------------------------------------------------------- writes
def test_a_write_lands_when_its_read_back_is_within_tolerance() -> None:
    """Oracle: the note section 1 (X-Plane acknowledges nothing: read back with RREF) and the
    tolerance abs_tol + rel_tol |value| = 0.001 + 0.001 x 100 = 0.101 for a write of 100."""
    c = check([Dref(value=100.0, dataref="a"), Dref(value=0.0, dataref="b")])
    c.observe(1, 100.2)
    assert c.step(0.1) == "wait"
    c.observe(1, 100.1)
    c.observe(2, 0.0005)
    assert c.done and c.step(0.1) == "finished" and c.failure(version=12) is None


def test_writes_without_any_reply_are_sent_once_more_then_named() -> None:
    """Oracle: UDP may lose a DREF or its read-back (the note section 1): at the deadline the writes
    with no reply at all are sent once more (and a read-only one, answered with its old value, is
    not); after another timeout the error names each write that did not land, with why."""
    c = check([Dref(value=1.0, dataref="lost"), Dref(value=5.0, dataref="sim/read_only"), Dref(value=2.0, dataref="ok")])
    c.observe(2, 3.0)
    c.observe(3, 2.0)
    assert c.step(0.49) == "wait"
    assert c.step(0.5) == "resend" and [d.dataref for d in c.unanswered()] == ["lost"]
    assert c.step(0.99) == "wait" and c.step(1.01) == "finished"
    err = c.failure(version=11)
    assert err is not None
    assert str(err) == (
        "X-Plane did not take 2 of 3 writes: lost = 1: no reply in 0.5 s (not a dataref X-Plane 11 knows?); "
        "sim/read_only = 5: reads back 3 (read-only, or not a dataref X-Plane 11 knows?)"
    )


def test_the_last_write_to_a_path_is_the_one_expected() -> None:
    """Oracle: DREF semantics (a later write overwrites an earlier one): two writes to one path
    expect the second value."""
    c = check([Dref(value=1.0, dataref="a"), Dref(value=2.0, dataref="a")])
    c.observe(1, 1.0)
    assert not c.done
    c.observe(1, 2.0)
    assert c.done


def test_drefs_go_in_bursts() -> None:
    """Oracle: writes.py (a hundred datagrams at once overflow a socket buffer): 45 DREFs are
    bursts of 20, 20 and 5, in order."""
    drefs = [Dref(value=float(k), dataref=f"p{k}") for k in range(45)]
    assert [len(b) for b in bursts(drefs)] == [BURST, BURST, 5] and [d for b in bursts(drefs) for d in b] == drefs


# -------------------------------------------------------------------------------- visual mode
def test_visual_mode_messages() -> None:
    """Oracle: the note sections 5.1 and 8 (override_planepath[0] = 1 turns X-Plane's flight model
    off, VEHX places the aircraft with its true heading in 0..360 deg, 0 gives the physics back) and
    the catalogue's surface datarefs (degrees; the rudder's sign flipped): surfaces at most at their
    rate and only when they change, everything again each second, the release said three times."""
    cat = load_catalogue(12)
    v = VisualMode(cat, surface_rate_hz=10.0, now=0.0)
    planepath, surfaces = cat.aux_path("override_planepath"), cat.aux_path("override_control_surfaces")
    assert [(m.dataref, m.value) for m in v.start() if isinstance(m, Dref)] == [(planepath, 1.0), (surfaces, 1.0)]
    pose = dict(lat_deg=1.0, lon_deg=2.0, elev_msl_m=300.0, psi_deg=-90.0, theta_deg=3.0, phi_deg=-4.0)
    out = v.pose(0.05, **pose, surfaces={"rudder_rad": math.radians(2.0)})
    assert isinstance(out[0], Vehx) and out[0].psi_true_deg == 270.0 and out[0].ele_msl_m == 300.0
    rudder = cat.signal("rudder_rad").path
    assert [(m.dataref, m.value) for m in out[1:] if isinstance(m, Dref)] == [(rudder, pytest.approx(-2.0))]
    assert len(v.pose(0.1, **pose, surfaces={"rudder_rad": math.radians(5.0)})) == 1  # within 1/10 s: no surfaces
    assert len(v.pose(0.2, **pose, surfaces={"rudder_rad": math.radians(2.0)})) == 1  # unchanged: not sent
    again = v.pose(REFRESH_S + 0.1, **pose, surfaces={"rudder_rad": math.radians(2.0)})
    assert {m.dataref for m in again if isinstance(m, Dref)} == {planepath, surfaces, rudder}
    release = v.stop()
    assert [(m.dataref, m.value) for m in release if isinstance(m, Dref)] == [(surfaces, 0.0), (planepath, 0.0)] * RELEASE_REPEATS
    assert v.stop() == [] and not v.active


# ----------------------------------------------------------------------------------- derived
def test_derived_signals() -> None:
    """Oracle: the definitions (EAS = TAS sqrt(rho / 1.225), q = rho V^2 / 2, track = atan2(v_east,
    v_north) with OpenGL z south, gamma = atan2(v_up, v_horizontal)) and sim_core's WGS-84 local
    tangent plane for north/east."""
    values = {"tas_mps": 100.0, "rho_kgpm3": 0.9, "lat_deg": 45.01, "lon_deg": 7.02}
    aux = {"local_vx_mps": 30.0, "local_vy_mps": -5.0, "local_vz_mps": -40.0, "engine_count": 2.0}
    derive(values, aux, {"eas_mps", "qbar_pa", "track_rad", "gamma_rad"}, (45.0, 7.0))
    assert values["eas_mps"] == pytest.approx(100.0 * math.sqrt(0.9 / 1.225)) and values["qbar_pa"] == pytest.approx(4500.0)
    assert values["track_rad"] == pytest.approx(math.atan2(30.0, 40.0)) and values["gamma_rad"] == pytest.approx(math.atan2(-5.0, 50.0))
    n, e = north_east_from_lat_lon(math.radians(45.0), math.radians(7.0), math.radians(45.01), math.radians(7.02))
    assert (values["north_m"], values["east_m"]) == (n, e) and 1000.0 < n < 1200.0 and values["n_engines"] == 2.0
