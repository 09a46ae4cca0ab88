"""The weight-and-balance chart: the profile's CG envelope (x: CG % MAC, y: mass kg), the
maximum mass, the present loading and a loading being prepared (the preview)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

from rich.text import Text

from console.braille import Canvas
from console.store import Store
from console.values import Signals, finite, items, section
from console.widgets.canvas_widget import CanvasWidget
from console.widgets.drawing import NA, TITLE

EDGE = "bold white"
MAX_MASS = "red"
NOW = "bold yellow"
OK, NOT_OK = "bold green", "bold red"
NOW_MARK, PREVIEW_MARK = "◆", "●"


@dataclass(frozen=True)
class Preview:
    mass_kg: float | None
    cg_x_mac: float | None
    ok: bool


@dataclass(frozen=True)
class Envelope:
    """Breakpoints by mass; a None limit is unbounded on that side."""

    mass_kg: tuple[float, ...]
    forward_mac: tuple[float | None, ...]
    aft_mac: tuple[float | None, ...]


def envelope_of(catalogue: Mapping[str, Any]) -> Envelope | None:
    """The catalogue's limits.cg_envelope, or None if absent or malformed."""
    env = section(catalogue, "limits", "cg_envelope")
    masses, fwd, aft = items(env, "mass_kg"), items(env, "forward_mac"), items(env, "aft_mac")
    if not masses or len(fwd) != len(masses) or len(aft) != len(masses):
        return None
    ms = tuple(finite(m) for m in masses)
    if any(m is None for m in ms):
        return None
    return Envelope(tuple(m for m in ms if m is not None), tuple(finite(v) for v in fwd), tuple(finite(v) for v in aft))


def limits_at(env: Envelope, mass_kg: float) -> tuple[float | None, float | None] | None:
    """(forward, aft) CG limits at a mass, interpolated linearly between breakpoints (None =
    unbounded); None when the mass is outside the envelope's mass range."""
    ms = env.mass_kg
    if not ms[0] - 1e-9 <= mass_kg <= ms[-1] + 1e-9:
        return None
    if len(ms) == 1:
        return env.forward_mac[0], env.aft_mac[0]
    i = max(0, min(len(ms) - 2, next((k for k in range(len(ms) - 1) if mass_kg <= ms[k + 1]), len(ms) - 2)))
    f = 0.0 if ms[i + 1] == ms[i] else (mass_kg - ms[i]) / (ms[i + 1] - ms[i])

    def lerp(a: float | None, b: float | None) -> float | None:
        return None if a is None or b is None else a + f * (b - a)

    return lerp(env.forward_mac[i], env.forward_mac[i + 1]), lerp(env.aft_mac[i], env.aft_mac[i + 1])


def inside_envelope(env: Envelope | None, mass_kg: float | None, cg_x_mac: float | None) -> bool | None:
    """Whether a loading is inside the envelope (None if there is no envelope or no loading)."""
    if env is None or mass_kg is None or cg_x_mac is None:
        return None
    lim = limits_at(env, mass_kg)
    if lim is None:
        return False
    fwd, aft = lim
    return (fwd is None or cg_x_mac >= fwd - 1e-9) and (aft is None or cg_x_mac <= aft + 1e-9)


def nice_step(span: float, count: int) -> float:
    """A 1-2-5 tick step giving about ``count`` intervals over ``span``."""
    raw = max(span, 1e-9) / max(1, count)
    p = 10.0 ** math.floor(math.log10(raw))
    return next(m * p for m in (1.0, 2.0, 5.0, 10.0) if m * p >= raw)


def _range(vals: Sequence[float], pad_frac: float, min_span: float) -> tuple[float, float]:
    lo, hi = min(vals), max(vals)
    span = max(hi - lo, min_span)
    mid = 0.5 * (lo + hi)
    return mid - span * (0.5 + pad_frac), mid + span * (0.5 + pad_frac)


def envelope_canvas(values: Signals, catalogue: Mapping[str, Any], width: int, height: int, preview: Preview | None = None) -> Canvas:
    """The chart of ``width`` x ``height`` cells (x: CG % MAC increasing to the right, y: mass kg up)."""
    c = Canvas(width, height)
    c.text(0, 0, "CG ENVELOPE  mass kg vs CG % MAC"[:width], TITLE)
    env = envelope_of(catalogue)
    max_mass = finite(section(catalogue, "limits").get("max_mass_kg"))
    mass, cg = finite(values.get("mass_kg")), finite(values.get("cg_x_mac"))
    now_in = inside_envelope(env, mass, cg)
    legend = [f"{NOW_MARK} now {_txt(mass, cg)}" + ("" if now_in is None else ("  inside" if now_in else "  OUTSIDE"))]
    if preview is not None:
        legend.append(f"{PREVIEW_MARK} preview {_txt(preview.mass_kg, preview.cg_x_mac)}  {'OK' if preview.ok else 'NOT OK'}")
    for i, s in enumerate(legend[: max(0, height - 1)]):
        c.text(0, height - len(legend) + i, s[:width], (NOW if i == 0 else (OK if preview and preview.ok else NOT_OK)))
    if env is None:
        c.text(0, min(2, height - 1), "no CG envelope in this profile"[:width], "bold red")
        return c
    lab_w, top_row, bot_row = 6, 1, height - len(legend) - 2  # plot rows top_row..bot_row, x labels below
    if bot_row - top_row < 2 or width - lab_w < 8:
        return c
    x0, x1 = 2.0 * lab_w, 2.0 * width - 2.0
    y0, y1 = 4.0 * top_row + 1.0, 4.0 * bot_row + 3.0  # y0 top (heaviest)
    bounded = [100.0 * v for v in env.forward_mac + env.aft_mac if v is not None]
    pts_x = bounded + [100.0 * v for v in (cg, preview.cg_x_mac if preview else None) if v is not None]
    pts_y = list(env.mass_kg) + [v for v in (max_mass, mass, preview.mass_kg if preview else None) if v is not None]
    xl, xh = _range(pts_x or [25.0], 0.15, 10.0)
    yl, yh = _range(pts_y, 0.08, 100.0)

    def px(x_pct: float) -> float:
        return x0 + (x_pct - xl) / (xh - xl) * (x1 - x0)

    def py(m: float) -> float:
        return y1 - (m - yl) / (yh - yl) * (y1 - y0)

    c.line(x0, y0, x0, y1, "dim")  # axes
    c.line(x0, y1, x1, y1, "dim")
    step = nice_step(yh - yl, max(1, (bot_row - top_row) // 3))
    m = math.ceil(yl / step) * step
    while m <= yh:
        row = int(py(m) // 4)
        c.line(x0 - 1, py(m), x0, py(m), "dim")
        c.text(0, row, f"{m:>{lab_w - 1}.0f}"[-(lab_w - 1) :], None)
        m += step
    step = nice_step(xh - xl, max(1, (width - lab_w) // 8))
    x = math.ceil(xl / step) * step
    while x <= xh:
        c.line(px(x), y1, px(x), y1 + 1, "dim")
        s = f"{x:g}"
        c.text(int(px(x) // 2) - len(s) // 2, bot_row + 1, s, None)
        x += step
    c.text(width - 5, bot_row + 1, "%MAC"[: max(0, width - 5)], "dim")
    fwd = [(px(100.0 * f) if f is not None else x0, py(m)) for f, m in zip(env.forward_mac, env.mass_kg)]
    aft = [(px(100.0 * a) if a is not None else x1, py(m)) for a, m in zip(env.aft_mac, env.mass_kg)]
    c.polyline(fwd, EDGE)
    c.polyline(aft, EDGE)
    c.line(*fwd[0], *aft[0], EDGE)
    c.line(*fwd[-1], *aft[-1], EDGE)
    if max_mass is not None:  # dashed across the plot
        y = py(max_mass)
        for k in range(int(x0), int(x1), 4):
            c.line(k, y, min(k + 2, x1), y, MAX_MASS)
        c.text(lab_w + 1, max(top_row, int(y // 4) - 1), f"max {max_mass:.0f} kg", MAX_MASS)
    if mass is not None and cg is not None:
        c.text(int(px(100.0 * cg) // 2), int(py(mass) // 4), NOW_MARK, NOW)
    if preview is not None and preview.mass_kg is not None and preview.cg_x_mac is not None:
        c.text(int(px(100.0 * preview.cg_x_mac) // 2), int(py(preview.mass_kg) // 4), PREVIEW_MARK, OK if preview.ok else NOT_OK)
    return c


def _txt(mass: float | None, cg: float | None) -> str:
    ms = f"{mass:.0f} kg" if mass is not None else f"{NA} kg"
    cs = f"{100.0 * cg:.1f} %MAC" if cg is not None else f"{NA} %MAC"
    return f"{ms}  {cs}"


def draw_envelope(values: Signals, catalogue: Mapping[str, Any], width: int, height: int, preview: Preview | None = None) -> Text:
    """The chart as rich Text of exactly ``height`` lines of ``width`` cells."""
    return envelope_canvas(values, catalogue, width, height, preview).render()


class CgEnvelope(CanvasWidget):
    """The CG envelope chart with the present loading and an optional preview."""

    def __init__(self, store: Store, *, id: str | None = None) -> None:
        super().__init__(store, id=id)
        self.preview: Preview | None = None

    def set_preview(self, mass_kg: float | None, cg_x_mac: float | None, ok: bool) -> None:
        """Show (or, with both None, clear) a loading being prepared: green if ``ok``, red if not."""
        m, c = finite(mass_kg), finite(cg_x_mac)
        self.preview = None if m is None and c is None else Preview(m, c, bool(ok))
        self.refresh()

    def state(self) -> tuple[Any, ...]:
        return (*super().state(), self.preview)

    def draw(self, width: int, height: int) -> Canvas:
        return envelope_canvas(self.store.values, self.store.catalogue, width, height, self.preview)
