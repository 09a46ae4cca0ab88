"""What the daemon writes and replaces on disk, as real processes: recordings only in the
recordings directory, created exclusively; start-up refusals that leave nothing behind."""

from __future__ import annotations

import json
import os
import socket
import stat
import subprocess
import sys
from pathlib import Path

import pytest

from ftelab.client import CommandError
from tests.ftelab.daemon_helpers import DaemonProcess
from tests.helpers import ROOT, read_csv

pytestmark = pytest.mark.live  # a daemon or the ftelab command in a subprocess


@pytest.fixture(scope="module")
def daemon(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    d = DaemonProcess(tmp_path_factory.mktemp("files"), "navion", "--no-joystick").wait_ready()
    yield d
    d.stop()


def _refused(d: DaemonProcess, path: str) -> str:
    with d.client("instructor") as c:
        with pytest.raises(CommandError) as err:
            c.command("record_start", path=path)
        assert not c.command("status")["recording"]["active"]
    assert err.value.code == "bad_args"
    return err.value.message


def _tree(root: Path) -> dict[str, bytes | str]:
    return {
        str(p.relative_to(root)): (os.readlink(p) if p.is_symlink() else p.read_bytes() if p.is_file() else "dir")
        for p in sorted(root.rglob("*"))
        if not p.name.endswith(".log") and not p.name.endswith(".sock")
    }


def test_record_start_refuses_paths_outside_the_recordings_directory(daemon: DaemonProcess) -> None:
    """Oracle: a recording goes into the recordings directory only: a name with separators,
    '..' or '~' is refused as bad_args naming it, and nothing is created anywhere."""
    root = daemon.socket.parent
    daemon.record_dir.mkdir(exist_ok=True)
    before = _tree(root)
    for name in ("../../escaped.csv", "../escaped.csv", str(root / "abs.csv"), "~/home.csv", "sub/x.csv", ".."):
        assert repr(name) in _refused(daemon, name)
    assert _tree(root) == before
    assert not (root.parent.parent / "escaped.csv").exists() and not (Path.home() / "home.csv").exists()


def test_record_start_never_replaces_or_follows(daemon: DaemonProcess) -> None:
    """Oracle: the CSV is created exclusively: an existing file (or an existing sidecar of that
    name) is refused and kept as it was; a symlink is refused and its target not created."""
    rd = daemon.record_dir
    rd.mkdir(exist_ok=True)
    (rd / "old.csv").write_text("precious\n")
    (rd / "side.json").write_text('{"mine": true}\n')
    target = daemon.socket.parent / "target.csv"
    (rd / "link.csv").symlink_to(target)
    before = _tree(daemon.socket.parent)
    assert "already exists" in _refused(daemon, "old.csv")
    assert "already exists" in _refused(daemon, "old")
    assert "side.json" in _refused(daemon, "side.csv")
    assert "symlink" in _refused(daemon, "link.csv")
    assert _tree(daemon.socket.parent) == before and not target.exists()


def test_record_start_sidecar_is_never_the_csv(daemon: DaemonProcess) -> None:
    """Oracle: 'same.json' gets .csv: the CSV and its sidecar are two files, both complete."""
    with daemon.client("instructor") as c:
        got = c.command("record_start", path="same.json")
        c.command("record_stop")
    csv = daemon.record_dir / "same.json.csv"
    assert got["path"] == str(csv)
    assert len(read_csv(csv)["t_s"]) >= 1
    assert json.loads(csv.with_suffix(".json").read_text())["status"] == "complete"


def _start(tmp: Path, *args: str, sock: Path | None = None) -> subprocess.CompletedProcess[str]:
    sock = sock or tmp / "d.sock"
    cmd = [sys.executable, "-m", "ftelab", "daemon", "navion", "--socket", str(sock), "--no-joystick", *args]
    env = dict(os.environ, XDG_CONFIG_HOME=str(tmp / "config"), SDL_VIDEODRIVER="dummy", SDL_AUDIODRIVER="dummy")
    return subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=ROOT, env=env)


@pytest.mark.parametrize("port", ["70000", "-1", "0", "x"])
def test_bad_tcp_port_is_refused_before_anything_is_created(tmp_path: Path, port: str) -> None:
    """Oracle: an out-of-range --tcp-port is an argument error (no traceback, non-zero status)
    and no socket is left behind."""
    run = _start(tmp_path, f"--tcp-port={port}")
    assert run.returncode != 0 and "Traceback" not in run.stderr
    assert "--tcp-port" in run.stderr and "1..65535" in run.stderr
    assert not (tmp_path / "d.sock").exists() and not (tmp_path / "tcp-token").exists()


def test_port_in_use_fails_before_the_banner_and_cleans_up(tmp_path: Path) -> None:
    """Oracle: everything is bound before the 'stop with Ctrl-C' banner: a TCP port in use is one
    line 'ftelab: error: ...', exit status 1, and neither the socket nor the token file remains."""
    with socket.socket() as busy:
        busy.bind(("127.0.0.1", 0))
        busy.listen()
        run = _start(tmp_path, "--tcp-port", str(busy.getsockname()[1]))
    assert run.returncode == 1, run.stderr
    errors = [line for line in run.stderr.splitlines() if "error" in line]
    assert len(errors) == 1 and errors[0].startswith("ftelab: error: ") and "Traceback" not in run.stderr
    assert "Ctrl-C" not in run.stderr
    assert not (tmp_path / "d.sock").exists() and not (tmp_path / "tcp-token").exists()


def test_a_symlinked_token_file_is_refused_and_the_socket_removed(tmp_path: Path) -> None:
    """Oracle: the token file never follows a symlink: the daemon refuses to start, saying so,
    the link's target is untouched and the socket it had bound is removed."""
    target = tmp_path / "elsewhere"
    target.write_text("mine\n")
    (tmp_path / "tcp-token").symlink_to(target)
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    run = _start(tmp_path, "--tcp-port", str(port))
    assert run.returncode == 1 and "ftelab: error: " in run.stderr and "symlink" in run.stderr and "Ctrl-C" not in run.stderr
    assert target.read_text() == "mine\n" and (tmp_path / "tcp-token").is_symlink() and not (tmp_path / "d.sock").exists()


def test_record_at_start_failing_leaves_nothing(tmp_path: Path) -> None:
    """Oracle: a start-up failure after the socket is bound (--record into an unusable directory)
    is one 'ftelab: error:' line, exit status 1, and the socket is removed."""
    (tmp_path / "not-a-dir").write_text("x\n")
    run = _start(tmp_path, "--record", "--record-dir", str(tmp_path / "not-a-dir"))
    assert run.returncode == 1 and "ftelab: error: --record:" in run.stderr and "Traceback" not in run.stderr, run.stderr
    assert "Ctrl-C" not in run.stderr and not (tmp_path / "d.sock").exists()


def test_unsafe_socket_paths_are_refused_and_kept(tmp_path: Path) -> None:
    """Oracle: a regular file at the socket path is refused (not deleted); a group-writable
    directory is refused and not chmodded; a 0755 directory is used and keeps its mode."""
    sock = tmp_path / "d.sock"
    sock.write_text("precious\n")
    run = _start(tmp_path)
    assert run.returncode == 1 and "is a regular file, not a socket" in run.stderr and "Traceback" not in run.stderr
    assert sock.read_text() == "precious\n"
    shared = tmp_path / "shared"
    shared.mkdir()
    os.chmod(shared, 0o775)
    run = _start(tmp_path, sock=shared / "d.sock")
    assert run.returncode == 1 and "0775" in run.stderr and "ftelab: error: " in run.stderr
    assert stat.S_IMODE(os.stat(shared).st_mode) == 0o775 and not (shared / "d.sock").exists()
    os.chmod(shared, 0o755)
    link = tmp_path / "link"
    link.symlink_to(shared)
    d = DaemonProcess(tmp_path, "navion", "--no-joystick", "--socket", str(link / "d.sock"))
    d.socket = link / "d.sock"
    d.wait_ready()
    try:
        assert stat.S_IMODE(os.stat(shared).st_mode) == 0o755
    finally:
        assert d.stop() == 0
