"""The aircraft seen three ways: from the right wing (pitch), from behind (roll), from above (heading).

Each view is a pure function ``values -> Canvas``; silhouettes are a few points in model axes
(x right / y up on the screen, fuselage length 1), filled with braille dots.  Braille dots are
about square (2 x 4 dots in a 1 x 2 cell), so rotating in dot coordinates keeps angles true.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping

from rich.text import Text

from console.braille import Canvas, Mosaic, rotate, to_screen
from console.units import KT
from console.values import Signals, finite, items, section
from console.widgets.canvas_widget import CanvasWidget
from console.widgets.drawing import NA, TITLE, show, wrap360

Pts = tuple[tuple[float, float], ...]
BODY = "bold white"
REF = "dim"
AIR = "bold cyan"
GROUND_VEC = "bold magenta"
WIND = "bold green"
FIGHTER_MAX_ASPECT = 4.5
"""Wing aspect ratio b^2/S below which the silhouette is fighter-like (F-16: 3.0; Navion 6.1, C310 7.8)."""


def _mirror(half: Pts) -> Pts:
    """A symmetric outline from its right half listed from the top down."""
    return half + tuple((-x, y) for x, y in reversed(half))


@dataclass(frozen=True)
class Silhouette:
    """Outlines in units of the fuselage length: side (x fwd, z up), rear (y right, z up), top (y right, x fwd)."""

    side: tuple[Pts, ...]
    rear: tuple[Pts, ...]
    top: tuple[Pts, ...]
    fin_top: float


def silhouette(catalogue: Mapping[str, Any]) -> Silhouette:
    """A generic fighter or light-aircraft shape; the span follows the profile's aspect ratio class
    (span/length about 0.6 for a fighter, 1.25 for a light twin or single) and twins get nacelles."""
    geo = section(catalogue, "geometry")
    span, area = finite(geo.get("span_m")), finite(geo.get("wing_area_m2"))
    fighter = span is not None and area is not None and area > 0 and span * span / area < FIGHTER_MAX_ASPECT
    b = 0.31 if fighter else 0.62  # half span / length: F-16 9.1 m / 15.0 m, C310 11.3 m / 8.9 m
    side: Pts
    rear: tuple[Pts, ...]
    top: tuple[Pts, ...]
    if fighter:
        side = (
            (0.5, 0.0),
            (0.3, 0.05),
            (0.15, 0.1),
            (0.02, 0.07),
            (-0.3, 0.05),
            (-0.42, 0.26),
            (-0.5, 0.26),
            (-0.5, 0.0),
            (-0.44, -0.05),
            (0.2, -0.07),
            (0.4, -0.03),
        )
        rear = (_mirror(((0.012, 0.28), (0.012, 0.05), (b, 0.01), (b, -0.01), (0.05, -0.04))), _mirror(((0.19, 0.0), (0.19, -0.015))))
        top = (
            _mirror(
                (
                    (0.0, 0.5),
                    (0.05, 0.2),
                    (0.06, 0.1),
                    (b, -0.14),
                    (b, -0.22),
                    (0.07, -0.22),
                    (0.07, -0.3),
                    (0.19, -0.44),
                    (0.19, -0.5),
                    (0.03, -0.48),
                )
            ),
        )
    else:
        dih = math.tan(math.radians(5.0))  # typical light-aircraft dihedral
        side = (
            (0.5, 0.0),
            (0.46, 0.06),
            (0.26, 0.08),
            (0.12, 0.14),
            (-0.06, 0.13),
            (-0.38, 0.05),
            (-0.44, 0.22),
            (-0.5, 0.22),
            (-0.5, 0.02),
            (-0.1, -0.06),
            (0.36, -0.07),
            (0.48, -0.04),
        )
        rear = (
            _mirror(((0.01, 0.22), (0.01, 0.06), (0.07, 0.0), (b, b * dih), (b, b * dih - 0.02), (0.07, -0.06))),
            _mirror(((0.2, 0.04), (0.2, 0.025))),
        )
        top = (
            _mirror(
                (
                    (0.0, 0.5),
                    (0.05, 0.45),
                    (0.06, 0.16),
                    (b, 0.14),
                    (b, 0.03),
                    (0.06, 0.02),
                    (0.03, -0.36),
                    (0.2, -0.37),
                    (0.2, -0.47),
                    (0.02, -0.47),
                )
            ),
        )
    nacelles: list[Pts] = []
    for eng in items(catalogue, "engines"):
        pos = (eng.get("position_m") if isinstance(eng, dict) else None) or []
        y_m = finite(pos[1]) if len(pos) >= 2 else None
        if span and y_m is not None and abs(y_m) > 0.05 * span:
            y = max(-b, min(b, y_m / span * 2.0 * b))
            nacelles.append(tuple((y + 0.035 * math.cos(k * math.pi / 4), -0.01 + 0.035 * math.sin(k * math.pi / 4)) for k in range(8)))
            top += (((y - 0.03, 0.32), (y + 0.03, 0.32), (y + 0.03, 0.0), (y - 0.03, 0.0)),)
    fus_r = 0.05 if fighter else 0.07
    fuselage = tuple((fus_r * math.cos(k * math.pi / 6), fus_r * math.sin(k * math.pi / 6)) for k in range(12))
    return Silhouette((side,), rear + (fuselage,) + tuple(nacelles), top, 0.28 if fighter else 0.22)


def _shape(c: Canvas, parts: tuple[Pts, ...], angle: float, cx: float, cy: float, scale: float, style: str) -> None:
    for part in parts:
        c.fill_polygon(to_screen(rotate(part, angle), cx, cy, scale), style)


def _arrow(c: Canvas, cx: float, cy: float, angle: float, length: float, style: str) -> None:
    """An arrow from (cx, cy) at ``angle`` (rad, counter-clockwise from +x, y up) with a head."""
    if length < 1.0:
        return
    ex, ey = cx + length * math.cos(angle), cy - length * math.sin(angle)
    c.line(cx, cy, ex, ey, style)
    head = min(4.0, 0.3 * length)
    for d in (2.6, -2.6):
        c.line(ex, ey, ex + head * math.cos(angle + d), ey - head * math.sin(angle + d), style)


def _frame(width: int, height: int, title: str) -> tuple[Canvas, float, float, float]:
    """A view canvas with its title; (canvas, cx, cy, usable radius in dots) of the drawing area."""
    c = Canvas(width, height)
    c.text(0, 0, title[:width], TITLE)
    rows = max(1, height - 3)  # title row, two number rows
    cx, cy = c.dots_x / 2.0, 4.0 + 2.0 * rows
    return c, cx, cy, max(2.0, min(c.dots_x / 2.0, 2.0 * rows) - 1.0)


def side_view(values: Signals, catalogue: Mapping[str, Any], width: int, height: int) -> Canvas:
    """Seen from the right wing, nose to the right: theta + nose up (counter-clockwise on screen),
    the velocity vector at gamma (+ climbing) and alpha marked from the body axis down to it."""
    c, cx, cy, r = _frame(width, height, "PITCH (right wing)")
    theta, gamma, alpha = finite(values.get("theta_rad")), finite(values.get("gamma_rad")), finite(values.get("alpha_rad"))
    c.line(0, cy, c.dots_x, cy, REF)  # horizon
    if gamma is not None:  # vectors first: the silhouette is painted over them
        _arrow(c, cx, cy, gamma, r, GROUND_VEC)
    if theta is not None:
        _shape(c, silhouette(catalogue).side, theta, cx, cy, 1.5 * r, BODY)
        for k in range(10):  # body x axis beyond the nose, dotted
            c.dot(cx + (0.8 + 0.02 * k) * r * math.cos(theta), cy - (0.8 + 0.02 * k) * r * math.sin(theta), BODY)
        if alpha is not None:  # the angle of attack, from the body axis down to the air-relative velocity
            a0, a1 = sorted((theta - alpha, theta))
            c.arc(cx, cy, 0.9 * r, "bold yellow", start=a0, end=a1)
            mid = 0.5 * (a0 + a1)
            c.text(int((cx + 0.9 * r * math.cos(mid)) // 2) + 1, int((cy - 0.9 * r * math.sin(mid)) // 4) - 1, "α", "bold yellow")
    c.text(0, height - 2, f"θ {show(values, 'theta_rad')}°  γ {show(values, 'gamma_rad')}°"[:width], "bold")
    c.text(0, height - 1, f"α {show(values, 'alpha_rad')}°  q {show(values, 'q_radps')}°/s"[:width], "bold")
    if theta is None:
        c.text(max(0, (width - 8) // 2), int(cy // 4), f"θ {NA}", "bold red")
    return c


def rear_view(values: Signals, catalogue: Mapping[str, Any], width: int, height: int) -> Canvas:
    """Seen from behind (right wing on the right): phi + right wing down, a clockwise turn on the
    screen; the yellow arc shows the roll rate p (+ right wing down), 1.5 deg of arc per deg/s."""
    c, cx, cy, r = _frame(width, height, "ROLL (from behind)")
    phi, p = finite(values.get("phi_rad")), finite(values.get("p_radps"))
    c.line(0, cy, c.dots_x, cy, REF)
    sil = silhouette(catalogue)
    scale = 0.95 * r / max(0.31, max(abs(x) for part in sil.rear for x, _ in part))
    if phi is not None:
        _shape(c, sil.rear, -phi, cx, cy, scale, BODY)
        if p is not None and abs(math.degrees(p)) > 0.05:
            sweep = math.radians(max(-150.0, min(150.0, 1.5 * math.degrees(p))))
            top = math.pi / 2 - phi
            rr = (sil.fin_top + 0.08) * scale
            c.arc(cx, cy, rr, "yellow", start=min(top, top - sweep), end=max(top, top - sweep))
            end = top - sweep
            c.fill_polygon(
                [
                    (cx + rr * math.cos(end) + dx, cy - rr * math.sin(end) + dy)
                    for dx, dy in ((-1.5, -1.5), (1.5, -1.5), (1.5, 1.5), (-1.5, 1.5))
                ],
                "yellow",
            )
    else:
        c.text(max(0, (width - 8) // 2), int(cy // 4), f"φ {NA}", "bold red")
    c.text(0, height - 2, f"φ {show(values, 'phi_rad')}°  p {show(values, 'p_radps')}°/s"[:width], "bold")
    c.text(0, height - 1, f"β {show(values, 'beta_rad')}°  ny {show(values, 'ny_g')} g"[:width], "bold")
    return c


def top_view(values: Signals, catalogue: Mapping[str, Any], width: int, height: int) -> Canvas:
    """Seen from above, north up: heading psi clockwise from north; the magenta ground-track vector
    (track, length ~ GS), the cyan air-relative velocity at psi + beta (beta + = velocity to the
    right of the nose, length ~ TAS), and a green arrow where the wind goes (wind_n/e)."""
    c, cx, cy, r = _frame(width, height, "HEADING (above, N up)")
    psi, trk, beta = finite(values.get("psi_rad")), finite(values.get("track_rad")), finite(values.get("beta_rad"))
    tas, gs = finite(values.get("tas_mps")), finite(values.get("gs_mps"))
    c.text(int(cx // 2), 1, "N", "bold")
    c.line(cx, 4 * 2, cx, cy - r, REF)
    vmax = max(abs(tas or 0.0), abs(gs or 0.0), 1e-6)

    def bearing(b: float) -> float:  # a true bearing, clockwise from north -> screen angle
        return math.pi / 2 - b

    if trk is not None:  # vectors first: the silhouette is painted over them
        _arrow(c, cx, cy, bearing(trk), r * (gs / vmax if gs is not None else 1.0), GROUND_VEC)
    if psi is not None and beta is not None:
        _arrow(c, cx, cy, bearing(psi + beta), r * (tas / vmax if tas is not None else 1.0), AIR)
    if psi is not None:
        _shape(c, silhouette(catalogue).top, -psi, cx, cy, 0.9 * r, BODY)
    wn, we = finite(values.get("wind_n_mps")), finite(values.get("wind_e_mps"))
    wind = "wind ----"
    if wn is not None and we is not None:
        speed = math.hypot(wn, we)
        if speed > 0.05:  # centred on a point in the top left corner, pointing where the air goes
            ln, ang = max(4.0, min(0.35 * r, 16.0)), bearing(math.atan2(we, wn))
            x0, y0 = 2.0 + ln / 2, 8.0 + ln / 2
            _arrow(c, x0 - ln / 2 * math.cos(ang), y0 + ln / 2 * math.sin(ang), ang, ln, WIND)
            wind = f"wind {wrap360(math.degrees(math.atan2(-we, -wn))):03d}°/{speed * KT:.0f}kt"  # from where it blows
        else:
            wind = "wind calm"
    hdg = f"{wrap360(math.degrees(psi)):03d}" if psi is not None else NA
    tk = f"{wrap360(math.degrees(trk)):03d}" if trk is not None else NA
    c.text(0, height - 2, f"ψ {hdg}°  trk {tk}°  β {show(values, 'beta_rad')}°"[:width], "bold")
    c.text(0, height - 1, wind[:width], WIND)
    if psi is None:
        c.text(max(0, (width - 8) // 2), int(cy // 4), f"ψ {NA}", "bold red")
    return c


def views_layout(width: int, height: int) -> list[tuple[int, int, int, int]]:
    """(col, row, width, height) of the three views: side by side or stacked, whichever gives the
    larger drawing (in dots, the smaller of its width and height)."""

    def score(w: int, h: int) -> float:
        return min(2.0 * w, 4.0 * (h - 3))

    wh = max(1, (width - 2) // 3)
    hv = max(1, height // 3)
    if score(wh, height) >= score(width, hv):
        return [(k * (wh + 1), 0, wh, height) for k in range(3)]
    return [(0, k * hv, width, hv) for k in range(3)]


def views_canvas(values: Signals, catalogue: Mapping[str, Any], width: int, height: int) -> Mosaic:
    """The three views of ``width`` x ``height`` cells."""
    c = Mosaic(width, height)
    for draw, (col, row, w, h) in zip((side_view, rear_view, top_view), views_layout(width, height)):
        c.place(draw(values, catalogue, w, h), col, row)
    return c


def draw_views(values: Signals, catalogue: Mapping[str, Any], width: int, height: int) -> Text:
    """The three views as rich Text of exactly ``height`` lines of ``width`` cells."""
    return views_canvas(values, catalogue, width, height).render()


class AircraftViews(CanvasWidget):
    """Side, rear and top views of the aircraft."""

    def draw(self, width: int, height: int) -> Mosaic:
        return views_canvas(self.store.values, self.store.catalogue, width, height)
