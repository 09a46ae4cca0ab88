"""The in-process daemon of the session tests (:class:`tests.ftelab.test_daemon_session.Desk`), as a fixture."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.ftelab.test_daemon_session import Desk


@pytest.fixture
def desk(tmp_path: Path) -> Iterator[Desk]:
    d = Desk(tmp_path)
    yield d
    if d.daemon.session_log is not None:
        d.daemon.session_log.close()
