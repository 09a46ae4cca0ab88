"""Dryden turbulence: scale lengths and intensities, the exact discretisation, statistics and PSD.

Reference values are those of MIL-F-8785C (5 Nov 1980) §3.7 and its Figs. 7, 10 and 11, evaluated
at the tested heights; statistical tolerances follow from first principles: for a Gaussian process
the time average of x^2 over T_run has the relative standard deviation sqrt(2 T_rho / T_run), with
T_rho the integral of the squared autocorrelation over all lags (Bendat & Piersol, *Random Data*,
the random error of mean-square estimates): T_rho = L/V for u (rho = e^(-V tau/L)) and 0.625 L/V
for v and w (rho = (1 - V tau/2L) e^(-V tau/L)).  Fixed seeds make the outcome deterministic.
"""

from __future__ import annotations

import math
from typing import Any, Callable

import mpmath
import numpy as np
import pytest
from scipy.integrate import quad
from scipy.linalg import solve_discrete_lyapunov
from scipy.signal import welch

from sim_core.environment.turbulence import (
    C_SIGMA_P,
    Dryden,
    Intensity,
    TurbulenceSpec,
    analytic_psd_p,
    analytic_psd_q,
    analytic_psd_r,
    analytic_psd_u,
    analytic_psd_vw,
    filter_lengths_m,
    first_order_coefficients,
    intensities_mps,
    scale_lengths_m,
    sigma_p_radps,
    two_state_coefficients,
)
from sim_core.errors import WeatherError

FT = 0.3048
KT = 1852.0 / 3600.0
SQ3 = math.sqrt(3.0)
C_OUT = np.array([SQ3, 1.0 - SQ3])  # y = sigma (sqrt3 x1 + (1 - sqrt3) x2)


# --- scale lengths and intensities -------------------------------------------------------------
@pytest.mark.parametrize(
    "h_ft, ratio, lu_ft",
    [(10, 1.963, 75.6), (50, 1.839, 310.8), (100, 1.716, 505.2), (200, 1.537, 725.8), (500, 1.236, 944.7), (1000, 1.000, 1000.0)],
)
def test_low_altitude_reference_table(h_ft: float, ratio: float, lu_ft: float) -> None:
    """Oracle: MIL-F-8785C Figs. 10-11 (pp. 55-56): sigma_u/sigma_w = 1/(0.177 + 0.000823 h)^0.4
    and Lu = h/(0.177 + 0.000823 h)^1.2, evaluated by hand at these heights to the digits given
    (half a unit of the last digit); Lw = h (8785C)."""
    su, sv, sw = intensities_mps(h_ft * FT, 30.0 * KT, 1e-3)
    lu, lv, lw = scale_lengths_m(h_ft * FT, "8785c")
    assert abs(su / sw - ratio) <= 5e-4 and sv == su
    assert sw == pytest.approx(0.1 * 30.0 * KT, rel=1e-12)
    assert abs(lu / FT - lu_ft) <= 0.05 and lv == lu and lw == pytest.approx(h_ft * FT, rel=1e-12)


def test_1797_lengths_are_half_of_8785c_for_v_and_w() -> None:
    """Oracle: MIL-HDBK-1797 (as implemented by Hakim & Arifianto, J. Phys. Conf. Ser. 1005 012017,
    2018, and UASLab/OpenFlightAnalysis): Lw = h/2 and Lv = Lu/2 at low altitude and
    Lu = 2Lv = 2Lw = 1750 ft above 2000 ft; its spectrum with these lengths is the 8785C one with
    L(8785C) = 2 L(1797), which is what the filter uses."""
    for h_ft in (10.0, 100.0, 700.0, 1500.0, 2000.0, 5000.0, 30000.0):
        lu7, lv7, lw7 = scale_lengths_m(h_ft * FT, "1797")
        lu8, lv8, lw8 = scale_lengths_m(h_ft * FT, "8785c")
        assert lu7 == lu8 and lv7 == pytest.approx(lv8 / 2) and lw7 == pytest.approx(lw8 / 2)
        assert filter_lengths_m(h_ft * FT) == (lu8, lv8, lw8)
    assert scale_lengths_m(100.0 * FT, "1797")[2] == pytest.approx(50.0 * FT)
    assert np.allclose(scale_lengths_m(3000.0 * FT, "1797"), np.array([1750.0, 875.0, 875.0]) * FT)
    assert np.allclose(scale_lengths_m(3000.0 * FT, "8785c"), np.array([1750.0, 1750.0, 1750.0]) * FT)


def test_spectra_of_both_documents_agree() -> None:
    """Oracle: the MIL-HDBK-1797 form sigma^2 (2L/pi)(1 + 12(L Omega)^2)/(1 + 4(L Omega)^2)^2 with
    the 1797 length equals the MIL-F-8785C §3.7.2 form with the 8785C length (evaluated numerically)."""
    omega = np.linspace(0.0, 20.0, 201)
    v, sigma = 80.0, 2.0
    for h in (5.0, 100.0, 1000.0):
        l7 = scale_lengths_m(h, "1797")[2]
        big = l7 * omega / v
        phi_1797 = sigma**2 * (2.0 * l7 / (math.pi * v)) * (1.0 + 12.0 * big**2) / (1.0 + 4.0 * big**2) ** 2
        phi_8785 = analytic_psd_vw(omega, sigma_mps=sigma, length_m=scale_lengths_m(h, "8785c")[2], tas_mps=v)
        assert np.allclose(phi_1797, phi_8785, rtol=1e-12)


def _parameters(intensity: Intensity) -> tuple[float, float]:
    """(w20_mps, poe) of a turbulence category."""
    p = TurbulenceSpec(intensity=intensity).parameters()
    assert p is not None
    return p


def test_poe_table_at_2000_ft() -> None:
    """Oracle: MIL-F-8785C Fig. 7 (p. 49, as tabulated in JSBSim FGWinds.cpp): at 2000 ft the table
    interpolated by hand gives light 6.96, moderate 9.73 and severe 18.28 ft/s (the 1e-2, 1e-3, 1e-5
    rows), isotropic; unrounded (linear between 1750 and 3750 ft, 1/8 of the way): 6.9625, 9.725,
    18.275."""
    cases: tuple[tuple[Intensity, float, float], ...] = (("light", 6.96, 6.9625), ("moderate", 9.73, 9.725), ("severe", 18.28, 18.275))
    for intensity, rounded, exact in cases:
        w20, poe = _parameters(intensity)
        s = intensities_mps(2000.0 * FT, w20, poe)
        assert s[0] == s[1] == s[2] and s[0] / FT == pytest.approx(exact, rel=1e-12) and abs(s[0] / FT - rounded) <= 0.0051


def test_categories_w20() -> None:
    """Oracle: the MathWorks Aerospace Blockset "Dryden Wind Turbulence Model" reference page (after
    MIL-F-8785C): W20 = 15 / 30 / 45 kt for light / moderate / severe = 7.72 / 15.43 / 23.15 m/s."""
    cases: tuple[tuple[Intensity, float], ...] = (("light", 7.72), ("moderate", 15.43), ("severe", 23.15))
    for intensity, want in cases:
        w20, _ = _parameters(intensity)
        assert abs(w20 - want) <= 0.005


def test_transition_band_interpolates_like_jsbsim() -> None:
    """Oracle: JSBSim FGWinds.cpp: between 1000 and 2000 ft, L = 1000 + 0.75 (h - 1000) ft
    and sigma = 0.1 W20 + (h - 1000)/1000 (POE(h) - 0.1 W20); POE(1500 ft) on the 1e-3 row is
    8.6 + (9.6 - 8.6)(1000/1250) = 9.4 ft/s (linear between 500 and 1750 ft)."""
    w20 = 30.0 * KT
    lu, lv, lw = scale_lengths_m(1500.0 * FT, "8785c")
    assert lu == lv == lw and lu / FT == pytest.approx(1375.0)
    s = intensities_mps(1500.0 * FT, w20, 1e-3)[0] / FT
    sw_low = 0.1 * w20 / FT
    assert s == pytest.approx(sw_low + 0.5 * (9.4 - sw_low), rel=1e-12)
    # continuous at both ends
    assert intensities_mps(999.999 * FT, w20, 1e-3)[0] == pytest.approx(intensities_mps(1000.0 * FT, w20, 1e-3)[0], rel=1e-5)
    assert intensities_mps(1999.999 * FT, w20, 1e-3)[0] == pytest.approx(intensities_mps(2000.0 * FT, w20, 1e-3)[0], rel=1e-5)


def test_low_altitude_clipped_at_10_ft() -> None:
    """Oracle: JSBSim FGWinds.cpp: the low-altitude laws are clipped at 10 ft, so the ground and
    below give the 10-ft values."""
    assert scale_lengths_m(-5.0, "8785c") == scale_lengths_m(0.0, "8785c") == scale_lengths_m(10.0 * FT, "8785c")
    assert intensities_mps(0.0, 10.0, 1e-2) == intensities_mps(10.0 * FT, 10.0, 1e-2)


def test_sigma_p_constant() -> None:
    """Oracle: first principles: the exact rms of the MIL-F-8785C Phi_p, 0.9543 sigma_w/(Lw b^2)^(1/3)
    (its closed-form integral), and the numerical integral of Phi_p (scipy quad)."""
    assert C_SIGMA_P == pytest.approx(0.9543, abs=5e-5)
    sw, lw, b, v = 1.5, 300.0, 11.0, 90.0
    var = quad(lambda w: float(analytic_psd_p(w, sigma_w_mps=sw, lw_m=lw, span_m=b, tas_mps=v)), 0.0, np.inf)[0]
    assert math.sqrt(var) == pytest.approx(sigma_p_radps(sw, lw, b), rel=1e-6)


def test_analytic_spectra_integrate_to_sigma_squared() -> None:
    """Oracle: MIL-F-8785C §3.7.2: every one-sided Phi integrates to sigma^2 (scipy quad)."""
    s, length, v = 1.7, 150.0, 70.0
    for fn in (analytic_psd_u, analytic_psd_vw):
        var = quad(lambda w: float(fn(w, sigma_mps=s, length_m=length, tas_mps=v)), 0.0, np.inf, limit=200)[0]
        assert var == pytest.approx(s * s, rel=1e-6)


# --- exact discretisation: deterministic --------------------------------------------------------
def _van_loan(dt: float, tau: float) -> tuple[np.ndarray, np.ndarray]:
    """Independent numerical discretisation (Van Loan, IEEE TAC 23(3), 1978, sec. 4) of the 2-state
    filter dx = F x dt + G dn with noise intensity pi, in the normalised coordinates
    x~ = sqrt(tau/pi) x, evaluated in 60-digit arithmetic (mpmath's matrix exponential).

    The reference must be more accurate than what it checks: in double precision (scipy's
    ``expm``) the exponential of the block matrix loses ~1e-5 of the covariance at dt/tau = 10,
    more than the closed forms' own rounding error (~1e-16)."""
    with mpmath.workdps(60):
        h, t = mpmath.mpf(dt), mpmath.mpf(tau)
        f = mpmath.matrix([[-1, 0], [1, -1]]) / t
        g = mpmath.matrix([[1 / t], [0]])
        gqg = g * g.T * mpmath.pi
        m = mpmath.zeros(4, 4)
        for i in range(2):
            for j in range(2):
                m[i, j], m[i, 2 + j], m[2 + i, 2 + j] = -f[i, j], gqg[i, j], f[j, i]
        e = mpmath.expm(m * h)
        phi = mpmath.matrix([[e[2 + j, 2 + i] for j in range(2)] for i in range(2)])
        q = phi * mpmath.matrix([[e[i, 2 + j] for j in range(2)] for i in range(2)]) * t / mpmath.pi
        return np.array(phi.tolist(), dtype=float), np.array(q.tolist(), dtype=float)


def _two_state_matrices(dt: float, tau: float) -> tuple[np.ndarray, np.ndarray]:
    e, l11, l21, l22 = two_state_coefficients(dt, tau)
    return e * np.array([[1.0, 0.0], [dt / tau, 1.0]]), np.array([[l11, 0.0], [l21, l22]])


@pytest.mark.parametrize("dt, tau", [(1 / 120, 5.334), (1 / 400, 10.7), (1 / 50, 0.0305), (1 / 120, 0.03), (1e-4, 20.0), (0.05, 0.005)])
def test_two_state_coefficients_match_van_loan(dt: float, tau: float) -> None:
    """Oracle: Van Loan's matrix-exponential method (an independent numerical discretisation,
    evaluated to 60 digits) gives the transition matrix and the discrete noise covariance; the
    closed forms must match them to 1e-12 (relative to the covariance scale), and every element of
    the covariance to 1e-9 of itself (the off-diagonal and the second state's variance are orders
    of magnitude smaller than the first state's at small dt/tau)."""
    phi_ref, q_ref = _van_loan(dt, tau)
    phi, chol = _two_state_matrices(dt, tau)
    assert np.max(np.abs(phi - phi_ref)) <= 1e-12
    q = chol @ chol.T
    assert np.max(np.abs(q - q_ref)) <= 1e-12 * q_ref[0, 0]
    assert np.all(np.abs(q - q_ref) <= 1e-9 * np.abs(q_ref))
    a, b = first_order_coefficients(dt, tau)
    assert a == pytest.approx(math.exp(-dt / tau), rel=1e-12) and b == pytest.approx(math.sqrt(1.0 - math.exp(-2 * dt / tau)), rel=1e-6)


@pytest.mark.parametrize("dt", [1 / 50, 1 / 120, 1 / 400])
def test_stationary_variance_by_lyapunov(dt: float) -> None:
    """Oracle: first principles: the discrete model's stationary variance (discrete Lyapunov
    equation, scipy) equals sigma^2 within 0.5 % (exact discretisation: to rounding) at
    V = 100 m/s for L = 533 m (1750 ft, 8785C's high-altitude length) and a short L = 3 m;
    u: a^2 P + b^2 = P."""
    for length in (533.0, 3.048):
        tau = length / 100.0
        phi, chol = _two_state_matrices(dt, tau)
        p = solve_discrete_lyapunov(phi, chol @ chol.T)
        assert C_OUT @ p @ C_OUT == pytest.approx(1.0, rel=5e-3)
        assert C_OUT @ p @ C_OUT == pytest.approx(1.0, rel=1e-9)
        a, b = first_order_coefficients(dt, tau)
        assert solve_discrete_lyapunov(np.array([[a]]), np.array([[b * b]]))[0, 0] == pytest.approx(1.0, rel=1e-9)


def _alias(fn: Callable[[np.ndarray], np.ndarray], omega: np.ndarray, omega_s: float, k: int = 2000) -> np.ndarray:
    """sum_k Phi(|omega + k omega_s|): the spectrum of the samples of a continuous process."""
    ks = np.arange(-k, k + 1)[:, None]
    return fn(np.abs(omega[None, :] + ks * omega_s)).sum(axis=0)


@pytest.mark.parametrize("dt", [1 / 50, 1 / 120, 1 / 400])
@pytest.mark.parametrize("length", [533.0, 3.048])
def test_discrete_psd_equals_aliased_dryden(dt: float, length: float) -> None:
    """Oracle: sampling (Poisson summation): the samples of a continuous stationary process have
    the one-sided PSD sum_k Phi(|omega + k omega_s|); an exact discretisation reproduces the
    samples, so its PSD (T/pi)|c (zI - Phi)^-1 L|^2 (unit-variance noise of step T) equals the aliased
    8785C Phi_w up to Nyquist (1e-3; the alias sum is cut at +/-2000, error < 3e-4).  Below fs/20,
    for L = 533 m, it is within 2 % of the un-aliased Phi itself.  Checked at dt = 1/50, 1/120, 1/400."""
    v, sigma = 100.0, 1.5
    ws = 2.0 * math.pi / dt
    omega = np.linspace(0.002, 0.5, 120) * ws
    phi, chol = _two_state_matrices(dt, length / v)
    z = np.exp(1j * omega * dt)
    h = np.array([C_OUT @ np.linalg.solve(zz * np.eye(2) - phi, chol) for zz in z])  # (n, 2) per noise input
    phi_d = dt / math.pi * sigma**2 * np.sum(np.abs(h) ** 2, axis=1)
    dryden = lambda w: analytic_psd_vw(w, sigma_mps=sigma, length_m=length, tas_mps=v)  # noqa: E731
    assert np.allclose(phi_d, _alias(dryden, omega, ws), rtol=1e-3)
    if length > 100.0:
        low = omega <= ws / 20.0
        assert np.allclose(phi_d[low], dryden(omega[low]), rtol=0.02)
    # u: first order
    a, b = first_order_coefficients(dt, length / v)
    phi_u = dt / math.pi * sigma**2 * np.abs(b / (z - a)) ** 2
    assert np.allclose(phi_u, _alias(lambda w: analytic_psd_u(w, sigma_mps=sigma, length_m=length, tas_mps=v), omega, ws), rtol=1e-3)


def test_w_autocorrelation_zero_and_minimum() -> None:
    """Oracle: first principles: the autocorrelation of the 8785C Phi_w (its inverse Fourier transform),
    (1 - s/2) e^-s with s = V tau/L, crosses zero at tau = 2L/V and has its minimum -e^-3/2 = -0.0249
    at 3L/V; the discrete model's is c Phi^k P c / (c P c)."""
    dt, tau = 0.01, 0.5  # 2 tau = 100 steps, 3 tau = 150 steps
    phi, chol = _two_state_matrices(dt, tau)
    p = solve_discrete_lyapunov(phi, chol @ chol.T)
    rho = [C_OUT @ np.linalg.matrix_power(phi, k) @ p @ C_OUT / (C_OUT @ p @ C_OUT) for k in range(0, 301)]
    assert abs(rho[100]) <= 1e-9
    assert int(np.argmin(rho)) == 150 and rho[150] == pytest.approx(-0.5 * math.exp(-3.0), rel=1e-9)
    assert rho[150] == pytest.approx(-0.0249, abs=5e-5)


# --- statistics ---------------------------------------------------------------------------------
V, DT, SPAN = 100.0, 0.01, 10.0
SEEDS, RUN_S = 10, 90.0
N_STEPS = int(RUN_S / DT)


@pytest.fixture(scope="module")
def runs() -> np.ndarray:
    """10 seeds x 90 s of moderate turbulence at 10 ft AGL (short L: Lu = 23.05 m, Lw = 3.05 m),
    V = 100 m/s, dt = 0.01 s, b = 10 m: shape (seeds, steps, 6)."""
    out = np.empty((SEEDS, N_STEPS, 6))
    for s in range(SEEDS):
        d = Dryden(TurbulenceSpec(intensity="moderate", seed=s), SPAN)
        for k in range(N_STEPS):
            out[s, k] = d.step(DT, V, 0.0)
    return out


def _gate(t_rho: float, t_run: float, k: float = 4.0) -> float:
    """k times the rel.std of the variance estimate, sqrt(2 T_rho / T_run) (module docstring)."""
    return k * math.sqrt(2.0 * t_rho / t_run)


def test_sigma_of_each_channel(runs: np.ndarray) -> None:
    """Oracle: the 8785C intensities (Fig. 11) and the integrals of the analytic spectra (Phi_p,
    Phi_q, Phi_r by scipy quad).  Gates: 4 x sqrt(2 T_rho/T_run) over the pooled 900 s:
    u T_rho = Lu/V -> 9.1 %; v 0.625 Lv/V -> 7.2 %; w 0.625 Lw/V -> 2.6 %; p, q, r (first-order
    corner 4b/(pi V) = 0.127 s, T_rho <= that) -> 6.7 %, plus 2 % for the q, r derivative
    discretisation (O((omega T)^2) at their corners)."""
    su, sv, sw = intensities_mps(0.0, 30.0 * KT, 1e-3)
    lu, lv, lw = filter_lengths_m(0.0)
    t_run = SEEDS * RUN_S
    var = np.mean(runs**2, axis=(0, 1))
    assert var[0] / su**2 == pytest.approx(1.0, abs=_gate(lu / V, t_run))
    assert var[1] / sv**2 == pytest.approx(1.0, abs=_gate(0.625 * lv / V, t_run))
    assert var[2] / sw**2 == pytest.approx(1.0, abs=_gate(0.625 * lw / V, t_run))
    tp = 4.0 * SPAN / (math.pi * V)
    var_p = quad(lambda w: float(analytic_psd_p(w, sigma_w_mps=sw, lw_m=lw, span_m=SPAN, tas_mps=V)), 0, np.inf)[0]
    var_q = quad(lambda w: float(analytic_psd_q(w, sigma_w_mps=sw, lw_m=lw, span_m=SPAN, tas_mps=V)), 0, np.inf, limit=500)[0]
    var_r = quad(lambda w: float(analytic_psd_r(w, sigma_v_mps=sv, lv_m=lv, span_m=SPAN, tas_mps=V)), 0, np.inf, limit=500)[0]
    assert var[3] / var_p == pytest.approx(1.0, abs=_gate(tp, t_run))
    assert var[4] / var_q == pytest.approx(1.0, abs=_gate(tp, t_run) + 0.02)
    assert var[5] / var_r == pytest.approx(1.0, abs=_gate(tp, t_run) + 0.02)
    assert np.all(np.abs(np.mean(runs, axis=(0, 1))) <= 4.0 * np.sqrt(var * 2 * (lu / V) / t_run))


def _welch_gate(n_bins: int, n_segments: int, k: float = 4.0) -> float:
    """k x std of a band mean of Welch estimates (Hann, 50 % overlap): per bin (1 + 2 x 0.167^2)/K
    (Welch 1967: overlap correlation 0.167), adjacent-bin correlation 4/9 and 1/36 at two bins."""
    per_bin = math.sqrt((1.0 + 2.0 * 0.167**2) / n_segments)
    return k * per_bin * math.sqrt((1.0 + 2.0 * 4.0 / 9.0 + 2.0 / 36.0) / n_bins)


def test_psd_matches_dryden(runs: np.ndarray) -> None:
    """Oracle: Welch's method (Hann, 1024-sample segments, 50 % overlap, no detrend) against the
    analytic one-sided 8785C spectra, aliased at fs (an exact discretisation reproduces the samples
    of the continuous process, whose PSD is the aliased one), in bands 0.3-1, 1-3 and 3-5 Hz (from 3
    bins up to fs/20).  q and r are
    compared with (omega/V)^2/(1 + (c b omega/(pi V))^2) x the aliased Phi_w (Phi_v): they are made
    from the sampled w (v).  Gates: 4 x the Welch band-mean std (:func:`_welch_gate`), + 1 % for
    window leakage, + 2 % for q and r (derivative discretisation)."""
    su, sv, sw = intensities_mps(0.0, 30.0 * KT, 1e-3)
    lu, lv, lw = filter_lengths_m(0.0)
    fs = 1.0 / DT
    f, pxx = welch(runs, fs=fs, window="hann", nperseg=1024, noverlap=512, detrend=False, axis=1)
    pxx = pxx.mean(axis=0) / (2.0 * math.pi)  # per Hz -> per rad/s, averaged over seeds
    n_seg = SEEDS * ((N_STEPS - 1024) // 512 + 1)
    om, ws = 2.0 * math.pi * f, 2.0 * math.pi * fs
    al_u = _alias(lambda w: analytic_psd_u(w, sigma_mps=su, length_m=lu, tas_mps=V), om, ws)
    al_v = _alias(lambda w: analytic_psd_vw(w, sigma_mps=sv, length_m=lv, tas_mps=V), om, ws)
    al_w = _alias(lambda w: analytic_psd_vw(w, sigma_mps=sw, length_m=lw, tas_mps=V), om, ws)
    al_p = _alias(lambda w: analytic_psd_p(w, sigma_w_mps=sw, lw_m=lw, span_m=SPAN, tas_mps=V), om, ws)
    gq = (om / V) ** 2 / (1.0 + (4.0 * SPAN * om / (math.pi * V)) ** 2)
    gr = (om / V) ** 2 / (1.0 + (3.0 * SPAN * om / (math.pi * V)) ** 2)
    expected = {0: (al_u, 0.0), 1: (al_v, 0.0), 2: (al_w, 0.0), 3: (al_p, 0.0), 4: (gq * al_w, 0.02), 5: (gr * al_v, 0.02)}
    for lo, hi in ((0.3, 1.0), (1.0, 3.0), (3.0, fs / 20.0)):
        band = (f >= lo) & (f < hi)
        gate = _welch_gate(int(band.sum()), n_seg) + 0.01
        for ch, (want, extra) in expected.items():
            ratio = float(np.mean(pxx[band, ch] / want[band]))
            assert ratio == pytest.approx(1.0, abs=gate + extra), f"channel {ch}, {lo}-{hi} Hz: {ratio:.3f}"


def test_rate_signs_follow_etkin(runs: np.ndarray) -> None:
    """Oracle: Etkin's convention q_g = -dw_g/dx, r_g = +dv_g/dx (frozen field: d/dx = (d/dt)/V):
    q is correlated negatively with the step change of w, r positively with that of v (the measured
    correlations are about -0.5 and +0.4; the gate is the sign with margin 0.2)."""
    dw = np.diff(runs[:, :, 2], axis=1).ravel()
    dv = np.diff(runs[:, :, 1], axis=1).ravel()
    assert np.corrcoef(runs[:, 1:, 4].ravel(), dw)[0, 1] < -0.2
    assert np.corrcoef(runs[:, 1:, 5].ravel(), dv)[0, 1] > 0.2


def test_sigma_independent_of_dt() -> None:
    """Oracle: first principles: sigma must not depend on the step (a continuous filter fed unit
    noise every step, or noise scaled by sqrt(1/T) without the pi, scales it by sqrt(T) or
    1/sqrt(pi)).  5 seeds x 30 s at each dt = 1/50, 1/120, 1/400; gates 4 x sqrt(2 T_rho/150 s):
    w 6.4 %, v 17.5 %, u 22 % on the variance."""
    su, sv, sw = intensities_mps(0.0, 30.0 * KT, 1e-3)
    lu, lv, lw = filter_lengths_m(0.0)
    for dt in (1 / 50, 1 / 120, 1 / 400):
        n = int(round(30.0 / dt))
        acc = np.zeros(3)
        for s in range(5):
            d = Dryden(TurbulenceSpec(intensity="moderate", seed=100 + s), SPAN)
            for _ in range(n):
                acc += d.step(dt, V, 0.0)[:3] ** 2
        var = acc / (5 * n)
        assert var[2] / sw**2 == pytest.approx(1.0, abs=_gate(0.625 * lw / V, 150.0)), dt
        assert var[1] / sv**2 == pytest.approx(1.0, abs=_gate(0.625 * lv / V, 150.0)), dt
        assert var[0] / su**2 == pytest.approx(1.0, abs=_gate(lu / V, 150.0)), dt


# --- behaviour ------------------------------------------------------------------------------------
def _series(d: Dryden, n: int, *, alt: float = 100.0, v: float = 60.0) -> np.ndarray:
    return np.array([d.step(1 / 120, v, alt) for _ in range(n)])


def test_same_seed_is_bit_identical() -> None:
    """Oracle: reproducibility as JSBSim's tests/TestTurbulenceRandomSeed.py checks: the same seed
    gives the same output bit for bit (across a 4096-step noise block boundary); another seed does not."""
    a = _series(Dryden(TurbulenceSpec(intensity="severe", seed=7), 9.0), 5000)
    b = _series(Dryden(TurbulenceSpec(intensity="severe", seed=7), 9.0), 5000)
    c = _series(Dryden(TurbulenceSpec(intensity="severe", seed=8), 9.0), 5000)
    assert np.array_equal(a, b) and not np.allclose(a, c)


def test_document_choice_does_not_change_the_turbulence() -> None:
    """Oracle: MIL-F-8785C and MIL-HDBK-1797 describe the same spectrum (see
    test_spectra_of_both_documents_agree), so the same seed gives the same
    turbulence whichever document is chosen (only the reported lengths differ)."""
    a = _series(Dryden(TurbulenceSpec(spec="8785c", intensity="light", seed=3), 9.0), 500)
    b = _series(Dryden(TurbulenceSpec(spec="1797", intensity="light", seed=3), 9.0), 500)
    assert np.array_equal(a, b)


def test_state_restores_exactly() -> None:
    """Oracle: determinism: restoring a saved state (filter state + noise-block counter) reproduces
    the continuation bit for bit, in the same or a fresh generator, across a block boundary."""
    d = Dryden(TurbulenceSpec(intensity="moderate", seed=11), 12.0)
    _series(d, 3000)
    st = d.state
    first = _series(d, 2500)
    d.set_state(st)
    assert np.array_equal(_series(d, 2500), first)
    fresh = Dryden(TurbulenceSpec(intensity="moderate", seed=11), 12.0)
    fresh.set_state(st)
    assert np.array_equal(_series(fresh, 2500), first)
    d.reset()
    assert np.array_equal(_series(d, 10), _series(Dryden(TurbulenceSpec(intensity="moderate", seed=11), 12.0), 10))


def test_none_and_standstill_give_exactly_zero() -> None:
    """Oracle: as JSBSim's tests/TestTurbulenceGustStop.py checks: turbulence off gives exactly zero; the
    frozen-field model has no meaning at V <= 1 m/s, which also gives zero; W20 = 0 gives zero
    velocities at low altitude (sigma = 0.1 W20)."""
    assert not np.any(_series(Dryden(TurbulenceSpec(), 10.0), 200))
    d = Dryden(TurbulenceSpec(intensity="severe"), 10.0)
    assert not np.any(_series(d, 50, v=1.0)) and not np.any(_series(d, 50, v=0.0))
    zero = _series(Dryden(TurbulenceSpec(w20_mps=0.0, poe=1e-3), 10.0), 200, alt=50.0)
    assert not np.any(zero)


def test_intensity_change_scales_output() -> None:
    """Oracle: 8785C Fig. 11: at low altitude every sigma is proportional to W20, and the whole
    model is linear in sigma: the same seed at 45 kt gives 1.5 x the 30-kt output, every channel
    (1e-9: q and r are made of differences, which round)."""
    a = _series(Dryden(TurbulenceSpec(w20_mps=30.0 * KT, poe=1e-3, seed=5), 10.0), 300, alt=50.0)
    b = _series(Dryden(TurbulenceSpec(w20_mps=45.0 * KT, poe=1e-3, seed=5), 10.0), 300, alt=50.0)
    assert np.allclose(b, 1.5 * a, rtol=1e-9, atol=0.0)


@pytest.mark.parametrize(
    "kwargs, words",
    [
        ({"intensity": "extreme"}, "intensity"),
        ({"w20_mps": -1.0, "poe": 1e-3}, "w20"),
        ({"w20_mps": 10.0}, "both"),
        ({"w20_mps": 10.0, "poe": 3e-3}, "exceedance"),
        ({"intensity": "light", "w20_mps": 10.0, "poe": 1e-3}, "not both"),
        ({"seed": -1}, "seed"),
        ({"spec": "9490d"}, "spec"),
    ],
)
def test_bad_specs(kwargs: dict[str, Any], words: str) -> None:  # deliberately ill-typed values
    """Oracle: the documented contract (docs/weather.md): a bad value is refused with a message
    naming what is wrong."""
    with pytest.raises(WeatherError, match=words):
        TurbulenceSpec(**kwargs)


def test_bad_span() -> None:
    """Oracle: the documented contract (docs/weather.md): a bad value is refused with a message
    naming it (the p, q, r filters need b > 0)."""
    with pytest.raises(WeatherError, match="wingspan"):
        Dryden(TurbulenceSpec(intensity="light"), 0.0)
