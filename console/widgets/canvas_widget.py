"""The base of the console's drawn widgets: a Textual widget painted from a braille
:class:`~console.braille.Canvas` (or :class:`~console.braille.Mosaic`) drawn from the store."""

from __future__ import annotations

from typing import Any

from rich.segment import Segment
from textual.geometry import Region, Size
from textual.strip import Strip
from textual.widget import Widget

from console.braille import Canvas, Mosaic
from console.store import Store


class CanvasWidget(Widget):
    """A widget painted from a :class:`Canvas` drawn from the store.  It redraws only when a new
    frame, catalogue or size arrived, and hands Textual ready-made lines (no rich Text layout)."""

    DEFAULT_CSS = """
    CanvasWidget { width: 1fr; height: 1fr; }
    """

    def __init__(self, store: Store, *, id: str | None = None) -> None:
        super().__init__(id=id)
        self.store = store
        self._seen: tuple[Any, ...] | None = None
        self._drawn: tuple[Any, ...] | None = None
        self._lines: list[list[Segment]] = []
        self._paint_size: Size | None = None

    def draw(self, width: int, height: int) -> Canvas | Mosaic:
        """The picture at this size (subclasses)."""
        raise NotImplementedError

    def state(self) -> tuple[Any, ...]:
        """What the picture depends on besides the size."""
        return (self.store.frames, id(self.store.catalogue))

    def update_view(self) -> None:
        """Repaint if the store changed since the last call (the app calls this at ~10 Hz)."""
        key = self.state()
        if key != self._seen:
            self._seen = key
            self.refresh()

    def render_lines(self, crop: Region) -> list[Strip]:
        self._paint_size = self.size  # once per paint: Widget.size is not free
        return super().render_lines(crop)

    def render_line(self, y: int) -> Strip:
        w, h = self._paint_size or self.size
        key = (self.state(), w, h)
        if key != self._drawn:
            self._drawn = key
            self._lines = self.draw(w, h).segments() if w > 0 and h > 0 else []
        if 0 <= y < len(self._lines):
            return Strip(self._lines[y], w)
        return Strip.blank(w)
