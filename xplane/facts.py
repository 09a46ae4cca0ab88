"""Facts about X-Plane that the codec, the catalogues and the link rely on: ONE place, each with
its source and status, so that a fact is corrected here and nowhere else.

``status`` is ``"sourced"`` (stated by a source we read, or shown by a real datagram in
``tests/xplane/vectors``) or ``"UNVERIFIED"`` (inferred, assumed, or stated only by a source that
disagrees with another; check it against a real X-Plane).  Source tags S1..S11 are the sources of
:data:`SOURCES`, with the topic in brackets ([1] transport, [2] messages, [3] DATA rows, [4] version
differences, [5] datarefs, [8] driving X-Plane's display without its physics); "DR10.41" is X-Plane
10.41's DataRefs.txt ("2 1041", der-On/X-Plane-Dataref-Search@5649777); "vector:NAME" is a test
vector.

The dataref catalogues (``xplane/datarefs/*.toml``) refer to these facts by key: a value written
``"fact:KEY"`` there is replaced by the fact's value when the catalogue is loaded, and an entry's
``facts = [...]`` list names the facts it relies on.  ``docs/xplane.md`` lists the UNVERIFIED ones
(a test checks that it lists every one).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Literal

from xplane.errors import XPlaneError

Status = Literal["sourced", "UNVERIFIED"]
VERSIONS: tuple[int, ...] = (10, 11, 12)

SOURCES: dict[str, str] = {
    "S1": "Laminar Research, 'Exchanging Data with X-Plane.rtfd' (X-Plane 12 edition; 'Sending Data to X-Plane.rtfd' "
    "in X-Plane 10/11), Instructions/X-Plane SPECS from Austin/",
    "S2": "Avacee/XPlane-Wireshark-Dissector-C, packet-xplane.c (b636e4e): packet lengths, offsets, the DATA index table",
    "S3": "XPPython3 documentation, 'Standalone Python & UDP' (xppython3.readthedocs.io/en/latest/development/udp/)",
    "S4": "charlylima/XPlaneUDP, XPlaneUdp.py (commits 3f44585 and 81fcd81)",
    "S5": "ArduPilot, libraries/SITL/SIM_XPlane.cpp and .h",
    "S6": "nasa/XPlaneConnect (11a5f35): xpcPlugin/MessageHandlers.cpp, DataManager.cpp, Python3/src/xpc/__init__.py",
    "S7": "X-Plane DataRefs.txt: 12.1.0 ('2 1210'), 10.41 ('2 1041'), and an X-Plane 11 list of names",
    "S8": "X-Plane SDK, 'Positioning Aircraft in X-Plane' (developer.x-plane.com/article/movingtheplane/) and the SDK "
    "wiki pages sim/operation/override/override_planepath and sim/flightmodel/position/q",
    "S9": "sisl/XPlaneConnectX, Python3/XPlaneConnectX.py (2024)",
    "S10": "leleopard/pyXPUDPServer, pyxpudpserver/XPlaneUDPServer.py (2024)",
    "S11": "X-Plane SDK, 'X-Plane Web API' (developer.x-plane.com/article/x-plane-web-api), X-Plane >= 12.1.1",
}
"""The sources the facts' tags name."""


@dataclass(frozen=True)
class Fact:
    key: str
    value: Any
    status: Status
    source: str
    statement: str


_FACTS: list[Fact] = [
    # --- header fifth byte of what X-Plane sends (we always send NUL; on input byte 5 is ignored) ---
    Fact("header_byte.RREF.10", b"O", "sourced", "S4 commit 81fcd81 [1]", "XP10 RREF replies start 'RREFO'"),
    Fact("header_byte.RREF.11", b",", "sourced", "S4 commit 3f44585 [1]", "XP11 RREF replies start 'RREF,'"),
    Fact(
        "header_byte.RREF.12",
        b",",
        "sourced",
        "vector:rref_reply_xp1211_xdevsoft (the note [4] had it UNVERIFIED)",
        "XP12 RREF replies start 'RREF,' (seen from 12.1.1)",
    ),
    Fact("header_byte.DATA.10", b"@", "sourced", "S4 example [1]; vector:data_xp10_amerigo_row20", "XP10 DATA output starts 'DATA@'"),
    Fact("header_byte.DATA.11", b"*", "sourced", "vector:data_xp11_olithissen_* [1]", "XP11 DATA output starts 'DATA*'"),
    Fact(
        "header_byte.DATA.12",
        b"*",
        "UNVERIFIED",
        "note [10]; only vector:data_xp11plus_cmabreu_row20x4 (hand-assembled, '11 or 12')",
        "XP12 DATA output starts 'DATA*' like XP11",
    ),
    Fact("header_byte.DREF.10", b"+", "UNVERIFIED", "assumed from the XP11 dump", "XP10 dataref output (DREF) starts 'DREF+'"),
    Fact("header_byte.DREF.11", b"+", "sourced", "vector:drefplus_xp11_wpiekarski_dump_*", "XP11 dataref output starts 'DREF+'"),
    Fact("header_byte.DREF.12", b"+", "UNVERIFIED", "assumed from the XP11 dump", "XP12 dataref output starts 'DREF+'"),
    Fact("header_byte.RPOS.10", b"4", "UNVERIFIED", "S3 states it for 11.55 only", "XP10 RPOS replies start 'RPOS4'"),
    Fact("header_byte.RPOS.11", b"4", "sourced", "S3 (11.55) [1]", "XP11 RPOS replies start 'RPOS4'"),
    Fact("header_byte.RPOS.12", b"4", "UNVERIFIED", "S3 states it for 11.55 only; S9 skips 5 bytes", "XP12 RPOS replies start 'RPOS4'"),
    Fact("header_byte.BECN.10", b"\0", "sourced", "S4 [1]", "beacons start 'BECN' + NUL"),
    Fact("header_byte.BECN.11", b"\0", "sourced", "S4 [1]", "beacons start 'BECN' + NUL"),
    Fact("header_byte.BECN.12", b"\0", "sourced", "S4 (checks minor <= 2, i.e. 11.50+/12) [1]", "beacons start 'BECN' + NUL"),
    # --- transport ---
    Fact("receive_port", 49000, "sourced", "S1 [1]", "X-Plane receives on UDP 49000 unless changed; take the port from the beacon"),
    Fact("beacon_group", "239.255.1.1", "sourced", "S1, S4 [1]", "beacon multicast group"),
    Fact("beacon_port.10", 49000, "sourced", "S4 commit 81fcd81 [1]", "XP10 beacon multicast port"),
    Fact("beacon_port.11", 49707, "sourced", "S4 [1]", "XP11 beacon multicast port"),
    Fact("beacon_port.12", 49707, "sourced", "S4 [1]", "XP12 beacon multicast port"),
    Fact("beacon_period_s", 1.0, "UNVERIFIED", "note [9]: not documented", "X-Plane multicasts its beacon about once a second"),
    Fact("max_rref_pairs", 183, "sourced", "S1, S4 [1]", "X-Plane packs at most 183 (index, value) pairs in one RREF reply"),
    Fact("max_rref_requests_per_frame", 148, "sourced", "S1 [1]", "X-Plane queues about 148 RREF requests per frame"),
    Fact("rref_batch", (100, 0.1), "sourced", "S1 (S4 uses 0.2 s) [1]", "send RREF requests in batches of 100, 100 ms apart"),
    Fact(
        "rref_same_key_replaces", True, "UNVERIFIED", "note [9]", "a new path on an existing (client, index) replaces the old subscription"
    ),
    Fact(
        "rref_keyed_by_port",
        True,
        "UNVERIFIED",
        "note [10]: S1 says 'for one receiver IP'",
        "RREF subscriptions are keyed by sender address and port",
    ),
    Fact(
        "rref_unknown_dataref", None, "UNVERIFIED", "note [10]", "what X-Plane answers to an RREF for an unknown dataref (nothing, or 0.0)"
    ),
    Fact(
        "data_row16_xp12_pqr_degps",
        True,
        "sourced",
        "S5; PX4 PR 27472 [3]",
        "DATA row 16 is P, Q, R in deg/s on XP12, Q, P, R in rad/s before",
    ),
    Fact("web_api_port", 8086, "UNVERIFIED", "S11 via third-party code [8]", "default port of the XP 12.1.1+ Web API"),
    # --- visual mode ---
    Fact(
        "vehx_on_xp10",
        None,
        "UNVERIFIED",
        "note [2]: XP11 removed VEH1/VEHA 'use VEHX'",
        "whether XP10 accepts VEHX at all (XP10's visual message was VEH1, whose layout is also unverified)",
    ),
    Fact("xp10_veh1_layout", None, "UNVERIFIED", "note [2], [10]", "the byte layout of XP10's VEH1 (not implemented)"),
    Fact("vehx_sets_override_planepath", True, "UNVERIFIED", "note [8], [9]", "VEHX for p=0 sets override_planepath[0]"),
    Fact(
        "release_physics_by_override_planepath",
        True,
        "UNVERIFIED",
        "note [8]",
        "DREF override_planepath[0] = 0 hands the aircraft back to X-Plane's flight model after VEHX",
    ),
    Fact("vehx_while_paused", None, "UNVERIFIED", "note [8]", "whether VEHX moves a paused sim (do not pause in visual mode)"),
    Fact(
        "surface_drefs_under_vehx",
        True,
        "UNVERIFIED",
        "note [8]",
        "surface deflection DREFs (with override_control_surfaces) animate the aircraft while VEHX has physics off",
    ),
    # --- failures ---
    Fact(
        "failure_value_failed",
        6,
        "UNVERIFIED",
        "note [5.7]: a FlyWithLua comment; plugins agree; Laminar's text not seen",
        "failure_enum 6 = inoperative now",
    ),
    Fact(
        "failure_value_ok",
        0,
        "UNVERIFIED",
        "note [5.7]: a FlyWithLua comment; plugins agree; Laminar's text not seen",
        "failure_enum 0 = always working",
    ),
    Fact(
        "xp10_flap_act_is_jam", True, "UNVERIFIED", "DR10.41 'Flap Actuator' (no more said)", "rel_flap_act stops the flaps where they are"
    ),
    Fact(
        "xp10_fc_flp_is_split_jam",
        True,
        "UNVERIFIED",
        "DR10.41 'Left flap activate' / 'Right Flap activate'",
        "rel_fc_L_flp / rel_fc_R_flp stop that side's flap (an asymmetric flap)",
    ),
    Fact(
        "fcon_lock_is_jam",
        True,
        "sourced",
        "note [5.7]: '_lock' = 'locked at current position'",
        "XP12 rel_fcon_*_lock holds the surface where it is",
    ),
    Fact(
        "fcon_mxdn_is_te_down",
        True,
        "UNVERIFIED",
        "from the names; the 12.1 '_gone' descriptions are shifted by one line [5.7]",
        "XP12 rel_fcon_*_mxdn / _mxup drive the surface to its trailing-edge-down / -up limit",
    ),
    Fact(
        "fcon_cntr_is_neutral", True, "UNVERIFIED", "from the name", "XP12 rel_fcon_*_cntr holds the surface at its neutral (zero) position"
    ),
    Fact(
        "failed_gyro_freezes",
        True,
        "UNVERIFIED",
        "DR10.41 names only",
        "a failed rel_ss_ahz / rel_ss_dgy freezes the pilot's indicator (rather than tumbling it)",
    ),
    # --- signs and units of readings ---
    Fact(
        "surface_def_unit",
        "deg",
        "UNVERIFIED",
        "DR10.41 states 'positive is trailing-edge down' for flightmodel2/wing/*_deg only",
        "flightmodel/controls/*_elv1def, *ail1def, *fla1def are degrees, + trailing edge down",
    ),
    Fact(
        "rudder_def_unit",
        "-deg",
        "UNVERIFIED",
        "DR10.41 states 'positive is trailing-edge right' for flightmodel2/wing/rudder1_deg only",
        "flightmodel/controls/vstab1_rud1def is degrees, + trailing edge right (ours: + left, hence '-deg')",
    ),
    Fact(
        "visual_mirror_surfaces",
        (
            ("aileron_rad", "sim/flightmodel/controls/lail1def", -1.0),
            ("elevator_rad", "sim/flightmodel/controls/hstab2_elv1def", 1.0),
            ("flap_rad", "sim/flightmodel/controls/wing1r_fla1def", 1.0),
        ),
        "UNVERIFIED",
        "the flightmodel/controls naming pattern of the catalogue's rail1def / hstab1_elv1def / wing1l_fla1def",
        "the other side's surface datarefs for the visual-mode animation, with the sign relative to the catalogue's side",
    ),
    Fact(
        "beta_unit",
        "-deg",
        "UNVERIFIED",
        "xplane-udp.md section 5.3: 'hpath + beta = psi', so X-Plane's beta is psi - hpath",
        "position/beta is degrees, heading minus flown path; ours is asin(v/V), "
        "+ with the path right of the nose (path minus heading), hence '-deg'",
    ),
    Fact(
        "acf_axis_velocity_earth_relative",
        True,
        "UNVERIFIED",
        "DR10.41 'Velocity of aircraft in its own coordinate system'",
        "forces/v[xyz]_acf_axis are relative to the Earth (X right, Y up, Z aft, as fside/fnrml/faxil)",
    ),
    Fact(
        "g_axil_unit",
        "g",
        "UNVERIFIED",
        "S5 reads DATA row 4's G axial as + forward; the dataref is assumed to agree",
        "forces/g_axil is the load factor along body x, + forward",
    ),
    Fact(
        "g_side_unit",
        "g",
        "UNVERIFIED",
        "S5 reads DATA row 4's G side as + right; the dataref is assumed to agree",
        "forces/g_side is the load factor along body y, + right",
    ),
    Fact(
        "wind_now_is_air_velocity",
        True,
        "UNVERIFIED",
        "DR10.41 'Wind direction vector in OpenGL coordinates'",
        "weather/wind_now_[xyz]_msc is the air's velocity (where it goes), m/s, OpenGL x east, y up, z south",
    ),
    Fact(
        "cg_offset_positive_aft",
        True,
        "UNVERIFIED",
        "third-party CG tools (XP12 'positive aft'); X-Plane's z axis points aft",
        "cgz_ref_to_default (XP10/11) and flightmodel2/misc/cg_offset_z (XP12) are m, + aft of the default CG",
    ),
    Fact(
        "xp12_m_fixed_writable",
        True,
        "UNVERIFIED",
        "note [5.5]: XP12 describes m_fixed as 'sum of all stations'",
        "a DREF to m_fixed sticks in XP12 (it may be recomputed from m_stations; read it back)",
    ),
    # --- weather ---
    Fact(
        "xp11_wind_speed_unit",
        "kt",
        "UNVERIFIED",
        "note [10]: XP10 says kt, XP12 says m/s",
        "XP11 sim/weather/wind_speed_kt[i] is in knots",
    ),
    Fact(
        "xp12_region_wind_speed_unit",
        "mps",
        "UNVERIFIED",
        "note [5.8]: the name says m/s, the unit column says kts (third-party code: m/s)",
        "XP12 sim/weather/region/wind_speed_msc is in m/s",
    ),
    Fact(
        "xp12_region_shear_speed_unit",
        "mps",
        "UNVERIFIED",
        "note [5.8]: as wind_speed_msc",
        "XP12 sim/weather/region/shear_speed_msc is in m/s",
    ),
    Fact(
        "shear_is_gust",
        True,
        "UNVERIFIED",
        "note [5.8]: inferred from 'gain from the shear'",
        "shear_speed is a gust increment on the layer wind; ftelab writes 0 (its gusts are events, not weather)",
    ),
    Fact(
        "xp12_region_turbulence_scale",
        "tenths",
        "UNVERIFIED",
        "XP10/11's turbulence[i] is 0-10 (DR10.41); XP12's scale not seen",
        "XP12 sim/weather/region/turbulence[i] is 0..10 like XP10/11 (unit 'tenths')",
    ),
    Fact("xp12_cloud_coverage_unit", "ratio", "UNVERIFIED", "note [5.8] gives the name only", "XP12 region/cloud_coverage_percent is 0..1"),
    Fact(
        "xp12_rain_unit",
        "ratio",
        "UNVERIFIED",
        "note [5.8] gives the name only; XP10's rain_percent is 0..1 (DR10.41)",
        "XP12 region/rain_percent is 0..1",
    ),
    # --- the catalogues themselves ---
    Fact(
        "xp11_types_inferred",
        True,
        "UNVERIFIED",
        "S7: the XP11 list is names only [10]",
        "the XP11 catalogue's types and writability are XP10's (DR10.41) or XP12's",
    ),
    Fact(
        "xp12_names_not_in_note",
        True,
        "UNVERIFIED",
        "carried over from DR10.41; the XP12 list (S7) was not available to us",
        "XP12 catalogue entries the note does not name keep their XP10 names, types and units",
    ),
]

FACTS: dict[str, Fact] = {f.key: f for f in _FACTS}
if len(FACTS) != len(_FACTS):  # pragma: no cover - a duplicate key is a programming error
    raise RuntimeError("xplane.facts: duplicate fact key")


def fact(key: str) -> Any:
    """The value of fact ``key`` (an :class:`XPlaneError` naming it when there is none)."""
    try:
        return FACTS[key].value
    except KeyError:
        raise XPlaneError(f"no X-Plane fact {key!r} in xplane/facts.py") from None


def unverified() -> list[Fact]:
    """Every UNVERIFIED fact, in the order of this module."""
    return [f for f in _FACTS if f.status == "UNVERIFIED"]


def header_byte(tag: str, version: int) -> bytes:
    """The fifth header byte X-Plane ``version`` puts after ``tag`` in what it sends."""
    value = fact(f"header_byte.{tag}.{version}")
    if not isinstance(value, bytes):  # pragma: no cover - a programming error in _FACTS
        raise XPlaneError(f"fact header_byte.{tag}.{version} is not bytes: {value!r}")
    return value
