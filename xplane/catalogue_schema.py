"""Reading a dataref catalogue file (``xplane/datarefs/xpNN.toml``) strictly into frozen
dataclasses: an unknown key, a missing field, a value of the wrong type, an unknown signal, fact or
unit, or a failure mode left out is an :class:`~xplane.errors.XPlaneError` naming the file and the
key path.  A string ``"fact:KEY"`` anywhere is replaced by the value of :mod:`xplane.facts`' KEY,
and KEY is recorded with the entry that used it.
"""

from __future__ import annotations

import re
import tomllib
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, NoReturn

from sim_core.failures.catalogue import INSTRUMENT_MODES, SURFACE_IDS, TRIM_SURFACES
from sim_core.signals import ENGINE_SIGNALS, SIGNALS
from xplane import facts as xfacts
from xplane.errors import XPlaneError
from xplane.xpunits import Conversion, conversion, identity

SIGNAL_UNITS: dict[str, str] = {s.name: s.unit for s in SIGNALS} | {s.name: s.unit for s in ENGINE_SIGNALS}
"""Every signal name (per-engine ones as their ``{i}`` template) -> its SI unit."""

# The failure ids and modes sim_core.failures.catalogue.catalogue offers (engines and split surfaces are
# literal there; the test suite cross-checks this table against a real profile's catalogue).
ENGINE_ID = "engine.{n}"
ENGINE_MODES = ("flameout", "power_loss", "stuck_throttle")
SURFACE_MODES = ("jam", "hardover", "float", "loss_of_effectiveness")
SPLIT_IDS = ("elevator.left", "elevator.right", "flaps.left", "flaps.right")
FAILURE_MODES: dict[str, tuple[str, ...]] = (
    {ENGINE_ID: ENGINE_MODES}
    | {fid: SURFACE_MODES + (("runaway_trim",) if fid in TRIM_SURFACES else ()) for fid in SURFACE_IDS}
    | {sid: ("jam",) for sid in SPLIT_IDS}
    | {fid: tuple(modes) for fid, modes in INSTRUMENT_MODES.items()}
)
_TYPE = re.compile(r"^(int|float|double)(?:\[([1-9][0-9]*)\])?$")
_PATH = re.compile(r"^[\x21-\x7e]+$")
AUX_NAME = re.compile(r"^[a-z][a-z0-9_]*$")


class Reader:
    """A strict view of one TOML table: every key must be read, every value checked."""

    def __init__(self, data: dict[str, Any], file: str, path: str, used_facts: list[str] | None = None) -> None:
        self.data, self.file, self.path = data, file, path
        self.used_facts = used_facts if used_facts is not None else []
        self._seen: set[str] = set()

    def where(self, key: str | None = None) -> str:
        p = f"{self.path}.{key}" if self.path and key else (key or self.path)
        return f"{self.file}: {p}" if p else self.file

    def fail(self, msg: str, key: str | None = None) -> NoReturn:
        raise XPlaneError(f"{self.where(key)}: {msg}")

    def has(self, key: str) -> bool:
        return key in self.data

    def _resolve(self, key: str, v: Any) -> Any:
        if isinstance(v, str) and v.startswith("fact:"):
            name = v[5:]
            if name not in xfacts.FACTS:
                self.fail(f"no fact {name!r} in xplane/facts.py", key)
            self.used_facts.append(name)
            return xfacts.FACTS[name].value
        return v

    def get(self, key: str, kind: str, *, required: bool = True, default: Any = None) -> Any:
        if key not in self.data:
            if required:
                self.fail("missing", key)
            return default
        self._seen.add(key)
        v = self._resolve(key, self.data[key])
        ok: Callable[[Any], bool] = {
            "str": lambda x: isinstance(x, str),
            "bool": lambda x: isinstance(x, bool),
            "int": lambda x: isinstance(x, int) and not isinstance(x, bool),
            "float": lambda x: isinstance(x, (int, float)) and not isinstance(x, bool),
            "table": lambda x: isinstance(x, dict),
            "str_list": lambda x: isinstance(x, list) and all(isinstance(i, str) for i in x),
            "float_list": lambda x: isinstance(x, list) and all(isinstance(i, (int, float)) and not isinstance(i, bool) for i in x),
            "table_list": lambda x: isinstance(x, list) and all(isinstance(i, dict) for i in x),
        }[kind]
        if not ok(v):
            self.fail(f"must be a {kind.replace('_', ' of ')}, got {v!r}", key)
        return float(v) if kind == "float" else v

    def table(self, key: str, *, required: bool = True) -> Reader | None:
        t = self.get(key, "table", required=required)
        if t is None:
            return None
        return Reader(t, self.file, f"{self.path}.{key}" if self.path else key)

    def tables(self, key: str) -> list[Reader]:
        return [
            Reader(t, self.file, f"{self.path}.{key}[{i}]") for i, t in enumerate(self.get(key, "table_list", required=False, default=[]))
        ]

    def items(self) -> list[tuple[str, Any]]:
        """All (key, value) pairs of a free-keyed table (each marked as read)."""
        self._seen.update(self.data)
        return list(self.data.items())

    def sub(self, key: str) -> Reader:
        v = self.data[key]
        self._seen.add(key)
        if not isinstance(v, dict):
            self.fail(f"must be a table, got {v!r}", key)
        return Reader(v, self.file, f"{self.path}.{key}" if self.path else key)

    def done(self) -> None:
        extra = sorted(set(self.data) - self._seen)
        if extra:
            self.fail(f"unknown key(s) {', '.join(map(repr, extra))}")

    def fact_list(self) -> tuple[str, ...]:
        keys = self.get("facts", "str_list", required=False, default=[])
        for k in keys:
            if k not in xfacts.FACTS:
                self.fail(f"no fact {k!r} in xplane/facts.py", "facts")
        return tuple(dict.fromkeys(list(keys) + self.used_facts))


def check_path(r: Reader, key: str, path: str, *, template: bool = False) -> str:
    probe = path.replace("{n0}", "0").replace("{n}", "1") if template else path
    if not _PATH.match(probe) or len(probe) > 399:
        r.fail(f"{path!r} is not a dataref path (printable ASCII without spaces, at most 399 characters)", key)
    if not template and ("{" in path or "}" in path):
        r.fail(f"{path!r}: placeholders are only allowed in {ENGINE_ID} failures", key)
    return path


# ----------------------------------------------------------------------------------- entries
@dataclass(frozen=True)
class DatarefEntry:
    """One of our names (a signal, a ``{i}`` template, or an auxiliary name) <-> one dataref."""

    name: str
    dataref: str
    type: str
    """"int", "float" or "double" (RREF always carries float32)."""
    length: int | None
    """Array length, None for a scalar."""
    element: int | None
    """The array element this name reads (None: a scalar, a per-engine template, or a whole array)."""
    conversion: Conversion
    writable: bool
    note: str = ""
    facts: tuple[str, ...] = ()

    def path(self, element: int | None = None) -> str:
        """The RREF/DREF path: ``dataref``, or ``dataref[i]`` for an array element."""
        e = self.element if element is None else element
        if e is None:
            return self.dataref
        if self.length is None or not 0 <= e < self.length:
            raise XPlaneError(f"{self.dataref} has no element {e} (length {self.length})")
        return f"{self.dataref}[{e}]"

    def to_si(self, xp: float) -> float:
        return self.conversion.to_si(xp)

    def from_si(self, si: float) -> float:
        return self.conversion.from_si(si)


def parse_type(r: Reader, key: str, text: str) -> tuple[str, int | None]:
    m = _TYPE.match(text)
    if not m:
        r.fail(f"{text!r} is not a type: int, float, double or one of them with [n]", key)
    return m.group(1), (int(m.group(2)) if m.group(2) else None)


def parse_unit(r: Reader, unit: str, si_unit: str | None) -> Conversion:
    if si_unit is not None and unit == si_unit:
        return identity(unit)
    try:
        conv = conversion(unit)
    except XPlaneError as exc:
        r.fail(str(exc), "unit")
    if si_unit is not None and conv.si_unit != si_unit:
        r.fail(f"unit {unit!r} converts to {conv.si_unit!r}, but this is in {si_unit!r}", "unit")
    return conv


def parse_entry(r: Reader, name: str, *, si_unit: str | None, template: bool = False, whole_array_ok: bool = False) -> DatarefEntry:
    dataref = check_path(r, "dataref", r.get("dataref", "str"))
    base, length = parse_type(r, "type", r.get("type", "str"))
    element = r.get("element", "int", required=False)
    conv = parse_unit(r, r.get("unit", "str"), si_unit)
    writable = r.get("writable", "bool")
    note = r.get("note", "str", required=False, default="")
    if template:
        if length is None or element is not None:
            r.fail("a per-engine signal maps to an array dataref, without 'element' (the engine picks it)")
    elif length is not None and element is None and not whole_array_ok:
        r.fail(f"an array dataref ({base}[{length}]) needs 'element'", "element")
    elif element is not None and (length is None or not 0 <= element < length):
        r.fail(f"element {element} is outside the dataref's {length or 'scalar'} length", "element")
    used = r.fact_list()
    r.done()
    return DatarefEntry(name, dataref, base, length, element, conv, writable, note, used)


# ------------------------------------------------------------------------------------- failures
@dataclass(frozen=True)
class FailureMode:
    """How one of our failure modes maps onto X-Plane failure datarefs, or why it cannot."""

    failure: str
    mode: str
    datarefs: tuple[str, ...] = ()
    positive: tuple[str, ...] = ()
    """For ``hardover``: the datarefs for ``direction`` = +1 (and ``negative`` for -1)."""
    negative: tuple[str, ...] = ()
    unsupported: str | None = None
    """"<what X-Plane N cannot do>: <why>", or None when it can."""
    requires: dict[str, tuple[float, str]] = field(default_factory=dict)
    """param -> (the only value X-Plane can carry out, why)."""
    forbids: dict[str, str] = field(default_factory=dict)
    """param -> why X-Plane cannot take it (it does the default)."""
    note: str = ""
    facts: tuple[str, ...] = ()

    def all_datarefs(self) -> tuple[str, ...]:
        return self.datarefs + self.positive + self.negative


def parse_failure_mode(r: Reader, fid: str, mode: str) -> FailureMode:
    template = fid == ENGINE_ID
    kinds = [k for k in ("datarefs", "by_direction", "unsupported") if r.has(k)]
    if len(kinds) != 1:
        r.fail("give exactly one of 'datarefs', 'by_direction' or 'unsupported'")
    datarefs: tuple[str, ...] = ()
    pos: tuple[str, ...] = ()
    neg: tuple[str, ...] = ()
    unsupported = None
    if kinds[0] == "datarefs":
        datarefs = tuple(check_path(r, "datarefs", d, template=template) for d in r.get("datarefs", "str_list"))
        if not datarefs:
            r.fail("an empty list", "datarefs")
    elif kinds[0] == "by_direction":
        if mode != "hardover":
            r.fail("'by_direction' is for hardover only", "by_direction")
        bd = r.table("by_direction")
        assert bd is not None
        pos = tuple(check_path(bd, "positive", d, template=template) for d in bd.get("positive", "str_list"))
        neg = tuple(check_path(bd, "negative", d, template=template) for d in bd.get("negative", "str_list"))
        bd.done()
        if not pos or not neg:
            r.fail("needs datarefs for both directions", "by_direction")
    else:
        unsupported = r.get("unsupported", "str")
        if ":" not in unsupported:
            r.fail("say what X-Plane cannot do and why: '<what>: <reason>'", "unsupported")
    requires: dict[str, tuple[float, str]] = {}
    req = r.table("requires", required=False)
    if req is not None:
        for param, _ in req.items():
            pr = req.sub(param)
            requires[param] = (pr.get("value", "float"), pr.get("reason", "str"))
            pr.done()
        req.done()
    forbids: dict[str, str] = {}
    fb = r.table("forbids", required=False)
    if fb is not None:
        for param, reason in fb.items():
            if not isinstance(reason, str):
                fb.fail("must be a reason (a string)", param)
            forbids[param] = reason
        fb.done()
    note = r.get("note", "str", required=False, default="")
    used = r.fact_list()
    r.done()
    return FailureMode(fid, mode, datarefs, pos, neg, unsupported, requires, forbids, note, used)


# -------------------------------------------------------------------------------------- loading
@dataclass(frozen=True)
class LoadingMapping:
    fuel_tanks: DatarefEntry
    payload: DatarefEntry
    cg_offset: DatarefEntry


def parse_loading(r: Reader) -> LoadingMapping:
    out = []
    for key, si, array in (("fuel_tanks", "kg", True), ("payload", "kg", False), ("cg_offset", "m", False)):
        t = r.table(key)
        assert t is not None
        e = parse_entry(t, key, si_unit=si, whole_array_ok=True)
        if (e.length is not None) != array or e.element is not None:
            t.fail("fuel_tanks is a whole array (no 'element'); payload and cg_offset are scalars")
        if not e.writable:
            t.fail("a loading dataref must be writable", "writable")
        out.append(e)
    r.done()
    return LoadingMapping(*out)


def read_toml(path: str, text: str) -> dict[str, Any]:
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise XPlaneError(f"{path}: not valid TOML: {exc}") from None
