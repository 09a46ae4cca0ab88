"""The one wait of the console's Pilot tests: let the app run until what a key produces is there.

Each keystroke in a test is followed by a wait for the state it produces, never by a wait of a
fixed time: a loaded machine makes a test slower, not wrong."""

from __future__ import annotations

import time
from typing import Any, Callable


async def until(pilot: Any, predicate: Callable[[], object], what: str, timeout: float = 20.0) -> None:
    """Let the app run until ``predicate()`` holds (polled every 20 ms); fail naming ``what`` after ``timeout`` s."""
    t_end = time.monotonic() + timeout
    while time.monotonic() < t_end:
        if predicate():
            return
        await pilot.pause(0.02)
    raise AssertionError(f"timed out waiting for {what}")
