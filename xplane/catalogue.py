"""The dataref catalogue of one X-Plane version: our signals <-> datarefs (type, unit conversion,
writability), and how loading, failures and weather are written into X-Plane.

The data live in ``xplane/datarefs/xp10.toml``, ``xp11.toml`` and ``xp12.toml`` (package data,
found through :mod:`importlib.resources`), read strictly by :mod:`xplane.catalogue_schema`.  What a
version cannot do is data too (``unsupported = "..."``); asking for it raises an
:class:`~xplane.errors.XPlaneError` that says "X-Plane N cannot ...".

Every ``*_writes`` method returns ``[(dataref_path, value)]`` in X-Plane's units, in the order to
send them as DREFs (``xplane.codec.Dref``); the link reads them back with RREF to confirm.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

from xplane import facts as xfacts
from xplane.catalogue_schema import (
    AUX_NAME,
    ENGINE_ID,
    FAILURE_MODES,
    SIGNAL_UNITS,
    DatarefEntry,
    FailureMode,
    LoadingMapping,
    Reader,
    parse_entry,
    parse_failure_mode,
    parse_loading,
    read_toml,
)
from xplane.errors import XPlaneError
from xplane.weather import Read, WeatherMapping, parse_weather, weather_from_datarefs, weather_writes

Writes = list[tuple[str, float]]
_INDEXED = re.compile(r"^(?P<path>[^\[\]]+)\[(?P<i>[0-9]+)\]$")
_ENGINE = re.compile(r"^engine\.(?P<n>[1-9][0-9]*)$")


@dataclass(frozen=True)
class SignalRef:
    """One concrete signal (``thrust_2_n``, not the template) and the dataref path it reads."""

    signal: str
    entry: DatarefEntry
    path: str

    def to_si(self, xp: float) -> float:
        return self.entry.to_si(xp)

    def from_si(self, si: float) -> float:
        return self.entry.from_si(si)

    @property
    def writable(self) -> bool:
        return self.entry.writable


def _template_regex(template: str) -> re.Pattern[str]:
    return re.compile("^" + re.escape(template).replace(re.escape("{i}"), "(?P<i>[1-9][0-9]*)") + "$")


class Catalogue:
    """The datarefs of X-Plane ``version``; build it with :func:`load_catalogue`."""

    def __init__(
        self,
        *,
        version: int,
        source: str,
        sources: tuple[str, ...],
        facts: tuple[str, ...],
        signals: dict[str, DatarefEntry],
        unmapped: dict[str, str],
        aux: dict[str, DatarefEntry],
        loading: LoadingMapping,
        failure_values: tuple[int, int],
        max_engines: int,
        failures: dict[tuple[str, str], FailureMode],
        weather: WeatherMapping,
    ) -> None:
        self.version, self.source, self.sources, self.facts = version, source, sources, facts
        self.signals, self.unmapped, self.aux, self.loading = signals, unmapped, aux, loading
        self.failed_value, self.ok_value = failure_values
        self.max_engines, self.failures, self.weather = max_engines, failures, weather
        self._templates = {name: _template_regex(name) for name in signals if "{i}" in name}
        self._by_path: dict[tuple[str, int | None], str] = {}
        for name, e in signals.items():
            self._by_path[(e.dataref, None if name in self._templates else e.element)] = name

    # ------------------------------------------------------------------------------ signals
    def signal(self, name: str) -> SignalRef:
        """The dataref behind signal ``name`` (per-engine ones as ``thrust_2_n``)."""
        if name in self.signals and name not in self._templates:
            e = self.signals[name]
            return SignalRef(name, e, e.path())
        for template, rx in self._templates.items():
            m = rx.match(name)
            if m:
                e, i = self.signals[template], int(m.group("i"))
                if e.length is not None and i > e.length:
                    raise XPlaneError(f"X-Plane {self.version} has {e.length} engines ({e.dataref}[0..{e.length - 1}]); there is no {name}")
                return SignalRef(name, e, e.path(i - 1))
        base = next((t for t, rx in _all_templates().items() if rx.match(name)), name)
        if base in self.unmapped:
            raise XPlaneError(f"X-Plane {self.version} has no dataref for {name}: {self.unmapped[base]}")
        raise XPlaneError(f"{name!r} is not a signal (see docs/signals.md)")

    def by_dataref(self, path: str) -> SignalRef:
        """The signal a dataref path (``path`` or ``path[i]``) carries."""
        m = _INDEXED.match(path)
        base, element = (m.group("path"), int(m.group("i"))) if m else (path, None)
        name = self._by_path.get((base, element))
        if name is not None:
            return SignalRef(name, self.signals[name], path)
        name = self._by_path.get((base, None))
        if name is not None and name in self._templates and element is not None:
            return self.signal(name.replace("{i}", str(element + 1)))
        raise XPlaneError(f"X-Plane {self.version} catalogue: no signal reads {path!r}")

    def subscriptions(self, n_engines: int) -> list[SignalRef]:
        """Every signal X-Plane can give for an aircraft with ``n_engines`` engines (RREF list)."""
        out: list[SignalRef] = []
        for name in self.signals:
            if name in self._templates:
                e = self.signals[name]
                count = n_engines if e.length is None else min(n_engines, e.length)
                out.extend(self.signal(name.replace("{i}", str(i + 1))) for i in range(count))
            else:
                out.append(self.signal(name))
        return out

    def signal_write(self, name: str, si_value: float) -> tuple[str, float]:
        """The DREF that sets signal ``name`` to ``si_value`` (SI), in X-Plane's unit."""
        ref = self.signal(name)
        if not ref.writable:
            raise XPlaneError(f"X-Plane {self.version} cannot set {name}: {ref.entry.dataref} is read-only")
        return ref.path, ref.from_si(si_value)

    def aux_path(self, name: str, element: int | None = None) -> str:
        if name not in self.aux:
            raise XPlaneError(f"X-Plane {self.version} catalogue has no auxiliary dataref {name!r} ({', '.join(self.aux) or 'none'})")
        return self.aux[name].path(element)

    # ------------------------------------------------------------------------------ loading
    def loading_writes(self, fuel_kg: Sequence[float] = (), payload_kg: float | None = None, cg_offset_m: float | None = None) -> Writes:
        """DREFs for fuel per tank (kg, tank order of the aircraft), the payload (kg) and the CG
        offset from X-Plane's default CG (m, + aft); ``None`` leaves a quantity alone."""
        lm = self.loading
        out: Writes = []
        tanks = list(fuel_kg)
        if lm.fuel_tanks.length is not None and len(tanks) > lm.fuel_tanks.length:
            n = lm.fuel_tanks.length
            raise XPlaneError(
                f"X-Plane {self.version} cannot carry {len(tanks)} fuel tanks: it has {n} ({lm.fuel_tanks.dataref}[0..{n - 1}])"
            )
        for i, kg in enumerate(tanks):
            _check_number(f"fuel tank {i + 1}", kg, lo=0.0)
            out.append((lm.fuel_tanks.path(i), lm.fuel_tanks.from_si(float(kg))))
        if payload_kg is not None:
            _check_number("payload", payload_kg, lo=0.0)
            out.append((lm.payload.path(), lm.payload.from_si(float(payload_kg))))
        if cg_offset_m is not None:
            _check_number("CG offset", cg_offset_m)
            out.append((lm.cg_offset.path(), lm.cg_offset.from_si(float(cg_offset_m))))
        return out

    # ----------------------------------------------------------------------------- failures
    def failure_mode(self, failure_id: str, mode: str) -> tuple[FailureMode, dict[str, int]]:
        """The mapping of (``failure_id``, ``mode``) and the placeholders of its datarefs."""
        key, subs = failure_id, {}
        m = _ENGINE.match(failure_id)
        if m:
            n = int(m.group("n"))
            if n > self.max_engines:
                raise XPlaneError(
                    f"X-Plane {self.version} cannot fail {failure_id}: it has failure datarefs for engines 1..{self.max_engines}"
                )
            key, subs = ENGINE_ID, {"n": n, "n0": n - 1}
        if key not in FAILURE_MODES:
            raise XPlaneError(f"unknown failure id {failure_id!r} (known: {', '.join(sorted(FAILURE_MODES))})")
        fm = self.failures.get((key, mode))
        if fm is None:
            raise XPlaneError(f"{failure_id} has no mode {mode!r} (modes: {', '.join(FAILURE_MODES[key])})")
        return fm, subs

    def failure_writes(self, failure_id: str, mode: str, params: Mapping[str, Any] | None = None, *, clear: bool = False) -> Writes:
        """DREFs that make X-Plane fail ``failure_id`` in ``mode`` with ``params`` (SI), or with
        ``clear`` set them back to working.  Triggers (at_s, until_s, ...) are the daemon's: only
        the mode's parameters come here.  What X-Plane cannot do raises "X-Plane N cannot ..."."""
        fm, subs = self.failure_mode(failure_id, mode)
        what = f"{failure_id} {mode}"
        if fm.unsupported is not None:
            raise XPlaneError(f"X-Plane {self.version} cannot {fm.unsupported}")
        if clear:
            return [(d.format(**subs), float(self.ok_value)) for d in fm.all_datarefs()]
        params = dict(params or {})
        for p, (value, reason) in fm.requires.items():
            got = params.pop(p, None)
            if got is None or not isinstance(got, (int, float)) or not math.isclose(float(got), value, rel_tol=1e-9, abs_tol=1e-12):
                raise XPlaneError(f"X-Plane {self.version} cannot carry out {what} with {p} = {got!r}: only {value:g} ({reason})")
        for p, reason in fm.forbids.items():
            got = params.pop(p, None)
            if got is not None:
                raise XPlaneError(f"X-Plane {self.version} cannot take {p} for {what}: {reason}")
        datarefs = fm.datarefs
        if fm.positive:
            d = params.pop("direction", None)
            if not isinstance(d, (int, float)) or isinstance(d, bool) or float(d) not in (1.0, -1.0):
                raise XPlaneError(f"{what} needs direction = +1 or -1, got {d!r}")
            datarefs = fm.positive if float(d) > 0 else fm.negative
        if params:
            raise XPlaneError(f"X-Plane {self.version} has no equivalent for {', '.join(sorted(params))} of {what}")
        return [(d.format(**subs), float(self.failed_value)) for d in datarefs]

    def failure_clear_all_writes(self, n_engines: int) -> Writes:
        """DREFs that set every failure dataref this catalogue uses back to working."""
        paths: dict[str, None] = {}
        for (fid, _mode), fm in self.failures.items():
            ns = range(1, min(n_engines, self.max_engines) + 1) if fid == ENGINE_ID else [0]
            for n in ns:
                for d in fm.all_datarefs():
                    paths[d.format(n=n, n0=n - 1)] = None
        return [(p, float(self.ok_value)) for p in paths]

    # ------------------------------------------------------------------------------ weather
    def weather_writes(self, weather_map: Mapping[str, Any], *, ground_msl_m: float = 0.0) -> Writes:
        """DREFs for a weather map as ``sim_core.environment.weather.weather_to_mapping`` writes it (SI keys).
        ``ground_msl_m`` is the terrain under the aircraft: the surface wind (20 ft AGL) is placed
        there."""
        return weather_writes(self.weather, weather_map, version=self.version, ground_msl_m=ground_msl_m)

    def weather_from_datarefs(self, read: Read, *, ground_msl_m: float = 0.0, unchanged: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """The inverse of :meth:`weather_writes`: the weather map X-Plane's weather datarefs hold
        (``read(path)`` gives a dataref's value); ``unchanged`` is the weather map in force, for
        what X-Plane does not carry (:func:`xplane.weather.weather_from_datarefs`)."""
        return weather_from_datarefs(self.weather, read, ground_msl_m=ground_msl_m, unchanged=unchanged or {})


def _check_number(what: str, v: Any, *, lo: float | None = None) -> None:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) or (lo is not None and v < lo):
        bound = f" >= {lo:g}" if lo is not None else ""
        raise XPlaneError(f"{what} must be a finite number{bound}, got {v!r}")


@cache
def _all_templates() -> dict[str, re.Pattern[str]]:
    return {name: _template_regex(name) for name in SIGNAL_UNITS if "{i}" in name}


# ---------------------------------------------------------------------------------- loading
def _parse(data: dict[str, Any], file: str, version: int | None) -> Catalogue:
    top = Reader(data, file, "")
    v = top.get("version", "int")
    if v not in xfacts.VERSIONS or (version is not None and v != version):
        top.fail(f"is {v}; expected {version if version is not None else 'one of 10, 11, 12'}", "version")
    sources = tuple(top.get("sources", "str_list"))
    file_facts = top.fact_list()
    sr = top.table("signals")
    assert sr is not None
    signals: dict[str, DatarefEntry] = {}
    for name, _ in sr.items():
        if name not in SIGNAL_UNITS:
            sr.fail("is not a signal of sim_core/signals.py", name)
        signals[name] = parse_entry(sr.sub(name), name, si_unit=SIGNAL_UNITS[name], template="{i}" in name)
    ur = top.table("unmapped")
    assert ur is not None
    unmapped: dict[str, str] = {}
    for name, reason in ur.items():
        if name not in SIGNAL_UNITS:
            ur.fail("is not a signal of sim_core/signals.py", name)
        if name in signals:
            ur.fail("is mapped in [signals] too", name)
        if not isinstance(reason, str) or not reason:
            ur.fail("must be the reason (a string)", name)
        unmapped[name] = reason
    ar = top.table("aux")
    assert ar is not None
    aux: dict[str, DatarefEntry] = {}
    for name, _ in ar.items():
        if not AUX_NAME.match(name):
            ar.fail("an auxiliary name is lower_case", name)
        aux[name] = parse_entry(ar.sub(name), name, si_unit=None, whole_array_ok=True)
    loading = parse_loading(top.table("loading"))  # type: ignore[arg-type]
    fv = top.table("failure_values")
    assert fv is not None
    values = (fv.get("failed", "int"), fv.get("ok", "int"))
    max_engines = fv.get("max_engines", "int")
    fv.fact_list()
    fv.done()
    fr = top.table("failures")
    assert fr is not None
    failures: dict[tuple[str, str], FailureMode] = {}
    for fid, _ in fr.items():
        if fid not in FAILURE_MODES:
            fr.fail(f"is not a failure id (known: {', '.join(FAILURE_MODES)})", fid)
        mr = fr.sub(fid)
        for mode, _ in mr.items():
            if mode not in FAILURE_MODES[fid]:
                mr.fail(f"is not a mode of {fid} (modes: {', '.join(FAILURE_MODES[fid])})", mode)
            failures[(fid, mode)] = parse_failure_mode(mr.sub(mode), fid, mode)
    missing = [f"{fid}.{mode}" for fid, modes in FAILURE_MODES.items() for mode in modes if (fid, mode) not in failures]
    if missing:
        fr.fail(f"{', '.join(missing)} missing: map each, or mark it unsupported with the reason")
    weather = parse_weather(top.table("weather"))  # type: ignore[arg-type]
    top.done()
    return Catalogue(
        version=v, source=file, sources=sources, facts=file_facts, signals=signals, unmapped=unmapped, aux=aux, loading=loading,
        failure_values=values, max_engines=max_engines, failures=failures, weather=weather,
    )  # fmt: skip


def load_catalogue_file(path: str | Path, version: int | None = None) -> Catalogue:
    """Read and check a catalogue file (e.g. a corrected copy); ``version`` must match if given."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise XPlaneError(f"{p}: cannot read: {exc}") from None
    return _parse(read_toml(str(p), text), str(p), version)


@cache
def load_catalogue(version: int) -> Catalogue:
    """The shipped catalogue of X-Plane ``version`` (10, 11 or 12)."""
    if version not in xfacts.VERSIONS:
        raise XPlaneError(f"no dataref catalogue for X-Plane {version!r}: there are {', '.join(map(str, xfacts.VERSIONS))}")
    res = resources.files("xplane").joinpath("datarefs", f"xp{version}.toml")
    try:
        text = res.read_text(encoding="utf-8")
    except OSError as exc:
        raise XPlaneError(f"xplane/datarefs/xp{version}.toml: cannot read: {exc}") from None
    return _parse(read_toml(f"xplane/datarefs/xp{version}.toml", text), f"xplane/datarefs/xp{version}.toml", version)
