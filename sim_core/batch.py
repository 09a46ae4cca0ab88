"""The same physics for N aircraft at once: sweeps and Monte Carlo.

:func:`simulate_batch` advances an ``(N, 12)`` (Euler) or ``(N, 13)`` (quaternion) array of initial
states with per-aircraft loading, controls and environment, running the very :func:`~sim_core.dynamics.step.step`
a :class:`~sim_core.simulation.Simulation` runs, in parallel over the aircraft (numba ``prange``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim_core.aircraft.loader import load_profile
from sim_core.aircraft.loading import check_amounts
from sim_core.aircraft.mass import N_MASS
from sim_core.aircraft.model import N_SURF, build_kernel_model, flatten_model, make_scratch
from sim_core.aircraft.profile import Profile
from sim_core.dynamics.loops import prepare_batch, run_batch
from sim_core.dynamics.state import ATTITUDE_CODES, LAYOUTS, AttitudeMode
from sim_core.dynamics.step import OK, STATUS_TEXT
from sim_core.environment.vector import N_ENV, Environment, check_environment
from sim_core.errors import SimError


@dataclass(frozen=True)
class BatchResult:
    """Final states of a batch run and, per aircraft, whether it finished."""

    states: np.ndarray
    """(N, n_state) states at the end (or where an aircraft stopped)."""
    status: np.ndarray
    """(N,) status codes, 0 = completed."""
    steps_done: np.ndarray
    dt: float
    fuel_kg: np.ndarray
    """(N, n_tanks) fuel left."""

    def failures(self) -> list[str]:
        """One line per aircraft that stopped early."""
        return [
            f"aircraft {i}: stopped at t = {self.steps_done[i] * self.dt:.3f} s: {STATUS_TEXT[int(s)]}"
            for i, s in enumerate(self.status)
            if s != OK
        ]


def _per_aircraft(value: object, n: int, width: int, name: str, default: float = 0.0) -> np.ndarray:
    """Broadcast a scalar, a (width,) row or an (n, width) array to (n, width) float64."""
    if value is None:
        return np.full((n, width), default, dtype=float)
    arr = np.asarray(value, dtype=float)
    try:
        out = np.broadcast_to(arr, (n, width)).copy()
    except ValueError:
        raise SimError(f"{name}: shape {arr.shape} does not fit {n} aircraft x {width}") from None
    if not np.all(np.isfinite(out)):
        raise SimError(f"{name}: values must be finite")
    return out


def simulate_batch(
    profile: Profile | str,
    x0: np.ndarray,
    *,
    duration_s: float,
    dt: float = 1.0 / 120.0,
    attitude: AttitudeMode = "euler",
    surfaces_rad: np.ndarray | None = None,
    throttle: np.ndarray | float | None = None,
    payload_kg: np.ndarray | None = None,
    fuel_kg: np.ndarray | None = None,
    cg_shift_m: np.ndarray | None = None,
    environment: Environment | np.ndarray | None = None,
) -> BatchResult:
    """Fly N aircraft of one type from ``x0`` for ``duration_s``.

    Per-aircraft parameters are broadcast: a scalar or one row applies to all, an ``(N, k)`` array
    gives each aircraft its own.  ``surfaces_rad`` are the held surface commands (elevator,
    aileron, rudder, flap); ``throttle`` the held levers (one per engine); loading defaults to the
    profile's; ``environment`` is one :class:`Environment` or an ``(N, N_ENV)`` array of vectors.
    """
    prof = profile if isinstance(profile, Profile) else load_profile(profile)
    model = build_kernel_model(prof)
    if attitude not in ATTITUDE_CODES:
        raise SimError(f"unknown attitude variant {attitude!r}; use 'euler' or 'quaternion'")
    mode = ATTITUDE_CODES[attitude]
    n_state = len(LAYOUTS[attitude])
    x = np.array(x0, dtype=float, copy=True)
    if x.ndim != 2 or x.shape[1] != n_state:
        raise SimError(f"x0 must be (N, {n_state}) for the {attitude} layout, got {x.shape}")
    n = x.shape[0]
    if not 0.0 < dt <= 0.1 or not duration_s >= dt:
        raise SimError(f"need 0 < dt <= 0.1 s and a duration of at least one step (dt {dt:g} s, duration {duration_s:g} s)")
    ne = max(len(prof.engines), 1)
    surf = _per_aircraft(surfaces_rad, n, N_SURF, "surfaces_rad")
    thr = _per_aircraft(throttle, n, ne, "throttle")
    if np.any(thr < 0.0) or np.any(thr > 1.0):
        raise SimError("throttle must be within 0..1")
    payload = _per_aircraft(payload_kg if payload_kg is not None else prof.default_payload(), n, len(prof.stations), "payload_kg")
    fuel = _per_aircraft(fuel_kg if fuel_kg is not None else prof.default_fuel(), n, len(prof.tanks), "fuel_kg")
    shift = _per_aircraft(cg_shift_m, n, 3, "cg_shift_m")
    for i in range(n):
        check_amounts(prof, payload[i], fuel[i])
    if isinstance(environment, Environment) or environment is None:
        env = np.tile((environment or Environment()).vector(), (n, 1))
    else:
        env = _per_aircraft(environment, n, N_ENV, "environment")
    for i in range(n):
        check_environment(env[i])
    massp = np.zeros((n, N_MASS))
    power = np.zeros((n, ne))
    prepare_batch(model, payload, fuel, shift, thr, massp, power, make_scratch(model, n_state))
    running = np.ones((n, ne))
    status = np.zeros(n, dtype=np.int64)
    steps_done = np.zeros(n, dtype=np.int64)
    n_steps = int(round(duration_s / dt))
    surf_cmd = surf[:, None, :].copy()  # one held command row per aircraft
    scratch = make_scratch(model, n_state, n)
    run_batch(
        x, mode, surf, power, running, fuel, payload, shift, massp, surf_cmd, thr[:, None, :].copy(), env,
        flatten_model(model), dt, n_steps, status, steps_done, scratch, 0, np.zeros((1, 1)),
    )  # fmt: skip
    return BatchResult(states=x, status=status, steps_done=steps_done, dt=dt, fuel_kg=fuel)
