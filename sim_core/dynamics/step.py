"""One simulation step, and loops of them for one aircraft or a batch: the executive's core.

The order inside :func:`step` is the data flow of the whole model, visible in one place:

1. actuators move towards their commands (first-order lag, then rate and travel limits);
2. engines spool towards the power their levers ask for (empty tanks stop them);
3. RK4 integrates the rigid body with surfaces, engine power and mass held for the step;
4. fuel burns from the tanks (in proportion to their contents) and the mass properties follow;
5. the new state is checked: non-finite or absurd values stop the run with a status code.

Discrete subsystems (1, 2, 4) are updated once per step (zero-order hold), the rigid body with
classical fourth-order Runge-Kutta (Butcher, *Numerical Methods for ODEs*, 2016, sec. 32).
:mod:`sim_core.dynamics.loops` runs it for one aircraft and, the very same :func:`step`, over N
aircraft in parallel.
"""

from __future__ import annotations

import math

import numpy as np

from sim_core.aircraft import propulsion
from sim_core.aircraft.mass import mass_properties
from sim_core.aircraft.model import A_MACH, N_SURF, KernelModel, Scratch
from sim_core.dynamics.eom import derivatives
from sim_core.dynamics.jit import kernel
from sim_core.dynamics.state import ALT, ATT, P, Q, R, U, V, W

# status codes returned by :func:`step` (see :data:`STATUS_TEXT`)
OK, NON_FINITE, SPEED, RATE, ALTITUDE, GIMBAL = range(6)
STATUS_TEXT = {
    NON_FINITE: "the state became non-finite",
    SPEED: "the speed exceeded 3000 m/s",
    RATE: "an angular rate exceeded 50 rad/s",
    ALTITUDE: "the altitude left the atmosphere model's -5 km .. 86 km range",
    GIMBAL: "the pitch angle reached +/-89.9 deg: Euler angles are singular at 90 deg "
    "(run with the quaternion attitude for high-pitch manoeuvres)",
}
MAX_SPEED = 3000.0
MAX_RATE = 50.0
ALT_MIN = -5000.0
ALT_MAX = 86000.0
GIMBAL_LIMIT = math.radians(89.9)  # Euler angles stop being usable here (tan(theta) ~ 570)


@kernel
def move_actuators(surf: np.ndarray, surf_cmd: np.ndarray, model: KernelModel, dt: float) -> None:
    """Advance the surfaces one step towards their (travel-limited) commands."""
    for k in range(N_SURF):
        lo, hi = model.surf_min[k], model.surf_max[k]
        cmd = min(max(surf_cmd[k], lo), hi)
        pos = surf[k]
        tau = model.surf_tau[k]
        target = cmd if (tau <= 0.0 or pos == cmd) else cmd + (pos - cmd) * math.exp(-dt / tau)
        dmax = model.surf_rate[k] * dt
        delta = min(max(target - pos, -dmax), dmax)
        surf[k] = min(max(pos + delta, lo), hi)


@kernel
def _total(a: np.ndarray) -> float:
    s = 0.0
    for k in range(a.shape[0]):
        s += a[k]
    return s


@kernel
def begin_step(
    surf: np.ndarray, power: np.ndarray, running: np.ndarray, fuel: np.ndarray, surf_cmd: np.ndarray,
    throttle_cmd: np.ndarray, model: KernelModel, dt: float, scr: Scratch,
) -> None:  # fmt: skip
    """Phases 1 and 2: actuators and engine spool.  Empty tanks stop every engine (no thrust, no
    rotor momentum) until fuel is loaded again (:meth:`~sim_core.simulation.Simulation.set_loading`)."""
    move_actuators(surf, surf_cmd, model, dt)
    ep = model.engines
    if fuel.shape[0] > 0 and _total(fuel) <= 0.0:
        for i in range(ep.n):
            running[i] = 0.0
    for i in range(ep.n):
        cmd = 0.0
        if running[i] > 0.0:
            cmd = propulsion.commanded_power(ep, i, throttle_cmd[i], scr.eng_var, scr.eng_idx, scr.eng_frac)
        power[i] = propulsion.spool(ep, i, power[i], cmd, dt)


@kernel
def rk4(
    x: np.ndarray, mode: int, surf: np.ndarray, power: np.ndarray, running: np.ndarray, massp: np.ndarray,
    env: np.ndarray, model: KernelModel, dt: float, scr: Scratch,
) -> None:  # fmt: skip
    """Phase 3: one classical Runge-Kutta step of the rigid body (quaternion renormalised)."""
    n = x.shape[0]
    k, xt = scr.k, scr.xt
    for s in range(4):
        c = 0.0 if s == 0 else (0.5 * dt if s < 3 else dt)
        for j in range(n):
            xt[j] = x[j] + c * k[s - 1, j] if s > 0 else x[j]
        derivatives(xt, mode, surf, power, running, massp, env, model, scr, k[s])
    for j in range(n):
        x[j] += dt / 6.0 * (k[0, j] + 2.0 * k[1, j] + 2.0 * k[2, j] + k[3, j])
    if mode == 1:
        normalise_quaternion(x)


@kernel
def normalise_quaternion(x: np.ndarray) -> None:
    nq = math.sqrt(x[ATT] ** 2 + x[ATT + 1] ** 2 + x[ATT + 2] ** 2 + x[ATT + 3] ** 2)
    if nq > 0.0:
        for j in range(4):
            x[ATT + j] /= nq


@kernel
def end_step(
    x: np.ndarray, mode: int, power: np.ndarray, running: np.ndarray, fuel: np.ndarray, payload: np.ndarray,
    cg_shift: np.ndarray, massp: np.ndarray, model: KernelModel, dt: float, scr: Scratch,
) -> int:  # fmt: skip
    """Phases 4 and 5: burn fuel (thrust of the last force evaluation), update the mass
    properties, check the state.  Returns the status code."""
    ep = model.engines
    if fuel.shape[0] > 0 and ep.n > 0:
        total = _total(fuel)
        burn = 0.0
        alt = x[ALT + mode]
        mach = scr.aux[A_MACH]
        for i in range(ep.n):
            if running[i] > 0.0 and total > 0.0:
                ff = propulsion.fuel_flow(ep, i, power[i], alt, mach, scr.thrust[i], scr.eng_var, scr.eng_idx, scr.eng_frac)
                burn += ff * dt
        if burn > 0.0 and total > 0.0:
            keep = max(0.0, 1.0 - burn / total)
            for kk in range(fuel.shape[0]):
                fuel[kk] *= keep
            mass_properties(model.mass, payload, fuel, cg_shift, massp)
    return check(x, mode)


@kernel
def step(
    x: np.ndarray,
    mode: int,
    surf: np.ndarray,
    power: np.ndarray,
    running: np.ndarray,
    fuel: np.ndarray,
    payload: np.ndarray,
    cg_shift: np.ndarray,
    massp: np.ndarray,
    surf_cmd: np.ndarray,
    throttle_cmd: np.ndarray,
    env: np.ndarray,
    model: KernelModel,
    dt: float,
    scr: Scratch,
) -> int:
    """Advance one aircraft by ``dt``; returns a status code (``OK`` = 0)."""
    begin_step(surf, power, running, fuel, surf_cmd, throttle_cmd, model, dt, scr)
    rk4(x, mode, surf, power, running, massp, env, model, dt, scr)
    return end_step(x, mode, power, running, fuel, payload, cg_shift, massp, model, dt, scr)


@kernel
def check(x: np.ndarray, mode: int) -> int:
    """Status of a state: ``OK`` or why it is unusable."""
    for j in range(x.shape[0]):
        if not math.isfinite(x[j]):
            return NON_FINITE
    if x[U] * x[U] + x[V] * x[V] + x[W] * x[W] > MAX_SPEED * MAX_SPEED:
        return SPEED
    if abs(x[P]) > MAX_RATE or abs(x[Q]) > MAX_RATE or abs(x[R]) > MAX_RATE:
        return RATE
    alt = x[ALT + mode]
    if alt < ALT_MIN or alt > ALT_MAX:
        return ALTITUDE
    if mode == 0 and abs(x[ATT + 1]) > GIMBAL_LIMIT:
        return GIMBAL
    return OK
