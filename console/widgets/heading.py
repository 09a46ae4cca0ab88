"""The heading indicator: a heading-up compass rose when there is room, else a heading tape,
with the magenta ground-track bug, ground speed and drift."""

from __future__ import annotations

import math
from functools import lru_cache

from console.braille import Canvas, Sprite
from console.values import Signals, finite
from console.widgets.drawing import BUG, LADDER, NA, SYMBOL, TITLE, show, text_centered, text_right, wrap360

_CARD = {0: "N", 90: "E", 180: "S", 270: "W"}


def heading_canvas(values: Signals, width: int, height: int) -> Canvas:
    """A heading-up compass rose (when there is room) or a heading tape, with the magenta
    ground-track bug.  psi and track are true, clockwise from north."""
    c = Canvas(width, height)
    psi, trk = finite(values.get("psi_rad")), finite(values.get("track_rad"))
    hdg = None if psi is None else math.degrees(psi)
    tdeg = None if trk is None else math.degrees(trk)
    drift = None if hdg is None or tdeg is None else (tdeg - hdg + 180.0) % 360.0 - 180.0
    hs, ts = (f"{wrap360(hdg):03d}°" if hdg is not None else NA), (f"{wrap360(tdeg):03d}°" if tdeg is not None else NA)
    if height >= 10 and width >= 24:
        _rose(c, hdg, tdeg)
        c.text(0, 0, "HDG", TITLE)
        c.text(0, 1, hs, "bold reverse")
        text_right(c, 0, "TRK", BUG)
        text_right(c, 1, ts, BUG)
        c.text(0, height - 2, "GS", None)
        c.text(0, height - 1, f"{show(values, 'gs_mps')} kt", None)
        text_right(c, height - 2, "drift", None)
        text_right(c, height - 1, f"{drift:+.1f}°" if drift is not None else NA, None)
        return c
    c.text(0, 0, f"HDG {hs}", TITLE)
    text_right(c, 0, f"TRK {ts}", BUG)
    if height >= 4 and hdg is not None:
        _heading_tape(c, hdg, tdeg)
    if height >= 5:
        c.text(0, height - 1, f"GS {show(values, 'gs_mps')}kt" + (f"  drift {drift:+.1f}°" if drift is not None else ""))
    return c


def _rose_geometry(width: int, height: int) -> tuple[float, float, float]:
    """(cx, cy, radius) in dots of the compass rose in a ``width`` x ``height`` canvas."""
    cx, cy = float(width), 2.0 * height + 1.0
    return cx, cy, max(6.0, min(2.0 * height - 4.0, width - 2.0))


@lru_cache(maxsize=32)
def _rose_fixed(width: int, height: int) -> Sprite:
    """The ring, the lubber mark and the miniature aircraft (nose up), fixed to the case."""
    c = Canvas(width, height)
    cx, cy, r = _rose_geometry(width, height)
    c.arc(cx, cy, r, LADDER)
    c.fill_polygon([(cx, cy - r - 1), (cx - 2, cy - r - 4), (cx + 2, cy - r - 4)], SYMBOL)
    c.line(cx, cy - 0.3 * r, cx, cy + 0.3 * r, SYMBOL)
    c.line(cx - 0.25 * r, cy - 0.05 * r, cx + 0.25 * r, cy - 0.05 * r, SYMBOL)
    c.line(cx - 0.1 * r, cy + 0.28 * r, cx + 0.1 * r, cy + 0.28 * r, SYMBOL)
    return c.sprite()


def _rose(c: Canvas, hdg: float | None, trk: float | None) -> None:
    """The rose turns so the heading is under the fixed lubber line at the top."""
    cx, cy, r = _rose_geometry(c.width, c.height)
    if hdg is None:
        c.stamp(_rose_fixed(c.width, c.height))
        text_centered(c, int(cy // 4), NA, "bold red")
        return
    for b in range(0, 360, 5):  # a bearing b appears (b - heading) clockwise from the top
        a = math.radians(b - hdg)
        sx, sy = math.sin(a), -math.cos(a)
        if b % 10 and r < 20:
            continue
        ln = 4.0 if b % 30 == 0 else (2.0 if b % 10 == 0 else 1.0)
        c.line(cx + r * sx, cy + r * sy, cx + (r - ln) * sx, cy + (r - ln) * sy, LADDER)
        if b % 30 == 0:
            lab = _CARD.get(b, str(b // 10))
            lx, ly = cx + (r - 8) * sx, cy + (r - 8) * sy
            c.text(int(lx // 2) - len(lab) // 2, int(ly // 4), lab, "bold" if b in _CARD else None)
    if trk is not None:
        a = math.radians(trk - hdg)
        sx, sy = math.sin(a), -math.cos(a)
        for f0 in (0.35, 0.5, 0.65):  # dashed track line, then the bug on the rim
            c.line(cx + f0 * r * sx, cy + f0 * r * sy, cx + (f0 + 0.08) * r * sx, cy + (f0 + 0.08) * r * sy, BUG)
        bx, by = cx + (r - 1.5) * sx, cy + (r - 1.5) * sy
        c.fill_polygon([(bx - 2, by), (bx, by - 2), (bx + 2, by), (bx, by + 2)], BUG)
    c.stamp(_rose_fixed(c.width, c.height))


def _heading_tape(c: Canvas, hdg: float, trk: float | None) -> None:
    """Heading tape: track bug (row 1), labels every 30 deg (row 2), ticks every 5 deg (row 3),
    lubber mark and heading box (rows 4, 5)."""
    dpd = max(0.8, c.dots_x / 90.0)
    cx = c.dots_x / 2.0
    half_span = cx / dpd
    for b in range(int(math.floor(hdg - half_span)) // 5 * 5, int(hdg + half_span) + 5, 5):
        x = cx + (b - hdg) * dpd
        if not 0 <= x < c.dots_x:
            continue
        c.line(x, 13.0 if b % 10 == 0 else 14.0, x, 15.0, LADDER)
        if b % 30 == 0:
            lab = _CARD.get(b % 360, f"{b % 360:03d}")
            c.text(int(x // 2) - len(lab) // 2, 2, lab, "bold" if b % 360 in _CARD else None)
    c.text(int(cx // 2), 4, "▲", SYMBOL)
    c.text(int(cx // 2) - 1, 5, f"{wrap360(hdg):03d}", "bold reverse")
    if trk is not None:
        d = (trk - hdg + 180.0) % 360.0 - 180.0
        col = int((cx + d * dpd) // 2)
        c.text(min(max(col, 0), c.width - 1), 1, "◆" if 0 <= col < c.width else ("◀" if col < 0 else "▶"), BUG)
