"""Gridded tables in a profile: the table form shared by the aerodynamic model and the engines.

A table is ``inputs`` (up to three unit-suffixed variable names, ``alpha_deg``), one strictly
increasing breakpoint list per input, ``data`` (nested, first input outermost; ``data_<unit>`` for
a dimensional value) and an optional ``extrapolate`` (one flag, or one per input).  Errors are
:class:`~sim_core.errors.ProfileError` naming the file and the key path (``docs/profiles.md``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from sim_core.aircraft.tables import Axis, Table
from sim_core.tomlread import Kind, Reader, parse_unit_name, spellings


class Variable(NamedTuple):
    """A variable named in a profile (``alpha_deg``): its base name, its index in the owner's
    variable vector and SI per unit."""

    base: str
    var: int
    factor: float


@dataclass(frozen=True)
class Variables:
    """The variables a family of tables reads (the aero model's, or an engine's): each base name's
    index in the owner's variable vector and its quantity kind (which unit suffixes it takes)."""

    index: dict[str, int]
    kinds: dict[str, Kind]

    @staticmethod
    def of(table: dict[str, tuple[int, Kind]]) -> Variables:
        return Variables({k: i for k, (i, _) in table.items()}, {k: kind for k, (_, kind) in table.items()})

    def parse(self, name: str, r: Reader) -> Variable:
        """The variable of a unit-suffixed name (``alpha_deg``); an unknown name is an error (of
        ``r``) listing the known spellings."""
        base, factor = parse_unit_name(name, self.kinds, lambda msg: r.fail(f"{msg}; known: {', '.join(spellings(self.kinds))}"))
        return Variable(base, self.index[base], factor)


def check_breakpoints(r: Reader, key: str) -> np.ndarray:
    """The breakpoints under ``key``: at least two strictly increasing values."""
    bp = r.numbers(key)
    if bp.size < 2 or not np.all(np.diff(bp) > 0):
        r.fail("breakpoints must be at least two strictly increasing values", key)
    return bp


def read_table(r: Reader, variables: Variables, *, name: str, value_kind: Kind | None = None, shared: Reader | None = None) -> Table:
    """A gridded table: ``inputs``, one breakpoint list per input (here or in ``shared``), and
    ``data`` (or ``data_<unit>`` of ``value_kind``)."""
    inputs = r.strings("inputs", what="variable names")
    if len(inputs) > 3:
        r.fail(f"at most 3 inputs, got {len(inputs)}", "inputs")
    extrap = r.raw("extrapolate", False)
    if isinstance(extrap, bool):
        extrap = [extrap] * len(inputs)
    if not isinstance(extrap, list) or len(extrap) != len(inputs) or not all(isinstance(e, bool) for e in extrap):
        r.fail("expected true/false, or one per input", "extrapolate")
    axes = []
    for inp, ex in zip(inputs, extrap):
        _, var, factor = variables.parse(inp, r)
        if r.has(inp):
            bp = check_breakpoints(r, inp)
        elif shared is not None and shared.has(inp):
            bp = shared.numbers(inp)
        else:
            r.fail(f"no breakpoints for input {inp!r} (give {inp} = [...] here or in the shared breakpoints)")
        axes.append(Axis(var, bp * factor, bool(ex)))
    data_key, scale = ("data", 1.0) if value_kind is None else r.unit_key("data", value_kind)
    if not axes:  # a constant: data is one number
        data = np.array(r.number(data_key) * scale)
    else:
        data = r.array(data_key) * scale
        shape = tuple(len(a.breakpoints) for a in axes)
        if data.shape != shape:
            r.fail(f"expected shape {shape} (one nesting level per input, first input outermost), got {data.shape}", data_key)
    r.done()
    return Table(tuple(axes), data, name)
