"""The daemon's time with the X-Plane source never runs backwards (docs/xplane.md: X-Plane restarts)."""

from __future__ import annotations

import pytest

from ftelab.daemon.xplane_source import ForwardClock


def test_time_goes_on_when_xplane_clock_goes_back_by_any_amount() -> None:
    """Oracle: independent bookkeeping: after X-Plane's clock restarts at a smaller value (here by
    less than a second, as a quickly restarted X-Plane does), the daemon's time continues from the
    last value and then advances at X-Plane's rate."""
    clock = ForwardClock()
    assert clock.time_s(0.5) == 0.5
    assert clock.time_s(1.31) == 1.31
    assert clock.time_s(0.85) == pytest.approx(1.31)  # restarted: stays where it was
    assert clock.time_s(1.85) == pytest.approx(2.31)  # then advances by X-Plane's 1.0 s
    assert clock.time_s(0.0) == pytest.approx(2.31)  # a second restart
    assert clock.time_s(0.25) == pytest.approx(2.56)


def test_time_follows_xplane_while_its_clock_advances_or_pauses() -> None:
    """Oracle: no restart, no offset: the daemon's time is X-Plane's, paused included."""
    clock = ForwardClock()
    assert [clock.time_s(t) for t in (10.0, 10.0, 10.5, 12.0)] == [10.0, 10.0, 10.5, 12.0]
