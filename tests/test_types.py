"""The type checker over the four packages, as strict as pyproject.toml's [tool.mypy] says."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = pytest.mark.live  # a subprocess, half a minute without its cache

ROOT = Path(__file__).resolve().parents[1]


def test_mypy_finds_nothing() -> None:
    """Oracle: mypy (strict; untyped third-party libraries treated as such) reports no error in
    sim_core, xplane, ftelab or console."""
    proc = subprocess.run([sys.executable, "-m", "mypy"], cwd=ROOT, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stdout[-6000:] + proc.stderr
