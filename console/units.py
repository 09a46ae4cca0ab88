"""Display units: what the FTE reads (ft, kt, deg, fpm) from the SI signals of the wire.

One table maps each displayed quantity to its signal, label, display unit (which gives the
factor from SI) and decimals, so the readouts, the strip charts and the instruments all say the
same thing in the same unit.  What an FTE types into a form is read by :func:`parse_number`.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from sim_core.units import DEG_PER_RAD, M_PER_FT, MPS_PER_FPM, MPS_PER_KT, N_PER_LBF, PA_PER_HPA, PA_PER_PSF

FT = 1.0 / M_PER_FT
KT = 1.0 / MPS_PER_KT
FPM = 1.0 / MPS_PER_FPM
DEG = DEG_PER_RAD
LBF = 1.0 / N_PER_LBF
ZERO_C_K = 273.15
"""0 degC in kelvin (the definition of the Celsius scale)."""

PER_SI: dict[str, float] = {
    "ft": FT, "kt": KT, "fpm": FPM, "deg": DEG, "deg/s": DEG, "g": 1.0, "kg": 1.0, "% MAC": 100.0, "%": 100.0, "": 1.0,
    "lbf": LBF, "hPa": 1.0 / PA_PER_HPA, "psf": 1.0 / PA_PER_PSF, "°C": 1.0, "kg/m3": 1.0,
}  # fmt: skip
"""Display unit -> display value per SI value (the SI unit is the signal's: m, m/s, rad, rad/s,
kg, N, Pa, K, kg/m^3, or a fraction for the % units; ``""``: a plain number).  Thrust is in lbf, beside the ft, kt and fpm of the rest."""

TREND_PER_S: dict[str, float] = {
    "ft": 5.0, "kt": 0.5, "fpm": 100.0, "deg": 0.2, "deg/s": 0.5, "g": 0.03, "kg": 2.0, "% MAC": 0.05, "%": 1.0,
    "": 0.005, "lbf": 20.0, "hPa": 0.2, "psf": 2.0, "°C": 0.1, "kg/m3": 0.001,
}  # fmt: skip
"""Dead band of the read-outs' trend arrows, display units per second: slower than this is
steady (``→``).  Each is above the jitter of a trimmed aircraft in light turbulence (a few ft,
tenths of a knot) and below a rate an FTE acts on (300 fpm, 0.5 kt/s, 0.2 deg/s)."""


@dataclass(frozen=True)
class Quantity:
    signal: str
    label: str
    unit: str
    """A unit of :data:`PER_SI`."""
    decimals: int = 1
    wrap_lo: float | None = None
    """An angle shown in [wrap_lo, wrap_lo + 360) deg: heading 0..360, roll -180..180."""
    short: str = ""
    """Label for narrow read-outs, at most :data:`SHORT_W` characters (default: the label)."""
    offset: float = 0.0
    """Display value = signal value * factor + offset (kelvin to degC)."""
    trend_per_s: float | None = None
    """Dead band of the trend arrow (display units per second); None: the unit's (:data:`TREND_PER_S`)."""

    @property
    def factor(self) -> float:
        """Display value = signal value * factor (+ offset); 1 for a signal already in degrees
        (``lat_deg``: the name carries its non-SI unit)."""
        return 1.0 if self.signal.endswith("_deg") else PER_SI[self.unit]

    @property
    def fmt(self) -> str:
        return f"{{:8.{self.decimals}f}}"

    @property
    def name(self) -> str:
        """The read-out label that fits a narrow column (:data:`SHORT_W`)."""
        return self.short or self.label

    @property
    def dead_band(self) -> float:
        return self.trend_per_s if self.trend_per_s is not None else TREND_PER_S[self.unit]

    def value(self, si: float) -> float:
        v = si * self.factor + self.offset
        if self.wrap_lo is not None:
            v = (round(v, self.decimals) - self.wrap_lo) % 360.0 + self.wrap_lo
        return v

    def text(self, si: float | None) -> str:
        if si is None or not math.isfinite(si):
            return "----"
        return self.fmt.format(self.value(si))


SHORT_W = 7
"""The read-out label column at 80x24 (the narrow read-outs are 25 columns: label, value, unit, arrow)."""

Q: dict[str, Quantity] = {
    q.signal: q
    for q in (
        Quantity("alt_msl_m", "Altitude", "ft", 0, short="Alt"),
        Quantity("alt_agl_m", "Height AGL", "ft", 0, short="AGL"),
        Quantity("north_m", "North", "ft", 0),
        Quantity("east_m", "East", "ft", 0),
        Quantity("lat_deg", "Latitude", "deg", 5, short="Lat"),
        Quantity("lon_deg", "Longitude", "deg", 5, short="Lon"),
        Quantity("u_mps", "u (body)", "kt", short="u"),
        Quantity("v_mps", "v (body)", "kt", short="v"),
        Quantity("w_mps", "w (body)", "kt", short="w"),
        Quantity("cas_mps", "CAS", "kt"),
        Quantity("tas_mps", "TAS", "kt"),
        Quantity("eas_mps", "EAS", "kt"),
        Quantity("gs_mps", "Ground speed", "kt", short="GS"),
        Quantity("mach", "Mach", "", 3, trend_per_s=0.001),
        Quantity("qbar_pa", "Dynamic pressure", "psf", 1, short="qbar"),
        Quantity("vs_mps", "Vert. speed", "fpm", 0, short="V/S"),
        Quantity("theta_rad", "Pitch", "deg", 2),
        Quantity("gamma_rad", "Flight path", "deg", 2, short="FPA"),
        Quantity("phi_rad", "Roll", "deg", wrap_lo=-180.0),
        Quantity("psi_rad", "Heading", "deg", wrap_lo=0.0, short="Hdg"),
        Quantity("track_rad", "Track", "deg", wrap_lo=0.0, short="Trk"),
        Quantity("alpha_rad", "Alpha", "deg", 2, short="AoA"),
        Quantity("beta_rad", "Sideslip", "deg", 2, short="Slip"),
        Quantity("p_radps", "Roll rate", "deg/s", 2, short="p"),
        Quantity("q_radps", "Pitch rate", "deg/s", 2, short="q"),
        Quantity("r_radps", "Yaw rate", "deg/s", 2, short="r"),
        Quantity("nx_g", "nx", "g", 3),
        Quantity("nz_g", "nz", "g", 2),
        Quantity("ny_g", "ny", "g", 3),
        Quantity("elevator_rad", "Elevator", "deg", 2, short="Elev"),
        Quantity("aileron_rad", "Aileron", "deg", 2, short="Ail"),
        Quantity("rudder_rad", "Rudder", "deg", 2, short="Rud"),
        Quantity("flap_rad", "Flap", "deg"),
        Quantity("elevator_trim_rad", "Elevator trim", "deg", 2, short="El trim"),
        Quantity("aileron_trim_rad", "Aileron trim", "deg", 2, short="Ai trim"),
        Quantity("rudder_trim_rad", "Rudder trim", "deg", 2, short="Ru trim"),
        Quantity("mass_kg", "Mass", "kg", 0),
        Quantity("cg_x_mac", "CG", "% MAC", 2),
        Quantity("fuel_kg", "Fuel", "kg"),
        Quantity("throttle_cmd", "Throttle", "%", short="Thr"),
        Quantity("stick_pitch", "Stick pitch", "", 2, short="Stk pit"),
        Quantity("stick_roll", "Stick roll", "", 2, short="Stk rol"),
        Quantity("pedal", "Pedal", "", 2),
        Quantity("rho_kgpm3", "Air density", "kg/m3", 4, short="rho"),
        Quantity("temp_k", "Temperature", "°C", 1, short="OAT", offset=-ZERO_C_K),
        Quantity("pressure_pa", "Static pressure", "hPa", 1, short="p stat"),
        Quantity("wind_n_mps", "Wind north", "kt", short="Wind N"),
        Quantity("wind_e_mps", "Wind east", "kt", short="Wind E"),
        Quantity("wind_d_mps", "Wind down", "kt", short="Wind D"),
    )
}
"""Displayed quantities by signal name (the per-engine ones: :func:`quantity`)."""

_PER_ENGINE = (
    (re.compile(r"throttle_(\d+)$"), "Throttle {n}", "Thr {n}", "%", 0),
    (re.compile(r"thrust_(\d+)_n$"), "Thrust {n}", "Thrust{n}", "lbf", 0),
)
"""Signals numbered per engine (``throttle_1``, ``thrust_2_n``): label, short label, unit, decimals."""


def quantity(signal: str) -> Quantity | None:
    """How ``signal`` is displayed: its entry of :data:`Q`, or one built for a per-engine signal
    (throttle in %, thrust in lbf); None for a signal the console has no FTE unit for."""
    q = Q.get(signal)
    if q is not None:
        return q
    for pattern, label, short, unit, decimals in _PER_ENGINE:
        m = pattern.match(signal)
        if m:
            n = m.group(1)
            return Quantity(signal, label.format(n=n), unit, decimals, short=short.format(n=n)[:SHORT_W])
    return None


def parse_number(text: str, what: str, *, expected: str = "a number") -> float:
    """A finite number typed into a form field; a ValueError naming the field otherwise
    (``what: 'abc' is not <expected>``).  Every form of the console parses its numbers here."""
    try:
        v = float(text.strip())
    except ValueError:
        raise ValueError(f"{what}: {text.strip()!r} is not {expected}") from None
    if not math.isfinite(v):
        raise ValueError(f"{what} must be finite")
    return v


def parse_whole(text: str, what: str) -> int:
    """A whole number typed into a form field (``7``, ``7.0``); a ValueError naming the field otherwise."""
    v = parse_number(text, what, expected="a whole number")
    if v != int(v):
        raise ValueError(f"{what}: {text.strip()!r} is not a whole number")
    return int(v)


def show(signal: str, values: dict[str, float]) -> str:
    """The formatted value of ``signal`` from a frame's signals ('----' if absent)."""
    return Q[signal].text(values.get(signal))
