"""Display units: what the FTE reads (ft, kt, deg, fpm) from the SI signals of the wire.

One table maps each displayed quantity to its signal, label, display unit (which gives the
factor from SI) and decimals, so the readouts, the strip charts and the instruments all say the
same thing in the same unit.  What an FTE types into a form is read by :func:`parse_number`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from sim_core.units import DEG_PER_RAD, M_PER_FT, MPS_PER_FPM, MPS_PER_KT

FT = 1.0 / M_PER_FT
KT = 1.0 / MPS_PER_KT
FPM = 1.0 / MPS_PER_FPM
DEG = DEG_PER_RAD

PER_SI: dict[str, float] = {
    "ft": FT, "kt": KT, "fpm": FPM, "deg": DEG, "deg/s": DEG, "g": 1.0, "kg": 1.0, "% MAC": 100.0, "%": 100.0, "": 1.0,
}  # fmt: skip
"""Display unit -> display value per SI value (the SI unit is the signal's: m, m/s, rad, rad/s,
kg, or a fraction for the % units; ``""``: a plain number)."""


@dataclass(frozen=True)
class Quantity:
    signal: str
    label: str
    unit: str
    """A unit of :data:`PER_SI`."""
    decimals: int = 1
    wrap360: bool = False
    short: str = ""
    """Label for narrow read-outs (default: the label)."""

    @property
    def factor(self) -> float:
        """Display value = signal value * factor."""
        return PER_SI[self.unit]

    @property
    def fmt(self) -> str:
        return f"{{:8.{self.decimals}f}}"

    def value(self, si: float) -> float:
        v = si * self.factor
        if self.wrap360:
            v = round(v, 1) % 360.0
        return v

    def text(self, si: float | None) -> str:
        if si is None or not math.isfinite(si):
            return "----"
        return self.fmt.format(self.value(si))


Q: dict[str, Quantity] = {
    q.signal: q
    for q in (
        Quantity("alt_msl_m", "Altitude", "ft", 0),
        Quantity("alt_agl_m", "Height AGL", "ft", 0),
        Quantity("cas_mps", "CAS", "kt"),
        Quantity("tas_mps", "TAS", "kt"),
        Quantity("eas_mps", "EAS", "kt"),
        Quantity("gs_mps", "Ground speed", "kt", short="GS"),
        Quantity("mach", "Mach", "", 3),
        Quantity("vs_mps", "Vert. speed", "fpm", 0, short="V/S"),
        Quantity("theta_rad", "Pitch", "deg", 2),
        Quantity("gamma_rad", "Flight path", "deg", 2, short="FPA"),
        Quantity("phi_rad", "Roll", "deg"),
        Quantity("psi_rad", "Heading", "deg", wrap360=True),
        Quantity("track_rad", "Track", "deg", wrap360=True),
        Quantity("alpha_rad", "Alpha", "deg", 2),
        Quantity("beta_rad", "Sideslip", "deg", 2),
        Quantity("p_radps", "Roll rate", "deg/s", 2),
        Quantity("q_radps", "Pitch rate", "deg/s", 2),
        Quantity("r_radps", "Yaw rate", "deg/s", 2),
        Quantity("nz_g", "nz", "g", 2),
        Quantity("ny_g", "ny", "g", 3),
        Quantity("elevator_rad", "Elevator", "deg", 2),
        Quantity("aileron_rad", "Aileron", "deg", 2),
        Quantity("rudder_rad", "Rudder", "deg", 2),
        Quantity("flap_rad", "Flap", "deg"),
        Quantity("mass_kg", "Mass", "kg", 0),
        Quantity("cg_x_mac", "CG", "% MAC", 2),
        Quantity("fuel_kg", "Fuel", "kg"),
        Quantity("throttle_cmd", "Throttle", "%"),
        Quantity("stick_pitch", "Stick pitch", "", 2),
        Quantity("stick_roll", "Stick roll", "", 2),
        Quantity("pedal", "Pedal", "", 2),
    )
}
"""Displayed quantities by signal name."""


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
