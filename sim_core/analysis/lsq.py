"""Small bound-constrained nonlinear least squares: the trim's solver.

A projected Levenberg-Marquardt method (Levenberg 1944; Marquardt, J. SIAM 11(2), 1963) with
Nielsen's damping update (Nielsen, *Damping parameter in Marquardt's method*, IMM-REP-1999-05,
DTU, 1999, eq. 2.13; Madsen, Nielsen & Tingleff, *Methods for non-linear least squares problems*,
2nd ed., DTU, 2004, sec. 3.2, Algorithm 3.16) and bounds handled by projection with an active set
(Kanzow, Yamashita & Fukushima, J. Comput. Appl. Math. 172, 2004): a variable on a bound whose
gradient pushes it outwards is held there for the step; the step of the others is projected back
into the box.  Marquardt's scaling ``D = diag(J^T J)`` makes it invariant to the units of the
unknowns (radians, throttle fraction).  The Jacobian is by forward differences, stepping into the
box at a bound.

Why not ``scipy.optimize.least_squares``: importing scipy.optimize alone takes longer (0.6 s and
more) than a whole ``ftelab trim`` should; the trim is a small (7 or 8 unknowns), smooth, square
system for which this is the textbook method.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

FloatArray = np.ndarray
EPS_STEP = math.sqrt(np.finfo(float).eps)  # forward-difference step, relative (Dennis & Schnabel 1996, sec. 5.4)


@dataclass(frozen=True)
class Solution:
    """The best point found and how it was reached."""

    x: FloatArray
    residuals: FloatArray
    evaluations: int
    converged: bool
    """``done(residuals)`` held at ``x``."""


def solve(
    fun: Callable[[FloatArray], FloatArray],
    x0: FloatArray,
    lo: FloatArray,
    hi: FloatArray,
    *,
    done: Callable[[FloatArray], bool],
    fixed: FloatArray | None = None,
    max_evaluations: int = 400,
    xtol: float = 1e-14,
    ftol: float = 1e-14,
) -> Solution:
    """Minimise ``|fun(x)|^2`` over ``lo <= x <= hi`` from ``x0``, to the point where a step changes
    ``x`` by less than ``xtol`` (relative) or the cost by less than ``ftol`` (relative), or after
    ``max_evaluations`` evaluations of ``fun``.  ``done(residuals)`` says whether the result counts
    as a solution; ``fixed`` marks unknowns that never move."""
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    x = np.clip(np.asarray(x0, dtype=float), lo, hi)
    hold = np.zeros(x.shape, dtype=bool) if fixed is None else np.asarray(fixed, dtype=bool)
    r = np.asarray(fun(x), dtype=float)
    evals = 1
    cost = 0.5 * float(r @ r)
    mu, nu = -1.0, 2.0
    finished = False
    while not finished and cost > 0.0 and evals + x.size < max_evaluations:
        jac = _jacobian(fun, x, r, lo, hi, hold)
        evals += int(np.count_nonzero(~hold))
        grad = jac.T @ r
        free = ~hold & ~((x <= lo) & (grad > 0.0)) & ~((x >= hi) & (grad < 0.0))
        if not free.any():
            break
        jf = jac[:, free]
        a = jf.T @ jf
        d = np.maximum(np.diag(a), 1e-12 * max(1.0, float(np.max(np.diag(a)))))
        if mu < 0.0:
            mu = 1e-3 * float(np.max(d))
        finished = True  # unless a step is taken below
        while evals < max_evaluations:
            try:
                step_f = np.linalg.solve(a + mu * np.diag(d), -grad[free])
            except np.linalg.LinAlgError:
                mu, nu = mu * nu, 2.0 * nu
                continue
            x_new = x.copy()
            x_new[free] += step_f
            np.clip(x_new, lo, hi, out=x_new)
            step = x_new - x
            if float(np.max(np.abs(step))) <= xtol * (float(np.max(np.abs(x))) + xtol):
                break  # no step left to take
            r_new = np.asarray(fun(x_new), dtype=float)
            evals += 1
            cost_new = 0.5 * float(r_new @ r_new)
            # gain ratio: actual over predicted reduction of the linear model (the predicted one
            # from the projected step, so that a clipped step is judged by what it really does)
            lin = r + jac @ step
            predicted = cost - 0.5 * float(lin @ lin)
            if math.isfinite(cost_new) and cost_new < cost and predicted > 0.0:
                rho = (cost - cost_new) / predicted
                mu *= max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)
                nu = 2.0
                finished = cost - cost_new <= ftol * cost
                x, r, cost = x_new, r_new, cost_new
                break
            mu, nu = mu * nu, 2.0 * nu
    return Solution(x=x, residuals=r, evaluations=evals, converged=done(r))


def _jacobian(
    fun: Callable[[FloatArray], FloatArray], x: FloatArray, r: FloatArray, lo: FloatArray, hi: FloatArray, hold: FloatArray
) -> FloatArray:
    """Forward differences; at the upper bound the step goes downwards (the function is not
    evaluated outside the box)."""
    jac = np.zeros((r.size, x.size))
    for i in np.flatnonzero(~hold):
        h = EPS_STEP * max(1.0, abs(float(x[i])))
        if x[i] + h > hi[i]:
            h = -h
        xh = x.copy()
        xh[i] += h
        jac[:, i] = (np.asarray(fun(xh), dtype=float) - r) / h
    return jac
