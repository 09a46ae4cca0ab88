"""The turn coordinator: the rear-view miniature aircraft banked with the Euler heading rate
against the level and standard-rate marks, and the inclinometer (slip ball) below it."""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

from console.braille import Canvas, Sprite, rotate
from console.values import Signals, finite
from console.widgets.drawing import LADDER, NA, SYMBOL, TITLE, show, text_centered, text_right

STANDARD_RATE_DPS = 3.0
"""Standard-rate turn, 3 deg/s (360 deg in 2 min): FAA Instrument Flying Handbook (FAA-H-8083-15B), ch. 5."""
TC_DISPLAY_DEG_PER_DPS = 20.0 / STANDARD_RATE_DPS
"""Turn-coordinator symbol bank per deg/s (a display choice): at standard rate the wing sits on the
index mark drawn 20 deg below level, as on the usual instrument face."""
BALL_FULL_DEG = 15.0
"""Inclinometer display scale: the ball reaches the end of the tube at 15 deg of apparent-gravity tilt."""


def turn_rate_dps(values: Signals) -> float | None:
    """Euler heading rate psi-dot = (q sin phi + r cos phi) / cos theta, deg/s (Etkin, Dynamics of
    Atmospheric Flight, 3-2-1 Euler kinematics); None if a term is missing or theta is +-90 deg."""
    q, r, phi, theta = (finite(values.get(n)) for n in ("q_radps", "r_radps", "phi_rad", "theta_rad"))
    if q is None or r is None or phi is None or theta is None or abs(math.cos(theta)) < 1e-6:
        return None
    return math.degrees((q * math.sin(phi) + r * math.cos(phi)) / math.cos(theta))


def ball_offset(values: Signals) -> float | None:
    """The inclinometer ball position, -1 (left end) .. +1 (right end).

    The ball feels only gravity and the tube's reaction, so it settles along the apparent gravity,
    which is minus the specific force the aircraft feels: a side force to the right (ny > 0, as
    when skidding in a right turn with the nose yawed right of the velocity, beta < 0) sends the
    ball left, to the outside of the turn; the pilot "steps on the ball".  Angle = atan(-ny / nz)."""
    ny = finite(values.get("ny_g"))
    if ny is None:
        return None
    nz = finite(values.get("nz_g"))
    ang = math.degrees(math.atan2(-ny, nz if nz is not None else 1.0))
    return max(-1.0, min(1.0, ang / BALL_FULL_DEG))


@dataclass(frozen=True)
class TurnGeometry:
    """Dot positions of the turn coordinator: symbol centre and span, ball row, radius, travel."""

    cx: float
    cy: float
    span: float
    sym_rows: int
    yb: float
    rb: float
    half: float


def turn_geometry(width: int, height: int) -> TurnGeometry:
    """The turn coordinator's layout for a ``width`` x ``height`` canvas (ball two rows tall from 12 rows)."""
    big_ball = height >= 12
    sym_rows = max(1, height - (5 if big_ball else 3))
    cx, cy = float(width), 4.0 + 4.0 * sym_rows * 0.4
    span = max(3.0, min(width - 7.0, 4.0 * sym_rows * 1.2, 30.0))
    rb = 3.0 if big_ball else 1.5
    yb = 4.0 * (1 + sym_rows) + (4.0 if big_ball else 1.5)
    return TurnGeometry(cx, cy, span, sym_rows, yb, rb, min(0.8 * width, 30.0))


@lru_cache(maxsize=32)
def _turn_fixed(width: int, height: int) -> Sprite:
    """Level and standard-rate index marks, their labels, the inclinometer tube and wires."""
    c = Canvas(width, height)
    g = turn_geometry(width, height)
    std = math.radians(TC_DISPLAY_DEG_PER_DPS * STANDARD_RATE_DPS)
    for a in (0.0, std):  # outside the wing tips
        for side in (-1, 1):
            ex, ey = side * math.cos(a), -math.sin(a)
            c.line(g.cx + ex * (g.span + 2), g.cy - ey * (g.span + 2), g.cx + ex * (g.span + 5), g.cy - ey * (g.span + 5), LADDER)
    if width >= 16:
        row = min(g.sym_rows, int((g.cy + (g.span + 4) * math.sin(std)) // 4) + 1)
        for side, lab in ((-1, "L"), (1, "R")):
            c.text(int((g.cx + side * (g.span + 3.5) * math.cos(std)) // 2), row, lab, "bold")
        if g.sym_rows >= 5:
            text_centered(c, row, "2 MIN", "dim")
    if height >= 3:
        if g.rb > 2.0:  # a tube drawn when the ball is two rows tall
            for dy in (-g.rb - 1, g.rb + 1):
                c.line(g.cx - g.half, g.yb + dy, g.cx + g.half, g.yb + dy, "dim")
        for dx in (-g.rb - 1.5, g.rb + 1.5):
            c.line(g.cx + dx, g.yb - g.rb, g.cx + dx, g.yb + g.rb, LADDER)
    return c.sprite()


def turn_canvas(values: Signals, width: int, height: int) -> Canvas:
    """Rear-view miniature aircraft banked with the turn rate, standard-rate index marks, slip ball."""
    c = Canvas(width, height)
    c.stamp(_turn_fixed(width, height))
    g = turn_geometry(width, height)
    rate = turn_rate_dps(values)
    c.text(0, 0, "TURN", TITLE)
    text_right(c, 0, f"{rate:+.2f}°/s" if rate is not None else NA, "bold")
    if rate is not None:  # a right turn (rate > 0) banks the symbol right wing down: clockwise
        bank = math.radians(max(-45.0, min(45.0, rate * TC_DISPLAY_DEG_PER_DPS)))
        span, body = g.span, max(1.5, 0.12 * g.span)
        wing = [(-span, 0.0), (-body, 0.0), (-body, -1.0), (-span, -1.0)] if span > 12 else [(-span, 0.0), (-body, 0.0)]
        fin = [(-0.6, body), (-0.6, body + 0.3 * span), (0.6, body + 0.3 * span), (0.6, body)]
        for part in (wing, [(-x, y) for x, y in wing], fin):
            c.fill_polygon([(g.cx + x, g.cy - y) for x, y in rotate(part, -bank)], SYMBOL)
        c.fill_polygon([(g.cx + body * math.cos(k * math.pi / 4), g.cy + body * math.sin(k * math.pi / 4)) for k in range(8)], SYMBOL)
    if height >= 3:  # the ball, over the tube and wires
        off = ball_offset(values)
        if off is not None:
            bx = g.cx + off * (g.half - g.rb)
            c.fill_polygon(
                [(bx + g.rb * math.cos(t * math.pi / 6), g.yb + g.rb * math.sin(t * math.pi / 6)) for t in range(12)], "bold white"
            )
        c.text(0, height - 1, f"slip ball  ny {show(values, 'ny_g')} g" if width >= 24 else f"ny {show(values, 'ny_g')} g", None)
    return c
