"""How the kernel is compiled.

Every kernel function is compiled without numba's reference counting of arrays (``_nrt=False``):
the kernel allocates nothing and only borrows arrays its caller owns, and the atomic
reference-count traffic on the model's arrays was four fifths of the cost of a derivative
evaluation (2.7 us -> 0.5 us on the F-16), serialising the threads of a batch too.  Small
functions are inlined where they are used (:data:`kernel`); the big units (the derivative, the
signals, the mass properties) are compiled once and called (:data:`kernel_function`), the
Runge-Kutta step included: inlining the derivative into it made the step no faster (calls with
the model's large structures cost little next to the physics) and the first compilation three
times longer, because numba's inlining re-types the inlined body at every call site.  The batch
runs the single aircraft's compiled loop on each aircraft (:mod:`sim_core.dynamics.loops`), so the
step is compiled once for both.  A first compilation of everything takes about 1.5 minutes on
one core (``make`` does it during set-up, ``python -m ftelab.warmup``).

``_nrt`` is a numba option rather than a documented API; if a numba release rejects it, the
decorators fall back to ordinary compilation (correct, about five times slower) with a warning.

The compiled code is cached on disk.  numba keys each function's cache on its own source file only,
but the entry points inline functions from every kernel module, so a change in ``eom.py`` would
leave a stale ``run_one`` in the cache.  The cache therefore lives in a directory named after a hash of
the kernel modules' sources (:data:`KERNEL_MODULES`, and the numba and Python versions): any change
to them compiles afresh.  Each checkout has its own directories (the hash includes its path), under
``$XDG_CACHE_HOME/ftelab/numba/`` or ``$FTELAB_CACHE_DIR/ftelab-numba/``; only directories this
module created (named ``<checkout>-<sources>`` and holding a marker file) are ever pruned, keeping
the newest two per checkout.
"""

from __future__ import annotations

import hashlib
import logging
import os
import shutil
import sys
from pathlib import Path
from typing import Any, Callable, ParamSpec, Protocol, TypeVar, cast

import numba
from numba import njit

log = logging.getLogger(__name__)
KEEP_CACHES = 2


KERNEL_MODULES = (
    "aircraft/aero", "aircraft/mass", "aircraft/model", "aircraft/propulsion", "aircraft/tables",
    "dynamics/eom", "dynamics/frames", "dynamics/jit", "dynamics/loops", "dynamics/outputs", "dynamics/state",
    "dynamics/step", "environment/atmosphere", "environment/earth", "environment/vector", "signals", "units",
)  # fmt: skip
"""The modules (paths under ``sim_core/``) whose code or constants end up in compiled kernels (a
test keeps this complete).  The executives (:mod:`sim_core.simulation`, :mod:`sim_core.batch`) are
not among them: editing them does not recompile the kernel."""
MARKER = "ftelab-kernel-cache"


def _hashes() -> tuple[str, str]:
    """(checkout, sources) hashes."""
    here = Path(__file__).resolve().parent.parent
    h = hashlib.sha256(f"{numba.__version__} {sys.version}".encode())
    for name in KERNEL_MODULES:
        path = here / f"{name}.py"
        h.update(name.encode())
        h.update(path.read_bytes())
    return hashlib.sha256(str(here).encode()).hexdigest()[:8], h.hexdigest()[:16]


def _cache_root() -> Path:
    if os.environ.get("FTELAB_CACHE_DIR"):
        return Path(os.environ["FTELAB_CACHE_DIR"]) / "ftelab-numba"
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "ftelab" / "numba"


def _use_source_keyed_cache() -> Path | None:
    """Point numba's cache at ``<root>/<checkout>-<sources>``; prune this checkout's old ones."""
    try:
        checkout, sources = _hashes()
        root = _cache_root()
        here = root / f"{checkout}-{sources}"
        here.mkdir(parents=True, exist_ok=True)
        (here / MARKER).touch()
        mine = [p for p in root.iterdir() if p.is_dir() and p != here and p.name.startswith(checkout + "-") and (p / MARKER).exists()]
        mine.sort(key=lambda p: p.stat().st_mtime)
        for stale in mine[: max(0, len(mine) - (KEEP_CACHES - 1))]:
            shutil.rmtree(stale, ignore_errors=True)
    except OSError as exc:  # read-only home, say: numba then caches beside the sources
        log.warning("cannot use the ftelab kernel cache directory (%s); using numba's default", exc)
        return None
    numba.config.CACHE_DIR = str(here)  # type: ignore[attr-defined]  # numba.config is filled from the environment at run time
    return here


CACHE_DIR = _use_source_keyed_cache()
"""Where the compiled kernel is cached (None: numba's default, beside the sources)."""


P = ParamSpec("P")
R = TypeVar("R")


class Compiled(Protocol[P, R]):
    """A compiled kernel function: called like the Python function it was made from, which stays
    available as ``py_func`` (to run the same formula in plain Python, compiling nothing)."""

    py_func: Callable[P, R]

    def __call__(self, *args: P.args, **kwargs: P.kwargs) -> R: ...


def _njit(**options: Any) -> Callable[[Callable[P, R]], Compiled[P, R]]:
    """``njit(cache=True, _nrt=False, **options)``, or without ``_nrt`` if numba rejects it."""

    def wrap(fn: Callable[P, R]) -> Compiled[P, R]:
        try:
            compiled = njit(cache=True, _nrt=False, **options)(fn)  # type: ignore[call-overload]  # _nrt: see the docstring
        except (KeyError, TypeError, ValueError) as exc:  # pragma: no cover - depends on numba
            log.warning("numba rejected _nrt=False (%s); %s compiles with reference counting", exc, fn.__name__)
            compiled = njit(cache=True, **options)(fn)
        return cast("Compiled[P, R]", compiled)

    return wrap


kernel = _njit(inline="always")
"""Decorator of the small kernel functions (inlined where they are used)."""

kernel_function = _njit()
"""Decorator of the big kernel units, compiled once and called."""


def hot_loop(*, parallel: bool = False) -> Callable[[Callable[P, R]], Compiled[P, R]]:
    """Decorator of a stepping entry point (the loops over steps, and over aircraft)."""
    return _njit(parallel=parallel)
