"""The dependency rules of docs/architecture.md, read from the sources."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
FORBIDDEN_IN_SIM_CORE = {
    "socket",
    "asyncio",
    "selectors",
    "threading",
    "multiprocessing",
    "concurrent",
    "textual",
    "plotext",
    "textual_plotext",
    "pygame",
    "xplane",
    "console",
    "ftelab",
}


def _imports(path: Path) -> set[str]:
    tree = ast.parse(path.read_text(), filename=str(path))
    out: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            out.update(a.name.split(".")[0] for a in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            out.add(node.module.split(".")[0])
    return out


def test_sim_core_is_pure() -> None:
    """Oracle: docs/architecture.md: sim_core imports only numpy/scipy/numba/msgpack and the standard
    library; never sockets, threads, asyncio, UI or an upper layer."""
    for path in (ROOT / "sim_core").rglob("*.py"):
        bad = _imports(path) & FORBIDDEN_IN_SIM_CORE
        assert not bad, f"{path.relative_to(ROOT)} imports {sorted(bad)}"


CONSOLE_SIM_CORE = {"sim_core.units", "sim_core.signals"}
CONSOLE_FTELAB = {"ftelab.client", "ftelab.wire"}


def test_console_talks_only_through_the_wire() -> None:
    """Oracle: docs/architecture.md: console imports sim_core's vocabulary (signals, units), the wire codec and
    the client library (ftelab.client, ftelab.wire) only."""
    for path in (ROOT / "console").rglob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("ftelab"):
                assert node.module in CONSOLE_FTELAB, f"{path}: imports {node.module}"
            if isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("sim_core"):
                assert node.module in CONSOLE_SIM_CORE, f"{path}: imports {node.module} (the engine)"
            if isinstance(node, ast.Import):
                assert not any(
                    a.name.startswith(("sim_core", "ftelab")) and a.name not in CONSOLE_SIM_CORE | CONSOLE_FTELAB for a in node.names
                ), path
        assert "xplane" not in _imports(path), path


def test_xplane_does_not_import_upper_layers() -> None:
    """Oracle: docs/architecture.md: sim_core <- xplane <- ftelab; xplane never imports ftelab or console."""
    for path in (ROOT / "xplane").rglob("*.py"):
        assert not (_imports(path) & {"ftelab", "console"}), path


def test_signal_docs_match_the_table() -> None:
    """Oracle: docs/architecture.md: docs/signals.md is the documented vocabulary; it lists every signal of
    sim_core/signals.py with its unit (and nothing the code does not publish)."""
    import re

    from sim_core.signals import ENGINE_SIGNALS, SIGNALS

    text = (ROOT / "docs" / "signals.md").read_text()
    rows = dict(re.findall(r"^\| `([^`]+)` \| ([^|]+) \|", text, flags=re.M))
    expected = {s.name: s.unit for s in SIGNALS} | {s.name.replace("{i}", "i"): s.unit for s in ENGINE_SIGNALS}
    assert {k: v.strip() for k, v in rows.items()} == expected


def test_protocol_docs_list_every_command() -> None:
    """Oracle: docs/protocol.md specifies every message: each registered command has a section."""
    from ftelab.daemon import handlers  # noqa: F401
    from ftelab.daemon.commands import REGISTRY

    text = (ROOT / "docs" / "protocol.md").read_text()
    missing = [n for n in REGISTRY if f"### `{n}`" not in text]
    assert not missing, f"docs/protocol.md lacks {missing}"


LINTED = ("sim_core", "ftelab", "console", "xplane", "tests", "benchmarks", "tools")


@pytest.mark.live  # a subprocess
def test_lint_and_format() -> None:
    """Oracle: ruff (pyflakes, import order, the 140-column line length of pyproject.toml) finds
    nothing, and ``ruff format`` would change nothing."""
    import subprocess
    import sys

    for args in (["check", "--no-cache"], ["format", "--check", "--no-cache"]):
        proc = subprocess.run([sys.executable, "-m", "ruff", *args, *LINTED], cwd=ROOT, capture_output=True, text=True)
        assert proc.returncode == 0, proc.stdout + proc.stderr


@pytest.mark.live  # a subprocess
def test_the_console_process_never_loads_the_engine() -> None:
    """Oracle: the console issue: the console imports only sim_core's signals and codec and the
    client library — checked in a fresh interpreter, transitive imports included."""
    import subprocess
    import sys

    engine = {"numba", "scipy", "sim_core.simulation", "sim_core.dynamics.eom", "ftelab.daemon", "ftelab.headless"}
    code = f"import console.app, sys; print(sorted(m for m in sys.modules if m in {engine!r}))"
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()
    assert out == "[]"
