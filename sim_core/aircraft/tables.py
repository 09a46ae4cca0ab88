"""Gridded tables with multilinear interpolation, packed into flat arrays for the compiled kernel.

A :class:`Table` has 0 to 3 axes; each axis reads one entry of a caller-defined variable vector
(the aero model's alpha, beta, Mach ...; an engine's power, altitude, Mach).  Between breakpoints
the value is interpolated linearly in each axis (the DAVE-ML ``griddedTable`` default, AIAA
S-119-2011 sec. 5.3.3).  Beyond the end breakpoints an axis either clamps (DAVE-ML
``extrapolate="neither"``) or extrapolates linearly from the end interval.

:func:`pack_tables` turns a list of tables into a :class:`TablePack`; :func:`locate` and
:func:`table_value` evaluate them without allocating.  Axes with identical variable, breakpoints
and extrapolation are shared, so each is searched once per evaluation.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple, Sequence

import numpy as np

from sim_core.dynamics.jit import kernel

MAX_DIMS = 3


@dataclass(frozen=True, eq=False)
class Axis:
    """One dimension of a table."""

    var: int
    """Index of the variable this axis reads, in the owner's variable vector."""
    breakpoints: np.ndarray
    """Strictly increasing breakpoints, SI units, at least two."""
    extrapolate: bool = False
    """Linear extrapolation beyond the ends (True) or clamping (False)."""

    def key(self) -> tuple[int, tuple[float, ...], bool]:
        return (self.var, tuple(float(b) for b in self.breakpoints), self.extrapolate)


@dataclass(frozen=True, eq=False)
class Table:
    """A gridded table: ``data.shape == tuple(len(a.breakpoints) for a in axes)``."""

    axes: tuple[Axis, ...]
    data: np.ndarray
    name: str = ""

    def __post_init__(self) -> None:
        if len(self.axes) > MAX_DIMS:
            raise ValueError(f"table {self.name!r}: at most {MAX_DIMS} axes, got {len(self.axes)}")
        shape = tuple(len(a.breakpoints) for a in self.axes)
        if tuple(self.data.shape) != shape:
            raise ValueError(f"table {self.name!r}: data shape {self.data.shape} does not match axes {shape}")
        for a in self.axes:
            bp = np.asarray(a.breakpoints, dtype=float)
            if bp.ndim != 1 or bp.size < 2 or not np.all(np.diff(bp) > 0):
                raise ValueError(f"table {self.name!r}: breakpoints must be >= 2 strictly increasing values")
        if not np.all(np.isfinite(self.data)):
            raise ValueError(f"table {self.name!r}: data must be finite")

    @staticmethod
    def constant(value: float, name: str = "") -> "Table":
        """A 0-axis table holding one value."""
        return Table((), np.array(float(value)), name)


class TablePack(NamedTuple):
    """Flat arrays of a set of tables, for the compiled kernel."""

    axis_var: np.ndarray  # int64[n_axes]
    axis_start: np.ndarray  # int64[n_axes]  first breakpoint in ``bp``
    axis_len: np.ndarray  # int64[n_axes]
    axis_extrap: np.ndarray  # int64[n_axes]  1 = extrapolate linearly
    axis_x0: np.ndarray  # float64[n_axes] first breakpoint (uniform axes)
    axis_inv_step: np.ndarray  # float64[n_axes] 1/spacing for uniform axes, 0 otherwise
    bp: np.ndarray  # float64[...]
    tab_ndim: np.ndarray  # int64[n_tables]
    tab_axis: np.ndarray  # int64[n_tables, 3]
    tab_start: np.ndarray  # int64[n_tables] first value in ``data``
    tab_stride: np.ndarray  # int64[n_tables, 3]
    data: np.ndarray  # float64[...]


def padded(values: Sequence[float], dtype: type[np.int64] | type[float], fill: float = 0.0) -> np.ndarray:
    """``values`` as a 1-D array of ``dtype``, or the one element ``fill`` when there are none (the
    compiled kernel's arrays are never empty)."""
    return np.array(list(values) or [fill], dtype=dtype)


def pack_tables(tables: Sequence[Table]) -> TablePack:
    """Pack ``tables`` (in order: table ``i`` of the list is table ``i`` of the pack)."""
    axis_index: dict[tuple[int, tuple[float, ...], bool], int] = {}
    axis_var: list[int] = []
    axis_start: list[int] = []
    axis_len: list[int] = []
    axis_extrap: list[int] = []
    axis_x0: list[float] = []
    axis_inv: list[float] = []
    bp: list[float] = []
    tab_ndim: list[int] = []
    tab_axis: list[list[int]] = []
    tab_start: list[int] = []
    tab_stride: list[list[int]] = []
    data: list[float] = []
    for table in tables:
        axes: list[int] = []
        for a in table.axes:
            k = a.key()
            if k not in axis_index:
                b = np.asarray(a.breakpoints, dtype=float)
                axis_index[k] = len(axis_var)
                axis_var.append(a.var)
                axis_start.append(len(bp))
                axis_len.append(b.size)
                axis_extrap.append(1 if a.extrapolate else 0)
                axis_x0.append(float(b[0]))
                steps = np.diff(b)
                uniform = np.allclose(steps, steps[0], rtol=1e-12, atol=0.0)
                axis_inv.append(1.0 / float(steps[0]) if uniform else 0.0)
                bp.extend(float(x) for x in b)
            axes.append(axis_index[k])
        shape = table.data.shape
        strides = [int(np.prod(shape[d + 1 :])) for d in range(len(shape))]
        tab_ndim.append(len(axes))
        tab_axis.append(axes + [0] * (MAX_DIMS - len(axes)))
        tab_stride.append(strides + [0] * (MAX_DIMS - len(strides)))
        tab_start.append(len(data))
        data.extend(float(v) for v in np.asarray(table.data, dtype=float).ravel())
    i64 = np.int64
    return TablePack(
        axis_var=np.array(axis_var, dtype=i64).reshape(-1),
        axis_start=np.array(axis_start, dtype=i64).reshape(-1),
        axis_len=np.array(axis_len, dtype=i64).reshape(-1),
        axis_extrap=np.array(axis_extrap, dtype=i64).reshape(-1),
        axis_x0=np.array(axis_x0, dtype=float).reshape(-1),
        axis_inv_step=np.array(axis_inv, dtype=float).reshape(-1),
        bp=np.array(bp + [0.0], dtype=float),
        tab_ndim=np.array(tab_ndim, dtype=i64).reshape(-1),
        tab_axis=np.array(tab_axis, dtype=i64).reshape(-1, MAX_DIMS),
        tab_start=np.array(tab_start, dtype=i64).reshape(-1),
        tab_stride=np.array(tab_stride, dtype=i64).reshape(-1, MAX_DIMS),
        data=np.array(data + [0.0], dtype=float),
    )


@kernel
def locate_axis(pack: TablePack, a: int, x: float, idx: np.ndarray, frac: np.ndarray) -> None:
    """Find the interval of axis ``a`` holding ``x``: lower index and fraction (clamped unless the
    axis extrapolates).  NaN reads as the first breakpoint."""
    start = pack.axis_start[a]
    n = pack.axis_len[a]
    inv = pack.axis_inv_step[a]
    if inv > 0.0:
        fk = (x - pack.axis_x0[a]) * inv  # clamp as a float: inf and NaN must not reach int()
        if not fk >= 0.0:
            fk = 0.0
        elif fk > n - 2:
            fk = n - 2
        k = int(fk)
    else:
        k = 0
        while k < n - 2 and x >= pack.bp[start + k + 1]:
            k += 1
    lo = pack.bp[start + k]
    f = (x - lo) / (pack.bp[start + k + 1] - lo) if x == x else 0.0
    if pack.axis_extrap[a] == 0:
        f = min(1.0, max(0.0, f))
    idx[a] = k
    frac[a] = f


@kernel
def locate(pack: TablePack, variables: np.ndarray, idx: np.ndarray, frac: np.ndarray) -> None:
    """Locate every axis of the pack for the given variable vector."""
    for a in range(pack.axis_var.shape[0]):
        locate_axis(pack, a, variables[pack.axis_var[a]], idx, frac)


@kernel
def locate_table(pack: TablePack, t: int, variables: np.ndarray, idx: np.ndarray, frac: np.ndarray) -> None:
    """Locate only the axes of table ``t``."""
    for d in range(pack.tab_ndim[t]):
        a = pack.tab_axis[t, d]
        locate_axis(pack, a, variables[pack.axis_var[a]], idx, frac)


@kernel
def table_value(pack: TablePack, t: int, idx: np.ndarray, frac: np.ndarray) -> float:
    """Multilinear value of table ``t`` once its axes are located."""
    nd = pack.tab_ndim[t]
    base = pack.tab_start[t]
    d = pack.data
    if nd == 0:
        return float(d[base])
    a0 = pack.tab_axis[t, 0]
    i0 = base + idx[a0] * pack.tab_stride[t, 0]
    f0 = frac[a0]
    s0 = pack.tab_stride[t, 0]
    if nd == 1:
        return float(d[i0] + f0 * (d[i0 + s0] - d[i0]))
    a1 = pack.tab_axis[t, 1]
    i1 = idx[a1] * pack.tab_stride[t, 1]
    f1 = frac[a1]
    s1 = pack.tab_stride[t, 1]
    if nd == 2:
        j = i0 + i1
        v0 = d[j] + f1 * (d[j + s1] - d[j])
        v1 = d[j + s0] + f1 * (d[j + s0 + s1] - d[j + s0])
        return float(v0 + f0 * (v1 - v0))
    a2 = pack.tab_axis[t, 2]
    i2 = idx[a2] * pack.tab_stride[t, 2]
    f2 = frac[a2]
    s2 = pack.tab_stride[t, 2]
    j = i0 + i1 + i2
    c00 = d[j] + f2 * (d[j + s2] - d[j])
    c01 = d[j + s1] + f2 * (d[j + s1 + s2] - d[j + s1])
    c10 = d[j + s0] + f2 * (d[j + s0 + s2] - d[j + s0])
    c11 = d[j + s0 + s1] + f2 * (d[j + s0 + s1 + s2] - d[j + s0 + s1])
    c0 = c00 + f1 * (c01 - c00)
    c1 = c10 + f1 * (c11 - c10)
    return float(c0 + f0 * (c1 - c0))


def evaluate(table: Table, variables: Sequence[float]) -> float:
    """Evaluate one table in Python (for tests and tools), through the same kernel."""
    pack = pack_tables([table])
    n = max(1, pack.axis_var.shape[0])
    idx = np.zeros(n, dtype=np.int64)
    frac = np.zeros(n)
    var = np.asarray(variables, dtype=float)
    locate(pack, var, idx, frac)
    return float(table_value(pack, 0, idx, frac))
