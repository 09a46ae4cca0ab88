"""``ftelab ctl``'s command line, generated from the daemon's command registry.

:func:`build` adds to an ``argparse`` parser one sub-command per command of the registry (by the
rules of :mod:`ftelab.ctl`), and :func:`request` turns a parsed command line back into the
command's name and its wire arguments, in SI.  Nothing here knows a command by its name: a
command declared in the registry appears on ctl's command line as it is declared.
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path

from ftelab.daemon.capabilities import StateSource
from ftelab.daemon.schema import Arg, CommandSpec, Registry
from ftelab.daemon.schema import number_text as _g
from sim_core.units import M_PER_FT, MPS_PER_KT, RAD_PER_DEG

Spec = CommandSpec[StateSource]


class Usage(Exception):
    """A command line that does not make a command (ctl's exit status 2)."""


@dataclass(frozen=True)
class Unit:
    suffix: str
    """In an option's name: ``--tas-kt``."""
    label: str
    si_per_unit: float


FTE_UNITS = {
    "m/s": Unit("kt", "kt", MPS_PER_KT),
    "m": Unit("ft", "ft", M_PER_FT),
    "rad": Unit("deg", "deg", RAD_PER_DEG),
    "rad/s": Unit("dps", "deg/s", RAD_PER_DEG),
}
"""The flight-test engineer's unit for an SI unit: what ctl also takes."""
SI_SUFFIXES = {"m/s": "mps", "m": "m", "rad": "rad", "rad/s": "radps", "s": "s", "kg": "kg", "Hz": "hz"}
"""How a name says its SI unit (``tas_mps``): the base name before it carries the FTE unit instead."""


@dataclass(frozen=True, kw_only=True)
class Way:
    """One way of giving an argument on the command line: positional, or an option in a unit."""

    arg: Arg
    dest: str
    flag: str | None
    unit: str
    si_per_unit: float = 1.0

    @property
    def metavar(self) -> str:
        if self.flag is None or self.arg.kind in ("string", "map"):
            return "FILE" if self.arg.kind == "map" else self.arg.name.upper()
        if self.arg.kind == "mass_map":
            return "NAME=KG"
        return "N" if self.arg.kind == "integer" else (self.unit.upper() if self.unit and self.unit != "%" else "X")


def _base(arg: Arg) -> str:
    suffix = SI_SUFFIXES.get(arg.unit)
    return arg.name[: -len(suffix) - 1] if suffix and arg.name.endswith("_" + suffix) else arg.name


def _option(name: str) -> str:
    return "--" + name.replace("_", "-")


def ways(arg: Arg) -> list[Way]:
    """How ``arg`` is given: its place, or its option in SI and in the FTE unit."""
    if arg.positional:
        return [Way(arg=arg, dest=arg.name, flag=None, unit=arg.unit)]
    out = [Way(arg=arg, dest=arg.name, flag=_option(arg.name), unit=arg.unit)]
    fte = FTE_UNITS.get(arg.unit) if arg.kind == "number" else None
    if fte is not None:
        flag = _option(f"{_base(arg)}_{fte.suffix}")
        out.append(Way(arg=arg, dest=f"{arg.name}__{fte.suffix}", flag=flag, unit=fte.label, si_per_unit=fte.si_per_unit))
    return out


def keys(spec: Spec) -> dict[str, Way]:
    """The ``KEY=VALUE`` keys of a keyvalue command: each optional argument by its name, and in
    the FTE unit (``rate_dps``)."""
    out: dict[str, Way] = {}
    for w in (w for a in spec.args if not a.positional for w in ways(a)):
        assert w.flag is not None
        out[w.flag[2:].replace("-", "_")] = w
    return out


# ---------------------------------------------------------------- help
def describe(w: Way) -> str:
    """The help of one way: meaning, unit, range and default, in the way's unit."""
    a, f = w.arg, w.si_per_unit
    bits = [w.unit] if w.unit else []
    if a.lo is not None or a.hi is not None:
        bits.append(f"{_g(a.lo / f) if a.lo is not None else ''}..{_g(a.hi / f) if a.hi is not None else ''}")
    if a.choices:
        bits.append("|".join(a.choices))
    if isinstance(a.default, (int, float)):
        bits.append(f"default {_g(a.default / f)}")
    elif a.default is not None:
        bits.append(f"default {a.default}")
    if a.ctl_default is not None:
        bits.append(f"ftelab ctl sends {_g(a.ctl_default / f)}")
    return f"{a.help} [{', '.join(bits)}]" if bits else a.help


def _form(spec: Spec) -> str:
    words = list(spec.ctl)
    if len(words) == 2 and words[1].startswith("--"):
        return " ".join(words + [a.name.upper() for a in spec.args])
    words += [w.metavar if a.required else f"[{w.metavar}]" for a in spec.args if a.positional for w in ways(a)]
    return " ".join(words + (["[KEY=VALUE ...]"] if spec.keyvalue else []))


def _given(spec: Spec, a: Arg) -> str:
    """How an argument is written on the command line, every way."""
    if len(spec.ctl) == 2 and spec.ctl[1].startswith("--"):
        return a.name.upper()
    if spec.keyvalue and not a.positional:
        return " | ".join(f"{k}=X" for k, w in keys(spec).items() if w.arg is a)
    out = [w.metavar if w.flag is None else f"{w.flag} {w.metavar}" for w in ways(a)] + _words(spec, a)
    if a.kind == "bool":
        out = [_option(a.name)]
    elif a.kind == "mass_map":
        out.append(f"{_option(_base(a))} {ways(a)[0].metavar}")
    out += [_option(c) for c in _choice_flags(a)]
    return " | ".join(out)


def _words(spec: Spec, a: Arg) -> list[str]:
    """The bool arguments also taken in the place of an optional positional number (``time-scale max``)."""
    if not (a.positional and a.kind in ("number", "integer") and not a.required):
        return []
    return [b.name for b in spec.args if b.kind == "bool"]


def _choice_flags(a: Arg) -> list[str]:
    """The choices of an option also given as flags of their own (``--hold`` for ``--shape hold``)."""
    return [c for c in a.choices if c.isidentifier() and len(c) > 1] if a.kind == "string" and not a.positional else []


def _arg_lines(spec: Spec, indent: int) -> list[str]:
    pad = " " * indent
    out = []
    for a in spec.args:
        given, about = _given(spec, a), describe(ways(a)[0])
        out.append(f"{pad}{given:<36} {about}" if len(given) < 36 else f"{pad}{given}\n{pad}{'':<37}{about}")
    return out


def summary(registry: Registry) -> str:
    """Every command on ctl's command line, with every argument, its unit and range."""
    lines = ["commands (ftelab ctl COMMAND --help for one):", ""]
    for spec in registry.values():
        lines.append(f"  {_form(spec)}")
        lines.append(f"      {spec.help}")
        lines += _arg_lines(spec, 8)
    lines += ["  watch [SIGNAL ...] [--count N] [--rate-hz HZ]", "      print frames of some signals (JSON lines with --json)"]
    lines += ["  raw COMMAND [JSON]", "      any command by name with JSON arguments"]
    return "\n".join(lines)


def _escape(text: str) -> str:
    return text.replace("%", "%%")  # argparse formats help with %


# ---------------------------------------------------------------- parsing values
@dataclass(frozen=True)
class Word:
    """The name of a bool argument given in the place of a positional (``time-scale max``)."""

    name: str


def _scalar(arg: Arg, text: str, words: Sequence[str] = ()) -> float | int | str | Word:
    if text in words:
        return Word(text)
    if arg.kind in ("number", "numbers"):
        return float(text)
    if arg.kind == "integer":
        return int(text)
    return text


def _type(arg: Arg, words: Sequence[str] = ()) -> Callable[[str], float | int | str | Word]:
    def parse(text: str) -> float | int | str | Word:
        try:
            return _scalar(arg, text, words)
        except ValueError:
            kind = "a number" if arg.kind == "number" else "an integer"
            raise argparse.ArgumentTypeError(f"{arg.name} wants {kind}{' or ' + ', '.join(words) if words else ''}, got {text!r}")

    parse.__name__ = arg.kind  # what argparse says in its error
    return parse


def _pair(text: str) -> tuple[str, float]:
    name, sep, value = text.partition("=")
    try:
        if not sep or not name:
            raise ValueError
        return name, float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"wants NAME=KG, got {text!r}") from None


def _map_file(path: str, name: str) -> dict[str, object]:
    """The map in a file: JSON, or TOML with the map at the top or in a [NAME] table."""
    import tomllib

    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise Usage(f"cannot read {path}: {exc}") from None
    try:
        data = json.loads(text) if text.lstrip().startswith("{") else tomllib.loads(text)
    except (json.JSONDecodeError, tomllib.TOMLDecodeError) as exc:
        raise Usage(f"{path} is neither a JSON object nor TOML: {exc}") from None
    if not isinstance(data, dict):
        raise Usage(f"{path} must hold a map")
    inner = data.get(name)
    return inner if isinstance(inner, dict) else data


# ---------------------------------------------------------------- building the parser
class Builder:
    def __init__(self, parser: argparse.ArgumentParser) -> None:
        parser.add_argument("--socket", metavar="PATH", help="daemon socket (default: $FTELAB_SOCKET or the runtime directory)")
        parser.add_argument("--json", action="store_true", help="print the reply as JSON")
        # the same two options after the command name, too (ftelab ctl watch alt_msl_m --json)
        self.common = argparse.ArgumentParser(add_help=False)
        self.common.add_argument("--socket", metavar="PATH", default=argparse.SUPPRESS, help="daemon socket")
        self.common.add_argument("--json", action="store_true", default=argparse.SUPPRESS, help="print JSON")
        self.sub = parser.add_subparsers(dest="ctl_command", metavar="COMMAND", required=True)

    def leaf(
        self,
        name: str,
        help: str,  # noqa: A002 - argparse's word
        sub: "argparse._SubParsersAction[argparse.ArgumentParser] | None" = None,
        *,
        description: str | None = None,
        epilog: str | None = None,
    ) -> argparse.ArgumentParser:
        p = (sub or self.sub).add_parser(
            name, help=_escape(help), description=description or help, epilog=epilog,
            parents=[self.common], formatter_class=argparse.RawDescriptionHelpFormatter if epilog else argparse.HelpFormatter,
        )  # fmt: skip
        p.set_defaults(ctl_spec=name, ctl_alternatives=())
        return p


def build(parser: argparse.ArgumentParser, registry: Registry, *, only: str | None = None) -> Builder:
    """One sub-command of ``parser`` per place of the registry's commands on ctl's command line
    (only the one named ``only``, when it is one: a command line needs no other)."""
    b = Builder(parser)
    entries: dict[str, list[Spec]] = {}
    for spec in registry.values():
        entries.setdefault(spec.ctl[0], []).append(spec)
    if only in entries:
        entries = {only: entries[only]}
    for entry, specs in entries.items():
        if all(len(s.ctl) == 2 and not s.ctl[1].startswith("--") for s in specs):
            group = b.leaf(entry, " | ".join(s.ctl[1] for s in specs))
            actions = group.add_subparsers(dest="ctl_action", metavar="ACTION", required=True)
            for spec in specs:
                _add(b.leaf(spec.ctl[1], spec.help, actions, description=_describe_spec(spec), epilog=_keys_epilog(spec)), spec)
            continue
        primary = [s for s in specs if len(s.ctl) == 1]
        alternatives = [s for s in specs if len(s.ctl) == 2 and s.ctl[1].startswith("--")]
        if len(primary) != 1 or len(primary) + len(alternatives) != len(specs):
            raise ValueError(f"the registry's ctl places of {entry!r} do not make one command line: {[s.ctl for s in specs]}")
        p = b.leaf(entry, primary[0].help, description=_describe_spec(primary[0]), epilog=_keys_epilog(primary[0]))
        _add(p, primary[0], optional=bool(alternatives))
        for alt in alternatives:
            _add_alternative(p, alt)
    return b


def _keys_epilog(spec: Spec) -> str | None:
    """For a keyvalue command: each KEY=VALUE with its unit and range."""
    if not spec.keyvalue:
        return None
    return "\n".join(["parameters (KEY=VALUE):", *(f"  {k + '=X':<24} {describe(w)}" for k, w in keys(spec).items())])


def _describe_spec(spec: Spec) -> str:
    needs = f", needs the source's {spec.needs.name} capability" if spec.needs.name else ""
    return f"{spec.help} ({spec.role}{needs})"


def _add(p: argparse.ArgumentParser, spec: Spec, *, optional: bool = False) -> None:
    p.set_defaults(ctl_spec=spec.name)
    for arg in spec.args:
        if spec.keyvalue and not arg.positional and arg.kind != "bool":  # a flag is a flag, KEY=true too
            continue
        ws = ways(arg)
        if arg.positional:
            words = _words(spec, arg)
            about = describe(ws[0]) + (f"; or {' or '.join(words)}" if words else "")
            nargs = "?" if optional or not arg.required else None
            p.add_argument(
                arg.name, nargs=nargs, type=_type(arg, words), metavar=ws[0].metavar, help=_escape(about),
                choices=arg.choices or None,
            )  # fmt: skip
        elif arg.kind == "bool":
            p.add_argument(_option(arg.name), dest=arg.name, action="store_const", const=True, help=_escape(arg.help))
        elif arg.kind == "mass_map":
            p.add_argument(*dict.fromkeys([_option(arg.name), _option(_base(arg))]), dest=arg.name, action="append", type=_pair,
                           metavar=ws[0].metavar, help=_escape(f"{describe(ws[0])}; repeatable"))  # fmt: skip
        else:
            choice_flags = _choice_flags(arg)
            g = p.add_mutually_exclusive_group(required=arg.required) if len(ws) > 1 or choice_flags else p
            for w in ws:
                assert w.flag is not None
                g.add_argument(
                    w.flag, dest=w.dest, type=_type(arg), choices=arg.choices or None,
                    nargs="+" if arg.kind in ("numbers", "strings") else None,
                    metavar=w.metavar, help=_escape(describe(w)), required=arg.required and g is p,
                )  # fmt: skip
            for c in choice_flags:
                g.add_argument(_option(c), dest=arg.name, action="store_const", const=c, help=_escape(f"{arg.name} {c}"))
    if spec.keyvalue:
        p.add_argument("params", nargs="*", metavar="KEY=VALUE", help=_escape(f"the optional arguments: {', '.join(keys(spec))}"))


def _add_alternative(p: argparse.ArgumentParser, spec: Spec) -> None:
    """A form of the command chosen by an option (``weather --preset NAME``)."""
    flag = spec.ctl[1]
    dest = f"alt__{spec.name}"
    if len(spec.args) > 1:
        raise ValueError(f"{spec.name}: a form chosen by {flag} takes at most one argument")
    if spec.args:
        p.add_argument(flag, dest=dest, metavar=spec.args[0].name.upper(), help=_escape(f"{spec.help} ({spec.name})"))
    else:
        p.add_argument(flag, dest=dest, action="store_const", const=True, help=_escape(f"{spec.help} ({spec.name})"))
    p.set_defaults(ctl_alternatives=(*p.get_default("ctl_alternatives"), spec.name))


# ---------------------------------------------------------------- the request
def _values(a: argparse.Namespace, spec: Spec) -> dict[str, object]:
    out: dict[str, object] = {}
    for arg in spec.args:
        if spec.keyvalue and not arg.positional and arg.kind != "bool":
            continue
        for w in ways(arg):
            v = getattr(a, w.dest, None)
            if v is None:
                continue
            if isinstance(v, Word):
                out[v.name] = True
            elif arg.kind == "map":
                out[arg.name] = _map_file(str(v), arg.name)
            elif arg.kind == "mass_map":
                out[arg.name] = dict(v)
            elif arg.kind == "numbers":
                out[arg.name] = [x * w.si_per_unit for x in v]
            elif isinstance(v, float):
                out[arg.name] = v * w.si_per_unit
            else:
                out[arg.name] = v
    if spec.keyvalue:
        out.update(_keyvalues(spec, list(getattr(a, "params", []))))
    return out


def _keyvalues(spec: Spec, words: list[str]) -> dict[str, object]:
    known = keys(spec)
    out: dict[str, object] = {}
    for item in words:
        key, sep, text = item.partition("=")
        if not sep or not key:
            raise Usage(f"{spec.ctl[0]} parameters are KEY=VALUE, got {item!r}")
        w = known.get(key)
        if w is None:
            raise Usage(f"{spec.ctl[0]}: no parameter {key!r}; parameters: {', '.join(known)}")
        if w.arg.kind == "bool":
            if text.lower() not in _BOOLS:
                raise Usage(f"{spec.ctl[0]}: {key} wants true or false, got {text!r}")
            out[w.arg.name] = _BOOLS[text.lower()]
            continue
        try:
            v = _scalar(w.arg, text)
        except ValueError:
            raise Usage(f"{spec.ctl[0]}: {key} wants a number, got {text!r}") from None
        out[w.arg.name] = v * w.si_per_unit if isinstance(v, float) else v
    return out


_BOOLS = {"true": True, "yes": True, "1": True, "false": False, "no": False, "0": False}


def request(a: argparse.Namespace, registry: Registry) -> tuple[str, dict[str, object]]:
    """The command and its wire arguments (SI) for a parsed command line."""
    spec = registry[a.ctl_spec]
    values = _values(a, spec)
    chosen = [registry[n] for n in a.ctl_alternatives if getattr(a, f"alt__{n}", None) is not None]
    forms = " | ".join(_form(s) for s in [spec, *(registry[n] for n in a.ctl_alternatives)])
    if chosen:
        if values or len(chosen) > 1:
            raise Usage(f"give one of: {forms}")
        alt = chosen[0]
        v = getattr(a, f"alt__{alt.name}")
        return alt.name, ({alt.args[0].name: v} if alt.args else {})
    missing = [arg.name for arg in spec.args if arg.required and arg.name not in values]
    if missing:
        raise Usage(f"give {forms}" if a.ctl_alternatives else f"{spec.ctl[0]} needs {', '.join(missing)}")
    for arg in spec.args:
        if arg.name not in values and arg.ctl_default is not None:
            values[arg.name] = int(arg.ctl_default) if arg.kind == "integer" else arg.ctl_default
    return spec.name, values
