"""The strip charts' y scales: round, evenly spaced ticks, and angles that wrap (heading 0..360,
roll -180..180) without the trace blowing up at the wrap.

Pure functions of numbers (no plotting): the chart hands their result to plotext.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

NICE_STEPS = (1.0, 2.0, 2.5, 5.0, 10.0)
"""Tick steps are these times a power of ten: what a chart recorder's grid and an FTE's eye use."""
TURN_DEG = 360.0


def nice_step(span: float, target: int) -> float:
    """The smallest 1, 2, 2.5 or 5 x 10^n step that cuts ``span`` into at most ``target`` parts."""
    if not math.isfinite(span) or span <= 0.0:
        return 1.0
    raw = span / max(1, target)
    power = 10.0 ** math.floor(math.log10(raw))
    for m in NICE_STEPS:
        if m * power >= raw * (1.0 - 1e-9):
            return m * power
    return 10.0 * power  # pragma: no cover - 10 >= raw / power always holds


def ticks(lo: float, hi: float, *, target: int = 5) -> list[float]:
    """The multiples of :func:`nice_step` inside [lo, hi]: at most ``target`` + 1, and at least
    two (a finer step is taken when the range falls between two ticks of the coarser one)."""
    if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
        return []
    while True:
        step = nice_step(hi - lo, target)
        first = math.ceil(lo / step - 1e-9)
        last = math.floor(hi / step + 1e-9)
        if last > first or target >= 64:
            return [round(k * step, 10) + 0.0 for k in range(first, last + 1)]
        target *= 2


def tick_labels(values: list[float], *, wrap_lo: float | None = None) -> list[str]:
    """Each tick as text, with as many decimals as the step needs (``2.5`` steps need one more
    than ``5``); an angle's ticks are put back in [wrap_lo, wrap_lo + 360) (the trace is unwrapped,
    its labels are not)."""
    step = abs(values[1] - values[0]) if len(values) > 1 else 1.0
    decimals = 0
    while decimals < 6 and abs(step * 10**decimals - round(step * 10**decimals)) > 1e-6:
        decimals += 1
    out = []
    for v in values:
        if wrap_lo is not None:
            v = (v - wrap_lo) % TURN_DEG + wrap_lo
        out.append(f"{v:.{decimals}f}")
    return out


@dataclass(frozen=True)
class AngleScale:
    """How a group of angles (display degrees) is drawn over the window."""

    series: list[np.ndarray]
    """The values to draw, one array per channel: unwrapped near each other (``continuous``), or
    each put in [wrap_lo, wrap_lo + 360) with NaN where it crosses the wrap (a break in the line)."""
    continuous: bool
    """True: the traces fit in less than a turn and are drawn unwrapped about the window's centre
    (tick labels wrapped); False: they cover a turn or more, the axis is the whole turn."""


WHOLE_TURN_SPAN_DEG = 300.0
"""Above this spread the unwrapped traces need nearly a whole turn of axis anyway: draw the turn."""


def angle_scale(series: list[np.ndarray], *, wrap_lo: float) -> AngleScale:
    """Unwrap each trace (no jump of 360 between samples), bring every trace within half a turn of
    the first one's centre, and shift them all together so that the window's centre reads in
    [wrap_lo, wrap_lo + 360).  A heading through north or a roll through inverted then stays one
    continuous line, with the slope and the overshoot an FTE reads, and the tick labels say the
    true angle (350, 0, 10).  Traces that spread over more than :data:`WHOLE_TURN_SPAN_DEG` (a
    continuous turn or roll in a long window) are drawn on the fixed whole turn instead, broken
    where they wrap, as a chart recorder does.  NaNs stay NaN."""
    unwrapped = []
    for y in series:
        u = np.array(y, dtype=float)
        ok = np.isfinite(u)
        if ok.any():
            u[ok] = np.unwrap(u[ok], period=TURN_DEG)
        unwrapped.append(u)
    finite = [u[np.isfinite(u)] for u in unwrapped]
    ref = next((0.5 * (f.min() + f.max()) for f in finite if f.size), None)
    if ref is None:
        return AngleScale(unwrapped, True)
    for u, f in zip(unwrapped, finite):
        if f.size:
            u -= TURN_DEG * round((0.5 * (f.min() + f.max()) - ref) / TURN_DEG)
    every = np.concatenate([u[np.isfinite(u)] for u in unwrapped])
    lo, hi = float(every.min()), float(every.max())
    if hi - lo <= WHOLE_TURN_SPAN_DEG:
        shift = TURN_DEG * math.floor((0.5 * (lo + hi) - wrap_lo) / TURN_DEG)
        return AngleScale([u - shift for u in unwrapped], True)
    wrapped = []
    for y in series:
        w = (np.array(y, dtype=float) - wrap_lo) % TURN_DEG + wrap_lo
        jump = np.zeros(w.shape, dtype=bool)
        jump[1:] = np.abs(np.diff(w)) > 0.5 * TURN_DEG
        w[jump] = np.nan  # the line breaks where it crosses the wrap
        wrapped.append(w)
    return AngleScale(wrapped, False)


def whole_turn_ticks(wrap_lo: float) -> list[float]:
    """The axis of a whole turn: every 90 deg from ``wrap_lo`` (0, 90, ... 360; -180 ... 180)."""
    return [wrap_lo + 90.0 * k for k in range(5)]
