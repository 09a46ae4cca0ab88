"""One-key export of what is on screen, for a report or a debrief: the screen as an SVG picture
(colours and braille as drawn; opens in any browser) and, from the Observer screen, the strip
charts' data over their window as CSV in the units shown.

Exports are written on the console's machine (the FTE's, over SSH the console's host), in
``$FTELAB_EXPORT_DIR`` or ``./exports``; a file is never overwritten.
"""

from __future__ import annotations

import csv
import io
import os
import time
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from console.units import quantity

EXPORT_DIR_ENV = "FTELAB_EXPORT_DIR"
EXTRA_DECIMALS = 2
"""The CSV's decimals beyond the screen's (it is for analysis: a little finer than what is read)."""


def export_dir() -> Path:
    """Where exports go: ``$FTELAB_EXPORT_DIR``, else ``exports`` in the console's working directory (absolute)."""
    return Path(os.environ.get(EXPORT_DIR_ENV) or "exports").expanduser().resolve()


def new_file(directory: Path, stem: str, suffix: str, text: str) -> Path:
    """Write ``text`` to a new file ``<stem><suffix>`` in ``directory`` (``<stem>-2<suffix>``, ... if
    taken: an export never replaces another) and return its absolute path."""
    directory.mkdir(parents=True, exist_ok=True)
    for n in range(1, 1000):
        path = directory / (f"{stem}{suffix}" if n == 1 else f"{stem}-{n}{suffix}")
        try:
            with open(path, "x", encoding="utf-8", newline="") as f:
                f.write(text)
        except FileExistsError:
            continue
        return path.resolve()
    raise OSError(f"{directory}: too many exports named {stem}*{suffix}")


def stamp(wall_s: float | None = None) -> str:
    return time.strftime("%Y%m%d-%H%M%S", time.localtime(wall_s))


def column_name(signal: str) -> str:
    """The CSV header of a signal shown in its display unit: ``Altitude (ft)``, ``CAS (kt)``, or the
    signal name itself for one without a display unit (then its value is SI)."""
    q = quantity(signal)
    if q is None:
        return signal
    return f"{q.label} ({q.unit})" if q.unit else q.label


def charts_csv(t: np.ndarray, columns: dict[str, np.ndarray], signals: Sequence[str]) -> str:
    """The charts' samples as CSV: sim time (s; it goes back where a reset or recall is in the
    window), then each signal in its display unit with two decimals more than the screen shows
    (``-0.0000``, not ``-4.39e-29``: a spreadsheet's columns line up; NaN: empty)."""
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    names = [s for s in signals if s in columns]
    w.writerow(["t (s)", *(column_name(s) for s in names)])
    scaled = [_shown(s, columns[s]) for s in names]
    decimals = [EXTRA_DECIMALS + (q.decimals if (q := quantity(s)) is not None else 4) for s in names]
    for i, tm in enumerate(t.tolist()):
        w.writerow([f"{tm:.2f}", *("" if not np.isfinite(v[i]) else f"{v[i]:.{d}f}" for v, d in zip(scaled, decimals))])
    return out.getvalue()


def _shown(signal: str, si: np.ndarray) -> np.ndarray:
    """SI values as the screen shows them (display unit; headings in 0..360)."""
    q = quantity(signal)
    if q is None:
        return si
    v = si * q.factor + q.offset
    return v if q.wrap_lo is None else np.mod(v - q.wrap_lo, 360.0) + q.wrap_lo
