"""Start real daemon processes for the tests."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from ftelab.client import Client, ClientError
from tests.helpers import ROOT


class DaemonProcess:
    def __init__(self, tmp: Path, *args: str, name: str = "d") -> None:
        self.socket = tmp / f"{name}.sock"
        self.log = tmp / f"{name}.log"
        self.record_dir = tmp / "recordings"
        env = dict(
            os.environ,
            FTELAB_SOCKET=str(self.socket),
            SDL_VIDEODRIVER="dummy",
            SDL_AUDIODRIVER="dummy",
            XDG_CONFIG_HOME=str(tmp / "config"),
        )
        self._log = open(self.log, "w")
        self.proc = subprocess.Popen([sys.executable, "-m", "ftelab", "daemon", *args, "--record-dir", str(self.record_dir)],
                                     stdout=self._log, stderr=subprocess.STDOUT, env=env, cwd=ROOT)  # fmt: skip

    def wait_ready(self, timeout: float = 240.0) -> "DaemonProcess":
        t_end = time.monotonic() + timeout
        while time.monotonic() < t_end:
            if self.proc.poll() is not None:
                raise AssertionError(f"daemon exited with {self.proc.returncode}:\n{self.log.read_text()}")
            try:
                with Client.connect(self.socket, timeout=2.0):
                    return self
            except ClientError:
                time.sleep(0.1)
        raise AssertionError(f"daemon not ready:\n{self.log.read_text()}")

    def client(self, role: str = "instructor", **kw: object) -> Client:
        return Client.connect(self.socket, role=role, client="test", **kw)  # type: ignore[arg-type]

    def stop(self, sig: int = signal.SIGTERM, timeout: float = 10.0) -> int:
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
            try:
                self.proc.wait(timeout)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()
        self._log.close()
        return self.proc.returncode

    def text(self) -> str:
        self._log.flush()
        return self.log.read_text()


class FakeXPlaneProcess:
    """``ftelab xplane-fake`` (the fake X-Plane peer of :mod:`xplane.fake`) in a subprocess."""

    def __init__(self, tmp: Path, version: int, port: int, *extra: str) -> None:
        self.port = port
        self._log = open(tmp / f"fake{version}-{port}.log", "a")
        cmd = [sys.executable, "-m", "ftelab", "xplane-fake", "--version", str(version), "--port", str(port), *extra]
        self.proc = subprocess.Popen(cmd, stdout=self._log, stderr=subprocess.STDOUT, cwd=ROOT, env=dict(os.environ))
        time.sleep(1.5)  # it builds and trims its aircraft before it answers

    def stop(self) -> None:
        self.proc.terminate()
        try:
            self.proc.wait(10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        self._log.close()
