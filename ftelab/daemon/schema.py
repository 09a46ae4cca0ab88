"""How a command is declared: its arguments' schemas, its role, the capability it needs.

A :class:`CommandSpec` says everything a client needs to call a command: its arguments (kind,
SI unit, range, choices, default), the role it needs and the source capability it needs.  The
registry of every command is :mod:`ftelab.daemon.commands`; the catalogue sends the specs to
clients (a console builds its forms from them), ``ftelab ctl`` builds its command line from them,
and :func:`validate` checks a command's arguments against its spec before the handler runs,
giving the handler an :class:`Args` whose values have the types the spec says.

Nothing here imports the engine: ``ftelab ctl`` imports the registry to build its parser.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import KW_ONLY, dataclass, replace
from typing import Generic, Literal

from ftelab import wire
from ftelab.daemon.capabilities import ANY_SOURCE, Capability, S_co, StateSource, WireMap

Kind = Literal["number", "integer", "string", "bool", "mass_map", "numbers", "map", "strings"]
Role = Literal["observer", "instructor"]
Value = float | int | str | bool | dict[str, float] | list[float] | dict[str, object] | list[str]
"""A validated argument's value (the Python type of each kind)."""

MAX_STRING = 200
MAX_NUMBERS = 16
MAX_STRINGS = 512
"""The most names a ``strings`` argument takes (a recording's channels: every signal of the widest aircraft)."""


def number_text(x: float) -> str:
    """A number for people: an integer as such (1000000, not 1e+06), else 6 significant digits."""
    return str(int(x)) if x == int(x) and abs(x) < 1e12 else f"{x:.6g}"


class CommandError(Exception):
    """A command refused: an error code of :mod:`ftelab.wire` and a message for people."""

    def __init__(self, code: str, message: str) -> None:
        super().__init__(message)
        self.code = code
        self.message = message


@dataclass(frozen=True)
class Arg:
    """One argument of a command."""

    name: str
    kind: Kind
    help: str
    _: KW_ONLY
    required: bool = False
    lo: float | None = None
    hi: float | None = None
    choices: tuple[str, ...] = ()
    unit: str = ""
    """The SI unit of a number (``m``, ``m/s``, ``rad``, ``rad/s``, ``s``, ``kg``, ``Hz``, ``%``);
    empty for a pure number or a non-number."""
    default: float | str | None = None
    """What the command takes when the argument is not given (documented; ``None``: nothing)."""
    positional: bool = False
    """``ftelab ctl`` takes it in order on the command line rather than as an ``--option``."""
    ctl_default: float | None = None
    """What ``ftelab ctl`` sends when the option is not given (a terminal's screenful of events
    rather than the daemon's own default)."""
    max_chars: int = MAX_STRING
    """The longest a string may be (a note is longer than a name)."""

    def describe(self) -> WireMap:
        d: WireMap = {"name": self.name, "kind": self.kind, "help": self.help, "required": self.required}
        if self.unit:
            d["unit"] = self.unit
        if self.lo is not None:
            d["min"] = self.lo
        if self.hi is not None:
            d["max"] = self.hi
        if self.choices:
            d["choices"] = list(self.choices)
        if self.default is not None:
            d["default"] = self.default
        if self.max_chars != MAX_STRING:
            d["max_chars"] = self.max_chars
        return d


@dataclass(frozen=True, kw_only=True)
class CommandSpec(Generic[S_co]):
    """A command: name, help, arguments, the role it needs and the source capability it needs."""

    name: str
    help: str
    args: tuple[Arg, ...]
    role: Role
    needs: Capability[S_co]
    ctl: tuple[str, ...]
    """Where it sits on ``ftelab ctl``'s command line: ``("trim",)``; ``("snapshot", "save")``
    for an action of a group; ``("weather", "--preset")`` for a form of another command chosen
    by an option that takes the command's one argument (or none)."""
    keyvalue: bool = False
    """``ftelab ctl`` takes the optional arguments as ``KEY=VALUE`` words (``fail``)."""

    def describe(self) -> WireMap:
        d: WireMap = {"name": self.name, "help": self.help, "role": self.role, "args": [a.describe() for a in self.args]}
        if self.needs is not ANY_SOURCE:
            d["needs"] = self.needs.name
        return d

    def arg(self, name: str) -> Arg:
        for a in self.args:
            if a.name == name:
                return a
        raise KeyError(f"{self.name} has no argument {name!r}")


class Registry(dict[str, CommandSpec[StateSource]]):
    """Commands by name, in the order they were declared."""

    def command(
        self,
        name: str,
        help: str,  # noqa: A002 - the catalogue's word
        *args: Arg,
        needs: Capability[S_co],
        role: Role = "instructor",
        ctl: tuple[str, ...] | None = None,
        keyvalue: bool = False,
    ) -> CommandSpec[S_co]:
        """Declare a command; returns its spec (to bind its handler to)."""
        if name in self:
            raise ValueError(f"command {name!r} declared twice")
        if len({a.name for a in args}) != len(args):
            raise ValueError(f"command {name!r} has two arguments of one name")
        spec = CommandSpec(
            name=name, help=help, args=tuple(args), role=role, needs=needs, ctl=ctl or (name.replace("_", "-"),), keyvalue=keyvalue
        )
        self[name] = spec
        return spec


# ================================================================ validated arguments
class Args:
    """A command's arguments, validated against its spec: typed accessors by kind.  An optional
    argument not given reads as its spec's default; asking for one without a default, or for
    an argument of another kind, is a mistake of the handler (``KeyError``)."""

    def __init__(self, spec: CommandSpec[StateSource]) -> None:
        self._spec = spec
        self._given: dict[str, Value] = {}
        self._numbers: dict[str, float] = {}
        self._integers: dict[str, int] = {}
        self._strings: dict[str, str] = {}
        self._flags: dict[str, bool] = {}
        self._masses: dict[str, dict[str, float]] = {}
        self._lists: dict[str, list[float]] = {}
        self._maps: dict[str, dict[str, object]] = {}
        self._names: dict[str, list[str]] = {}

    def __contains__(self, name: str) -> bool:
        return name in self._given

    def __bool__(self) -> bool:
        return bool(self._given)

    def given(self) -> dict[str, Value]:
        """The arguments the client gave (validated), by name."""
        return dict(self._given)

    def _default(self, name: str) -> float | str:
        d = self._spec.arg(name).default
        if d is None:
            raise KeyError(f"{self._spec.name}: {name} was not given and has no default")
        return d

    def number(self, name: str) -> float:
        if name in self._numbers:
            return self._numbers[name]
        d = self._default(name)
        if isinstance(d, str):
            raise KeyError(f"{self._spec.name}: {name} is not a number")
        return float(d)

    def get_number(self, name: str) -> float | None:
        self._spec.arg(name)
        return self._numbers.get(name)

    def integer(self, name: str) -> int:
        if name in self._integers:
            return self._integers[name]
        d = self._default(name)
        if isinstance(d, str):
            raise KeyError(f"{self._spec.name}: {name} is not an integer")
        return int(d)

    def string(self, name: str) -> str:
        if name in self._strings:
            return self._strings[name]
        return str(self._default(name))

    def get_string(self, name: str) -> str | None:
        self._spec.arg(name)
        return self._strings.get(name)

    def flag(self, name: str) -> bool:
        """A bool argument (false when not given)."""
        self._spec.arg(name)
        return self._flags.get(name, False)

    def masses(self, name: str) -> dict[str, float] | None:
        self._spec.arg(name)
        return self._masses.get(name)

    def numbers(self, name: str) -> list[float] | None:
        self._spec.arg(name)
        return self._lists.get(name)

    def names(self, name: str) -> list[str] | None:
        """A ``strings`` argument (``None`` when not given)."""
        self._spec.arg(name)
        return self._names.get(name)

    def mapping(self, name: str) -> dict[str, object]:
        return self._maps[name]

    def _take(self, a: Arg, v: object) -> None:
        """Check one given value against its argument's schema and keep it."""
        label = f"{self._spec.name}: {a.name}"
        value: Value
        if a.kind == "number":
            value = self._numbers[a.name] = _number(label, v, a)
        elif a.kind == "integer":
            if isinstance(v, bool) or not isinstance(v, int):
                raise CommandError(wire.BAD_ARGS, f"{label} must be an integer, got {v!r}")
            _number(label, v, a)
            value = self._integers[a.name] = v
        elif a.kind == "string":
            if not isinstance(v, str) or not v.strip() or len(v) > a.max_chars:
                raise CommandError(wire.BAD_ARGS, f"{label} must be a non-empty string of at most {a.max_chars} characters")
            if a.choices and v not in a.choices:
                raise CommandError(wire.BAD_ARGS, f"{label} must be one of {', '.join(a.choices)}, got {v!r}")
            value = self._strings[a.name] = v
        elif a.kind == "bool":
            if not isinstance(v, bool):
                raise CommandError(wire.BAD_ARGS, f"{label} must be true or false, got {v!r}")
            value = self._flags[a.name] = v
        elif a.kind == "mass_map":
            if not isinstance(v, dict) or not all(isinstance(k, str) for k in v):
                raise CommandError(wire.BAD_ARGS, f"{label} must be a map of name -> kg")
            kg = a if a.lo is not None else replace(a, lo=0.0)  # a mass is never negative
            value = self._masses[a.name] = {k: _number(f"{label}.{k}", x, kg) for k, x in v.items()}
        elif a.kind == "strings":
            if (
                not isinstance(v, list)
                or not v
                or len(v) > MAX_STRINGS
                or not all(isinstance(x, str) and x and len(x) <= MAX_STRING for x in v)
            ):
                raise CommandError(wire.BAD_ARGS, f"{label} must be a list of 1..{MAX_STRINGS} non-empty names")
            value = self._names[a.name] = list(v)
        elif a.kind == "map":
            if not isinstance(v, dict) or not _string_keyed(v):
                raise CommandError(wire.BAD_ARGS, f"{label} must be a map (name -> value) whose maps all have string keys")
            value = self._maps[a.name] = dict(v)
        else:  # numbers
            vals = v if isinstance(v, list) else [v]
            if not vals or len(vals) > MAX_NUMBERS:
                raise CommandError(wire.BAD_ARGS, f"{label} must be a number or a list of 1..{MAX_NUMBERS} numbers")
            value = self._lists[a.name] = [_number(label, x, a) for x in vals]
        self._given[a.name] = value


def _number(label: str, v: object, a: Arg) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise CommandError(wire.BAD_ARGS, f"{label} must be a finite number, got {v!r}")
    x = float(v)
    if a.lo is not None and x < a.lo:
        raise CommandError(wire.BAD_ARGS, f"{label} must be >= {a.lo:g}, got {x:g}")
    if a.hi is not None and x > a.hi:
        raise CommandError(wire.BAD_ARGS, f"{label} must be <= {a.hi:g}, got {x:g}")
    return x


def _string_keyed(v: object, depth: int = 0) -> bool:
    """A value whose maps (at any depth, through lists) have only string keys."""
    if depth > 8:
        return False
    if isinstance(v, dict):
        return all(isinstance(k, str) and _string_keyed(x, depth + 1) for k, x in v.items())
    if isinstance(v, list):
        return all(_string_keyed(x, depth + 1) for x in v)
    return True


def validate(spec: CommandSpec[StateSource], raw: Mapping[str, object]) -> Args:
    """Check ``raw`` against the command's schema; raises :class:`CommandError` (``bad_args``)."""
    known = {a.name for a in spec.args}
    unknown = sorted(set(raw) - known)
    if unknown:
        raise CommandError(wire.BAD_ARGS, f"{spec.name}: unknown argument(s) {', '.join(unknown)}; it takes {', '.join(known) or 'none'}")
    out = Args(spec)
    for a in spec.args:
        if a.name in raw:
            out._take(a, raw[a.name])
        elif a.required:
            raise CommandError(wire.BAD_ARGS, f"{spec.name}: missing argument {a.name} ({a.help})")
    return out
