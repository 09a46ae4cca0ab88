"""The daemon's command registry, its handlers and the capabilities of the sources (in-process)."""

from __future__ import annotations

import subprocess
import sys

import pytest

from ftelab.daemon import capabilities as cap
from ftelab.daemon import commands
from ftelab.daemon.commands import REGISTRY
from ftelab.daemon.schema import Arg, CommandError, Registry, validate
from tests.helpers import ROOT


def test_every_command_has_one_handler() -> None:
    """Oracle: the registry's contract (ftelab/daemon/commands.py): every declared command is bound
    to a handler, and no handler is bound to a command that is not declared."""
    from ftelab.daemon import handlers  # noqa: F401 - binds the handlers
    from ftelab.daemon.dispatch import HANDLERS

    assert set(HANDLERS) == set(REGISTRY)


def test_the_vocabulary_is_the_engines() -> None:
    """Oracle: an independent source, the engine's own vocabulary: the registry's copies of the test
    inputs' controls and shapes, the failure triggers' crossing signals and the surfaces are
    sim_core's."""
    from sim_core.aircraft.model import SURFACES
    from sim_core.failures.catalogue import CROSSING_SIGNALS
    from sim_core.scenario import CONTROLS, SHAPES

    assert commands.INPUT_CONTROLS == tuple(CONTROLS) and commands.INPUT_SHAPES == tuple(SHAPES)
    assert commands.CROSSING_SIGNALS == tuple(CROSSING_SIGNALS)
    assert commands.SURFACES == tuple(SURFACES)


@pytest.mark.live  # a fresh interpreter in a subprocess
def test_the_registry_does_not_load_the_engine() -> None:
    """Oracle: ftelab ctl builds its parser from the registry: importing it (and ctl) in a fresh
    interpreter loads neither numpy, numba, scipy nor the engine."""
    code = "import ftelab.ctl, ftelab.ctlargs, ftelab.daemon.commands, sys; print(sorted(m for m in sys.modules if m.split('.')[0] in {'numpy', 'numba', 'scipy'} or m.startswith('sim_core.simulation')))"  # noqa: E501
    out = subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=True).stdout.strip()
    assert out == "[]"


def test_validation_refuses_what_the_schema_says() -> None:
    """Oracle: docs/protocol.md's argument kinds: a finite number within its range, an integer
    that is not a bool, a string among its choices, a map of name -> kg >= 0; anything else is
    bad_args, and an argument not declared too."""
    reg = Registry()
    spec = reg.command(
        "x", "a test command",
        Arg("v", "number", "", lo=0.0, hi=1.0), Arg("n", "integer", ""), Arg("s", "string", "", choices=("a", "b")),
        Arg("m", "mass_map", ""), Arg("f", "bool", ""), Arg("r", "number", "", required=True),
        needs=cap.ANY_SOURCE,
    )  # fmt: skip
    ok = validate(spec, {"v": 0.5, "n": 3, "s": "a", "m": {"tank": 2}, "f": True, "r": -1})
    assert (ok.number("v"), ok.integer("n"), ok.string("s"), ok.masses("m"), ok.flag("f"), ok.number("r")) == (
        0.5, 3, "a", {"tank": 2.0}, True, -1.0,
    )  # fmt: skip
    for bad in ({"v": 1.5}, {"v": float("nan")}, {"n": True}, {"n": 1.5}, {"s": "c"}, {"m": {"tank": -1}}, {"f": 1}, {"w": 1}, {}):
        raw = {"r": 0.0, **bad} if bad else {}
        with pytest.raises(CommandError) as err:
            validate(spec, raw)
        assert err.value.code == "bad_args", bad


def test_arguments_not_given_read_as_their_documented_default() -> None:
    """Oracle: the schema's documented defaults (docs/protocol.md's default column): manoeuvre's
    width_s is 1 s and delay_s 0 s unless given; events' count 100."""
    a = validate(REGISTRY["manoeuvre"], {"control": "elevator", "shape": "step", "amplitude": 0.01})
    assert (a.number("width_s"), a.number("delay_s")) == (1.0, 0.0)
    assert validate(REGISTRY["events"], {}).integer("count") == 100
    with pytest.raises(KeyError):
        validate(REGISTRY["trim"], {}).number("tas_mps")  # no default: the handler must ask get_number


def test_capabilities_come_from_the_types() -> None:
    """Oracle: docs/protocol.md (the replay source has step and seek only) and docs/xplane.md
    (X-Plane takes loading, failures and weather): the capability names the catalogue lists follow
    from the Protocols each source class implements; our own equations have all but seek."""
    from ftelab.daemon.sources import EngineSource, ReplaySource
    from ftelab.daemon.xplane_source import XPlaneSource

    def names(cls: type) -> set[str]:
        return {c.name for c in cap.CAPABILITIES if any(base is c.protocol for base in cls.__mro__)}

    assert names(EngineSource) == {c.name for c in cap.CAPABILITIES} - {"seek"}
    assert names(ReplaySource) == {"step", "seek"}
    assert names(XPlaneSource) == {"loading", "failures", "weather"}
    needs = {s.needs.name for s in REGISTRY.values()} - {""}
    assert needs <= {c.name for c in cap.CAPABILITIES}


def test_the_protocol_document_lists_the_registry() -> None:
    """Oracle: docs/protocol.md is the protocol's specification: its commands section is what the
    registry declares (python -m ftelab.daemon.protocol_doc writes it)."""
    from ftelab.daemon.protocol_doc import BEGIN, END, commands_markdown

    text = (ROOT / "docs" / "protocol.md").read_text()
    assert text[text.index(BEGIN) : text.index(END) + len(END)] == commands_markdown()


def test_every_number_a_command_takes_has_a_physical_range() -> None:
    """Oracle: the validation rule of docs/architecture.md (bad input is refused at the door and
    changes nothing): every numeric argument of every command is bounded on both sides, so that a
    value the model cannot hold (north_m = 1e308) is bad_args before the handler runs; positions
    lie within the Earth's (|north|, |east| <= 2e7 m) and altitudes within the atmosphere's
    (-5..86 km)."""
    unbounded = [
        f"{name}.{a.name}"
        for name, spec in REGISTRY.items()
        for a in spec.args
        if a.kind in ("number", "integer", "numbers", "mass_map") and (a.lo is None or a.hi is None)
    ]
    assert unbounded == []
    for name in ("storm", "reposition"):
        for arg in ("north_m", "east_m"):
            a = REGISTRY[name].arg(arg)
            assert a.lo is not None and a.hi is not None and -2e7 <= a.lo and a.hi <= 2e7
            for bad in (1e308, -1e308, 2.1e7):
                with pytest.raises(CommandError) as err:
                    validate(REGISTRY[name], {arg: bad})
                assert err.value.code == "bad_args" and arg in err.value.message
    for name, spec in REGISTRY.items():
        for a in spec.args:
            if a.unit == "m" and a.name.startswith("alt"):
                assert a.lo is not None and a.hi is not None and -5000.0 <= a.lo and a.hi <= 86000.0, name
