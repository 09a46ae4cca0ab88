"""Tolerant readers of what the daemon sends: frames, replies and the catalogue.

The wire carries msgpack maps, so a value the console expects to be a number may be missing, a
string, a bool or None (a bug or another version at the other end).  These readers never raise:
a number that is not one is NaN (:func:`number`) or None (:func:`finite`, where "absent" reads
better), a map that is not one is empty, a list that is not one is empty.  Every screen reads the
daemon's data through them, so "what counts as a number" is decided once.

What an FTE types into a form is parsed by :func:`console.units.parse_number` instead: there a
bad value must be refused with a message, not read as NaN.
"""

from __future__ import annotations

import math
from typing import Any, Mapping


def number(v: object, default: float = math.nan) -> float:
    """``v`` as a float if it is a real number, else ``default`` (NaN: shown as '----').  Bools
    are not numbers here; NaN and infinities are numbers (they pass through)."""
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        return default
    return float(v)


def finite(v: object) -> float | None:
    """``v`` as a finite float, or None (absent, NaN, infinite, not a number).  -0.0 reads 0.0, so
    nothing shows "-0"."""
    x = number(v)
    return x + 0.0 if math.isfinite(x) else None


def mapping(v: object) -> dict[str, Any]:
    """``v`` if it is a map, else an empty one."""
    return v if isinstance(v, dict) else {}


def section(m: Mapping[str, Any], *keys: str) -> Mapping[str, Any]:
    """A nested map (``section(cat, "limits", "cg_envelope")``), empty if a part is absent or not a map."""
    for key in keys:
        part = m.get(key) if isinstance(m, Mapping) else None
        m = part if isinstance(part, Mapping) else {}
    return m


def items(m: Mapping[str, Any], key: str) -> list[Any]:
    """A list in a map (``items(cat, "engines")``), empty if absent or not a list."""
    part = m.get(key) if isinstance(m, Mapping) else None
    return list(part) if isinstance(part, (list, tuple)) else []


Signals = Mapping[str, object]
"""A frame's signals by name: the store's are floats (NaN where the daemon's value was not a
number); a drawing reads each with :func:`finite`, so it takes any map."""
