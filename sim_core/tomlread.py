"""A strict reader over parsed TOML: every key is accounted for, every value checked, every error
names the file and the key path.  Keys carry their unit as a suffix (``span_ft``, ``alpha_deg``);
the reader converts to SI and accepts exactly one spelling of each quantity.

Values read from a file are of unknown type until checked, so the reader holds them as ``object``
and every accessor narrows with ``isinstance`` (or fails naming the key)."""

from __future__ import annotations

import builtins
import datetime
import difflib
import enum
import math
import tomllib
from pathlib import Path
from typing import Callable, Final, Iterator, Literal, NoReturn, Sequence, TypeAlias, TypeVar, overload

import numpy as np

from sim_core import units as un
from sim_core.errors import SimError

TomlValue: TypeAlias = (
    "str | int | float | bool | datetime.datetime | datetime.date | datetime.time | list[TomlValue] | dict[str, TomlValue]"
)
"""A value TOML holds (what ``tomllib`` gives): the mapping forms (weather, failures) are made of them."""
TomlTable: TypeAlias = "dict[str, TomlValue]"
"""A TOML table."""

Kind = Literal[
    "length",
    "area",
    "mass",
    "inertia",
    "angle",
    "angular_rate",
    "speed",
    "force",
    "time",
    "temperature_delta",
    "angular_momentum",
    "mass_flow",
    "tsfc",
    "gravitational_parameter",
    "acceleration",
    "pressure",
    "distance",
    "dimensionless",
]
"""A quantity kind: which unit suffixes a key may carry."""

UNITS: dict[Kind, dict[str, float]] = {
    "length": {"m": 1.0, "ft": un.M_PER_FT, "in": un.M_PER_IN},
    "area": {"m2": 1.0, "ft2": un.M_PER_FT**2},
    "mass": {"kg": 1.0, "lb": un.KG_PER_LB, "slug": un.KG_PER_SLUG},
    "inertia": {"kgm2": 1.0, "slugft2": un.KGM2_PER_SLUGFT2},
    "angle": {"deg": un.RAD_PER_DEG, "rad": 1.0},
    "angular_rate": {"dps": un.RAD_PER_DEG, "radps": 1.0},
    "speed": {"mps": 1.0, "kt": un.MPS_PER_KT, "fps": un.M_PER_FT, "fpm": un.MPS_PER_FPM},
    "force": {"n": 1.0, "lbf": un.N_PER_LBF},
    "time": {"s": 1.0, "min": 60.0},
    "temperature_delta": {"k": 1.0},
    "angular_momentum": {"kgm2ps": 1.0, "slugft2ps": un.KGM2_PER_SLUGFT2},
    "mass_flow": {"kgps": 1.0, "kgph": 1.0 / un.S_PER_H, "lbph": un.KG_PER_LB / un.S_PER_H},
    "tsfc": {
        "kg_per_n_s": 1.0,
        "kg_per_n_h": 1.0 / un.S_PER_H,
        "lb_per_lbf_h": un.KG_PER_LB / (un.N_PER_LBF * un.S_PER_H),
    },
    "gravitational_parameter": {"m3ps2": 1.0, "ft3ps2": un.M_PER_FT**3},
    "acceleration": {"mps2": 1.0, "fps2": un.M_PER_FT},
    "pressure": {"pa": 1.0, "hpa": un.PA_PER_HPA, "inhg": un.PA_PER_INHG},
    # visibility-style distances; a statute mile is 5280 ft exactly (NIST SP 811, B.8)
    "distance": {"m": 1.0, "km": 1000.0, "sm": 5280.0 * un.M_PER_FT, "nmi": un.M_PER_NMI},
    "dimensionless": {"": 1.0},
}
"""Quantity kind -> accepted unit suffix -> SI per unit."""
_Choice = TypeVar("_Choice", bound=str)
_T = TypeVar("_T")


class _Missing(enum.Enum):
    """The type of :data:`MISSING` (an enum member, so a type checker can tell it from a value)."""

    MISSING = enum.auto()


MISSING: Final = _Missing.MISSING
"""The default of a required key: absent is an error."""


def spelling(base: str, unit: str) -> str:
    """The key of quantity ``base`` in ``unit`` (``alpha`` + ``deg`` -> ``alpha_deg``; no suffix
    for a dimensionless quantity)."""
    return f"{base}_{unit}" if unit else base


def spellings(kinds: dict[str, Kind]) -> list[str]:
    """Every accepted key of the quantities ``kinds`` (base name -> kind)."""
    return [spelling(base, u) for base, kind in kinds.items() for u in UNITS[kind]]


def load_toml(path: Path, error: type[SimError]) -> TomlTable:
    """Parse a TOML file; a missing or malformed file is an ``error`` naming it."""
    try:
        with open(path, "rb") as f:
            return tomllib.load(f)
    except FileNotFoundError:
        raise error(f"{path}: no such file") from None
    except tomllib.TOMLDecodeError as exc:
        raise error(f"{path}: not valid TOML: {exc}") from None
    except OSError as exc:
        raise error(f"{path}: cannot read: {exc}") from None


class Reader:
    """A view of one TOML table; ``done()`` rejects keys nobody read.

    The scalar accessors are named after the types they return (``str``, ``bool``, ``int``), so
    inside this class the builtin types are spelled ``builtins.str`` and so on."""

    def __init__(self, data: object, where: builtins.str, source: builtins.str, error: type[SimError]) -> None:
        self._where = where
        self._source = source
        self._error = error
        if not isinstance(data, dict):
            self.fail(f"expected a table, got {_kind(data)}")
        self._data: dict[builtins.str, object] = data
        self._used: set[builtins.str] = set()

    # --- errors ----------------------------------------------------------------------
    def path(self, key: builtins.str = "") -> builtins.str:
        return ".".join(p for p in (self._where, key) if p) or "(top level)"

    def fail(self, message: builtins.str, key: builtins.str = "") -> NoReturn:
        raise self._error(f"{self._source}: {self.path(key)}: {message}")

    # --- structure -------------------------------------------------------------------
    def has(self, key: builtins.str) -> builtins.bool:
        return key in self._data

    def keys(self) -> list[builtins.str]:
        return list(self._data)

    def missing(self, message: builtins.str, spellings: Sequence[builtins.str], key: builtins.str = "") -> NoReturn:
        """Fail for a required key not given (any of ``spellings``), naming a key of this table
        not read so far that looks like a misspelling of it (``wing_area_m3`` for ``wing_area_m2``)."""
        unread = [k for k in self._data if k not in self._used]
        hints = []
        for k in unread:
            near = difflib.get_close_matches(k, spellings, n=1, cutoff=0.75)
            if near:
                hints.append(f"unknown key {k!r} given: did you mean {near[0]!r}?")
        self.fail("; ".join([message, *hints]), key)

    def raw(self, key: builtins.str, default: object = MISSING) -> object:
        if key not in self._data:
            if default is MISSING:
                self.missing("missing (required)", [key], key)
            return default
        self._used.add(key)
        return self._data[key]

    def _child(self, data: object, where: builtins.str) -> Reader:
        return Reader(data, where, self._source, self._error)

    @overload
    def table(self, key: builtins.str, *, required: Literal[True] = ...) -> Reader: ...
    @overload
    def table(self, key: builtins.str, *, required: builtins.bool) -> Reader | None: ...
    def table(self, key: builtins.str, *, required: builtins.bool = True) -> Reader | None:
        if key not in self._data and not required:
            return None
        return self._child(self.raw(key), self.path(key))

    def read_optional(self, key: builtins.str, read: Callable[[Reader], _T], default: _T) -> _T:
        """``read`` of the table ``key``, or ``default`` when there is no such table."""
        r = self.table(key, required=False)
        return read(r) if r is not None else default

    def tables(self, key: builtins.str, *, most: builtins.int | None = None, what: builtins.str = "tables") -> list[Reader]:
        """An array of tables (``[[key]]``), at most ``most`` of them (``what`` names them in the
        error); absent means empty."""
        items = self.raw(key, [])
        if not isinstance(items, list):
            self.fail(f"expected an array of tables, got {_kind(items)}", key)
        if most is not None and len(items) > most:
            self.fail(f"{len(items)} {what}; at most {most} are allowed", key)
        return [self._child(it, f"{self.path(key)}[{i}]") for i, it in enumerate(items)]

    def subtables(self) -> Iterator[tuple[builtins.str, Reader]]:
        """Every remaining key, as a table."""
        for key in list(self._data):
            if key not in self._used:
                yield key, self._child(self.raw(key), self.path(key))

    def done(self) -> None:
        unknown = [k for k in self._data if k not in self._used]
        if unknown:
            self.fail(f"unknown key(s): {', '.join(sorted(unknown))}")

    # --- scalars -----------------------------------------------------------------------
    def str(
        self, key: builtins.str, default: builtins.str | _Missing = MISSING, *, choices: Sequence[builtins.str] | None = None
    ) -> builtins.str:
        v = self.raw(key, default)
        if not isinstance(v, builtins.str):
            self.fail(f"expected a string, got {_kind(v)}", key)
        if choices is not None and v not in choices:
            self.fail(f"{v!r} is not one of {', '.join(repr(c) for c in choices)}", key)
        return v

    def choice(self, key: builtins.str, choices: Sequence[_Choice], default: _Choice | _Missing = MISSING) -> _Choice:
        """One of ``choices`` (typed as they are: a tuple of a ``Literal`` type gives that type)."""
        v = self.str(key, default, choices=choices)
        return next(c for c in choices if c == v)

    def strings(self, key: builtins.str, *, what: builtins.str = "strings") -> tuple[builtins.str, ...]:
        """A list of strings (absent means empty); ``what`` names them in the error."""
        v = self.raw(key, [])
        if not isinstance(v, list) or not all(isinstance(s, builtins.str) for s in v):
            self.fail(f"expected a list of {what}", key)
        return tuple(v)

    def bool(self, key: builtins.str, default: builtins.bool | _Missing = MISSING) -> builtins.bool:
        v = self.raw(key, default)
        if not isinstance(v, builtins.bool):
            self.fail(f"expected true or false, got {_kind(v)}", key)
        return v

    def number(self, key: builtins.str, default: float | _Missing = MISSING, *, lo: float | None = None, hi: float | None = None) -> float:
        """A number; a default is checked against ``lo`` and ``hi`` like a given value."""
        v = self.raw(key, default)
        if isinstance(v, builtins.bool) or not isinstance(v, (builtins.int, float)):
            self.fail(f"expected a number, got {_kind(v)}", key)
        x = float(v)
        if not math.isfinite(x):
            self.fail(f"must be finite, got {v}", key)
        if lo is not None and x < lo:
            self.fail(f"must be >= {lo:g}, got {x:g}", key)
        if hi is not None and x > hi:
            self.fail(f"must be <= {hi:g}, got {x:g}", key)
        return x

    def int(self, key: builtins.str, default: builtins.int | _Missing = MISSING, *, lo: builtins.int | None = None) -> builtins.int:
        v = self.raw(key, default)
        if isinstance(v, builtins.bool) or not isinstance(v, builtins.int):
            self.fail(f"expected an integer, got {_kind(v)}", key)
        if lo is not None and v < lo:
            self.fail(f"must be >= {lo}, got {v}", key)
        return v

    def numbers(self, key: builtins.str, *, n: builtins.int | None = None) -> np.ndarray:
        """A flat list of numbers (of length ``n`` when given)."""
        arr = self.array(key)
        if arr.ndim != 1 or (n is not None and arr.size != n):
            want = f"a list of {n} numbers" if n is not None else "a flat list of numbers"
            self.fail(f"expected {want}, got shape {arr.shape}", key)
        return arr

    def array(self, key: builtins.str) -> np.ndarray:
        """A rectangular nested list of finite numbers."""
        v = self.raw(key)

        def bad(x: object) -> builtins.bool:
            if isinstance(x, list):
                return any(bad(y) for y in x)
            return isinstance(x, builtins.bool) or not isinstance(x, (builtins.int, float))

        if not isinstance(v, list) or bad(v):
            self.fail("expected a (nested) list of numbers", key)
        try:
            arr = np.array(v, dtype=float)
        except ValueError:
            self.fail("nested lists must be rectangular", key)
        if not np.all(np.isfinite(arr)):
            self.fail("values must be finite", key)
        return arr

    # --- quantities with units -------------------------------------------------------
    @overload
    def unit_key(self, base: builtins.str, kind: Kind, *, required: Literal[True] = ...) -> tuple[builtins.str, float]: ...
    @overload
    def unit_key(self, base: builtins.str, kind: Kind, *, required: builtins.bool) -> tuple[builtins.str, float] | None: ...
    def unit_key(self, base: builtins.str, kind: Kind, *, required: builtins.bool = True) -> tuple[builtins.str, float] | None:
        """The one key spelling ``base_<unit>`` present, and its SI factor."""
        units = UNITS[kind]
        found = [(spelling(base, u), f) for u, f in units.items() if spelling(base, u) in self._data]
        if len(found) > 1:
            self.fail(f"give {base} once, not as {' and '.join(k for k, _ in found)}")
        if not found:
            if required:
                names = [spelling(base, u) for u in units]
                self.missing(f"missing (required; one of {', '.join(names)})", names)
            return None
        return found[0]

    def given(self, base: builtins.str, kind: Kind) -> builtins.bool:
        """Whether quantity ``base`` is given (in any one unit)."""
        return self.unit_key(base, kind, required=False) is not None

    def quantity(
        self, base: builtins.str, kind: Kind, default: float | _Missing = MISSING, *, lo: float | None = None, hi: float | None = None
    ) -> float:
        """A scalar quantity in SI; ``lo``/``hi`` bounds are in SI too (a default is not checked)."""
        hit = self.unit_key(base, kind, required=default is MISSING)
        if hit is None:
            assert not isinstance(default, _Missing)  # unit_key failed for a required quantity
            return float(default)
        key, factor = hit
        x = self.number(key) * factor
        if lo is not None and x < lo:
            self.fail(f"must be >= {lo / factor:g}, got {x / factor:g}", key)
        if hi is not None and x > hi:
            self.fail(f"must be <= {hi / factor:g}, got {x / factor:g}", key)
        return x

    def optional_quantity(self, base: builtins.str, kind: Kind, *, lo: float | None = None, hi: float | None = None) -> float | None:
        """A scalar quantity in SI, or None when it is not given."""
        return self.quantity(base, kind, lo=lo, hi=hi) if self.given(base, kind) else None

    def vector(self, base: builtins.str, kind: Kind, default: Sequence[float] | _Missing = MISSING, *, n: builtins.int = 3) -> np.ndarray:
        """A list of ``n`` numbers in SI."""
        hit = self.unit_key(base, kind, required=default is MISSING)
        if hit is None:
            assert not isinstance(default, _Missing)  # unit_key failed for a required quantity
            return np.asarray(default, dtype=float)
        key, factor = hit
        return self.numbers(key, n=n) * factor

    def optional_vector(self, base: builtins.str, kind: Kind, *, n: builtins.int = 3) -> np.ndarray | None:
        """A list of ``n`` numbers in SI, or None when it is not given."""
        return self.vector(base, kind, n=n) if self.given(base, kind) else None


def _kind(v: object) -> str:
    if isinstance(v, bool):
        return "a boolean"
    if isinstance(v, (int, float)):
        return f"the number {v}"
    if isinstance(v, str):
        return f"the string {v!r}"
    if isinstance(v, list):
        return "a list"
    if isinstance(v, dict):
        return "a table"
    return type(v).__name__


def parse_unit_name(name: str, kinds: dict[str, Kind], fail: Callable[[str], NoReturn]) -> tuple[str, float]:
    """Split ``alpha_deg`` into base ``alpha`` and SI factor, given ``kinds[base] -> quantity kind``."""
    for base, kind in kinds.items():
        for unit, factor in UNITS[kind].items():
            if name == spelling(base, unit):
                return base, factor
    fail(f"unknown variable {name!r}")
