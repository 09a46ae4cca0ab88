"""The command line as a user meets it: help, errors, outputs."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from tests.helpers import ftelab, read_csv

pytestmark = pytest.mark.live  # a daemon or the ftelab command in a subprocess, in real time


def test_help_lists_the_commands() -> None:
    """Oracle: the CLI contract (README.md's tour, `ftelab --help` lists all): --help lists the commands."""
    out = ftelab("--help").stdout
    for cmd in ("run", "trim", "profiles"):
        assert cmd in out


def test_run_writes_csv_and_sidecar(tmp_path: Path) -> None:
    """Oracle: the recording contract: a CSV whose header is t_s then the signal names, one row
    per step unless thinned (2 s at 120 Hz thinned to 10 Hz: 21 rows with t = 0), and a JSON
    sidecar naming the profile, the units and the versions."""
    out = tmp_path / "run.csv"
    proc = ftelab("run", "c310", "--duration", "2", "--out", str(out), "--out-rate-hz", "10")
    assert "2.0 s simulated" in proc.stdout and "wrote" in proc.stdout
    cols = read_csv(out)
    assert list(cols)[0] == "t_s" and "thrust_2_n" in cols
    assert len(cols["t_s"]) == 21 and cols["t_s"][-1] == 2.0
    meta = json.loads(out.with_suffix(".json").read_text())
    assert meta["profile"]["name"] == "c310" and meta["units"]["alt_msl_m"] == "m" and "numba" in meta["versions"]


def test_a_long_run_leaves_every_row_written(tmp_path: Path) -> None:
    """Oracle: the recording contract and ftelab.cli.entry's promise: a run that flies in calls of
    changing length (about 0.1 s of wall time each) and leaves without the interpreter's teardown
    still writes one row per output interval, in time order, with the last row at the end time,
    and a complete sidecar (300 s at 2 Hz: 601 rows)."""
    out = tmp_path / "long.csv"
    ftelab("run", "c310", "--duration", "300", "--out", str(out), "--out-rate-hz", "2")
    t = read_csv(out)["t_s"]
    assert len(t) == 601 and np.allclose(np.diff(t), 0.5, atol=1e-9) and t[-1] == pytest.approx(300.0, abs=1e-9)
    assert json.loads(out.with_suffix(".json").read_text())["rows"] == 601


def test_output_piped_into_a_reader_that_stops(tmp_path: Path) -> None:
    """Oracle: the CLI contract (errors are one clear line, and only for errors): output piped into
    a reader that has stopped (``ftelab profiles | head -c 0``: the write meets a closed pipe)
    ends quietly with status 0, as a Unix filter does."""
    import subprocess
    import sys

    proc = subprocess.Popen([sys.executable, "-m", "ftelab", "profiles"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, bufsize=0)
    assert proc.stdout is not None and proc.stderr is not None
    proc.stdout.close()  # the reader is gone before ftelab writes anything
    err = proc.stderr.read().decode()
    assert proc.wait(timeout=60) == 0 and "error" not in err and "Traceback" not in err


def test_run_with_overrides(tmp_path: Path) -> None:
    """Oracle: the CLI contract: --tas-mps/--alt-m/--cg-x-mac set the trimmed initial condition."""
    out = tmp_path / "o.csv"
    ftelab("run", "navion", "--duration", "1", "--tas-mps", "60", "--alt-m", "1000", "--cg-x-mac", "0.25", "--out", str(out))
    cols = read_csv(out)
    assert abs(cols["tas_mps"][0] - 60.0) < 1e-9 and abs(cols["alt_msl_m"][0] - 1000.0) < 1e-9
    assert abs(cols["cg_x_mac"][0] - 0.25) < 1e-12


def test_errors_are_one_clear_line(tmp_path: Path) -> None:
    """Oracle: the CLI contract: a bad profile, a bad value or an impossible trim gives a
    non-zero exit and one 'ftelab: error:' line naming the problem; no traceback."""
    for args, text in (
        (("run", "f17", "--duration", "1", "--out", str(tmp_path / "x.csv")), "no profile named 'f17'"),
        (("run", "f16", "--duration", "-1", "--out", str(tmp_path / "x.csv")), "--duration must be a positive"),
        (("run", "f16", "--duration", "1", "--tas-mps", "nan", "--out", str(tmp_path / "x.csv")), "--tas-mps must be a finite number"),
        (("run", "f16", "--duration", "1", "--out", str(tmp_path / "x.json")), "give the CSV file name"),
        (("run", "f16", "--duration", "1", "--out", "/proc/none/x.csv"), "No such file or directory"),
        (("run", "f16", "--duration", "1", "--out-rate-hz", "500", "--out", str(tmp_path / "x.csv")), "faster than the physics rate"),
        (("trim", "f16", "--tas-mps", "150", "--alt-m", "-6000"), "outside the 1976 atmosphere"),
        (("trim", "navion", "--tas-mps", "53.6", "--alt-m", "0", "--gamma-deg", "30"), "throttle at its 1 limit"),
        (("trim", "navion", "--tas-mps", "53.6", "--alt-m", "0", "--mass-kg", "99999"), "cannot be reached by fuel alone"),
    ):
        proc = ftelab(*args, check=False)
        assert proc.returncode == 1, (args, proc.stderr)
        assert proc.stderr.startswith("ftelab: error:") and text in proc.stderr, proc.stderr
        assert "Traceback" not in proc.stderr


def test_usage_errors_exit_2() -> None:
    """Oracle: argparse's convention: a missing required option is a usage error (exit 2)."""
    proc = ftelab("run", "f16", check=False)
    assert proc.returncode == 2 and "--duration" in proc.stderr


def test_trim_human_output() -> None:
    """Oracle: the published S&L trim again, as printed for a person (degrees, percent MAC)."""
    out = ftelab("trim", "f16", "--tas-mps", "153.01", "--alt-m", "0", "--cg-x-mac", "0.35").stdout
    assert "alpha       2.11" in out and "elevator   -0.75" in out and "CG 35.00 % MAC" in out


def test_profiles_lists_the_bundle() -> None:
    """Oracle: the shipped profiles."""
    out = ftelab("profiles").stdout
    for name in ("f16", "navion", "c310", "nesc_sphere", "nesc_brick"):
        assert name in out


def test_every_aircraft_flies_60_s_from_trim(tmp_path: Path) -> None:
    """Oracle: the definition of trim (the issue's acceptance): each shipped aircraft flies 60 s
    from its cruise trim through ``ftelab run`` and stays within 20 m of its altitude.  The NESC
    check-case vehicles have no equilibrium; asking to trim them is a clear error."""
    for name in ("f16", "navion", "c310"):
        out = tmp_path / f"{name}.csv"
        ftelab("run", name, "--duration", "60", "--out", str(out), "--out-rate-hz", "1")
        alt = read_csv(out)["alt_msl_m"]
        assert len(alt) == 61 and abs(alt[-1] - alt[0]) < 20.0, name
    proc = ftelab("run", "nesc_brick", "--duration", "1", "--out", str(tmp_path / "b.csv"), check=False)
    assert proc.returncode == 1 and "has no cruise condition" in proc.stderr


def test_engine_out_in_the_climb_scenario(tmp_path: Path) -> None:
    """Oracle: twin-engine asymmetric-thrust physics (Etkin & Reid, Dynamics of Flight, the
    one-engine-inoperative case): with the controls free, losing the left engine passing 1,000 ft
    yaws the aircraft left (r < 0), then sideslip and dihedral roll it left (phi < 0) and the
    heading falls; the sidecar records the failure with its time, the altitude crossing it fired
    at."""
    from tests.helpers import ROOT

    out = tmp_path / "eo.csv"
    ftelab(
        "run",
        "c310",
        "--scenario",
        str(ROOT / "scenarios" / "c310_engine_out_climb.toml"),
        "--duration",
        "20",
        "--out",
        str(out),
        "--out-rate-hz",
        "20",
    )
    meta = json.loads(out.with_suffix(".json").read_text())
    fired = [e for e in meta["events"] if e["kind"] == "failure" and e["what"] == "failure_active" and e["failure"]["id"] == "engine.1"]
    assert fired, meta["events"]
    t_fail = fired[0]["t_s"]
    cols = read_csv(out)
    t = cols["t_s"]
    i = int(np.searchsorted(t, t_fail))
    assert abs(cols["alt_msl_m"][i] - 304.8) < 2.0  # it fired at the crossing
    assert cols["thrust_1_n"][i + 2] == 0.0 and cols["thrust_2_n"][i + 2] > 1000.0
    before = slice(0, max(1, i - 1))
    assert np.all(np.abs(cols["r_radps"][before]) < 1e-3)
    assert np.all(cols["r_radps"][(t > t_fail + 0.5) & (t < t_fail + 5.0)] < 0.0)
    j = int(np.searchsorted(t, t_fail + 6.0))
    assert cols["phi_rad"][j] < -math.radians(5.0)
    dpsi = (cols["psi_rad"][j] - cols["psi_rad"][i] + math.pi) % (2 * math.pi) - math.pi
    assert dpsi < -math.radians(10.0)
