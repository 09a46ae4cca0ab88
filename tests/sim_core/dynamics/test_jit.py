"""The kernel cache's key covers every source that ends up in compiled code."""

from __future__ import annotations

import ast
from pathlib import Path

from sim_core.dynamics.jit import KERNEL_MODULES

SIM_CORE = Path(__file__).resolve().parents[3] / "sim_core"
NOT_COMPILED = {"errors"}  # exception classes raised by the Python-side checks, never in a kernel


def _module(path: Path) -> str:
    return path.relative_to(SIM_CORE).with_suffix("").as_posix()


def _imports(path: Path) -> set[str]:
    """sim_core modules imported at module level by ``path`` (``from sim_core.x import y``,
    ``from sim_core.x import module``), as paths under sim_core/."""
    out: set[str] = set()
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("sim_core"):
            base = node.module.removeprefix("sim_core").lstrip(".").replace(".", "/")
            for alias in node.names:
                sub = f"{base}/{alias.name}" if base else alias.name
                out.add(sub if (SIM_CORE / f"{sub}.py").exists() else base)
    return {m for m in out if m}


def test_every_compiled_module_and_what_it_imports_is_hashed() -> None:
    """Oracle: numba keys a cached function on its own file only, so the cache directory's hash
    must cover (1) every module that defines compiled functions (it imports the decorators of
    sim_core.dynamics.jit) and (2) every sim_core module such a module imports (its functions
    and constants are inlined into the kernels) — read from the sources with ast."""
    compiled = {_module(p) for p in SIM_CORE.rglob("*.py") if "dynamics/jit" in _imports(p)} | {"dynamics/jit"}
    listed = set(KERNEL_MODULES)
    assert compiled <= listed, f"compiled but not in KERNEL_MODULES: {sorted(compiled - listed)}"
    for name in sorted(listed):
        missing = _imports(SIM_CORE / f"{name}.py") - listed - NOT_COMPILED
        assert not missing, f"{name} imports {sorted(missing)}, which KERNEL_MODULES does not hash"
    assert all((SIM_CORE / f"{name}.py").is_file() for name in listed)
