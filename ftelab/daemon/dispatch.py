"""Running a command: its spec's checks, then its handler with what the handler needs.

A handler is bound to its spec (:mod:`ftelab.daemon.commands`) with :func:`on_source` (it gets
the source seen through the command's capability) or :func:`on_desk` (it gets a
:class:`~ftelab.daemon.context.Desk`, typed by the narrow view it declares).  :func:`run` refuses,
changing nothing, an unknown command (``unknown_command``), an observer's changing command
(``forbidden``), a source without the capability the command needs (``unavailable``) and bad
arguments (``bad_args``), in that order; then the handler runs.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from typing import Protocol

from ftelab import wire
from ftelab.daemon.capabilities import StateSource, T_source, WireMap
from ftelab.daemon.context import Desk
from ftelab.daemon.schema import Args, CommandError, CommandSpec, Registry, Role, validate
from sim_core.errors import SimError


class Bound(Protocol):
    def __call__(self, desk: Desk[StateSource], raw: Mapping[str, object]) -> WireMap: ...


HANDLERS: dict[str, Bound] = {}


@contextmanager
def refusing(code: str, error: type[SimError] = SimError) -> Iterator[None]:
    """The engine's refusal (``error``, having changed nothing) as the command's, with ``code``."""
    try:
        yield
    except error as exc:
        raise CommandError(code, str(exc)) from None


def unavailable(spec: CommandSpec[StateSource], source: StateSource) -> CommandError:
    why = source.reasons.get(spec.needs.name)
    return CommandError(wire.UNAVAILABLE, f"{spec.name} is not available with the {source.kind} source" + (f": {why}" if why else ""))


def _bind(spec: CommandSpec[T_source], call: Callable[[Desk[T_source], Args], WireMap]) -> None:
    if spec.name in HANDLERS:
        raise ValueError(f"command {spec.name!r} has two handlers")

    def bound(desk: Desk[StateSource], raw: Mapping[str, object]) -> WireMap:
        source = spec.needs.of(desk.source)
        if source is None:
            raise unavailable(spec, desk.source)
        return call(desk.on(source), validate(spec, raw))

    HANDLERS[spec.name] = bound


def on_desk(
    spec: CommandSpec[T_source],
) -> Callable[[Callable[[Desk[T_source], Args], WireMap]], Callable[[Desk[T_source], Args], WireMap]]:
    """Bind a handler ``fn(view, args)`` that takes part of the desk (a view of
    :mod:`ftelab.daemon.context`)."""

    def register(fn: Callable[[Desk[T_source], Args], WireMap]) -> Callable[[Desk[T_source], Args], WireMap]:
        _bind(spec, fn)
        return fn

    return register


def on_source(spec: CommandSpec[T_source]) -> Callable[[Callable[[T_source, Args], WireMap]], Callable[[T_source, Args], WireMap]]:
    """Bind a handler ``fn(source, args)`` that needs only the source (as its capability)."""

    def register(fn: Callable[[T_source, Args], WireMap]) -> Callable[[T_source, Args], WireMap]:
        _bind(spec, lambda desk, args: fn(desk.source, args))
        return fn

    return register


def run(registry: Registry, desk: Desk[StateSource], name: str, *, args: Mapping[str, object], role: Role) -> WireMap:
    """Check and execute one command; raises :class:`CommandError`."""
    spec = registry.get(name)
    if spec is None:
        raise CommandError(wire.UNKNOWN_COMMAND, f"no command {name!r}; commands: {', '.join(sorted(registry))}")
    if spec.role == "instructor" and role != "instructor":
        raise CommandError(wire.FORBIDDEN, f"{name} needs the instructor role; this connection is an observer (read-only)")
    return HANDLERS[name](desk, args)
