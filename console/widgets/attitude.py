"""The attitude indicator: sky and ground split by the horizon (rotated by bank, shifted by
pitch), the pitch ladder, the bank scale with its sky pointer, the fixed miniature aircraft."""

from __future__ import annotations

import math
from functools import lru_cache

from rich.text import Text

from console.braille import Canvas, Sprite, rotate
from console.values import Signals, finite
from console.widgets.drawing import LADDER, NA, SYMBOL, show, text_centered

HORIZON = "bold bright_white"
SKY, GROUND = "#1d4f91", "#6b4a24"


def attitude_geometry(width: int, height: int) -> tuple[float, float, float, float]:
    """(cx, cy, pitch dots per degree, bank-scale radius) of an attitude indicator of this size."""
    hs = 4 * max(1, height - 1) if height >= 6 else 4 * height  # last row holds the readout
    w = 2 * width
    cx, cy = w / 2.0, hs * 0.55
    ppd = max(0.8, (hs / 2.0) / 22.0)  # about +-22 deg of pitch visible
    radius = max(4.0, min(cy - 6.0, w / 2.0 - 3.0))
    return cx, cy, ppd, radius


def attitude_canvas(values: Signals, width: int, height: int) -> Canvas:
    """Sky/ground with the horizon rotated by bank and shifted by pitch, ladder, bank scale, symbol.

    Conventions: phi + = right wing down, so the horizon turns counter-clockwise on the screen
    (it rises on the right); theta + = nose up, so the horizon moves down, ``ppd`` dots per degree.
    """
    att_rows = height - 1 if height >= 6 else height
    c = Canvas(width, att_rows)
    cx, cy, ppd, radius = attitude_geometry(width, height)
    phi, theta = finite(values.get("phi_rad")), finite(values.get("theta_rad"))
    if phi is not None and theta is not None:
        ux, uy = math.cos(phi), math.sin(phi)  # along the horizon (x right, y up)
        nx, ny = -uy, ux  # towards the sky
        h0 = -math.degrees(theta) * ppd  # horizon offset along n from the aircraft symbol
        for r in range(att_rows):  # sky and ground as cell backgrounds: sky where (p . n) > h0
            py = cy - (4 * r + 2)
            if abs(nx) < 1e-9:
                c.background(0, r, SKY if py * ny > h0 else GROUND, width)
                continue
            split = (h0 - py * ny) / nx + cx - 1.0  # the boundary is at col = split / 2
            k = max(0, min(width, math.floor(split / 2.0) + 1))
            left, right = (GROUND, SKY) if nx > 0 else (SKY, GROUND)
            c.background(0, r, left, k)
            c.background(k, r, right, width - k)
        span = 2.0 * (c.dots_x + c.dots_y)
        half10 = min(0.5 * radius, 0.2 * c.dots_x)
        for k in range(-90, 91, 5):  # pitch ladder every 5 deg, labelled every 10 deg
            off = h0 + k * ppd
            if k == 0 or abs(off) > 0.8 * radius or (k % 10 and 5 * ppd < 7.0):
                continue  # 5 deg lines only when they are 7 dots or more apart
            half = half10 if k % 10 == 0 else 0.5 * half10
            mx, my = off * nx, off * ny
            if k > 0:
                c.line(cx + mx - half * ux, cy - my + half * uy, cx + mx + half * ux, cy - my - half * uy, LADDER)
            else:  # below the horizon: dashed, as on most PFDs
                for a, b in ((-1.0, -0.35), (0.35, 1.0)):
                    c.line(cx + mx + a * half * ux, cy - my - a * half * uy, cx + mx + b * half * ux, cy - my - b * half * uy, LADDER)
            if k % 10 == 0:
                lx, ly = cx + mx + (half + 3) * ux, cy - my - (half + 3) * uy
                col, row = int(lx // 2), int(ly // 4)
                if 0 <= row < att_rows:
                    c.text(col, row, str(abs(k)), LADDER)
        mx, my = h0 * nx, h0 * ny
        c.line(cx + mx - span * ux, cy - my + span * uy, cx + mx + span * ux, cy - my - span * uy, HORIZON)
    c.stamp(_attitude_fixed(width, height))
    if phi is not None:  # Boeing-style sky pointer: turns with the horizon, so at 30 deg right bank it points at the left 30 deg mark
        tri = [(0.0, radius - 1.0), (-2.5, radius - 5.0), (2.5, radius - 5.0)]
        c.fill_polygon([(cx + x, cy - y) for x, y in rotate(tri, phi)], SYMBOL)
    if phi is None or theta is None:
        text_centered(c, max(0, int(cy // 4) - 2), f"ATT {NA}", "bold red")
    if att_rows == height:
        return c
    out = Canvas(width, height)
    out.blit(c, 0, 0)
    th, ph = show(values, "theta_rad"), show(values, "phi_rad")
    text_centered(out, height - 1, f"pitch θ {th}°    roll φ {ph}°" if width >= 40 else f"θ {th}°  φ {ph}°", "bold")
    return out


@lru_cache(maxsize=32)
def _attitude_fixed(width: int, height: int) -> Sprite:
    """The parts fixed to the case: bank-scale marks and the miniature aircraft."""
    c = Canvas(width, height)
    cx, cy, _, radius = attitude_geometry(width, height)
    _bank_marks(c, cx, cy, radius)
    _aircraft_symbol(c, cx, cy, radius)
    return c.sprite()


def _bank_marks(c: Canvas, cx: float, cy: float, radius: float) -> None:
    """Fixed bank-scale marks at 0, 10, 20, 30, 45, 60 deg each side of the top."""
    small = radius < 25.0
    if not small:
        c.arc(cx, cy, radius, LADDER, start=math.radians(30), end=math.radians(150))
    for m in (10, 20, 30, 45, 60):
        tick = (4.0 if m in (30, 60) else 0.0) if small else (5.0 if m in (30, 60) else 3.0)
        for side in (-1, 1):
            a = math.radians(side * m)
            sx, sy = math.sin(a), math.cos(a)
            c.line(cx + radius * sx, cy - radius * sy, cx + (radius + tick) * sx, cy - (radius + tick) * sy, LADDER)
    c.polyline([(cx, cy - radius - 1), (cx - 2, cy - radius - 4), (cx + 2, cy - radius - 4)], LADDER, closed=True)


def _aircraft_symbol(c: Canvas, cx: float, cy: float, radius: float) -> None:
    """The fixed miniature aircraft: two wing bars with inner drops and a centre dot."""
    outer, inner = max(4.0, 0.6 * radius), max(2.0, 0.22 * radius)
    for side in (-1, 1):
        c.fill_polygon([(cx + side * inner, cy), (cx + side * outer, cy), (cx + side * outer, cy + 1), (cx + side * inner, cy + 1)], SYMBOL)
        c.line(cx + side * inner, cy, cx + side * inner, cy + 3, SYMBOL)
    c.fill_polygon([(cx - 1, cy - 1), (cx + 1, cy - 1), (cx + 1, cy + 1), (cx - 1, cy + 1)], SYMBOL)


def draw_attitude(values: Signals, width: int, height: int) -> Text:
    """The attitude indicator as rich Text of ``height`` lines of ``width`` cells."""
    return attitude_canvas(values, width, height).render()
