"""A braille-dot canvas: lines and polygons at twice the horizontal and four times the vertical
resolution of the character grid (Unicode block U+2800), for the instruments and aircraft views.

A terminal cell is about twice as tall as it is wide, so a braille dot (2 x 4 per cell) is about
square: geometry drawn in dot coordinates keeps its aspect ratio and its angles on screen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from itertools import groupby
from typing import Iterable, Iterator, Sequence

from rich.segment import Segment
from rich.style import Style
from rich.text import Span, Text

# dot bit for (column 0..1, row 0..3) of a braille cell
_BITS = ((0x01, 0x08), (0x02, 0x10), (0x04, 0x20), (0x40, 0x80))
_GLYPHS = tuple(" " if b == 0 else chr(0x2800 + b) for b in range(256))
_BIT_LIST = tuple((bit, dx, dy) for dy, row in enumerate(_BITS) for dx, bit in enumerate(row))


@lru_cache(maxsize=1024)
def _style(fg: str | None, bg: str | None) -> Style:
    """The rich style of a cell: a foreground style string over a background colour."""
    style = Style.parse(fg) if fg else Style()
    if bg and style.bgcolor is None:
        style = style + Style(bgcolor=bg)
    return style


@dataclass(frozen=True)
class Sprite:
    """Fixed picture parts: lit cells (row, col, dot bits, style) and labels (row, col, char, style)."""

    dots: tuple[tuple[int, int, int, str | None], ...]
    labels: tuple[tuple[int, int, str, str | None], ...]


Row = tuple[str, list[tuple[int, int, Style]]]
"""A picture's row: its characters and its styled runs (start, end, style)."""


class Picture:
    """Something drawn of ``width`` x ``height`` cells, rendered row by row (:meth:`_rows`)."""

    width: int
    height: int

    def _rows(self, base_style: str | None) -> Iterator[Row]:
        raise NotImplementedError

    def render(self, base_style: str | None = None) -> Text:
        """The picture as rich Text: ``height`` lines of ``width`` cells, one span per style run."""
        rows: list[str] = []
        spans: list[Span] = []
        pos = 0
        for chars, runs in self._rows(base_style):
            spans.extend(Span(pos + a, pos + b, st) for a, b, st in runs)
            rows.append(chars)
            pos += len(chars) + 1
        return Text("\n".join(rows), no_wrap=True, overflow="crop", spans=spans)

    def segments(self, base_style: str | None = None) -> list[list[Segment]]:
        """The picture as one list of rich Segments per row (for Textual's line API: no Text layout)."""
        out = []
        for chars, runs in self._rows(base_style):
            segs, pos = [], 0
            for a, b, st in runs:
                if a > pos:
                    segs.append(Segment(chars[pos:a]))
                segs.append(Segment(chars[a:b], st))
                pos = b
            if pos < len(chars):
                segs.append(Segment(chars[pos:]))
            out.append(segs)
        return out


class Canvas(Picture):
    """``width`` x ``height`` characters; coordinates in dots, origin top left, y down."""

    def __init__(self, width: int, height: int) -> None:
        self.width = max(1, width)
        self.height = max(1, height)
        self.dots_x = 2 * self.width
        self.dots_y = 4 * self.height
        self._cells = [[0] * self.width for _ in range(self.height)]
        self._styles: list[list[str | None]] = [[None] * self.width for _ in range(self.height)]
        self._bg: list[list[str | None]] = [[None] * self.width for _ in range(self.height)]
        self._text: list[dict[int, tuple[str, str | None]]] = [{} for _ in range(self.height)]
        """Labels by row: {column: (character, style)}."""

    # --- dots ----------------------------------------------------------------------------
    def dot(self, x: float, y: float, style: str | None = None) -> None:
        if not (math.isfinite(x) and math.isfinite(y)):
            return
        xi, yi = int(round(x)), int(round(y))
        if 0 <= xi < self.dots_x and 0 <= yi < self.dots_y:
            cx, cy = xi // 2, yi // 4
            self._cells[cy][cx] |= _BITS[yi % 4][xi % 2]
            if style is not None:
                self._styles[cy][cx] = style

    def _run(self, xi0: int, xi1: int, yi: int, style: str | None) -> None:
        """Dots xi0..xi1 (inclusive) of dot row yi, clipped."""
        if not 0 <= yi < self.dots_y:
            return
        cells, styles, bits = self._cells[yi // 4], self._styles[yi // 4], _BITS[yi % 4]
        for xi in range(max(0, xi0), min(self.dots_x - 1, xi1) + 1):
            cx = xi // 2
            cells[cx] |= bits[xi % 2]
            if style is not None:
                styles[cx] = style

    def line(self, x0: float, y0: float, x1: float, y1: float, style: str | None = None) -> None:
        """A straight line of dots, clipped to the canvas first (cheap for far-off end points)."""
        xm, ym = self.dots_x - 1.0, self.dots_y - 1.0
        if not (0.0 <= x0 <= xm and 0.0 <= x1 <= xm and 0.0 <= y0 <= ym and 0.0 <= y1 <= ym):
            clipped = clip_segment(x0, y0, x1, y1, 0.0, 0.0, xm, ym)
            if clipped is None:
                return
            x0, y0, x1, y1 = clipped
        n = int(max(abs(x1 - x0), abs(y1 - y0))) + 1
        dx, dy = (x1 - x0) / n, (y1 - y0) / n
        xa, ya = x0 + 0.5, y0 + 0.5  # all points are >= 0 now: int() rounds down
        cells, styles, bits = self._cells, self._styles, _BITS
        for _ in range(n + 1):
            xi, yi = int(xa), int(ya)
            cells[yi >> 2][xi >> 1] |= bits[yi & 3][xi & 1]
            if style is not None:
                styles[yi >> 2][xi >> 1] = style
            xa += dx
            ya += dy

    def polyline(self, points: Sequence[tuple[float, float]], style: str | None = None, *, closed: bool = False) -> None:
        pts = list(points) + ([points[0]] if closed and points else [])
        for (a, b), (c, d) in zip(pts, pts[1:]):
            self.line(a, b, c, d, style)

    def fill_polygon(self, points: Sequence[tuple[float, float]], style: str | None = None) -> None:
        """Every dot whose centre is inside the polygon (even-odd scanline fill), and its outline."""
        pts = list(points)
        if not all(math.isfinite(v) for p in pts for v in p):
            return
        if len(pts) < 3:
            self.polyline(pts, style)
            return
        y_lo = max(0, int(math.floor(min(p[1] for p in pts))))
        y_hi = min(self.dots_y - 1, int(math.ceil(max(p[1] for p in pts))))
        edges = list(zip(pts, pts[1:] + pts[:1]))
        for yi in range(y_lo, y_hi + 1):
            xs = []
            for (ax, ay), (bx, by) in edges:
                if (ay <= yi < by) or (by <= yi < ay):
                    xs.append(ax + (yi - ay) * (bx - ax) / (by - ay))
            xs.sort()
            for xa, xb in zip(xs[::2], xs[1::2]):
                self._run(int(math.ceil(xa)), int(math.floor(xb)), yi, style)
        self.polyline(pts, style, closed=True)

    def arc(self, cx: float, cy: float, r: float, style: str | None = None, *, start: float = 0.0, end: float = 2 * math.pi) -> None:
        """A circle or an arc of radius ``r`` dots; angles in rad counter-clockwise from +x as
        seen on screen (y up), so ``start=0, end=pi`` is the upper half."""
        if not all(math.isfinite(v) for v in (cx, cy, r, start, end)):
            return
        if abs(end - start) > 2 * math.pi:
            start, end = 0.0, 2 * math.pi
        steps = max(8, int(abs(end - start) * abs(r) * 1.5) + 2)  # consecutive dots under one dot apart
        da = (end - start) / steps
        w, h, cells, styles, floor, cos, sin = self.dots_x, self.dots_y, self._cells, self._styles, math.floor, math.cos, math.sin
        for i in range(steps + 1):
            a = start + i * da
            xi, yi = floor(cx + r * cos(a) + 0.5), floor(cy - r * sin(a) + 0.5)
            if 0 <= xi < w and 0 <= yi < h:
                cells[yi >> 2][xi >> 1] |= _BITS[yi & 3][xi & 1]
                if style is not None:
                    styles[yi >> 2][xi >> 1] = style

    # --- cells ---------------------------------------------------------------------------
    def text(self, col: int, row: int, s: str, style: str | None = None) -> None:
        """Characters over the dots (labels); clipped to the canvas."""
        if not 0 <= row < self.height:
            return
        labels = self._text[row]
        for i, ch in enumerate(s):
            if 0 <= col + i < self.width:
                labels[col + i] = (ch, style)

    def background(self, col: int, row: int, color: str | None, length: int = 1) -> None:
        """The background colour (a rich colour name or ``#rrggbb``) of ``length`` cells from (col, row)."""
        c0, c1 = max(0, col), min(self.width, col + length)
        if 0 <= row < self.height and c0 < c1:
            self._bg[row][c0:c1] = [color] * (c1 - c0)

    def blit(self, other: Canvas, col: int, row: int) -> None:
        """Copy ``other`` (dots, styles, backgrounds and labels) with its top left at (col, row)."""
        c0, c1 = max(0, -col), min(other.width, self.width - col)
        if c0 >= c1:
            return
        k0, k1 = col + c0, col + c1
        for r in range(max(0, -row), min(other.height, self.height - row)):
            rr = row + r
            self._cells[rr][k0:k1] = other._cells[r][c0:c1]
            self._styles[rr][k0:k1] = other._styles[r][c0:c1]
            self._bg[rr][k0:k1] = other._bg[r][c0:c1]
            labels, theirs = self._text[rr], other._text[r]
            if labels:
                for k in [k for k in labels if k0 <= k < k1]:
                    del labels[k]
            if theirs:
                if c0 == 0 and c1 == other.width:
                    labels.update({col + c: v for c, v in theirs.items()})
                else:
                    labels.update({col + c: v for c, v in theirs.items() if c0 <= c < c1})

    def sprite(self) -> Sprite:
        """The lit cells and labels as an immutable stamp (cache the fixed parts of a picture)."""
        dots = tuple((r, c, b, self._styles[r][c]) for r, row in enumerate(self._cells) for c, b in enumerate(row) if b)
        labels = tuple((r, c, ch, st) for r, row in enumerate(self._text) for c, (ch, st) in row.items())
        return Sprite(dots, labels)

    def stamp(self, sprite: Sprite, col: int = 0, row: int = 0) -> None:
        """Draw a sprite over the canvas at (col, row): its dots are added, its styles and labels win."""
        w, h, cells, styles = self.width, self.height, self._cells, self._styles
        for r, c, b, st in sprite.dots:
            r, c = r + row, c + col
            if 0 <= r < h and 0 <= c < w:
                cells[r][c] |= b
                if st is not None:
                    styles[r][c] = st
        for r, c, ch, st in sprite.labels:
            if 0 <= r + row < h and 0 <= c + col < w:
                self._text[r + row][c + col] = (ch, st)

    # --- reading back ----------------------------------------------------------------------
    def lit_dots(self, style: str | None = None) -> list[tuple[int, int]]:
        """The lit dots (x, y) not hidden by a label, only in cells of foreground ``style`` if given."""
        out: list[tuple[int, int]] = []
        for cy in range(self.height):
            for cx in range(self.width):
                bits = self._cells[cy][cx]
                if not bits or cx in self._text[cy] or (style is not None and self._styles[cy][cx] != style):
                    continue
                out.extend((2 * cx + dx, 4 * cy + dy) for bit, dx, dy in _BIT_LIST if bits & bit)
        return out

    def _rows(self, base_style: str | None) -> Iterator[Row]:
        glyph = _GLYPHS.__getitem__
        blank = " " * self.width
        for r in range(self.height):
            if not base_style and not self._text[r] and not any(self._cells[r]) and not any(self._bg[r]):
                yield blank, []  # an empty row: nothing to style
                continue
            fgs = [st or base_style for st in self._styles[r]] if base_style else self._styles[r]
            labels = self._text[r]
            if labels:
                chars = list(map(glyph, self._cells[r]))
                fgs = list(fgs)
                for c, (ch, st) in labels.items():
                    chars[c], fgs[c] = ch, st
                line = "".join(chars)
            else:
                line = "".join(map(glyph, self._cells[r]))
            runs: list[tuple[int, int, Style]] = []
            pos = 0
            bgs = self._bg[r]
            if any(bgs):
                for (fg, bg), cells in groupby(zip(fgs, bgs)):
                    n = len(list(cells))
                    if fg is not None or bg is not None:
                        runs.append((pos, pos + n, _style(fg, bg)))
                    pos += n
            else:  # no backgrounds on this row: runs of the foreground alone
                for fg, same in groupby(fgs):
                    n = len(list(same))
                    if fg is not None:
                        runs.append((pos, pos + n, _style(fg, None)))
                    pos += n
            yield line, runs


class Mosaic(Picture):
    """Canvases placed side by side or stacked (not overlapping), rendered as one picture without
    copying them into a big canvas; parts are clipped to the mosaic."""

    def __init__(self, width: int, height: int) -> None:
        self.width = max(1, width)
        self.height = max(1, height)
        self.parts: list[tuple[int, int, Canvas]] = []

    def place(self, canvas: Canvas, col: int, row: int) -> None:
        if col < self.width and row < self.height and col + canvas.width > 0 and row + canvas.height > 0:
            self.parts.append((col, row, canvas))

    def _rows(self, base_style: str | None) -> Iterator[Row]:
        rows: list[list[tuple[int, str, list[tuple[int, int, Style]]]]] = [[] for _ in range(self.height)]
        for col, row, canvas in self.parts:
            for r, (line, runs) in enumerate(canvas._rows(base_style)):
                if 0 <= row + r < self.height:
                    rows[row + r].append((col, line, runs))
        for pieces in rows:
            pieces.sort(key=lambda p: p[0])
            chunks: list[str] = []
            out: list[tuple[int, int, Style]] = []
            pos = 0
            for col, line, runs in pieces:
                lo, hi = max(0, pos - col), min(len(line), self.width - col)  # the visible part of this piece
                if lo >= hi:
                    continue
                if col + lo > pos:
                    chunks.append(" " * (col + lo - pos))
                chunks.append(line[lo:hi])
                out.extend((col + max(a, lo), col + min(b, hi), st) for a, b, st in runs if b > lo and a < hi)
                pos = col + hi
            if pos < self.width:
                chunks.append(" " * (self.width - pos))
            yield "".join(chunks), out


def rotate(points: Iterable[tuple[float, float]], angle: float) -> list[tuple[float, float]]:
    """Points rotated by ``angle`` (rad, counter-clockwise in x-right/y-up axes)."""
    c, s = math.cos(angle), math.sin(angle)
    return [(x * c - y * s, x * s + y * c) for x, y in points]


def to_screen(points: Iterable[tuple[float, float]], cx: float, cy: float, scale: float) -> list[tuple[float, float]]:
    """Points from x-right/y-up model axes to dot coordinates (y down) about the centre (cx, cy)."""
    return [(cx + x * scale, cy - y * scale) for x, y in points]


def clip_segment(
    x0: float, y0: float, x1: float, y1: float, xmin: float, ymin: float, xmax: float, ymax: float
) -> tuple[float, float, float, float] | None:
    """The part of a segment inside a rectangle (Liang-Barsky), or None if it misses it."""
    if not all(math.isfinite(v) for v in (x0, y0, x1, y1)):
        return None
    dx, dy = x1 - x0, y1 - y0
    t0, t1 = 0.0, 1.0
    for p, q in ((-dx, x0 - xmin), (dx, xmax - x0), (-dy, y0 - ymin), (dy, ymax - y0)):
        if p == 0.0:
            if q < 0.0:
                return None
            continue
        t = q / p
        if p < 0.0:
            if t > t1:
                return None
            t0 = max(t0, t)
        else:
            if t < t0:
                return None
            t1 = min(t1, t)
    return x0 + t0 * dx, y0 + t0 * dy, x0 + t1 * dx, y0 + t1 * dy
