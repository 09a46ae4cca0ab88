"""The compiled entry points: loops of :func:`~sim_core.dynamics.step.step` for one aircraft and
for a batch, and the batch's set-up.

They live apart from the executives (:mod:`sim_core.simulation`, :mod:`sim_core.batch`), which are
plain Python, so that editing an executive does not invalidate the compiled kernel's cache (see
:mod:`sim_core.dynamics.jit`).  Each is compiled on its first call (or by
:mod:`sim_core.dynamics.precompile` during set-up): a process that never flies a batch never
loads the batch kernel.
"""

from __future__ import annotations

import numpy as np
from numba import prange

from sim_core.aircraft import propulsion
from sim_core.aircraft.mass import mass_properties
from sim_core.aircraft.model import KernelModel, Scratch, scratch_row, unflatten_model
from sim_core.dynamics.jit import hot_loop, kernel_function
from sim_core.dynamics.outputs import compute_signals
from sim_core.dynamics.step import OK, step

ModelLeaves = tuple[object, ...]
"""A :class:`~sim_core.aircraft.model.KernelModel` flattened (:func:`~sim_core.aircraft.model.flatten_model`)."""


@hot_loop()
def run_one(
    x: np.ndarray, mode: int, surf: np.ndarray, power: np.ndarray, running: np.ndarray, fuel: np.ndarray,
    payload: np.ndarray, cg_shift: np.ndarray, massp: np.ndarray, surf_cmd: np.ndarray, thr_cmd: np.ndarray,
    env: np.ndarray, model: KernelModel, dt: float, n_steps: int, step0: int, record_every: int,
    rec: np.ndarray, scr: Scratch,
) -> tuple[int, int]:  # fmt: skip
    """``n_steps`` steps of one aircraft; command row ``min(k, rows-1)`` drives step ``k``; a row of
    signals is written into ``rec`` after every ``record_every`` steps.  Returns (status, steps done)."""
    rows = surf_cmd.shape[0]
    r = 0
    for k in range(n_steps):
        j = min(k, rows - 1)
        s = step(x, mode, surf, power, running, fuel, payload, cg_shift, massp, surf_cmd[j], thr_cmd[j], env, model, dt, scr)
        if s != OK:
            return s, k + 1
        if record_every > 0 and (k + 1) % record_every == 0 and r < rec.shape[0]:
            compute_signals(x, mode, surf, power, running, fuel, massp, thr_cmd[j], env, model, scr, (step0 + k + 1) * dt, rec[r])
            r += 1
    return OK, n_steps


@hot_loop(parallel=True)
def run_batch(
    x: np.ndarray, mode: int, surf: np.ndarray, power: np.ndarray, running: np.ndarray, fuel: np.ndarray,
    payload: np.ndarray, cg_shift: np.ndarray, massp: np.ndarray, surf_cmd: np.ndarray, throttle_cmd: np.ndarray,
    env: np.ndarray, model_leaves: ModelLeaves, dt: float, n_steps: int, status: np.ndarray, steps_done: np.ndarray,
    scratch: Scratch, step0: int, no_rows: np.ndarray,
) -> None:  # fmt: skip
    """Advance N aircraft (row ``i`` of every array is aircraft ``i``) by ``n_steps`` each, in
    parallel; ``surf_cmd`` and ``throttle_cmd`` are ``(N, 1, k)``: one held command row each.

    ``model_leaves`` is :func:`~sim_core.aircraft.model.flatten_model` of the aircraft type (numba's
    parallel loops cannot take nested tuples) and ``scratch`` one row of working memory per
    aircraft (:func:`~sim_core.aircraft.model.make_scratch` with ``n_aircraft``).  An aircraft whose
    state becomes unusable stops there: ``status[i]`` says why and ``steps_done[i]`` how many
    steps it completed.  ``step0`` is 0 and ``no_rows`` any ``(1, k)`` array: no signals are recorded
    (both come from the caller so that :func:`run_one` is called with the types a single aircraft
    uses, and its one compiled version serves both; the kernel allocates nothing)."""
    for ac in prange(x.shape[0]):
        # np.int64: the index of the generated parallel loop is unsigned, which would compile a
        # second copy of _fly_one for it
        _fly_one(
            np.int64(ac), x, mode, surf, power, running, fuel, payload, cg_shift, massp, surf_cmd, throttle_cmd, env,  # type: ignore[arg-type]
            model_leaves, dt, n_steps, status, steps_done, scratch, step0, no_rows,
        )  # fmt: skip


@hot_loop()
def _fly_one(
    ac: int, x: np.ndarray, mode: int, surf: np.ndarray, power: np.ndarray, running: np.ndarray, fuel: np.ndarray,
    payload: np.ndarray, cg_shift: np.ndarray, massp: np.ndarray, surf_cmd: np.ndarray, throttle_cmd: np.ndarray,
    env: np.ndarray, model_leaves: ModelLeaves, dt: float, n_steps: int, status: np.ndarray, steps_done: np.ndarray,
    scratch: Scratch, step0: int, no_rows: np.ndarray,
) -> None:  # fmt: skip
    """Aircraft ``ac`` of a batch: :func:`run_one` on its rows (the very code, and the very
    compiled function, that flies one aircraft).  A function of its own rather than the body of
    the parallel loop: numba's parfor lowering of large bodies lost writes into the scratch arrays
    (seen with numba 0.68: the thrust written inside the derivative never reached the fuel burn)."""
    model = unflatten_model(model_leaves)
    scr = scratch_row(scratch, ac)
    code, done = run_one(
        x[ac], mode, surf[ac], power[ac], running[ac], fuel[ac], payload[ac], cg_shift[ac], massp[ac],
        surf_cmd[ac], throttle_cmd[ac], env[ac], model, dt, n_steps, step0, step0, no_rows, scr,
    )  # fmt: skip
    status[ac] = code
    steps_done[ac] = done


@kernel_function
def prepare_batch(
    model: KernelModel, payload: np.ndarray, fuel: np.ndarray, cg_shift: np.ndarray, throttle: np.ndarray, massp: np.ndarray,
    power: np.ndarray, scr: Scratch,
) -> None:  # fmt: skip
    """Mass properties of every aircraft of a batch, and its engines at the steady power of their levers."""
    for i in range(payload.shape[0]):
        mass_properties(model.mass, payload[i], fuel[i], cg_shift[i], massp[i])
        for e in range(model.engines.n):
            power[i, e] = propulsion.commanded_power(model.engines, e, throttle[i, e], scr.eng_var, scr.eng_idx, scr.eng_frac)
