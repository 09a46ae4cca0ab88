"""The systems strip beside the basic T: per-engine throttle and thrust, flap, trims (and the
surface deflections when there is room) as bars within the catalogue's ranges, then a few numbers."""

from __future__ import annotations

import math
from typing import Any, Mapping

from console.braille import Canvas
from console.units import DEG, Q
from console.values import Signals, finite, items, section
from console.widgets.drawing import NA, TITLE, level_bar, position_bar, show


def engine_count(values: Signals, catalogue: Mapping[str, Any]) -> int:
    """Engines in the catalogue, else as many as the frame has throttle_i signals."""
    engines = items(catalogue, "engines")
    if engines:
        return len(engines)
    n = 0
    while f"throttle_{n + 1}" in values:
        n += 1
    return n


_SURFACE_BARS = (("elevator", "EL", ("NU", "ND"), False), ("aileron", "AI", ("L", "R"), True), ("rudder", "RU", ("L", "R"), True))
"""(surface, label, bar ends, reversed): a bar points the way the deflection moves the aircraft.
Elevator + = trailing edge down = nose down (right, ND); aileron + rolls left and rudder + yaws
left, so their + end is on the left."""


def surface_range(catalogue: Mapping[str, Any], name: str, v: float | None) -> tuple[float, float]:
    """(min, max) rad of a surface from the catalogue; +-25 deg (or the value) when unknown."""
    s = section(catalogue, "surfaces", name)
    lo, hi = finite(s.get("min_rad")), finite(s.get("max_rad"))
    if lo is None or hi is None:
        m = max(abs(v or 0.0) * 1.2, math.radians(25.0))
        return -m, m
    return lo, hi


def _surface_lines(values: Signals, catalogue: Mapping[str, Any], suffix: str, n: int) -> list[tuple[str, str | None]]:
    out: list[tuple[str, str | None]] = []
    for name, lab, ends, flip in _SURFACE_BARS:
        v = finite(values.get(f"{name}{suffix}"))
        lo, hi = surface_range(catalogue, name, v)
        vs = f"{v * DEG:+5.1f}" if v is not None else f"{NA:>5}"
        out.append((f"{lab}{vs} {ends[0]:>2}{position_bar(v, lo, hi, n, flip=flip)}{ends[1]:<2}", None))
    return out


def systems_canvas(values: Signals, catalogue: Mapping[str, Any], width: int, height: int) -> Canvas:
    """Per-engine throttle % and thrust kN, flap deg, trims (and surfaces when there is room) as
    bars within the catalogue's surface range, then a few numbers."""
    c = Canvas(width, height)
    eng_n, bar_n = max(2, width - 15), max(3, width - 13)
    lines: list[tuple[str, str | None]] = [(f"{'ENGINES':<{eng_n + 3}}thr%   kN", TITLE)]
    names = [str(e.get("name", "")) if isinstance(e, dict) else str(e) for e in items(catalogue, "engines")]
    for i in range(1, engine_count(values, catalogue) + 1):
        thr, fn = finite(values.get(f"throttle_{i}")), finite(values.get(f"thrust_{i}_n"))
        ts = f"{thr * 100:3.0f}" if thr is not None else NA[:3]
        fs = (f"{fn / 1000:5.2f}" if abs(fn) < 9999.5 else f"{fn / 1000:5.1f}") if fn is not None else f"{NA:>5}"
        if width >= 30 and i <= len(names):
            lines.append((f"{i} {names[i - 1]}", "dim"))
        lines.append((f"{i} ▕{level_bar(thr, eng_n)}▏{ts}%{fs}", None))
    flap = finite(values.get("flap_rad"))
    lo, hi = surface_range(catalogue, "flap", flap)
    fl = f"{flap * DEG:5.1f}" if flap is not None else f"{NA:>5}"
    frac = None if flap is None or hi <= lo else (flap - lo) / (hi - lo)
    lines.append((f"FLAP{fl}° " + (f"▕{level_bar(frac, bar_n - 1)}▏" if hi > lo else "(none)"), None))
    lines += [("TRIM deg", TITLE), *_surface_lines(values, catalogue, "_trim_rad", bar_n)]
    if height - len(lines) >= 16:  # room for the actual deflections too
        lines += [("SURFACES deg", TITLE), *_surface_lines(values, catalogue, "_rad", bar_n)]
    room = height - len(lines)
    if room >= 2:
        lines.append(("", None))
        for name in ("nz_g", "alpha_rad", "beta_rad", "mach", "tas_mps", "gs_mps", "mass_kg", "fuel_kg", "cg_x_mac")[: room - 1]:
            q = Q[name]
            label = "GS" if name == "gs_mps" else q.label
            lines.append((f"{label[:10]:<10}{show(values, name):>{max(1, width - 16)}} {q.unit}", None))
    for row, (s, st) in enumerate(lines[:height]):
        c.text(0, row, s[:width], st)
    return c
