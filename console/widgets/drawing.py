"""Shared pieces of the console's drawings: the palette, a signal in its display unit, text placement
on a canvas and one-line text bars.

Nothing here raises on bad data: a missing or non-finite signal (:func:`console.values.finite`) is
None and reads "----".
"""

from __future__ import annotations

from console.braille import Canvas
from console.units import Q
from console.values import Signals, finite

NA = "----"
TITLE = "bold cyan"
LADDER = "white"
SYMBOL = "bold yellow"
BUG = "bold magenta"


def show(values: Signals, name: str) -> str:
    """The signal in its display unit, as the units table formats it (stripped), or '----'."""
    return Q[name].text(finite(values.get(name))).strip()


def wrap360(deg: float) -> int:
    """A heading in whole degrees, 0..359 (359.6 reads 000, as a compass card does)."""
    return int(round(deg)) % 360


def text_centered(c: Canvas, row: int, s: str, style: str | None = None) -> None:
    """``s`` centred on ``row`` of the canvas (cut to its width)."""
    c.text(max(0, (c.width - len(s)) // 2), row, s[: c.width], style)


def text_right(c: Canvas, row: int, s: str, style: str | None = None) -> None:
    """``s`` flush right on ``row`` of the canvas (its tail kept when too long)."""
    c.text(max(0, c.width - len(s)), row, s[-c.width :], style)


# --- text bars --------------------------------------------------------------------------------
_EIGHTHS = " ▏▎▍▌▋▊▉█"


def level_bar(frac: float | None, n: int) -> str:
    """A bar of ``n`` cells filled to ``frac`` (0..1) in eighths of a cell."""
    if frac is None or n <= 0:
        return " " * max(0, n)
    e = int(round(max(0.0, min(1.0, frac)) * n * 8))
    full, part = divmod(e, 8)
    return ("█" * full + (_EIGHTHS[part] if part else "")).ljust(n)[:n]


def position_bar(v: float | None, lo: float, hi: float, n: int, *, flip: bool = False) -> str:
    """A track of ``n`` cells from ``lo`` to ``hi`` (reversed if ``flip``), zero marked, pointer at ``v``."""
    if n <= 0:
        return ""
    cells = ["─"] * n
    span = hi - lo
    if span <= 0:
        return "·" * n

    def at(x: float) -> int:
        f = (x - lo) / span
        return int(round((1.0 - f if flip else f) * (n - 1)))

    if lo <= 0.0 <= hi:
        cells[at(0.0)] = "┼"
    if v is not None:
        cells[max(0, min(n - 1, at(v)))] = "●"
    return "".join(cells)
