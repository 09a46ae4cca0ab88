"""The daemon's commands: one registry of names, argument schemas, roles and handlers.

Every command is declared with :func:`command`; the catalogue lists them (with their argument
schemas, so a console can build its forms), the session layer validates arguments against the
schema before the handler runs, and a handler either returns a result or raises
:class:`CommandError`, having changed nothing.  Later features (failures, weather) add their
commands here the same way; nothing else changes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Callable

from ftelab import wire

if TYPE_CHECKING:
    from ftelab.daemon.app import Daemon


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
    kind: str  # number | integer | string | bool | mass_map | numbers | map
    help: str
    required: bool = False
    lo: float | None = None
    hi: float | None = None
    choices: tuple[str, ...] = ()

    def describe(self) -> dict[str, Any]:
        d: dict[str, Any] = {"name": self.name, "kind": self.kind, "help": self.help, "required": self.required}
        if self.lo is not None:
            d["min"] = self.lo
        if self.hi is not None:
            d["max"] = self.hi
        if self.choices:
            d["choices"] = list(self.choices)
        return d


@dataclass(frozen=True)
class CommandSpec:
    name: str
    help: str
    args: tuple[Arg, ...]
    role: str
    needs: str | None
    handler: Callable[["Daemon", dict[str, Any]], dict[str, Any]] = field(repr=False)

    def describe(self) -> dict[str, Any]:
        d: dict[str, Any] = {"name": self.name, "help": self.help, "role": self.role, "args": [a.describe() for a in self.args]}
        if self.needs is not None:
            d["needs"] = self.needs
        return d


REGISTRY: dict[str, CommandSpec] = {}


def command(
    name: str, help: str, *args: Arg, role: str = "instructor", needs: str | None = None
) -> Callable[[Callable[..., dict[str, Any]]], Callable[..., dict[str, Any]]]:
    """Register a command handler ``fn(daemon, args) -> result``."""

    def register(fn: Callable[..., dict[str, Any]]) -> Callable[..., dict[str, Any]]:
        if name in REGISTRY:
            raise ValueError(f"command {name!r} registered twice")
        REGISTRY[name] = CommandSpec(name, help, tuple(args), role, needs, fn)
        return fn

    return register


def _number(name: str, v: Any, a: Arg) -> float:
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise CommandError(wire.BAD_ARGS, f"{name} must be a finite number, got {v!r}")
    x = float(v)
    if a.lo is not None and x < a.lo:
        raise CommandError(wire.BAD_ARGS, f"{name} must be >= {a.lo:g}, got {x:g}")
    if a.hi is not None and x > a.hi:
        raise CommandError(wire.BAD_ARGS, f"{name} must be <= {a.hi:g}, got {x:g}")
    return x


def _string_keyed(v: Any, depth: int = 0) -> bool:
    """A map whose maps (at any depth, through lists) have only string keys."""
    if depth > 8:
        return False
    if isinstance(v, dict):
        return all(isinstance(k, str) and _string_keyed(x, depth + 1) for k, x in v.items())
    if isinstance(v, list):
        return all(_string_keyed(x, depth + 1) for x in v)
    return True


def validate(spec: CommandSpec, raw: dict[str, Any]) -> dict[str, Any]:
    """Check ``raw`` against the command's schema; returns the typed arguments."""
    known = {a.name: a for a in spec.args}
    unknown = sorted(set(raw) - set(known))
    if unknown:
        raise CommandError(wire.BAD_ARGS, f"{spec.name}: unknown argument(s) {', '.join(unknown)}; it takes {', '.join(known) or 'none'}")
    out: dict[str, Any] = {}
    for a in spec.args:
        if a.name not in raw:
            if a.required:
                raise CommandError(wire.BAD_ARGS, f"{spec.name}: missing argument {a.name} ({a.help})")
            continue
        v = raw[a.name]
        label = f"{spec.name}: {a.name}"
        if a.kind == "number":
            out[a.name] = _number(label, v, a)
        elif a.kind == "integer":
            if isinstance(v, bool) or not isinstance(v, int):
                raise CommandError(wire.BAD_ARGS, f"{label} must be an integer, got {v!r}")
            out[a.name] = int(_number(label, v, a))
        elif a.kind == "string":
            if not isinstance(v, str) or not v.strip() or len(v) > 200:
                raise CommandError(wire.BAD_ARGS, f"{label} must be a non-empty string of at most 200 characters")
            if a.choices and v not in a.choices:
                raise CommandError(wire.BAD_ARGS, f"{label} must be one of {', '.join(a.choices)}, got {v!r}")
            out[a.name] = v
        elif a.kind == "bool":
            if not isinstance(v, bool):
                raise CommandError(wire.BAD_ARGS, f"{label} must be true or false, got {v!r}")
            out[a.name] = v
        elif a.kind == "mass_map":
            if not isinstance(v, dict) or not all(isinstance(k, str) for k in v):
                raise CommandError(wire.BAD_ARGS, f"{label} must be a map of name -> kg")
            out[a.name] = {k: _number(f"{label}.{k}", x, Arg(k, "number", "", lo=0.0)) for k, x in v.items()}
        elif a.kind == "map":
            if not _string_keyed(v):
                raise CommandError(wire.BAD_ARGS, f"{label} must be a map (name -> value) whose maps all have string keys")
            out[a.name] = v
        elif a.kind == "numbers":
            vals = v if isinstance(v, list) else [v]
            if not vals or len(vals) > 16:
                raise CommandError(wire.BAD_ARGS, f"{label} must be a number or a list of 1..16 numbers")
            out[a.name] = [_number(label, x, a) for x in vals]
        else:  # pragma: no cover - a registry mistake
            raise AssertionError(a.kind)
    return out


def run(daemon: "Daemon", name: str, raw_args: dict[str, Any], role: str) -> dict[str, Any]:
    """Validate and execute one command; raises :class:`CommandError`."""
    spec = REGISTRY.get(name)
    if spec is None:
        raise CommandError(wire.UNKNOWN_COMMAND, f"no command {name!r}; commands: {', '.join(sorted(REGISTRY))}")
    if spec.role == "instructor" and role != "instructor":
        raise CommandError(wire.FORBIDDEN, f"{name} needs the instructor role; this connection is an observer (read-only)")
    if spec.needs is not None and spec.needs not in daemon.source.capabilities:
        raise CommandError(wire.UNAVAILABLE, f"{name} is not available with the {daemon.source.kind} source")
    args = validate(spec, raw_args)
    return spec.handler(daemon, args)


def catalogue_entries() -> list[dict[str, Any]]:
    return [REGISTRY[n].describe() for n in sorted(REGISTRY)]


# The handlers live in ftelab.daemon.handlers (imported by the daemon), grouped by concern.
