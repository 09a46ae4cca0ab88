"""Dryden turbulence per MIL-F-8785C §3.7.2-3.7.3 and MIL-HDBK-1797, discretised exactly.

Sources: MIL-F-8785C, *Flying Qualities of Piloted Airplanes*, 5 Nov 1980, §3.7 (the Dryden
spectra of §3.7.2; the medium/high-altitude scale length of §3.7.2.1, p. 48, and the
probability-of-exceedance intensities of Fig. 7, p. 49; the low-altitude lengths and intensities of
Figs. 10-11, pp. 55-56); MIL-HDBK-1797 for its own notation of the same spectra (as implemented in
Hakim & Arifianto, J. Phys. Conf. Ser. 1005 012017, 2018); and JSBSim's ``FGWinds.cpp``
(JSBSim-Team/jsbsim, ``src/models/atmosphere/``) for the two choices the documents leave open (the
10-ft floor and the 1000-2000 ft interpolation).  Units inside are SI; the scale-length and
intensity laws are stated in ft and ft/s by the documents and are evaluated in those units, then
converted.

**One filter, two documents.**  MIL-HDBK-1797 writes the v and w spectra with lengths that are half
of MIL-F-8785C's: the 1797 spectrum with L(1797) is exactly the 8785C spectrum with
L(8785C) = 2 L(1797), for v, w and p (and so q and r) (substitute and compare; the tests check it).
:func:`scale_lengths_m` returns the lengths as the chosen document states them; the filter always
uses the 8785C form with 8785C lengths (:func:`filter_lengths_m`), converting 1797 lengths by
``L_8785 = 2 L_1797`` for v and w.  So the choice of document changes only the reported lengths,
never the turbulence: pairing one document's formula with the other's lengths (which puts the v,
w, p, q and r corner frequencies off by 2, the disagreement Hakim & Arifianto 2018 found between
their 1797 build and MATLAB's Aerospace Blockset) cannot happen.

**Axes.**  The filter's u, v, w are along the body axes at every altitude (the frozen field flown
along x).  The low-altitude model of 8785C aligns its axes with the mean wind at 20 ft (MATLAB's
Dryden blocks rotate by the wind direction there); that refinement is not implemented.  Rates
follow Etkin (*Dynamics of Atmospheric Flight*, Wiley, 1972): ``p_g = dw_g/dy``,
``q_g = -dw_g/dx``, ``r_g = dv_g/dx`` (the rates of the air's equivalent rigid rotation), so the
aerodynamics see ``omega - omega_g``.

**Altitude.**  Everything uses height above the terrain, clipped below at 10 ft (as JSBSim's
``FGWinds.cpp`` does).  The exact discretisation stays stable at the short lengths this gives,
where an explicit-Euler coefficient ``1 - 2T/tau`` (JSBSim's) turns negative once T > tau/2.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from sim_core.environment.validate import in_range, is_number, one_of
from sim_core.errors import WeatherError
from sim_core.units import M_PER_FT, MPS_PER_KT

Document = Literal["8785c", "1797"]
Intensity = Literal["none", "light", "moderate", "severe"]
DOCUMENTS: tuple[Document, ...] = ("8785c", "1797")
INTENSITIES: tuple[Intensity, ...] = ("none", "light", "moderate", "severe")

# --- MIL-F-8785C constants ------------------------------------------------------------------
H_MIN_FT = 10.0  # low-altitude laws clipped at 10 ft (JSBSim FGWinds.cpp)
H_LOW_FT = 1000.0  # below: low-altitude model (8785C Figs. 10-11)
H_HIGH_FT = 2000.0  # above: medium/high-altitude model (8785C §3.7.2.1, Fig. 7)
L_HIGH_FT = 1750.0  # Dryden scale length above 2000 ft, 8785C §3.7.2.1 p. 48
# W20 of light / moderate / severe low-altitude turbulence: 15 / 30 / 45 kt (MathWorks Aerospace
# Blockset, "Dryden Wind Turbulence Model" reference page, after MIL-F-8785C Fig. 11)
CATEGORY_W20_KT = {"light": 15.0, "moderate": 30.0, "severe": 45.0}
# the 10^-2 / 10^-3 / 10^-5 curves of 8785C Fig. 7 (JSBSim FGWinds.h severities 3, 4, 6)
CATEGORY_POE = {"light": 1e-2, "moderate": 1e-3, "severe": 1e-5}
MAX_W20_MPS = 50.0
MIN_SPEED_MPS = 1.0  # at or below this true airspeed the frozen-field model is meaningless: zero

POE_VALUES: tuple[float, ...] = (2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6)
"""Probability-of-exceedance rows of 8785C Fig. 7 (the row to POE mapping of JSBSim FGWinds.cpp and of
LADAC, iff-gsc/LADAC ``environment/atmosphere/turbulenceIntensityRMS.m``: exponents -0.699, -1 ... -6)."""
POE_ALT_FT = (500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0, 75000.0, 80000.0)
POE_SIGMA_FPS: tuple[tuple[float, ...], ...] = (
    (3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    (4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    (6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0),
    (8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0),
    (11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1),
    (15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1),
    (18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2),
)
"""sigma (ft/s) vs altitude (ft) per POE row: 8785C Fig. 7 (p. 49) as tabulated by JSBSim FGWinds.cpp,
the MathWorks Dryden blocks' ``sigma_vec`` and LADAC (the same numbers in all three); interpolated
linearly in altitude, held beyond the ends."""

SQRT3 = math.sqrt(3.0)
C_SIGMA_P = math.sqrt(0.1 * math.pi**2 * (math.pi / 4.0) ** (1.0 / 3.0))
"""sigma_p = C_SIGMA_P sigma_w / (Lw b^2)^(1/3) = 0.9543...: the exact integral of the 8785C Phi_p
(§3.7.2), derived here: the integral over Omega of 1/(1+(4b Omega/pi)^2) is pi^2/(8b)."""
P_STATIONARY_2 = ((0.5, 0.25), (0.25, 0.25))
"""Stationary covariance of the normalised 2-state (v, w) filter state (see :class:`Dryden`)."""
BLOCK = 4096  # noise rows drawn per block
N_NOISE = 6  # normal draws per step: u, v1, v2, w1, w2, p


def poe_index(poe: float) -> int:
    """The row of 8785C Fig. 7 for a probability of exceedance (one of :data:`POE_VALUES`)."""
    for i, v in enumerate(POE_VALUES):
        if math.isclose(poe, v, rel_tol=1e-9):
            return i
    raise WeatherError(f"turbulence: probability of exceedance {poe!r} is not one of {', '.join(f'{v:g}' for v in POE_VALUES)}")


@dataclass(frozen=True)
class TurbulenceSpec:
    """Which turbulence: by category (``intensity``), or explicitly by ``w20_mps`` (mean wind at
    20 ft, setting the low-altitude intensity) and ``poe`` (the high-altitude row), not both.
    ``spec`` picks the document whose scale lengths are reported (the turbulence is the same)."""

    spec: Document = "8785c"
    intensity: Intensity = "none"
    w20_mps: float | None = None
    poe: float | None = None
    seed: int = 0

    def __post_init__(self) -> None:
        one_of("turbulence", "spec", self.spec, DOCUMENTS)
        one_of("turbulence", "intensity", self.intensity, INTENSITIES)
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or not 0 <= self.seed < 2**63:
            raise WeatherError(f"turbulence: seed must be an integer in 0..2^63-1, got {self.seed!r}")
        explicit = (self.w20_mps is not None, self.poe is not None)
        if self.intensity != "none" and any(explicit):
            raise WeatherError("turbulence: give an intensity or w20 and poe, not both")
        if any(explicit) and not all(explicit):
            raise WeatherError("turbulence: explicit turbulence needs both w20 and poe")
        if self.w20_mps is not None:
            in_range("turbulence", "w20", self.w20_mps, (0.0, MAX_W20_MPS), "m/s")
        if self.poe is not None:
            if not is_number(self.poe):
                raise WeatherError(f"turbulence: probability of exceedance must be a number, got {self.poe!r}")
            poe_index(self.poe)

    @property
    def active(self) -> bool:
        return self.intensity != "none" or self.w20_mps is not None

    def parameters(self) -> tuple[float, float] | None:
        """``(w20_mps, poe)`` in effect, or None when off."""
        if self.intensity != "none":
            return CATEGORY_W20_KT[self.intensity] * MPS_PER_KT, CATEGORY_POE[self.intensity]
        if self.w20_mps is not None and self.poe is not None:
            return float(self.w20_mps), float(self.poe)
        return None


# --- scale lengths and intensities ---------------------------------------------------------
def _low_den(h_ft: float) -> float:
    return 0.177 + 0.000823 * h_ft  # 8785C Figs. 10-11, pp. 55-56


def _lengths_8785c_ft(h_ft: float) -> tuple[float, float, float]:
    """(Lu, Lv, Lw) in ft per 8785C; h already clipped at 10 ft."""
    if h_ft < H_LOW_FT:
        lu = h_ft / _low_den(h_ft) ** 1.2
        return lu, lu, h_ft
    if h_ft < H_HIGH_FT:
        # 1000-2000 ft: parameters interpolated linearly in h, as JSBSim FGWinds.cpp does
        # (L = 1000 + 0.75 (h - 1000) ft), from the 1000-ft values to 1750 ft.
        el = H_LOW_FT + (L_HIGH_FT - H_LOW_FT) * (h_ft - H_LOW_FT) / (H_HIGH_FT - H_LOW_FT)
        return el, el, el
    return L_HIGH_FT, L_HIGH_FT, L_HIGH_FT


def _poe_sigma_fps(h_ft: float, row: int) -> float:
    sig = POE_SIGMA_FPS[row]
    if h_ft <= POE_ALT_FT[0]:
        return sig[0]
    for k in range(1, len(POE_ALT_FT)):
        if h_ft <= POE_ALT_FT[k]:
            h0, h1 = POE_ALT_FT[k - 1], POE_ALT_FT[k]
            return sig[k - 1] + (sig[k] - sig[k - 1]) * (h_ft - h0) / (h1 - h0)
    return sig[-1]


def _sigmas_fps(h_ft: float, w20_fps: float, row: int) -> tuple[float, float, float]:
    """(sigma_u, sigma_v, sigma_w) in ft/s; h already clipped at 10 ft."""
    sw_low = 0.1 * w20_fps  # 8785C Fig. 11: sigma_w = 0.1 W20
    if h_ft < H_LOW_FT:
        su = sw_low / _low_den(h_ft) ** 0.4  # 8785C Fig. 11: the 0.4 exponent, not the length's 1.2
        return su, su, sw_low
    if h_ft < H_HIGH_FT:
        # JSBSim's interpolation (FGWinds.cpp): sigma = 0.1 W20 + (h-1000)/1000 (POE(h) - 0.1 W20)
        s = sw_low + (h_ft - H_LOW_FT) / (H_HIGH_FT - H_LOW_FT) * (_poe_sigma_fps(h_ft, row) - sw_low)
        return s, s, s
    s = _poe_sigma_fps(h_ft, row)
    return s, s, s


def scale_lengths_m(h_agl_m: float, spec: Document = "8785c") -> tuple[float, float, float]:
    """(Lu, Lv, Lw) in m at ``h_agl_m`` as document ``spec`` states them (1797: Lv = Lu/2 and
    Lw = h/2 at low altitude, Lv = Lw = 875 ft above 2000 ft; MIL-HDBK-1797 as implemented by
    Hakim & Arifianto 2018 and UASLab/OpenFlightAnalysis ``Core/Environment.py``)."""
    lu, lv, lw = _lengths_8785c_ft(max(h_agl_m / M_PER_FT, H_MIN_FT))
    if spec == "1797":
        lv, lw = lv / 2.0, lw / 2.0
    else:
        one_of("turbulence", "spec", spec, DOCUMENTS)
    return lu * M_PER_FT, lv * M_PER_FT, lw * M_PER_FT


def filter_lengths_m(h_agl_m: float) -> tuple[float, float, float]:
    """The lengths the filter uses: 8785C's (the 1797 v and w lengths times 2)."""
    return scale_lengths_m(h_agl_m, "8785c")


def intensities_mps(h_agl_m: float, w20_mps: float, poe: float) -> tuple[float, float, float]:
    """(sigma_u, sigma_v, sigma_w) in m/s at ``h_agl_m`` (the same in 8785C and 1797)."""
    s = _sigmas_fps(max(h_agl_m / M_PER_FT, H_MIN_FT), w20_mps / M_PER_FT, poe_index(poe))
    return s[0] * M_PER_FT, s[1] * M_PER_FT, s[2] * M_PER_FT


def sigma_p_radps(sigma_w_mps: float, lw_m: float, span_m: float) -> float:
    """The exact rms of the 8785C Phi_p: 0.9543 sigma_w / (Lw b^2)^(1/3) (8785C Lw)."""
    return C_SIGMA_P * sigma_w_mps / float((lw_m * span_m * span_m) ** (1.0 / 3.0))


# --- analytic spectra (one-sided, per rad/s; the MIL-F-8785C §3.7.2 forms with 8785C lengths) ---
def analytic_psd_u(omega: np.ndarray, *, sigma_mps: float, length_m: float, tas_mps: float) -> np.ndarray:
    """Phi_u(omega) = sigma^2 (2L/(pi V)) / (1 + (L omega/V)^2)."""
    x = length_m * np.asarray(omega, dtype=float) / tas_mps
    return sigma_mps**2 * (2.0 * length_m / (math.pi * tas_mps)) / (1.0 + x * x)


def analytic_psd_vw(omega: np.ndarray, *, sigma_mps: float, length_m: float, tas_mps: float) -> np.ndarray:
    """Phi_v or Phi_w(omega) = sigma^2 (L/(pi V)) (1 + 3 (L omega/V)^2) / (1 + (L omega/V)^2)^2."""
    x2 = (length_m * np.asarray(omega, dtype=float) / tas_mps) ** 2
    return sigma_mps**2 * (length_m / (math.pi * tas_mps)) * (1.0 + 3.0 * x2) / (1.0 + x2) ** 2


analytic_psd_v = analytic_psd_vw
analytic_psd_w = analytic_psd_vw


def analytic_psd_p(omega: np.ndarray, *, sigma_w_mps: float, lw_m: float, span_m: float, tas_mps: float) -> np.ndarray:
    """Phi_p(omega) = (sigma_w^2/(Lw V)) 0.8 (pi Lw/(4b))^(1/3) / (1 + (4b omega/(pi V))^2)."""
    om = np.asarray(omega, dtype=float)
    c = 0.8 * float((math.pi * lw_m / (4.0 * span_m)) ** (1.0 / 3.0))
    return sigma_w_mps**2 / (lw_m * tas_mps) * c / (1.0 + (4.0 * span_m * om / (math.pi * tas_mps)) ** 2)


def analytic_psd_q(omega: np.ndarray, *, sigma_w_mps: float, lw_m: float, span_m: float, tas_mps: float) -> np.ndarray:
    """Phi_q(omega) = (omega/V)^2 / (1 + (4b omega/(pi V))^2) Phi_w(omega)."""
    om = np.asarray(omega, dtype=float)
    g = (om / tas_mps) ** 2 / (1.0 + (4.0 * span_m * om / (math.pi * tas_mps)) ** 2)
    return np.asarray(g * analytic_psd_vw(om, sigma_mps=sigma_w_mps, length_m=lw_m, tas_mps=tas_mps), dtype=float)


def analytic_psd_r(omega: np.ndarray, *, sigma_v_mps: float, lv_m: float, span_m: float, tas_mps: float) -> np.ndarray:
    """Phi_r(omega) = (omega/V)^2 / (1 + (3b omega/(pi V))^2) Phi_v(omega)."""
    om = np.asarray(omega, dtype=float)
    g = (om / tas_mps) ** 2 / (1.0 + (3.0 * span_m * om / (math.pi * tas_mps)) ** 2)
    return np.asarray(g * analytic_psd_vw(om, sigma_mps=sigma_v_mps, length_m=lv_m, tas_mps=tas_mps), dtype=float)


# --- exact discretisation -------------------------------------------------------------------
def first_order_coefficients(dt: float, tau: float) -> tuple[float, float]:
    """(a, b) of the exact unit-variance first-order Markov step x+ = a x + b eta, eta ~ N(0,1):
    a = e^(-T/tau), b = sqrt(1 - e^(-2T/tau))."""
    r = dt / tau
    return math.exp(-r), math.sqrt(-math.expm1(-2.0 * r))


def _exp_tail3(x: float) -> float:
    """e^x - 1 - x - x^2/2 without cancellation (x >= 0)."""
    if x < 0.5:
        s = 1.0
        for n in range(16, 3, -1):  # x^3/3! (1 + x/4 (1 + x/5 (1 + ...))), 13 terms: < 1e-17 relative
            s = 1.0 + x * s / n
        return x * x * x / 6.0 * s
    return math.expm1(x) - x - 0.5 * x * x


def two_state_coefficients(dt: float, tau: float) -> tuple[float, float, float, float]:
    """(e, l11, l21, l22) of the exact step of the normalised 2-state filter (see :class:`Dryden`):
    x+ = e [[1, 0], [a, 1]] x + [[l11, 0], [l21, l22]] eta, with a = T/tau, e = e^(-a), and the lower
    triangle the Cholesky factor of Qd = [[I0, I1], [I1, I2]], I_k = int_0^a u^k e^(-2u) du."""
    a = dt / tau
    x = 2.0 * a
    if x > 60.0:  # e^-60 is below double precision relative to the limits
        i0, i1, i2 = 0.5, 0.25, 0.25
    else:
        em = math.exp(-x)
        t3 = _exp_tail3(x)
        i0 = -0.5 * math.expm1(-x)  # (1 - e^-2a)/2
        i1 = 0.25 * em * (t3 + 0.5 * x * x)  # (1 - e^-2a (1 + 2a))/4
        i2 = 0.25 * em * t3  # (1 - e^-2a (1 + 2a + 2a^2))/4
    l11 = math.sqrt(i0)
    l21 = i1 / l11
    l22 = math.sqrt(max(i0 * i2 - i1 * i1, 0.0) / i0)
    return math.exp(-a), l11, l21, l22


class Dryden:
    """Dryden turbulence generator: u, v, w (m/s, body axes) and p, q, r (rad/s, body axes).

    **u** (exact first-order Markov): the normalised state ``xu`` has unit variance,
    ``xu+ = e^(-T/tau) xu + sqrt(1 - e^(-2T/tau)) eta``, tau = Lu/V, and ``u_g = sigma_u xu``.

    **v, w** (8785C second-order form).  ``Hw(s) = sigma sqrt(tau/pi) (1 + sqrt3 tau s)/(1 + tau s)^2``
    (tau = Lw/V) driven by white noise n of two-sided intensity pi (the spectra are |H|^2 times a
    one-sided PSD of 1, which is a two-sided intensity of pi in the per-rad/s convention
    sigma^2 = int_0^inf Phi d omega).  By partial fractions ``(1 + sqrt3 tau s)/(1 + tau s)^2 =
    sqrt3/(1 + tau s) + (1 - sqrt3)/(1 + tau s)^2``, so ``y = K (sqrt3 x1 + (1 - sqrt3) x2)`` with
    ``x1 = n/(1 + tau s)``, ``x2 = x1/(1 + tau s)``, K = sigma sqrt(tau/pi).  State form
    ``dx/dt = F x + G n``, ``F = (1/tau) [[-1, 0], [1, -1]]``, ``G = (1/tau) [1, 0]^T``.

    * Transition: F = (-I + N)/tau with N = [[0, 0], [1, 0]] nilpotent, so
      ``e^(FT) = e^(-a) [[1, 0], [a, 1]]``, a = T/tau.
    * Noise: ``Qd = int_0^T e^(Fs) G pi G^T e^(F^T s) ds``; ``e^(Fs) G = (1/tau) e^(-s/tau) [1, s/tau]^T``,
      and with u = s/tau, ``Qd = (pi/tau) int_0^a e^(-2u) [[1, u], [u, u^2]] du = (pi/tau) [[I0, I1], [I1, I2]]``,
      ``I0 = (1 - e^(-2a))/2``, ``I1 = (1 - e^(-2a)(1 + 2a))/4``, ``I2 = (1 - e^(-2a)(1 + 2a + 2a^2))/4``.
    * Normalisation: the state kept is ``x~ = sqrt(tau/pi) x``, whose noise covariance is
      ``[[I0, I1], [I1, I2]]`` and whose stationary covariance (a -> inf) is ``[[1/2, 1/4], [1/4, 1/4]]``,
      independent of tau; the output is ``y = sigma (sqrt3 x~1 + (1 - sqrt3) x~2)`` and its stationary
      variance is ``sigma^2 (3/2 + sqrt3 (1 - sqrt3)/2 + (1 - sqrt3)^2/4) = sigma^2``.
    * The noise enters through the 2x2 Cholesky factor of ``[[I0, I1], [I1, I2]]``; the exponential
      tails are evaluated without cancellation, so the factor is accurate for T << tau.

    **p**: the first-order 8785C Hp (corner tau_p = 4b/(pi V)) with its own noise, exact as for u,
    with sigma_p from :func:`sigma_p_radps`.

    **q, r**: ``q_g = -(dw_g/dt)/V`` through ``1/(1 + (4b/(pi V)) s)`` and ``r_g = +(dv_g/dt)/V``
    through ``1/(1 + (3b/(pi V)) s)``; the derivative is the step's backward difference of the
    filter output (at this step's sigma), held over the step, and the lag is discretised exactly
    for that held input (ZOH): ``q+ = e^(-T/tq) q + (1 - e^(-T/tq)) (-(w_k - w_{k-1})/(V T))``.

    All coefficients are recomputed every step from V and h.  The filter state is normalised, so a
    change of sigma (altitude, intensity) scales the output at once.  The state starts in the
    stationary distribution (turbulence at full strength from the first step; q and r start at 0).

    **Noise**: counter-based blocks of N(0,1): block k is drawn from PCG64 seeded with
    ``SeedSequence(seed, spawn_key=(k,))``, 6 numbers a step.  The state (:attr:`state`) is the filter
    state plus the block number and the index within it, so :meth:`set_state` reproduces the
    sequence exactly.
    """

    def __init__(self, spec: TurbulenceSpec, span_m: float) -> None:
        if isinstance(span_m, bool) or not isinstance(span_m, (int, float)) or not math.isfinite(span_m) or not span_m > 0.0:
            raise WeatherError(f"turbulence: the wingspan must be a positive number of metres, got {span_m!r}")
        self._b = float(span_m)
        self._spec = spec
        self._set_parameters()
        self.reset()

    # --- configuration ---------------------------------------------------------------------
    @property
    def spec(self) -> TurbulenceSpec:
        return self._spec

    def set_spec(self, spec: TurbulenceSpec) -> None:
        """Change the turbulence; the filter state carries on unless the seed changes (then reset)."""
        old_seed = self._spec.seed
        self._spec = spec
        self._set_parameters()
        if spec.seed != old_seed:
            self.reset()

    def _set_parameters(self) -> None:
        p = self._spec.parameters()
        self._on = p is not None
        self._w20_fps = p[0] / M_PER_FT if p is not None else 0.0
        self._row = poe_index(p[1]) if p is not None else 0

    # --- noise -------------------------------------------------------------------------------
    def _load_block(self, k: int) -> None:
        ss = np.random.SeedSequence(self._spec.seed, spawn_key=(k,))
        self._block: list[list[float]] = np.random.Generator(np.random.PCG64(ss)).standard_normal((BLOCK, N_NOISE)).tolist()
        self._block_no = k

    def reset(self) -> None:
        """Back to the start of the seed's sequence, the state drawn from the stationary distribution."""
        self._load_block(0)
        n0, n1, n2, n3, n4, n5 = self._block[0]
        self._index = 1
        # Cholesky of [[1/2, 1/4], [1/4, 1/4]] = [[1/sqrt2, 0], [sqrt2/4, sqrt(1/8)]]
        c11, c21, c22 = math.sqrt(0.5), math.sqrt(2.0) / 4.0, math.sqrt(0.125)
        self._x = [n0, c11 * n1, c21 * n1 + c22 * n2, c11 * n3, c21 * n3 + c22 * n4, n5, 0.0, 0.0]
        self._last = np.zeros(6)

    @property
    def state(self) -> np.ndarray:
        """A copy of the state: xu, xv1, xv2, xw1, xw2, xp, q, r, block number, index."""
        return np.array([*self._x, float(self._block_no), float(self._index)])

    def set_state(self, state: np.ndarray) -> None:
        s = np.asarray(state, dtype=float)
        if s.shape != (10,) or not np.all(np.isfinite(s)):
            raise WeatherError(f"turbulence: a state is 10 finite numbers, got shape {s.shape}")
        k, i = int(s[8]), int(s[9])
        if k != self._block_no:
            self._load_block(k)
        self._index = i
        self._x = [float(v) for v in s[:8]]

    # --- the step ----------------------------------------------------------------------------
    def step(self, dt: float, tas_mps: float, alt_agl_m: float) -> np.ndarray:
        """Advance by ``dt`` and return (u_g, v_g, w_g [m/s], p_g, q_g, r_g [rad/s]), body axes."""
        if not self._on or not tas_mps > MIN_SPEED_MPS:
            return np.zeros(6)
        if not dt > 0.0:
            return self._last.copy()
        i = self._index
        if i >= BLOCK:
            self._load_block(self._block_no + 1)
            i = 0
        n0, n1, n2, n3, n4, n5 = self._block[i]
        self._index = i + 1

        h_ft = max(alt_agl_m / M_PER_FT, H_MIN_FT)
        lu, lv, lw = _lengths_8785c_ft(h_ft)
        su, sv, sw = _sigmas_fps(h_ft, self._w20_fps, self._row)
        lu, lv, lw = lu * M_PER_FT, lv * M_PER_FT, lw * M_PER_FT
        su, sv, sw = su * M_PER_FT, sv * M_PER_FT, sw * M_PER_FT
        v = tas_mps
        b = self._b
        xu, xv1, xv2, xw1, xw2, xp, q, r = self._x

        ru = dt * v / lu
        xu = math.exp(-ru) * xu + math.sqrt(-math.expm1(-2.0 * ru)) * n0

        e, l11, l21, l22 = two_state_coefficients(dt, lv / v)
        a = dt * v / lv
        yv_old = SQRT3 * xv1 + (1.0 - SQRT3) * xv2
        xv1, xv2 = e * xv1 + l11 * n1, e * (a * xv1 + xv2) + l21 * n1 + l22 * n2
        yv = SQRT3 * xv1 + (1.0 - SQRT3) * xv2

        e, l11, l21, l22 = two_state_coefficients(dt, lw / v)
        a = dt * v / lw
        yw_old = SQRT3 * xw1 + (1.0 - SQRT3) * xw2
        xw1, xw2 = e * xw1 + l11 * n3, e * (a * xw1 + xw2) + l21 * n3 + l22 * n4
        yw = SQRT3 * xw1 + (1.0 - SQRT3) * xw2

        rq = dt * math.pi * v / (4.0 * b)  # T / tau_q = T / tau_p, tau = 4b/(pi V)
        eq = math.exp(-rq)
        xp = eq * xp + math.sqrt(-math.expm1(-2.0 * rq)) * n5
        q = eq * q - math.expm1(-rq) * (-sw * (yw - yw_old) / (v * dt))
        rr = dt * math.pi * v / (3.0 * b)  # tau_r = 3b/(pi V)
        r = math.exp(-rr) * r - math.expm1(-rr) * (sv * (yv - yv_old) / (v * dt))

        self._x = [xu, xv1, xv2, xw1, xw2, xp, q, r]
        p = C_SIGMA_P * sw / (lw * b * b) ** (1.0 / 3.0) * xp
        out = np.array([su * xu, sv * yv, sw * yw, p, q, r])
        self._last = out
        return out.copy()
