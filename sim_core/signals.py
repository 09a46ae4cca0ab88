"""The signal vocabulary: every value that crosses a seam (daemon frames, CSV recordings, the
console, the X-Plane mapping) uses these names.  SI units, the unit in the name.  Extend the table
(and ``docs/signals.md``); never rename.

Per-engine signals are numbered from 1: ``throttle_1``, ``thrust_1_n``, ... (see
:func:`signal_names`).  The index constants below are what the compiled kernel writes into.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class Signal:
    """One named value published by the simulation."""

    name: str
    unit: str
    """SI unit of the value ("1" when dimensionless)."""
    meaning: str


SIGNALS: tuple[Signal, ...] = (
    Signal("t_s", "s", "simulation time"),
    Signal("north_m", "m", "north position from the scenario origin"),
    Signal("east_m", "m", "east position from the scenario origin"),
    Signal("alt_msl_m", "m", "geometric altitude above mean sea level"),
    Signal("alt_agl_m", "m", "height above the (flat) terrain"),
    Signal("lat_deg", "deg", "geodetic latitude (local tangent plane about the origin)"),
    Signal("lon_deg", "deg", "longitude (local tangent plane about the origin)"),
    Signal("u_mps", "m/s", "body-x velocity relative to the Earth"),
    Signal("v_mps", "m/s", "body-y velocity relative to the Earth"),
    Signal("w_mps", "m/s", "body-z velocity relative to the Earth"),
    Signal("p_radps", "rad/s", "body roll rate"),
    Signal("q_radps", "rad/s", "body pitch rate"),
    Signal("r_radps", "rad/s", "body yaw rate"),
    Signal("phi_rad", "rad", "roll angle"),
    Signal("theta_rad", "rad", "pitch angle"),
    Signal("psi_rad", "rad", "heading (true), 0..2 pi"),
    Signal("tas_mps", "m/s", "true airspeed"),
    Signal("cas_mps", "m/s", "calibrated airspeed (compressible, standard sea level)"),
    Signal("eas_mps", "m/s", "equivalent airspeed"),
    Signal("mach", "1", "Mach number"),
    Signal("qbar_pa", "Pa", "dynamic pressure"),
    Signal("alpha_rad", "rad", "angle of attack"),
    Signal("beta_rad", "rad", "angle of sideslip"),
    Signal("gs_mps", "m/s", "ground speed"),
    Signal("track_rad", "rad", "ground track (true), 0..2 pi"),
    Signal("gamma_rad", "rad", "flight-path angle relative to the ground (+ up)"),
    Signal("vs_mps", "m/s", "vertical speed (+ up)"),
    Signal("nx_g", "1", "load factor along body x at the CG"),
    Signal("ny_g", "1", "load factor along body y at the CG"),
    Signal("nz_g", "1", "load factor along -body z at the CG (cos(theta), about +1, in level flight)"),
    Signal("elevator_rad", "rad", "elevator deflection (+ trailing edge down)"),
    Signal("aileron_rad", "rad", "aileron deflection (+ right trailing edge down, rolls left)"),
    Signal("rudder_rad", "rad", "rudder deflection (+ trailing edge left, yaws left)"),
    Signal("flap_rad", "rad", "flap deflection (+ down)"),
    Signal("stick_pitch", "1", "pilot pitch input, -1..1, pull positive"),
    Signal("stick_roll", "1", "pilot roll input, -1..1, right positive"),
    Signal("pedal", "1", "pilot pedal input, -1..1, right pedal positive"),
    Signal("throttle_cmd", "1", "pilot throttle lever, 0..1"),
    Signal("elevator_trim_rad", "rad", "elevator trim (the hands-off command the stick adds to)"),
    Signal("aileron_trim_rad", "rad", "aileron trim"),
    Signal("rudder_trim_rad", "rad", "rudder trim"),
    Signal("mass_kg", "kg", "total mass"),
    Signal("cg_x_mac", "1", "CG position as a fraction of the MAC, aft of its leading edge"),
    Signal("fuel_kg", "kg", "fuel on board"),
    Signal("rho_kgpm3", "kg/m^3", "ambient air density"),
    Signal("temp_k", "K", "ambient air temperature"),
    Signal("pressure_pa", "Pa", "ambient static pressure"),
    Signal("wind_n_mps", "m/s", "wind at the aircraft, north component (where the air goes)"),
    Signal("wind_e_mps", "m/s", "wind at the aircraft, east component"),
    Signal("wind_d_mps", "m/s", "wind at the aircraft, down component"),
    Signal("ias_ind_mps", "m/s", "indicated airspeed: what the airspeed indicator shows (CAS; pitot/static failures change it)"),
    Signal("alt_ind_m", "m", "indicated altitude: what the altimeter shows (a static failure freezes it)"),
    Signal("vs_ind_mps", "m/s", "indicated vertical speed (+ up; a static failure stops it)"),
    Signal("phi_ind_rad", "rad", "indicated bank: what the attitude indicator shows"),
    Signal("theta_ind_rad", "rad", "indicated pitch: what the attitude indicator shows"),
    Signal("psi_ind_rad", "rad", "indicated heading: what the heading indicator shows, 0..2 pi"),
)

ENGINE_SIGNALS: tuple[Signal, ...] = (
    Signal("throttle_{i}", "1", "throttle of engine {i}, 0..1 (commanded lever)"),
    Signal("thrust_{i}_n", "N", "thrust of engine {i} along its axis"),
)

_NAMES = [s.name for s in SIGNALS]
N_FIXED = len(SIGNALS)

# Index constants for the kernel (numba freezes module-level ints).
T_S = _NAMES.index("t_s")
NORTH, EAST, ALT_MSL, ALT_AGL = (_NAMES.index(n) for n in ("north_m", "east_m", "alt_msl_m", "alt_agl_m"))
LAT, LON = _NAMES.index("lat_deg"), _NAMES.index("lon_deg")
S_U, S_V, S_W = (_NAMES.index(n) for n in ("u_mps", "v_mps", "w_mps"))
S_P, S_Q, S_R = (_NAMES.index(n) for n in ("p_radps", "q_radps", "r_radps"))
S_PHI, S_THETA, S_PSI = (_NAMES.index(n) for n in ("phi_rad", "theta_rad", "psi_rad"))
TAS, CAS, EAS, MACH, QBAR = (_NAMES.index(n) for n in ("tas_mps", "cas_mps", "eas_mps", "mach", "qbar_pa"))
ALPHA, BETA = _NAMES.index("alpha_rad"), _NAMES.index("beta_rad")
GS, TRACK, GAMMA, VS = (_NAMES.index(n) for n in ("gs_mps", "track_rad", "gamma_rad", "vs_mps"))
NX, NY, NZ = (_NAMES.index(n) for n in ("nx_g", "ny_g", "nz_g"))
ELEVATOR, AILERON, RUDDER, FLAP = (_NAMES.index(n) for n in ("elevator_rad", "aileron_rad", "rudder_rad", "flap_rad"))
STICK_PITCH, STICK_ROLL, PEDAL, THROTTLE_CMD = (_NAMES.index(n) for n in ("stick_pitch", "stick_roll", "pedal", "throttle_cmd"))
MASS, CG_X_MAC, FUEL = (_NAMES.index(n) for n in ("mass_kg", "cg_x_mac", "fuel_kg"))
RHO, TEMP, PRESSURE = (_NAMES.index(n) for n in ("rho_kgpm3", "temp_k", "pressure_pa"))
WIND_N, WIND_E, WIND_D = (_NAMES.index(n) for n in ("wind_n_mps", "wind_e_mps", "wind_d_mps"))
IAS_IND, ALT_IND, VS_IND = (_NAMES.index(n) for n in ("ias_ind_mps", "alt_ind_m", "vs_ind_mps"))
PHI_IND, THETA_IND, PSI_IND = (_NAMES.index(n) for n in ("phi_ind_rad", "theta_ind_rad", "psi_ind_rad"))


def signal_names(n_engines: int) -> tuple[str, ...]:
    """All signal names for an aircraft with ``n_engines`` engines, in vector order."""
    per_engine = [s.name.format(i=i + 1) for i in range(n_engines) for s in ENGINE_SIGNALS]
    return tuple(_NAMES) + tuple(per_engine)


def signal_table(n_engines: int) -> tuple[Signal, ...]:
    """The full signal table (names, units, meanings) for ``n_engines`` engines."""
    per_engine = [Signal(s.name.format(i=i + 1), s.unit, s.meaning.format(i=i + 1)) for i in range(n_engines) for s in ENGINE_SIGNALS]
    return SIGNALS + tuple(per_engine)
