"""Write TOML (the subset the weather presets need: tables, arrays of tables, strings, booleans,
integers, finite floats and flat arrays of those), the inverse of ``tomllib`` for it: what this
writes, ``tomllib.loads`` reads back equal, floats to the last bit (their shortest ``repr``).
TOML 1.0.0 (https://toml.io/en/v1.0.0): bare keys are ``A-Za-z0-9_-``, basic strings escape
``"``, ``\\`` and the control characters."""

from __future__ import annotations

import math
import re
from typing import Mapping, TypeGuard

from sim_core.errors import SimError
from sim_core.tomlread import TomlValue

_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def dump_toml(data: Mapping[str, TomlValue], error: type[SimError]) -> str:
    """The TOML document of ``data``; a value TOML cannot hold (a non-finite float) is an ``error``."""
    lines: list[str] = []
    _emit(lines, [], data, "", error)
    return "\n".join(lines).lstrip("\n") + "\n"


def _key(k: str) -> str:
    return k if _BARE_KEY.match(k) else _string(k)


def _string(s: str) -> str:
    out = ['"']
    for ch in s:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ch < " " or ch == "\x7f":
            out.append(f"\\u{ord(ch):04x}")
        else:
            out.append(ch)
    return "".join(out) + '"'


def _value(v: TomlValue, error: type[SimError]) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if not math.isfinite(v):
            raise error(f"cannot write the non-finite number {v!r}")
        return repr(v)  # shortest repr: parses back to the same double
    if isinstance(v, str):
        return _string(v)
    if isinstance(v, list):
        return "[" + ", ".join(_value(x, error) for x in v) + "]"
    raise error(f"cannot write a {type(v).__name__} to TOML")


def _is_table_array(v: TomlValue) -> TypeGuard[list[dict[str, TomlValue]]]:
    return isinstance(v, list) and bool(v) and all(isinstance(x, dict) for x in v)


def _emit(lines: list[str], path: list[str], table: Mapping[str, TomlValue], header: str, error: type[SimError]) -> None:
    if path:
        lines.append("")
        lines.append(header.format(".".join(_key(p) for p in path)))
    for k, v in table.items():
        if not isinstance(v, dict) and not _is_table_array(v):
            lines.append(f"{_key(k)} = {_value(v, error)}")
    for k, v in table.items():
        if isinstance(v, dict):
            _emit(lines, path + [k], v, "[{}]", error)
    for k, v in table.items():
        if _is_table_array(v):
            for item in v:
                _emit(lines, path + [k], item, "[[{}]]", error)
