"""Every test that starts a process or opens a socket is marked ``live`` (``make test-fast`` leaves
those out, ``make test`` runs them): a test without the mark that tries either fails, naming what
it tried, so the edit loop stays free of real time and subprocesses."""

from __future__ import annotations

import os
import socket
import subprocess
from collections.abc import Iterator
from typing import Any

import pytest


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption("--long", action="store_true", help="the fuzz suites with ten times their examples")


def _refuse(what: str) -> Any:
    def refuse(*_args: Any, **_kwargs: Any) -> Any:
        raise AssertionError(f"this test {what}: mark it live (pytest.mark.live), or test it without")

    return refuse


@pytest.fixture(autouse=True)
def _live_needs_its_mark(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> Iterator[None]:
    if request.node.get_closest_marker("live") is None:
        monkeypatch.setattr(subprocess.Popen, "__init__", _refuse("starts a process"))
        monkeypatch.setattr(socket.socket, "bind", _refuse("binds a socket"))
        monkeypatch.setattr(socket.socket, "connect", _refuse("connects a socket"))
    yield


@pytest.fixture(autouse=True, scope="session")
def _files_in_a_temporary_place(tmp_path_factory: pytest.TempPathFactory) -> Iterator[None]:
    """The daemons the tests start write their session logs and recordings, and the consoles their
    exports, under pytest's temporary directory, never into the checkout (unless a test says where)."""
    saved = {k: os.environ.get(k) for k in ("FTELAB_RECORD_DIR", "FTELAB_EXPORT_DIR")}
    os.environ["FTELAB_RECORD_DIR"] = str(tmp_path_factory.mktemp("recordings"))
    os.environ["FTELAB_EXPORT_DIR"] = str(tmp_path_factory.mktemp("exports"))
    yield
    for k, v in saved.items():
        if v is None:
            os.environ.pop(k, None)
        else:
            os.environ[k] = v
