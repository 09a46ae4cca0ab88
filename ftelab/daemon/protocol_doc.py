"""The commands of ``docs/protocol.md``, written from the command registry.

``python -m ftelab.daemon.protocol_doc`` prints the section; ``docs/protocol.md`` holds it between
the markers below, and a test checks that it is what the registry says.
"""

from __future__ import annotations

from ftelab.daemon.commands import REGISTRY
from ftelab.daemon.schema import Arg, Registry
from ftelab.daemon.schema import number_text as _g

BEGIN = "<!-- the commands: written from ftelab/daemon/commands.py by python -m ftelab.daemon.protocol_doc -->"
END = "<!-- end of the commands -->"


def _range(a: Arg) -> str:
    if a.choices:
        return ", ".join(a.choices)
    if a.lo is None and a.hi is None:
        return ""
    return f"{_g(a.lo) if a.lo is not None else ''}..{_g(a.hi) if a.hi is not None else ''}"


def _default(a: Arg) -> str:
    if a.default is None:
        return ""
    return _g(a.default) if isinstance(a.default, (int, float)) else str(a.default)


def commands_markdown(registry: Registry = REGISTRY) -> str:
    out = [BEGIN, ""]
    for name in sorted(registry):
        spec = registry[name]
        needs = f", needs {spec.needs.name}" if spec.needs.name else ""
        out += [f"### `{name}` ({spec.role}{needs})", "", f"{spec.help[0].upper()}{spec.help[1:]}.", ""]
        if spec.args:
            out += ["| argument | type | unit | required | range | default | meaning |", "|---|---|---|---|---|---|---|"]
            out += [
                f"| `{a.name}` | {a.kind} | {a.unit} | {'yes' if a.required else 'no'} | {_range(a)} | {_default(a)} | {a.help} |"
                for a in spec.args
            ]
            out.append("")
    return "\n".join([*out, END])


if __name__ == "__main__":
    print(commands_markdown())
