"""Checks shared by the weather's frozen dataclasses (wind layers, gusts, downbursts, clouds,
turbulence): each refuses a bad value with a :class:`~sim_core.errors.WeatherError` that names the
item (``label``), the field and the value, so a command or a file that sets it gets a clear error."""

from __future__ import annotations

import math
from typing import Sequence, TypeGuard

from sim_core.errors import WeatherError


def is_number(v: object) -> TypeGuard[int | float]:
    """A real number: an int or a float, not a bool (``True`` is an ``int`` to Python)."""
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def finite_fields(obj: object, names: Sequence[str], label: str) -> None:
    """Each attribute ``names`` of ``obj`` is a finite number."""
    for name in names:
        v = getattr(obj, name)
        if not is_number(v) or not math.isfinite(v):
            raise WeatherError(f"{label}: {name} must be a finite number, got {v!r}")


def in_range(label: str, name: str, v: object, bounds: tuple[float, float], unit: str) -> None:
    """``v`` is a number within ``bounds`` (inclusive; NaN is not within anything)."""
    lo, hi = bounds
    if not is_number(v) or not lo <= v <= hi:
        raise WeatherError(f"{label}: {name} must be within {lo:g}..{hi:g} {unit}, got {v!r}")


def within(label: str, what: str, v: float, bounds: tuple[float, float], unit: str) -> None:
    """The number ``v`` (already known finite) is within ``bounds`` (inclusive)."""
    lo, hi = bounds
    if not lo <= v <= hi:
        raise WeatherError(f"{label}: {what} {v:g} {unit} is outside {lo:g}..{hi:g} {unit}")


def one_of(label: str, name: str, v: object, choices: Sequence[object]) -> None:
    """``v`` is one of ``choices``."""
    if v not in choices:
        raise WeatherError(f"{label}: {name} {v!r} is not one of {', '.join(map(repr, choices))}")


def tuple_field(obj: object, name: str, *, most: int, label: str, what: str) -> tuple[object, ...]:
    """The sequence field ``name`` of the frozen dataclass ``obj``, stored back as a tuple, and at
    most ``most`` long."""
    items = tuple(getattr(obj, name))
    object.__setattr__(obj, name, items)
    if len(items) > most:
        raise WeatherError(f"{label}: {len(items)} {what}; at most {most} are allowed")
    return items
