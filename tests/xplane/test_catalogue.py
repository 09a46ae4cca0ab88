"""The dataref catalogues of X-Plane 10, 11 and 12: complete against our signal and failure
vocabularies, strict when read, the unit conversions right, and the loading, failure and weather
writes landing on the right datarefs with the right values."""

from __future__ import annotations

import math
import re
from importlib import resources
from pathlib import Path

import pytest

from sim_core.aircraft.loader import load_profile
from sim_core.environment.turbulence import TurbulenceSpec
from sim_core.environment.weather import CloudLayer, WeatherSpec, weather_to_mapping
from sim_core.environment.wind import SURFACE_REF_AGL_M, WindLayer, WindProfile
from sim_core.failures.catalogue import catalogue as failure_catalogue
from sim_core.signals import ENGINE_SIGNALS, SIGNALS
from sim_core.units import P_SL
from xplane import facts
from xplane.catalogue import load_catalogue, load_catalogue_file
from xplane.catalogue_schema import FAILURE_MODES
from xplane.errors import XPlaneError

ROOT = Path(__file__).resolve().parents[2]
VERSIONS = (10, 11, 12)
ALL_SIGNALS = {s.name for s in SIGNALS} | {s.name for s in ENGINE_SIGNALS}
KT = 1852.0 / 3600.0  # m/s per knot, exact (international nautical mile)


@pytest.fixture(params=VERSIONS)
def cat(request: pytest.FixtureRequest):  # type: ignore[no-untyped-def]
    return load_catalogue(request.param)


def test_each_version_loads_from_package_data(cat) -> None:  # type: ignore[no-untyped-def]
    """Oracle: the issue: one catalogue per version, shipped as package data (importlib.resources)."""
    assert cat.version in VERSIONS
    assert resources.files("xplane").joinpath("datarefs", f"xp{cat.version}.toml").is_file()
    with pytest.raises(XPlaneError, match="no dataref catalogue"):
        load_catalogue(9)


def test_every_signal_is_mapped_or_explained(cat) -> None:  # type: ignore[no-untyped-def]
    """Oracle: sim_core/signals.py: every entry names a real signal, and every signal is either
    mapped to a dataref or listed as unmapped with the reason."""
    assert set(cat.signals) <= ALL_SIGNALS and set(cat.unmapped) <= ALL_SIGNALS
    assert set(cat.signals) | set(cat.unmapped) == ALL_SIGNALS
    assert not set(cat.signals) & set(cat.unmapped)
    assert all(len(reason) > 20 for reason in cat.unmapped.values())


def test_every_failure_mode_is_mapped_or_refused(cat) -> None:  # type: ignore[no-untyped-def]
    """Oracle: sim_core.failures.catalogue.catalogue for real profiles (the twin C310, the F-16, the Navion):
    every id and mode it offers has an entry (datarefs, or unsupported with a reason)."""
    for name in ("c310", "f16", "navion"):
        offered = failure_catalogue(load_profile(name), {"cm_elevator": -1.0, "cl_elevator": 0.4, "cl_flap": 0.5})
        for fid, fdef in offered.items():
            key = "engine.{n}" if fid.startswith("engine.") else fid
            assert set(fdef.modes) == set(FAILURE_MODES[key]), fid
            for mode in fdef.modes:
                fm, _subs = cat.failure_mode(fid, mode)
                assert fm.unsupported or fm.all_datarefs()


@pytest.mark.parametrize(
    "version, signal, xp, si",
    [
        (10, "alt_ind_m", 1000.0, 304.8),  # 1000 ft (international foot, 0.3048 m exactly)
        (12, "alt_ind_m", 1000.0, 304.8),
        (11, "ias_ind_mps", 100.0, 100.0 * KT),
        (10, "cas_mps", 250.0, 250.0 * KT),
        (10, "vs_ind_mps", 1000.0, 5.08),  # 1000 ft/min = 304.8 m / 60 s
        (10, "theta_rad", 90.0, math.pi / 2),
        (12, "psi_rad", 180.0, math.pi),
        (10, "p_radps", 0.5, 0.5),  # Prad is rad/s already
        (10, "temp_k", 15.0, 288.15),  # ITS-90: 0 degC = 273.15 K
        (12, "temp_k", -56.5, 216.65),
        (10, "pressure_pa", 29.92, 29.92 * 3386.389),  # conventional inHg (NIST SP 811 B.8)
        (12, "pressure_pa", 101325.0, 101325.0),
        (12, "cg_x_mac", 25.0, 0.25),  # % MAC -> fraction
        (10, "rudder_rad", 10.0, -math.radians(10.0)),  # X-Plane + trailing edge right; ours + left
        (10, "elevator_rad", -5.0, -math.radians(5.0)),
        (10, "wind_n_mps", 5.0, -5.0),  # OpenGL z is south
        (12, "wind_e_mps", 5.0, 5.0),  # OpenGL x is east
        (10, "wind_d_mps", 2.0, -2.0),  # OpenGL y is up
        (10, "u_mps", -60.0, 60.0),  # aircraft Z points aft
        (10, "lat_deg", 47.5, 47.5),  # our lat_deg is degrees too
        (10, "thrust_2_n", 1234.0, 1234.0),
        (10, "nz_g", 1.0, 1.0),
    ],
)
def test_conversions_for_known_values(version: int, signal: str, xp: float, si: float) -> None:
    """Oracle: unit definitions (NIST SP 811) and the axis conventions of DataRefs.txt 10.41."""
    ref = load_catalogue(version).signal(signal)
    assert ref.to_si(xp) == pytest.approx(si, rel=1e-12, abs=1e-12)
    assert ref.from_si(ref.to_si(xp)) == pytest.approx(xp, rel=1e-12, abs=1e-12)


def test_per_engine_signals_and_reverse_lookup(cat) -> None:  # type: ignore[no-untyped-def]
    """Oracle: signals.py numbers engines from 1; X-Plane's arrays from 0 (8 engines)."""
    ref = cat.signal("thrust_2_n")
    assert ref.path == "sim/cockpit2/engine/indicators/thrust_n[1]"
    assert cat.by_dataref("sim/cockpit2/engine/indicators/thrust_n[1]").signal == "thrust_2_n"
    assert cat.by_dataref("sim/cockpit2/engine/actuators/throttle_ratio[0]").signal == "throttle_1"
    assert cat.by_dataref("sim/flightmodel/position/elevation").signal == "alt_msl_m"
    with pytest.raises(XPlaneError, match="8 engines"):
        cat.signal("thrust_9_n")
    with pytest.raises(XPlaneError, match="not a signal"):
        cat.signal("altitude")
    with pytest.raises(XPlaneError, match="no signal reads"):
        cat.by_dataref("sim/unknown/thing")
    names = [r.signal for r in cat.subscriptions(2)]
    assert {"throttle_1", "throttle_2", "thrust_1_n", "thrust_2_n"} <= set(names) and "thrust_3_n" not in names
    assert len(names) == len(set(names)) == len(cat.signals) - 2 + 4
    with pytest.raises(XPlaneError, match="has no dataref for north_m"):
        cat.signal("north_m")


def test_writability(cat) -> None:  # type: ignore[no-untyped-def]
    """Oracle: DataRefs.txt 10.41's writable column: surfaces are writable, the position is not."""
    path, value = cat.signal_write("rudder_rad", math.radians(5.0))
    assert path == "sim/flightmodel/controls/vstab1_rud1def" and value == pytest.approx(-5.0)
    with pytest.raises(XPlaneError, match=f"X-Plane {cat.version} cannot set alt_msl_m"):
        cat.signal_write("alt_msl_m", 100.0)
    assert cat.aux_path("override_planepath") == "sim/operation/override/override_planepath[0]"


# ------------------------------------------------------------------------------------- failures
def test_engine_failures(cat) -> None:  # type: ignore[no-untyped-def]
    """Oracle: DataRefs.txt 10.41: rel_engfla<n>/rel_engfai<n> for engines 1..8 from 0; note 5.7:
    6 = inoperative, 0 = working."""
    assert cat.failure_writes("engine.2", "flameout", {}) == [("sim/operation/failures/rel_engfla1", 6.0)]
    assert cat.failure_writes("engine.2", "flameout", {}, clear=True) == [("sim/operation/failures/rel_engfla1", 0.0)]
    assert cat.failure_writes("engine.1", "power_loss", {"percent": 100.0}) == [("sim/operation/failures/rel_engfai0", 6.0)]
    with pytest.raises(XPlaneError, match=f"X-Plane {cat.version} cannot carry out engine.1 power_loss with percent = 40"):
        cat.failure_writes("engine.1", "power_loss", {"percent": 40.0})
    with pytest.raises(XPlaneError, match=f"X-Plane {cat.version} cannot stick one engine's throttle"):
        cat.failure_writes("engine.1", "stuck_throttle", {})
    with pytest.raises(XPlaneError, match="engines 1..8"):
        cat.failure_writes("engine.9", "flameout", {})
    assert (cat.failed_value, cat.ok_value) == (facts.fact("failure_value_failed"), facts.fact("failure_value_ok"))


@pytest.mark.parametrize("version", [10, 11])
def test_xp10_11_cannot_jam_a_surface(version: int) -> None:
    """Oracle: DataRefs.txt 10.41 has only rel_fc_<surface>_<direction> ('Pitch Up Control' ...)."""
    c = load_catalogue(version)
    with pytest.raises(XPlaneError, match=f"X-Plane {version} cannot jam the elevator"):
        c.failure_writes("elevator", "jam", {})
    with pytest.raises(XPlaneError, match=f"X-Plane {version} cannot run the rudder hard over"):
        c.failure_writes("rudder", "hardover", {"direction": 1.0})
    with pytest.raises(XPlaneError, match=f"X-Plane {version} cannot jam one elevator half"):
        c.failure_writes("elevator.left", "jam", {})
    assert c.failure_writes("elevator", "loss_of_effectiveness", {"percent": 100.0}) == [
        ("sim/operation/failures/rel_fc_elv_U", 6.0),
        ("sim/operation/failures/rel_fc_elv_D", 6.0),
    ]
    assert c.failure_writes("flaps.left", "jam", {}) == [("sim/operation/failures/rel_fc_L_flp", 6.0)]


def test_xp12_surface_failures() -> None:
    """Oracle: note 5.7: XP12's per-surface rel_fcon_<surface>_1_<side>_<lock|mxdn|mxup|cntr>;
    our hardover +1 is the positive limit (elevator trailing edge down; right aileron down, left up)."""
    c = load_catalogue(12)
    f = "sim/operation/failures/"
    assert c.failure_writes("elevator", "jam", {}) == [(f + "rel_fcon_elev_1_lft_lock", 6.0), (f + "rel_fcon_elev_1_rgt_lock", 6.0)]
    assert c.failure_writes("elevator.right", "jam", {}) == [(f + "rel_fcon_elev_1_rgt_lock", 6.0)]
    assert c.failure_writes("aileron", "hardover", {"direction": 1.0}) == [
        (f + "rel_fcon_ailn_1_rgt_mxdn", 6.0),
        (f + "rel_fcon_ailn_1_lft_mxup", 6.0),
    ]
    assert c.failure_writes("aileron", "hardover", {"direction": -1}) == [
        (f + "rel_fcon_ailn_1_rgt_mxup", 6.0),
        (f + "rel_fcon_ailn_1_lft_mxdn", 6.0),
    ]
    assert c.failure_writes("rudder", "float", {}) == [(f + "rel_fcon_rudd_1_ctr_cntr", 6.0)]
    assert c.failure_writes("rudder", "loss_of_effectiveness", {"percent": 100}) == [(f + "rel_rud_L", 6.0), (f + "rel_rud_R", 6.0)]
    cleared = c.failure_writes("elevator", "hardover", {}, clear=True)
    assert {p for p, _v in cleared} == {f + f"rel_fcon_elev_1_{s}_{d}" for s in ("lft", "rgt") for d in ("mxdn", "mxup")}
    assert all(v == 0.0 for _p, v in cleared)
    with pytest.raises(XPlaneError, match="X-Plane 12 cannot take position_rad for elevator jam"):
        c.failure_writes("elevator", "jam", {"position_rad": 0.05})
    with pytest.raises(XPlaneError, match="needs direction"):
        c.failure_writes("elevator", "hardover", {"direction": 0.3})
    with pytest.raises(XPlaneError, match="X-Plane 12 cannot run the rudder hard over"):
        c.failure_writes("rudder", "hardover", {"direction": 1})


def test_instrument_failures_and_errors(cat) -> None:  # type: ignore[no-untyped-def]
    """Oracle: DataRefs.txt 10.41: 'Pitot 1 - Blockage', 'Static 1 - Blockage', the pilot's
    artificial horizon and directional gyro."""
    f = "sim/operation/failures/"
    assert cat.failure_writes("pitot", "blocked", {}) == [(f + "rel_pitot", 6.0)]
    assert cat.failure_writes("static", "blocked") == [(f + "rel_static", 6.0)]
    assert cat.failure_writes("attitude", "frozen", {}) == [(f + "rel_ss_ahz", 6.0)]
    assert cat.failure_writes("heading", "frozen", {}) == [(f + "rel_ss_dgy", 6.0)]
    with pytest.raises(XPlaneError, match=f"X-Plane {cat.version} cannot make the attitude indicator drift"):
        cat.failure_writes("attitude", "drift", {"rate_radps": 0.01})
    with pytest.raises(XPlaneError, match="no equivalent for rate_radps"):
        cat.failure_writes("pitot", "blocked", {"rate_radps": 0.01})
    with pytest.raises(XPlaneError, match="unknown failure id"):
        cat.failure_writes("gear", "jam", {})
    with pytest.raises(XPlaneError, match="has no mode"):
        cat.failure_writes("pitot", "frozen", {})
    all_clear = cat.failure_clear_all_writes(2)
    assert (f + "rel_engfla1", 0.0) in all_clear and (f + "rel_engfla2", 0.0) not in all_clear and (f + "rel_pitot", 0.0) in all_clear


# -------------------------------------------------------------------------------------- loading
def test_loading_writes(cat) -> None:  # type: ignore[no-untyped-def]
    """Oracle: note 5.5/5.6: m_fuel[9] and m_fixed in kg; the CG offset cgz_ref_to_default
    (XP10/11) or flightmodel2/misc/cg_offset_z (XP12), in m."""
    cg = "sim/flightmodel2/misc/cg_offset_z" if cat.version == 12 else "sim/flightmodel/misc/cgz_ref_to_default"
    assert cat.loading_writes([120.0, 80.5], 250.0, -0.04) == [
        ("sim/flightmodel/weight/m_fuel[0]", 120.0),
        ("sim/flightmodel/weight/m_fuel[1]", 80.5),
        ("sim/flightmodel/weight/m_fixed", 250.0),
        (cg, -0.04),
    ]
    assert cat.loading_writes(payload_kg=10.0) == [("sim/flightmodel/weight/m_fixed", 10.0)]
    with pytest.raises(XPlaneError, match=f"X-Plane {cat.version} cannot carry 10 fuel tanks: it has 9"):
        cat.loading_writes([1.0] * 10)
    for bad in ([-1.0], [math.nan]):
        with pytest.raises(XPlaneError, match="fuel tank 1"):
            cat.loading_writes(bad)


# -------------------------------------------------------------------------------------- weather
def _weather(**kw) -> dict:  # type: ignore[no-untyped-def]
    base = dict(
        wind=WindProfile(
            layers=(WindLayer(alt_m=1500.0, from_rad=math.radians(280.0), speed_mps=15.0),),
            surface=WindLayer(alt_m=SURFACE_REF_AGL_M, from_rad=math.radians(270.0), speed_mps=10.0 * KT),
        ),
        turbulence=TurbulenceSpec(intensity="moderate"),
        isa_dev_k=10.0,
        qnh_pa=P_SL,
        visibility_m=8046.72,  # 5 statute miles
        precipitation="light",
        clouds=(CloudLayer(base_m=600.0, tops_m=1200.0, cover="broken"),),
        thunderstorm=0,
    )
    base.update(kw)
    return weather_to_mapping(WeatherSpec(**base))


def test_weather_xp10() -> None:
    """Oracle: DataRefs.txt 10.41 sim/weather/*: 3 wind layers (MSL m, degrees true the wind blows
    from, knots), turbulence 0-10, visibility m, rain 0-1, barometer inHg, temperature degC, cloud
    coverage 0..6; our surface wind at terrain + 20 ft; our level choices in xp10.toml."""
    w = dict(load_catalogue(10).weather_writes(_weather(thunderstorm=2), ground_msl_m=400.0))
    p = "sim/weather/"
    assert w[p + "use_real_weather_bool"] == 0.0
    assert w[p + "wind_altitude_msl_m[0]"] == pytest.approx(400.0 + 20 * 0.3048)
    assert w[p + "wind_direction_degt[0]"] == pytest.approx(270.0) and w[p + "wind_speed_kt[0]"] == pytest.approx(10.0)
    assert w[p + "wind_altitude_msl_m[1]"] == 1500.0 and w[p + "wind_speed_kt[1]"] == pytest.approx(15.0 / KT)
    assert w[p + "wind_altitude_msl_m[2]"] == 2500.0 and w[p + "wind_direction_degt[2]"] == pytest.approx(280.0)  # padded
    assert w[p + "shear_speed_kt[1]"] == 0.0 and w[p + "turbulence[0]"] == pytest.approx(5.0)
    assert w[p + "visibility_reported_m"] == pytest.approx(8046.72)
    assert w[p + "rain_percent"] == 0.25 and w[p + "thunderstorm_percent"] == 0.67
    assert w[p + "barometer_sealevel_inhg"] == pytest.approx(29.92, abs=0.005)  # standard QNH
    assert w[p + "temperature_sealevel_c"] == pytest.approx(25.0)  # ISA 15 degC + 10 K
    assert w[p + "cloud_type[0]"] == 3.0 and w[p + "cloud_coverage[0]"] == pytest.approx(4.5)
    assert w[p + "cloud_base_msl_m[0]"] == 600.0 and w[p + "cloud_tops_msl_m[0]"] == 1200.0
    assert w[p + "cloud_type[1]"] == 0.0 and w[p + "cloud_coverage[2]"] == 0.0 and p + "cloud_base_msl_m[1]" not in w


def test_weather_xp12_region() -> None:
    """Oracle: note 5.8: XP12 writes sim/weather/region/* (13 wind levels in m/s, visibility in
    statute miles, pressure in Pa) and applies them with update_immediately; no thunderstorm level."""
    writes = load_catalogue(12).weather_writes(_weather())
    w = dict(writes)
    p = "sim/weather/region/"
    assert writes[0] == (p + "change_mode", 3.0) and writes[-1] == (p + "update_immediately", 1.0)
    assert w[p + "wind_speed_msc[1]"] == pytest.approx(15.0) and w[p + "wind_speed_msc[0]"] == pytest.approx(10.0 * KT)
    assert w[p + "wind_altitude_msl_m[12]"] == pytest.approx(1500.0 + 11 * 1000.0)
    assert w[p + "visibility_reported_sm"] == pytest.approx(5.0)
    assert w[p + "sealevel_pressure_pas"] == P_SL and w[p + "sealevel_temperature_c"] == pytest.approx(25.0)
    assert w[p + "turbulence[7]"] == pytest.approx(5.0) and w[p + "cloud_coverage_percent[0]"] == 0.75
    assert not any("thunderstorm" in k for k in w)
    with pytest.raises(XPlaneError, match="X-Plane 12 cannot set a thunderstorm level"):
        load_catalogue(12).weather_writes(_weather(thunderstorm=1))


def test_weather_limits() -> None:
    """Oracle: the layer counts (3 in XP10/11, 13 in XP12) and the catalogues' unsupported list."""
    four = WindProfile(layers=tuple(WindLayer(alt_m=1000.0 * (i + 1), from_rad=0.0, speed_mps=5.0) for i in range(4)))
    with pytest.raises(XPlaneError, match="X-Plane 11 cannot carry 4 wind layers: it has 3"):
        load_catalogue(11).weather_writes(_weather(wind=four))
    thirteen = WindProfile(
        layers=tuple(WindLayer(alt_m=1000.0 * (i + 1), from_rad=0.0, speed_mps=5.0) for i in range(13)),
        surface=WindLayer(alt_m=SURFACE_REF_AGL_M, from_rad=0.0, speed_mps=2.0),
    )
    with pytest.raises(XPlaneError, match=r"X-Plane 12 cannot carry 14 wind layers \(the surface wind takes one\)"):
        load_catalogue(12).weather_writes(_weather(wind=thirteen))
    assert len(load_catalogue(12).weather_writes(_weather(wind=WindProfile(layers=thirteen.layers)))) > 13 * 6
    for v in VERSIONS:
        with pytest.raises(XPlaneError, match=f"X-Plane {v} cannot make snow fall"):
            load_catalogue(v).weather_writes(_weather(precipitation="moderate", precipitation_type="snow"))
        with pytest.raises(XPlaneError, match=f"X-Plane {v} cannot take turbulence given as w20/poe"):
            load_catalogue(v).weather_writes(_weather(turbulence=TurbulenceSpec(w20_mps=15.0, poe=1e-3)))
        calm = dict(load_catalogue(v).weather_writes(_weather(wind=WindProfile(), turbulence=TurbulenceSpec())))
        assert all(val == 0.0 for k, val in calm.items() if "wind_speed" in k or "turbulence" in k)
    with pytest.raises(XPlaneError, match="below sea level"):
        load_catalogue(10).weather_writes(_weather(wind=WindProfile(layers=(WindLayer(alt_m=-100.0, from_rad=0.0, speed_mps=1.0),))))


# ----------------------------------------------------------------------------------- strictness
def _variant(tmp_path: Path, old: str, new: str) -> Path:
    text = (ROOT / "xplane" / "datarefs" / "xp10.toml").read_text()
    assert old in text, old
    p = tmp_path / "xp10.toml"
    p.write_text(text.replace(old, new, 1))
    return p


@pytest.mark.parametrize(
    "old, new, match",
    [
        ("[signals.t_s]\n", "[signals.t_s]\nbogus = 1\n", r"signals\.t_s: unknown key\(s\) 'bogus'"),
        ('[signals.t_s]\ndataref = "sim/time/total_running_time_sec"\n', "[signals.t_s]\n", r"signals\.t_s\.dataref: missing"),
        (
            'type = "double"\nunit = "m"\nwritable = false',
            'type = "double"\nunit = "m"\nwritable = "no"',
            r"signals\.alt_msl_m\.writable: must be a bool",
        ),
        ("[signals.alt_agl_m]", "[signals.alt_agl_ft]", r"signals\.alt_agl_ft: is not a signal"),
        ('unit = "fact:g_axil_unit"', 'unit = "fact:no_such_fact"', r"signals\.nx_g\.unit: no fact 'no_such_fact'"),
        (
            'dataref = "sim/cockpit2/gauges/indicators/altitude_ft_pilot"\ntype = "float"\nunit = "ft"',
            'dataref = "sim/cockpit2/gauges/indicators/altitude_ft_pilot"\ntype = "float"\nunit = "kt"',
            r"alt_ind_m\.unit: unit 'kt' converts to 'm/s'",
        ),
        ('type = "float[8]"\nunit = "N"', 'type = "float"\nunit = "N"', r"thrust_\{i\}_n: a per-engine signal maps to an array"),
        ('type = "int[20]"\nelement = 0', 'type = "int[20]"\nelement = 20', r"override_planepath\.element: element 20 is outside"),
        ("[failures.heading.drift]", "[failures.heading.wobble]", r"failures\.heading\.wobble: is not a mode"),
        (
            'unsupported = "make the heading indicator drift at a given rate: rel_ss_dgy fails it the way X-Plane chooses"',
            'unsupported = "no reason given"',
            r"heading\.drift\.unsupported: say what",
        ),
        ("wind_layers = 3", "wind_layers = 0", r"weather: wind_layers and cloud_layers"),
        ("version = 10", "version = 11", r"version: is 11; expected 10"),
        ("few = { type = 2, coverage = 0.25 }", "few = { type = 2, coverage = 1.5 }", r"cloud_covers\.few\.coverage"),
    ],  # fmt: skip
)
def test_strict_reading_names_file_and_key(tmp_path: Path, old: str, new: str, match: str) -> None:
    """Oracle: docs/architecture.md (validate at the boundaries; errors name the file and the key path)."""
    path = _variant(tmp_path, old, new)
    with pytest.raises(XPlaneError, match=match) as info:
        load_catalogue_file(path, 10)
    assert str(path) in str(info.value)


def test_a_missing_failure_mode_is_an_error(tmp_path: Path) -> None:
    """Oracle: the issue: what X-Plane cannot do is listed (unsupported), not silently missing."""
    path = _variant(
        tmp_path,
        '[failures.heading.drift]\nunsupported = "make the heading indicator drift at a given rate: '
        'rel_ss_dgy fails it the way X-Plane chooses"\n',
        "",
    )
    with pytest.raises(XPlaneError, match=r"heading\.drift missing: map each, or mark it unsupported"):
        load_catalogue_file(path, 10)


def test_bad_toml_and_missing_file(tmp_path: Path) -> None:
    """Oracle: docs/architecture.md: a malformed file is an error naming it."""
    bad = tmp_path / "bad.toml"
    bad.write_text("version = [")
    with pytest.raises(XPlaneError, match="not valid TOML"):
        load_catalogue_file(bad)
    with pytest.raises(XPlaneError, match="cannot read"):
        load_catalogue_file(tmp_path / "none.toml")


# ---------------------------------------------------------------------------------------- facts
def test_unverified_facts_are_listed_in_the_docs() -> None:
    """Oracle: the issue: UNVERIFIED facts are kept in one place (xplane/facts.py) and docs/xplane.md
    lists every one of them."""
    text = (ROOT / "docs" / "xplane.md").read_text()
    missing = [f.key for f in facts.unverified() if f"`{f.key}`" not in text]
    assert not missing, missing
    assert all(f.status in ("sourced", "UNVERIFIED") and f.source and f.statement for f in facts.FACTS.values())


def test_every_fact_the_catalogues_use_exists_and_units_come_from_facts(cat) -> None:  # type: ignore[no-untyped-def]
    """Oracle: xplane/facts.py is the one place: a catalogue value that depends on an UNVERIFIED
    fact reads it from there ("fact:KEY"), so correcting the fact corrects the catalogue."""
    used = set(cat.facts)
    for e in list(cat.signals.values()) + list(cat.aux.values()):
        used |= set(e.facts)
    for fm in cat.failures.values():
        used |= set(fm.facts)
    assert used <= set(facts.FACTS)
    text = (ROOT / "xplane" / "datarefs" / f"xp{cat.version}.toml").read_text()
    assert len(re.findall(r'"fact:([a-z0-9_.]+)"', text)) >= 6
    if cat.version == 12:
        assert cat.weather.wind["wind_speed"].conversion.unit == facts.fact("xp12_region_wind_speed_unit")
    if cat.version == 11:
        assert cat.weather.wind["wind_speed"].conversion.unit == facts.fact("xp11_wind_speed_unit")


@pytest.mark.parametrize("version", [10, 11, 12])
def test_sideslip_sign_follows_our_convention(version: int) -> None:
    """Oracle: xplane-udp.md section 5.3, 'hpath + beta = psi': X-Plane's beta is heading minus
    flown path, ours asin(v/V) is path minus heading, so 5 deg from X-Plane is -5 deg for us."""
    import math

    from xplane.catalogue import load_catalogue

    assert load_catalogue(version).signal("beta_rad").to_si(5.0) == pytest.approx(-math.radians(5.0))
