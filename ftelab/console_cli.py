"""``ftelab console`` (connect to a running daemon) and the main job of plain ``ftelab``: start a
daemon on the default aircraft if none answers on the socket, open the console on it, and stop
that daemon again when the console closes (a daemon that was already running is left alone)."""

from __future__ import annotations

import argparse
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

from ftelab.paths import ensure_private_dir, runtime_dir, socket_path

START_TIMEOUT_S = 600.0
"""A first start compiles the engine (about a minute on two cores); later starts take seconds."""


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "console",
        help="the FTE's terminal console on a running daemon",
        description="Open the Textual console on a running daemon: live strip charts, instruments, the three aircraft views, "
        "loading, failures, weather, events. Press ? in the console for every key.",
    )
    p.add_argument("--socket", metavar="PATH", help="daemon socket (default $XDG_RUNTIME_DIR/ftelab/daemon.sock, or $FTELAB_SOCKET)")
    p.add_argument("--observer", action="store_true", help="watch only: every action that changes the flight is greyed out")
    p.set_defaults(handler=cmd_console)


def cmd_console(args: argparse.Namespace) -> int:
    from console.app import run

    log_to_file()
    return run(socket_path(args.socket), observer=args.observer)


def log_to_file() -> Path:
    """Send log records to ``console.log`` in the runtime directory: the terminal belongs to the
    console's screen, and a log line written there would garble it."""
    import logging

    path = ensure_private_dir(runtime_dir()) / "console.log"
    root = logging.getLogger()
    for h in list(root.handlers):
        root.removeHandler(h)
    handler = logging.FileHandler(path)
    handler.setFormatter(logging.Formatter("%(asctime)s %(levelname)s %(name)s: %(message)s"))
    root.addHandler(handler)
    return path


def daemon_answers(path: Path) -> bool:
    """True if a daemon accepts a connection on ``path`` now."""
    from ftelab.client import Client, ClientError

    try:
        with Client.connect(path, client="ftelab-probe", timeout=2.0):
            return True
    except ClientError:
        return False


def main_job(profile: str = "f16") -> int:
    """Start (if needed) a daemon on ``profile`` trimmed in cruise, open the console on it."""
    from console.app import run

    path = socket_path(None)
    if daemon_answers(path):
        print(f"ftelab: a daemon is already running on {path}; opening the console on it", file=sys.stderr)
        log_to_file()
        return run(path)
    proc, log_path = start_daemon(profile, path)
    try:
        log_to_file()
        return run(path)
    finally:
        stop_daemon(proc)
        print(f"ftelab: daemon stopped (its log: {log_path})", file=sys.stderr)


def start_daemon(profile: str, path: Path) -> tuple[subprocess.Popen[bytes], Path]:
    """Start ``ftelab daemon PROFILE`` in the background, its log in the runtime directory, and
    wait until it answers, showing its progress (the first start compiles the engine)."""
    from sim_core.errors import SimError

    log_path = ensure_private_dir(runtime_dir()) / "daemon.log"
    print(f"ftelab: starting the daemon on {profile} (log: {log_path})", file=sys.stderr, flush=True)
    log = open(log_path, "wb")
    proc = subprocess.Popen(
        [sys.executable, "-m", "ftelab", "daemon", profile, "--socket", str(path)],
        stdout=log,
        stderr=subprocess.STDOUT,
        stdin=subprocess.DEVNULL,
        start_new_session=True,
    )
    log.close()
    shown = 0
    deadline = time.monotonic() + START_TIMEOUT_S
    while time.monotonic() < deadline:
        shown = _echo_new(log_path, shown)
        if proc.poll() is not None:
            raise SimError(f"the daemon exited with status {proc.returncode} before it was ready; see {log_path}")
        if path.exists() and daemon_answers(path):
            return proc, log_path
        time.sleep(0.2)
    stop_daemon(proc)
    raise SimError(f"the daemon did not answer on {path} within {START_TIMEOUT_S:.0f} s; see {log_path}")


def _echo_new(log_path: Path, shown: int) -> int:
    """Print the daemon log's new lines (compile progress) while we wait for it."""
    try:
        data = log_path.read_bytes()
    except OSError:
        return shown
    new = data[shown:]
    cut = new.rfind(b"\n") + 1
    if cut:
        sys.stderr.write(new[:cut].decode(errors="replace"))
        sys.stderr.flush()
    return shown + cut


def stop_daemon(proc: subprocess.Popen[bytes], timeout_s: float = 10.0) -> None:
    """SIGTERM (the daemon flushes its recording and says goodbye), then SIGKILL if it hangs."""
    if proc.poll() is not None:
        return
    os.kill(proc.pid, signal.SIGTERM)
    try:
        proc.wait(timeout_s)
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.wait()
