"""The adaptive integrator option, for verification runs: the same steps as the RK4 loop, with the
rigid body integrated between the discrete updates by scipy's DOP853 (Dormand-Prince 8(5,3),
Hairer, Norsett & Wanner, *Solving ODEs I*, 1993, sec. II.10) to tight tolerances."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from sim_core.aircraft.model import KernelModel, Scratch
from sim_core.dynamics import step as kernel
from sim_core.dynamics.eom import derivatives
from sim_core.dynamics.outputs import compute_signals

RTOL = 1e-11
ATOL = 1e-10


def run_adaptive(
    x: np.ndarray, mode: int, surf: np.ndarray, power: np.ndarray, running: np.ndarray, fuel: np.ndarray,
    payload: np.ndarray, cg_shift: np.ndarray, massp: np.ndarray, surf_cmd: np.ndarray, thr_cmd: np.ndarray,
    env: np.ndarray, model: KernelModel, dt: float, n_steps: int, step0: int, record_every: int,
    rec: np.ndarray, scr: Scratch,
) -> tuple[int, int]:  # fmt: skip
    """Same arguments and result as :func:`sim_core.dynamics.loops.run_one`."""
    xdot = np.zeros_like(x)

    def f(_t: float, y: np.ndarray) -> np.ndarray:
        derivatives(y, mode, surf, power, running, massp, env, model, scr, xdot)
        return xdot.copy()

    rows = surf_cmd.shape[0]
    r = 0
    for k in range(n_steps):
        j = min(k, rows - 1)
        kernel.begin_step(surf, power, running, fuel, surf_cmd[j], thr_cmd[j], model, dt, scr)
        sol = solve_ivp(f, (0.0, dt), x, method="DOP853", rtol=RTOL, atol=ATOL)
        x[:] = sol.y[:, -1]
        if mode == 1:
            kernel.normalise_quaternion(x)
        derivatives(x, mode, surf, power, running, massp, env, model, scr, xdot)  # thrust for the fuel burn
        s = kernel.end_step(x, mode, power, running, fuel, payload, cg_shift, massp, model, dt, scr)
        if s != kernel.OK:
            return s, k + 1
        if record_every > 0 and (k + 1) % record_every == 0 and r < rec.shape[0]:
            compute_signals(x, mode, surf, power, running, fuel, massp, thr_cmd[j], env, model, scr, (step0 + k + 1) * dt, rec[r])
            r += 1
    return kernel.OK, n_steps
