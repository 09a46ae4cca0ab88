"""xplane/ is typed strictly (design.md: type hints everywhere; pyproject.toml's [tool.mypy] strict)."""

from __future__ import annotations

import subprocess
import sys

from tests.helpers import ROOT


def test_xplane_passes_mypy_strict() -> None:
    """Oracle: mypy --strict (pyproject.toml's [tool.mypy]) over xplane/ finds nothing; the modules
    it imports from sim_core are read for their types, their own findings belong to sim_core."""
    cache = ROOT / ".pytest_cache" / "mypy"  # ignored by git, like the rest of .pytest_cache
    args = ["--follow-imports=silent", "--no-error-summary", "--cache-dir", str(cache), "xplane"]
    proc = subprocess.run([sys.executable, "-m", "mypy", *args], cwd=ROOT, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout + proc.stderr
