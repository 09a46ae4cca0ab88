"""Trim: the steady equilibrium at a given airspeed, altitude and loading.

Solved as one nonlinear least-squares problem with bounds (:mod:`sim_core.analysis.lsq`, a projected
Levenberg-Marquardt method) over every unknown at once:

* straight, wings-level flight: alpha, beta, theta, elevator, aileron, rudder, throttle;
* coordinated turn at a given rate: the same plus the bank angle, with beta = 0 (Stevens, Lewis &
  Johnson 2016, sec. 3.6: the turn-coordination constraint); at a given (non-zero) bank: the turn
  rate instead.  A rate and a bank together are refused.

The residuals are the body accelerations (udot, vdot, wdot, pdot, qdot, rdot) and the air-relative
flight-path angle error, plus beta in a turn.  The body rates of a steady turn follow from the
turn rate: ``p = -psidot sin(theta)``, ``q = psidot sin(phi) cos(theta)``, ``r = psidot cos(phi)
cos(theta)``.  A trim that does not converge raises :class:`~sim_core.errors.TrimError` saying
which unknowns sit on a bound and which residuals remain.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from sim_core.aircraft import propulsion
from sim_core.aircraft.model import A_BETA, N_SURF, S_AILERON, S_ELEVATOR, S_FLAP, S_RUDDER, KernelModel, make_scratch
from sim_core.analysis import lsq
from sim_core.dynamics.eom import derivatives
from sim_core.dynamics.frames import dcm_body_from_ned
from sim_core.dynamics.state import ALT, ATT, N_EULER, POS, P, Q, R, U, V, W
from sim_core.environment.atmosphere import check_altitude
from sim_core.environment.vector import E_WIND_D, E_WIND_E, E_WIND_N
from sim_core.errors import AltitudeError, TrimError
from sim_core.units import STANDARD_GRAVITY_MPS2 as G0

ACCEL_TOL = 1e-6  # m/s^2 and rad/s^2: what counts as "in equilibrium"
ANGLE_TOL = 1e-6  # rad
RESIDUAL_NAMES = ("udot", "vdot", "wdot", "pdot", "qdot", "rdot", "gamma", "beta")
RESIDUAL_UNITS = ("m/s^2", "m/s^2", "m/s^2", "rad/s^2", "rad/s^2", "rad/s^2", "rad", "rad")


@dataclass(frozen=True)
class TrimTarget:
    """The flight condition to trim for."""

    tas_mps: float
    alt_m: float
    gamma_rad: float = 0.0
    turn_rate_radps: float | None = None
    bank_rad: float | None = None
    heading_rad: float = 0.0
    flap_rad: float = 0.0
    north_m: float = 0.0
    east_m: float = 0.0


@dataclass(frozen=True)
class TrimResult:
    """An equilibrium: attitude, controls, the Euler state vector and what is left of the residuals."""

    alpha_rad: float
    beta_rad: float
    phi_rad: float
    theta_rad: float
    psi_rad: float
    turn_rate_radps: float
    elevator_rad: float
    aileron_rad: float
    rudder_rad: float
    flap_rad: float
    throttle: tuple[float, ...]
    power_pct: tuple[float, ...]
    state: np.ndarray
    residual: float
    """Largest absolute residual (SI)."""
    residuals: dict[str, float] = field(default_factory=dict)
    warnings: tuple[str, ...] = ()

    def as_dict(self) -> dict[str, Any]:
        return {
            "alpha_rad": self.alpha_rad,
            "beta_rad": self.beta_rad,
            "phi_rad": self.phi_rad,
            "theta_rad": self.theta_rad,
            "psi_rad": self.psi_rad,
            "turn_rate_radps": self.turn_rate_radps,
            "elevator_rad": self.elevator_rad,
            "aileron_rad": self.aileron_rad,
            "rudder_rad": self.rudder_rad,
            "flap_rad": self.flap_rad,
            "throttle": list(self.throttle),
            "power_pct": list(self.power_pct),
            "residual": self.residual,
            "residuals": dict(self.residuals),
            "warnings": list(self.warnings),
        }


class _Problem:
    """Maps the unknown vector to a state and evaluates the residuals."""

    def __init__(self, model: KernelModel, massp: np.ndarray, env: np.ndarray, running: np.ndarray, target: TrimTarget) -> None:
        self.model = model
        self.massp = massp
        self.env = env
        self.running = running
        self.t = target
        self.turning = bool(target.turn_rate_radps) or bool(target.bank_rad)
        self.scr = make_scratch(model, N_EULER)
        self.xdot = np.zeros(N_EULER)
        self.n_eng = model.engines.n
        # unknowns: alpha, beta, theta, elevator, aileron, rudder, throttle [, phi or psidot]
        self.names = ["alpha", "beta", "theta", "elevator", "aileron", "rudder", "throttle"]
        if self.turning:
            self.names.append("phi" if target.turn_rate_radps else "turn_rate")
        deg = math.radians
        lo = [deg(-20), deg(-30), deg(-89), model.surf_min[S_ELEVATOR], model.surf_min[S_AILERON], model.surf_min[S_RUDDER], 0.0]
        hi = [deg(60), deg(30), deg(89), model.surf_max[S_ELEVATOR], model.surf_max[S_AILERON], model.surf_max[S_RUDDER], 1.0]
        if self.turning:
            lo.append(deg(-85) if target.turn_rate_radps else -2.0)
            hi.append(deg(85) if target.turn_rate_radps else 2.0)
        self.lo = np.array(lo, dtype=float)
        self.hi = np.array(hi, dtype=float)
        self.fixed = self.hi - self.lo < 1e-12  # a surface without travel stays where it is

    def unpack(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, float, float, float]:
        """Unknowns -> (state, surfaces, engine power, throttle, phi, psidot)."""
        t = self.t
        alpha, beta, theta, de, da, dr, thr = z[:7]
        if self.turning and t.turn_rate_radps:
            phi, psidot = z[7], t.turn_rate_radps
        elif self.turning:
            phi, psidot = t.bank_rad or 0.0, z[7]
        else:
            phi, psidot = t.bank_rad or 0.0, 0.0
        psi = t.heading_rad
        x = np.zeros(N_EULER)
        va = t.tas_mps * np.array([math.cos(alpha) * math.cos(beta), math.sin(beta), math.sin(alpha) * math.cos(beta)])
        c = dcm_body_from_ned(phi, theta, psi)
        wind = np.array([self.env[E_WIND_N], self.env[E_WIND_E], self.env[E_WIND_D]])
        vb = va + c @ wind
        x[U], x[V], x[W] = vb
        x[P] = -psidot * math.sin(theta)
        x[Q] = psidot * math.sin(phi) * math.cos(theta)
        x[R] = psidot * math.cos(phi) * math.cos(theta)
        x[ATT], x[ATT + 1], x[ATT + 2] = phi, theta, psi
        x[POS], x[POS + 1], x[POS + 2] = t.north_m, t.east_m, t.alt_m
        surf = np.zeros(N_SURF)
        surf[S_ELEVATOR], surf[S_AILERON], surf[S_RUDDER], surf[S_FLAP] = de, da, dr, t.flap_rad
        power = np.array([self.power_at(i, thr) for i in range(self.n_eng)] or [0.0])
        return x, surf, power, thr, phi, psidot

    def power_at(self, i: int, throttle: float) -> float:
        s = self.scr
        return float(propulsion.commanded_power(self.model.engines, i, throttle, s.eng_var, s.eng_idx, s.eng_frac))

    def residuals(self, z: np.ndarray) -> np.ndarray:
        x, surf, power, _, _, _ = self.unpack(z)
        derivatives(x, 0, surf, power, self.running, self.massp, self.env, self.model, self.scr, self.xdot)
        xd = self.xdot
        # air-relative flight-path angle: -v_air_down / tas
        v_down = -xd[ALT] - self.env[E_WIND_D]
        gamma = math.asin(max(-1.0, min(1.0, -v_down / max(self.t.tas_mps, 1e-9))))
        r = [xd[U], xd[V], xd[W], xd[P], xd[Q], xd[R], gamma - self.t.gamma_rad]
        if self.turning:
            r.append(self.scr.aux[A_BETA])
        return np.array(r)


def trim(
    model: KernelModel, massp: np.ndarray, env: np.ndarray, running: np.ndarray, *, target: TrimTarget, stall_alpha_rad: float = math.inf
) -> TrimResult:
    """Solve for the equilibrium at ``target``; raises :class:`TrimError` when there is none."""
    if not target.tas_mps > 0.0:
        raise TrimError(f"cannot trim at a true airspeed of {target.tas_mps:g} m/s")
    values = (
        target.alt_m,
        target.gamma_rad,
        target.heading_rad,
        target.flap_rad,
        target.north_m,
        target.east_m,
        target.turn_rate_radps or 0.0,
        target.bank_rad or 0.0,
    )
    if not all(math.isfinite(v) for v in values):
        raise TrimError(f"trim target values must be finite: {target}")
    if target.turn_rate_radps and target.bank_rad:
        raise TrimError("give a turn rate or a bank angle for the turn, not both")
    try:
        check_altitude(target.alt_m, "trim altitude")
    except AltitudeError as exc:
        raise TrimError(str(exc)) from None
    prob = _Problem(model, massp, env, running, target)
    best = None
    for alpha0, thr0 in ((0.05, 0.3), (0.02, 0.7), (0.15, 0.5), (0.0, 0.05), (0.3, 0.9)):
        z0 = np.array([alpha0, 0.0, alpha0 + target.gamma_rad, 0.0, 0.0, 0.0, thr0] + ([0.0] if prob.turning else []))
        if prob.turning and target.bank_rad:
            z0[7] = G0 * math.tan(target.bank_rad) / target.tas_mps
        elif prob.turning:
            z0[7] = math.atan(target.turn_rate_radps * target.tas_mps / G0)  # type: ignore[operator]
        z0 = np.clip(z0, prob.lo, prob.hi)
        sol = lsq.solve(prob.residuals, z0, prob.lo, prob.hi, done=_converged, fixed=prob.fixed, max_evaluations=400)
        res = sol.residuals
        if best is None or np.max(np.abs(res)) < best[1]:
            best = (sol, float(np.max(np.abs(res))), res)
        if _converged(res):
            break
    assert best is not None
    sol, worst, res = best
    if not _converged(res):
        raise TrimError(_why(prob, sol.x, res, target), result=sol)
    x, surf, power, thr, phi, psidot = prob.unpack(sol.x)
    warnings = []
    alpha = float(sol.x[0])
    if alpha > stall_alpha_rad:
        warnings.append(
            f"trim angle of attack {math.degrees(alpha):.1f} deg is beyond the "
            f"profile's stall angle {math.degrees(stall_alpha_rad):.1f} deg"
        )
    return TrimResult(
        alpha_rad=alpha,
        beta_rad=float(sol.x[1]),
        phi_rad=float(phi),
        theta_rad=float(sol.x[2]),
        psi_rad=target.heading_rad,
        turn_rate_radps=float(psidot),
        elevator_rad=float(surf[S_ELEVATOR]),
        aileron_rad=float(surf[S_AILERON]),
        rudder_rad=float(surf[S_RUDDER]),
        flap_rad=float(surf[S_FLAP]),
        throttle=tuple(float(thr) for _ in range(prob.n_eng)),
        power_pct=tuple(float(p) for p in power[: prob.n_eng]),
        state=x,
        residual=worst,
        residuals={n: float(v) for n, v in zip(RESIDUAL_NAMES, res)},
        warnings=tuple(warnings),
    )


def _converged(res: np.ndarray) -> bool:
    return bool(np.all(np.abs(res[:6]) < ACCEL_TOL) and np.all(np.abs(res[6:]) < ANGLE_TOL))


def _why(prob: _Problem, z: np.ndarray, res: np.ndarray, target: TrimTarget) -> str:
    """Say which unknowns are pinned at a bound and which residuals remain."""
    pinned = []
    units = {"throttle": ""}
    for i, name in enumerate(prob.names):
        if prob.fixed[i]:
            continue
        for bound, label in ((prob.lo[i], "lower"), (prob.hi[i], "upper")):
            if abs(z[i] - bound) <= 1e-6 * max(1.0, abs(bound)):
                if name in units:
                    pinned.append(f"{name} at its {bound:g} limit")
                elif name == "turn_rate":
                    pinned.append(f"turn rate at its {label} bound {bound:g} rad/s")
                else:
                    pinned.append(f"{name} at its {label} limit {math.degrees(bound):.2f} deg")
    order = np.argsort(-np.abs(res))
    worst = [
        f"{RESIDUAL_NAMES[k]} residual {res[k]:.3g} {RESIDUAL_UNITS[k]}"
        for k in order[:3]
        if abs(res[k]) > (ACCEL_TOL if k < 6 else ANGLE_TOL)
    ]
    cond = f"{target.tas_mps:.2f} m/s TAS, {target.alt_m:.1f} m, gamma {math.degrees(target.gamma_rad):.2f} deg"
    if target.turn_rate_radps:
        cond += f", turn rate {math.degrees(target.turn_rate_radps):.2f} deg/s"
    if target.bank_rad:
        cond += f", bank {math.degrees(target.bank_rad):.1f} deg"
    parts = pinned + worst
    return f"no trim at {cond}: " + ("; ".join(parts) if parts else "the solver did not converge")
