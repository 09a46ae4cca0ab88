"""What the link reads from X-Plane and where each value goes, pure.

:func:`plan_reads` turns a catalogue and the signals wanted into the dataref paths to subscribe
(in index order: the path at position k gets RREF index k + 1) and, per path, the signals and
auxiliary names it feeds with their conversion to SI.  :class:`Readings` keeps the latest values:
``values`` in our signal names (SI, the derived ones of :mod:`xplane.derived` included) and
``aux`` for the auxiliary datarefs (tank contents and capacities, the engine count, X-Plane's
local velocity ...).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

from xplane.catalogue import Catalogue
from xplane.derived import DERIVED, NEEDS_LOCAL_VELOCITY, NEEDS_ORIGIN, derive
from xplane.errors import XPlaneError

AUX_READ = ("local_vx_mps", "local_vy_mps", "local_vz_mps", "engine_count")
LOADING_AUX = ("fuel_capacity", "max_mass")


@dataclass(frozen=True)
class Target:
    """Where a dataref's value goes: signal ``name`` (or auxiliary name when ``aux``), through ``to_si``."""

    name: str
    aux: bool
    to_si: Callable[[float], float]


@dataclass(frozen=True)
class ReadPlan:
    paths: tuple[str, ...]
    """The datarefs to subscribe, in index order (index = position + 1)."""
    targets: tuple[tuple[Target, ...], ...]
    """Per path, what it feeds."""
    derived: tuple[str, ...]
    """The derived signals wanted (:data:`xplane.derived.DERIVED`)."""


@dataclass
class _Builder:
    targets: dict[str, list[Target]] = field(default_factory=dict)

    def add(self, path: str, name: str, to_si: Callable[[float], float], *, aux: bool = False) -> None:
        self.targets.setdefault(path, []).append(Target(name, aux, to_si))


def plan_reads(cat: Catalogue, *, signals: Sequence[str] | None, n_engines: int, with_origin: bool) -> ReadPlan:
    """Everything the catalogue maps for ``n_engines`` engines (the loading too) when ``signals`` is
    None; else those signals and what their derivation needs.  ``north_m``/``east_m`` need a
    reference origin (``with_origin``)."""
    if signals is None:
        refs = cat.subscriptions(n_engines)
        derived = [d for d in DERIVED if d not in NEEDS_ORIGIN or with_origin]
    else:
        derived = [s for s in signals if s in DERIVED]
        if set(NEEDS_ORIGIN) & set(derived) and not with_origin:
            raise XPlaneError("north_m/east_m need a reference origin (origin_lat_lon_deg)")
        wanted = [s for s in signals if s not in DERIVED]
        wanted += [dep for d in derived for dep in DERIVED[d] if dep not in wanted]
        refs = [cat.signal(s) for s in wanted]
    b = _Builder()
    for ref in refs:
        b.add(ref.path, ref.signal, ref.to_si)
    needs_velocity = signals is None or bool(set(NEEDS_LOCAL_VELOCITY) & set(derived))
    for a in AUX_READ:
        if a in cat.aux and (a == "engine_count" or needs_velocity):
            b.add(cat.aux[a].path(), a, cat.aux[a].to_si, aux=True)
    if signals is None:  # the whole state: the loading too (tanks, payload, capacities)
        lm = cat.loading
        for i in range(lm.fuel_tanks.length or 1):
            b.add(lm.fuel_tanks.path(i), f"fuel_tank_{i}", lm.fuel_tanks.to_si, aux=True)
            if "tank_ratio" in cat.aux:
                b.add(cat.aux_path("tank_ratio", i), f"tank_ratio_{i}", cat.aux["tank_ratio"].to_si, aux=True)
        b.add(lm.payload.path(), "payload", lm.payload.to_si, aux=True)
        for a in LOADING_AUX:
            if a in cat.aux:
                b.add(cat.aux_path(a), a, cat.aux[a].to_si, aux=True)
    return ReadPlan(tuple(b.targets), tuple(tuple(t) for t in b.targets.values()), tuple(derived))


class Readings:
    """The latest values read from X-Plane, by RREF index (see the module docstring)."""

    def __init__(self, plan: ReadPlan, origin_lat_lon_deg: tuple[float, float] | None = None) -> None:
        self.values: dict[str, float] = {}
        self.aux: dict[str, float] = {}
        self._targets = {i: t for i, t in enumerate(plan.targets, start=1)}
        self._derived = set(plan.derived)
        self._origin = origin_lat_lon_deg

    def set_origin(self, lat_deg: float, lon_deg: float) -> None:
        """The point whose north/east are zero; ``north_m``/``east_m`` are derived from now on."""
        self._origin = (float(lat_deg), float(lon_deg))
        self._derived |= set(NEEDS_ORIGIN)

    def take(self, index: int, raw: float) -> None:
        """One value from a reply (X-Plane's units); indexes read for nothing are ignored."""
        for t in self._targets.get(index, ()):
            (self.aux if t.aux else self.values)[t.name] = t.to_si(raw)

    def derive(self) -> None:
        """The derived signals from the latest values (after each reply)."""
        derive(self.values, self.aux, self._derived, self._origin)


__all__ = ["ReadPlan", "Readings", "Target", "plan_reads"]
