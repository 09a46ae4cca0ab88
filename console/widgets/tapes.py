"""The vertical tapes of the basic T: airspeed (CAS kt, Vne band), altitude (ft MSL, trend
vector) and the vertical speed indicator (fpm, auto-ranging scale)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

from console.braille import Canvas
from console.units import FPM, FT, KT
from console.values import Signals, finite, section
from console.widgets.drawing import BUG, LADDER, NA, TITLE, show

TREND_S = 6.0
"""Altitude trend vector: where the altitude will be in 6 s at the present vertical speed (as on glass PFDs)."""


# --- airspeed and altitude tapes --------------------------------------------------------------
@dataclass(frozen=True)
class Tape:
    """A moving vertical scale: ``per_row`` display units per text row, labels every ``label``."""

    title: str
    per_row: float
    label: float
    tick: float
    fmt: str
    ticks_right: bool
    minimum: float | None = None


ASI_TAPE = Tape("CAS kt", 5.0, 10.0, 5.0, "{:.1f}", ticks_right=True, minimum=0.0)
ALT_TAPE = Tape("ALT ft", 100.0, 200.0, 100.0, "{:.0f}", ticks_right=False)


def tape_canvas(
    tape: Tape,
    value: float | None,
    width: int,
    height: int,
    *,
    red_above: float | None = None,
    trend: float | None = None,
    footer: tuple[tuple[str, str | None], ...] = (),
) -> Canvas:
    """A tape of ``value`` (display units) centred on its middle row, scale marks in braille.

    ``red_above`` marks the band at and above that value in red (Vne); ``trend`` is drawn as a
    magenta bar from the centre to that value (the altitude trend vector)."""
    c = Canvas(width, height)
    c.text(0, 0, tape.title[:width], TITLE)
    rows = max(1, height - 1 - len(footer))
    for i, (s, st) in enumerate(footer):
        c.text(0, 1 + rows + i, s[:width], st)
    if value is None:
        c.text(0, 1 + rows // 2, NA.center(width)[:width], "bold red")
        return c
    crow = 1 + rows // 2
    ycen = 4 * crow + 2.0
    dpu = 4.0 / tape.per_row  # dots per display unit
    tick_x = 2 * width - 2 if tape.ticks_right else 0
    lab_w = width - 1
    lo, hi = value - (crow - 1 + 0.5) * tape.per_row, value + (1 + rows - crow + 0.5) * tape.per_row
    k = math.floor(lo / tape.tick)
    while k * tape.tick <= hi:
        v = k * tape.tick
        k += 1
        if tape.minimum is not None and v < tape.minimum:
            continue
        y = ycen - (v - value) * dpu
        if not 4.0 <= y < 4.0 * (1 + rows):
            continue
        red = red_above is not None and v >= red_above
        is_label = abs(v / tape.label - round(v / tape.label)) < 1e-9
        length = 3 if is_label else 1
        x0, x1 = (tick_x + 1 - length, tick_x + 1) if tape.ticks_right else (0, length)
        c.line(x0, y, x1, y, "red" if red else LADDER)
        row = int(y // 4)
        if is_label and abs(row - crow) >= 1:
            s = f"{v:.0f}"
            col = lab_w - len(s) - 1 if tape.ticks_right else 3
            c.text(max(0, col), row, s, "bold red" if red else None)
    if red_above is not None:  # Vne: a red line along the scale edge over the never-exceed band
        y = ycen - (red_above - value) * dpu
        if y > 4.0:
            y = min(y, 4.0 * (1 + rows) - 1)
            edge = 2 * width - 1 if tape.ticks_right else 0
            c.line(edge, 4.0, edge, y, "bold red")
    if trend is not None:
        y = min(max(4.0, ycen - (trend - value) * dpu), 4.0 * (1 + rows) - 1)
        edge = 2 * width - 3 if tape.ticks_right else 2
        c.line(edge, ycen, edge, y, BUG)
    box = tape.fmt.format(value).rjust(lab_w)
    c.text(0, crow, box + "◀" if tape.ticks_right else "▶" + box, "bold reverse")
    return c


def asi_canvas(values: Signals, catalogue: Mapping[str, Any], width: int, height: int) -> Canvas:
    """The airspeed tape (CAS kt) with the never-exceed band in red when the profile gives Vne."""
    cas = finite(values.get("cas_mps"))
    vne = finite(section(catalogue, "limits").get("vne_mps"))
    foot: list[tuple[str, str | None]] = []
    if height >= 20:
        foot += [(f"TAS {show(values, 'tas_mps')}", None), (f"GS  {show(values, 'gs_mps')}", None), (f"M  {show(values, 'mach')}", None)]
    if height >= 8:
        foot.append((f"Vne {vne * KT:.0f}", "red") if vne is not None else (f"Vne {NA}", "dim"))
    return tape_canvas(
        ASI_TAPE, None if cas is None else cas * KT, width, height, red_above=None if vne is None else vne * KT, footer=tuple(foot)
    )


def alt_canvas(values: Signals, width: int, height: int) -> Canvas:
    """The altimeter tape (ft MSL) with the 6 s trend vector from the vertical speed."""
    alt, vs = finite(values.get("alt_msl_m")), finite(values.get("vs_mps"))
    trend = None if alt is None or vs is None else (alt + vs * TREND_S) * FT
    foot: list[tuple[str, str | None]] = []
    if height >= 20:
        foot += [(f"AGL {show(values, 'alt_agl_m')}", None), (f"trend {TREND_S:.0f}s", BUG)]
    if height >= 8:
        foot.append((f"VS {show(values, 'vs_mps')}", None))
    return tape_canvas(ALT_TAPE, None if alt is None else alt * FT, width, height, trend=trend, footer=tuple(foot))


# --- vertical speed ---------------------------------------------------------------------------
VSI_SCALES_FPM = (2000.0, 4000.0, 6000.0, 10000.0, 20000.0, 40000.0, 60000.0)


def vsi_scale_fpm(vs_fpm: float | None) -> float:
    """Full scale: +-2000 fpm, widened to the next step when the needle would leave the scale."""
    v = abs(vs_fpm or 0.0)
    return next((s for s in VSI_SCALES_FPM if v <= s), VSI_SCALES_FPM[-1])


def vsi_canvas(values: Signals, width: int, height: int) -> Canvas:
    """Vertical speed (fpm, + up) as a bar from the zero mark on a linear, auto-ranging scale."""
    c = Canvas(width, height)
    vs = finite(values.get("vs_mps"))
    fpm = None if vs is None else vs * FPM
    fs = vsi_scale_fpm(fpm)
    c.text(0, 0, "VS fpm", TITLE)
    rows = max(1, height - 2)
    top, bot = 4.0 + 2.0, 4.0 * (1 + rows) - 2.0
    y0 = (top + bot) / 2.0
    half = (bot - top) / 2.0
    fracs = (1.0, 0.75, 0.5, 0.25, 0.0, -0.25, -0.5, -0.75, -1.0) if rows >= 12 else (1.0, 0.5, 0.0, -0.5, -1.0)
    lab_w = 6 if width >= 12 else 5
    for f in fracs:
        y = y0 - f * half
        c.line(2 * lab_w, y, 2 * lab_w + 2, y, LADDER)
        if rows >= 3 and (f in (1.0, 0.0, -1.0) or rows >= 7):
            v = f * fs / 1000.0
            c.text(0, int(y // 4), ("0" if f == 0 else f"{v:+g}k").rjust(lab_w - 1), None)
    c.line(2 * lab_w, top, 2 * lab_w, bot, "dim")
    if fpm is not None:
        y = y0 - max(-1.0, min(1.0, fpm / fs)) * half
        style = "bold green" if fpm >= 0 else "bold yellow"
        for x in range(2 * lab_w + 2, min(c.dots_x, 2 * lab_w + 6)):
            c.line(x, y0, x, y, style)
    if height >= 2:
        c.text(0, height - 1, (f"{fpm:+.0f}" if fpm is not None else NA).rjust(min(width, 7)), "bold")
    return c
