"""``ftelab ctl``'s command line, generated from the daemon's command registry: parsed in-process
(no daemon), checked against the documented usages and against the registry's own schemas."""

from __future__ import annotations

import argparse
import math

import pytest

from ftelab import ctl, ctlargs
from ftelab.daemon import capabilities as cap
from ftelab.daemon.capabilities import StateSource
from ftelab.daemon.commands import REGISTRY
from ftelab.daemon.schema import Arg, CommandSpec, Registry, number_text, validate

M_PER_FT = 0.3048  # exact (international foot)
MPS_PER_KT = 1852.0 / 3600.0  # exact (international nautical mile per hour)
RAD_PER_DEG = math.pi / 180.0


def parse(*argv: str, registry: Registry = REGISTRY) -> tuple[str, dict[str, object]]:
    """``ftelab ctl ARGV`` parsed as the ftelab command line parses it: (command, wire arguments)."""
    if registry is REGISTRY:
        root = argparse.ArgumentParser(prog="ftelab")
        ctl.add_parser(root.add_subparsers(dest="command"))
        top = root.parse_args(["ctl", *argv])
        return ctl.request(ctl.parse(top.words, socket=top.socket, json_output=top.json))
    p = argparse.ArgumentParser(prog="ftelab ctl")
    ctlargs.build(p, registry)
    return ctlargs.request(p.parse_args(list(argv)), registry)


DOCUMENTED = [
    # README.md
    (("freeze",), ("freeze", {})),
    (("snapshot", "save", "before-stall"), ("snapshot_save", {"name": "before-stall"})),
    (("loading", "--cg-x-mac", "0.30"), ("loading", {"cg_x_mac": 0.30})),
    (("loading", "--cg-x-mac", "0.30", "--confirm"), ("loading", {"cg_x_mac": 0.30, "confirm": True})),
    (("manoeuvre", "elevator", "doublet", "--amplitude-deg", "2", "--width-s", "1"),
     ("manoeuvre", {"control": "elevator", "shape": "doublet", "amplitude": 2 * RAD_PER_DEG, "width_s": 1.0})),
    (("record", "start"), ("record_start", {})),
    (("snapshot", "recall", "before-stall"), ("snapshot_recall", {"name": "before-stall"})),
    (("--json", "status"), ("status", {})),
    (("weather", "--preset", "moderate_turbulence"), ("weather_preset", {"name": "moderate_turbulence"})),
    (("fail", "engine.1", "flameout", "signal=alt_msl_m", "value=304.8", "for_s=120"),
     ("fail", {"id": "engine.1", "mode": "flameout", "signal": "alt_msl_m", "value": 304.8, "for_s": 120.0})),
    (("failures",), ("failures", {})),
    (("failure-clear", "--all"), ("failure_clear_all", {})),
    (("gust", "5", "60", "w"), ("gust", {"amplitude_mps": 5.0, "length_m": 60.0, "axis": "w"})),
    # docs/failures.md
    (("fail", "engine.1", "flameout", "until_s=300"), ("fail", {"id": "engine.1", "mode": "flameout", "until_s": 300.0})),
    (("catalogue", "--json"), ("catalogue", {})),
    # tests/ftelab/test_ctl.py and the forms of the ctl before it was generated
    (("reposition", "--alt-ft", "10000", "--tas-kt", "300", "--heading-deg", "90"),
     ("reposition", {"alt_m": 10000 * M_PER_FT, "tas_mps": 300 * MPS_PER_KT, "heading_rad": math.pi / 2})),
    (("trim", "--gamma-deg", "3", "--turn-rate-dps", "3", "--alt-m", "1000"),
     ("trim", {"gamma_rad": 3 * RAD_PER_DEG, "turn_rate_radps": 3 * RAD_PER_DEG, "alt_m": 1000.0})),
    (("fail", "engine.1", "power_loss", "percent=30", "after_s=600"),
     ("fail", {"id": "engine.1", "mode": "power_loss", "percent": 30.0, "after_s": 600.0})),
    (("snapshot", "list"), ("snapshot_list", {})),
    (("step", "120"), ("step", {"n": 120})),
    (("time-scale", "max"), ("time_scale", {"max": True})),
    (("time-scale", "5"), ("time_scale", {"scale": 5.0})),
    (("gust", "-3", "40", "u", "--hold"), ("gust", {"amplitude_mps": -3.0, "length_m": 40.0, "axis": "u", "shape": "hold"})),
    (("loading", "--fuel", "left_tip=20", "--payload", "pilot=80", "--preview"),
     ("loading", {"fuel_kg": {"left_tip": 20.0}, "payload_kg": {"pilot": 80.0}, "preview": True})),
    (("controls", "--throttle", "0.5", "0.6", "--stick-pitch", "0.1"), ("controls", {"throttle": [0.5, 0.6], "stick_pitch": 0.1})),
    (("trim-surfaces", "--elevator-deg", "-2"), ("trim_surfaces", {"elevator_rad": -2 * RAD_PER_DEG})),
    (("record", "start", "--path", "x.csv", "--rate-hz", "10"), ("record_start", {"path": "x.csv", "rate_hz": 10.0})),
    (("seek", "12.5"), ("seek", {"t_s": 12.5})),
    (("events",), ("events", {"count": 20})),
    (("failure-clear", "engine.1"), ("failure_clear", {"id": "engine.1"})),
    (("weather", "--save", "mine"), ("weather_save", {"name": "mine"})),
    (("raw", "warp_speed"), ("warp_speed", {})),
]  # fmt: skip


@pytest.mark.parametrize(("argv", "want"), DOCUMENTED, ids=[" ".join(a) for a, _ in DOCUMENTED])
def test_documented_usages(argv: tuple[str, ...], want: tuple[str, dict[str, object]]) -> None:
    """Oracle: the usages of README.md, docs/failures.md and tests/ftelab/test_ctl.py give these
    commands, with FTE units converted to SI by the exact definitions (1 ft = 0.3048 m, 1 kt =
    1852/3600 m/s, 1 deg = pi/180 rad)."""
    name, args = parse(*argv)
    assert name == want[0]
    assert args == pytest.approx(want[1]) if all(isinstance(v, float) for v in want[1].values()) else args.keys() == want[1].keys()
    for k, v in want[1].items():
        assert args[k] == (pytest.approx(v) if isinstance(v, (float, list)) else v), k


def test_weather_from_a_file(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Oracle: README.md's `ftelab ctl weather my_weather.toml`: the file's [weather] table (or a
    JSON object) is the weather map, sent whole."""
    toml = tmp_path / "my_weather.toml"
    toml.write_text("[weather]\nvisibility_m = 5000\nsurface = { from_deg = 200, speed_kt = 12 }\n")
    assert parse("weather", str(toml)) == ("weather", {"weather": {"visibility_m": 5000, "surface": {"from_deg": 200, "speed_kt": 12}}})
    js = tmp_path / "w.json"
    js.write_text('{"visibility_m": 3000}')
    assert parse("weather", str(js), "--preview") == ("weather", {"weather": {"visibility_m": 3000}, "preview": True})


@pytest.mark.parametrize(
    "argv",
    [
        ("step",),  # N missing
        ("weather",),  # neither a file nor --preset/--save
        ("weather", "x.toml", "--preset", "calm"),  # two forms at once
        ("manoeuvre", "elevator", "doublet"),  # no amplitude
        ("manoeuvre", "elevator", "doublet", "--amplitude", "0.1", "--amplitude-deg", "2"),
        ("manoeuvre", "spoiler", "doublet", "--amplitude", "0.1"),  # not a control
        ("fail", "engine.1", "flameout", "bogus=1"),
        ("fail", "engine.1", "flameout", "for_s"),
        ("trim", "--tas-kt", "fast"),
        ("failure-clear",),
        ("snapshot", "save"),
        ("loading", "--fuel", "left_tip"),
    ],
)
def test_usage_errors(argv: tuple[str, ...]) -> None:
    """Oracle: the exit-code contract of ftelab ctl (2: usage): a command line that does not make a
    command is refused before any daemon is asked."""
    with pytest.raises((SystemExit, ctlargs.Usage)) as err:
        parse(*argv)
    assert not isinstance(err.value, SystemExit) or err.value.code == 2


def _sample(w: ctlargs.Way) -> tuple[list[str], object]:
    """Words giving a value of the argument in the way's unit, and the SI value it means."""
    a = w.arg
    if a.kind in ("number", "integer", "numbers"):
        lo, hi = a.lo if a.lo is not None else -7.0, a.hi if a.hi is not None else 7.0
        x = float(round(lo + 0.25 * (hi - lo))) if a.kind == "integer" else lo + 0.25 * (hi - lo)
        text = str(int(x)) if a.kind == "integer" else repr(x / w.si_per_unit)
        return [text], (int(x) if a.kind == "integer" else [x] if a.kind == "numbers" else x)
    if a.kind == "string":
        v = a.choices[-1] if a.choices else "sample"
        return [v], v
    if a.kind == "mass_map":
        return ["left=12.5"], {"left": 12.5}
    if a.kind == "strings":
        return ["alt_msl_m", "cas_mps"], ["alt_msl_m", "cas_mps"]
    raise AssertionError(a.kind)


def _command_line(spec: CommandSpec[StateSource], tested: ctlargs.Way | None) -> tuple[list[str], dict[str, object]]:
    """A command line for ``spec`` giving its positional and required arguments (and ``tested``,
    in its unit), and the SI arguments it means."""
    if spec.ctl[-1].startswith("--"):
        words, si = _sample(ctlargs.ways(spec.args[0])[0]) if spec.args else ([], None)
        return [*spec.ctl, *words], ({spec.args[0].name: si} if spec.args else {})
    argv, want = list(spec.ctl), {}
    for a in spec.args:
        w = tested if tested is not None and tested.arg is a else ctlargs.ways(a)[0]
        if a.kind in ("map", "bool") or not (a.positional or a.required or w is tested):
            continue
        words, si = _sample(w)
        if spec.keyvalue and not a.positional:
            argv.append(f"{next(k for k, kw in ctlargs.keys(spec).items() if kw == w)}={words[0]}")
        else:
            argv += ([w.flag] if w.flag else []) + words
        want[a.name] = si
    return argv, want


@pytest.mark.parametrize("name", sorted(n for n, s in REGISTRY.items() if not any(a.kind == "map" for a in s.args)))
def test_every_command_round_trips(name: str) -> None:
    """Oracle: the registry's own schema (the daemon's validate) and the exact unit definitions: for
    every command, a command line giving each argument (in each of its units) makes that command
    with the SI values meant, and the daemon's validation accepts it.  (weather, whose map comes
    from a file, is test_weather_from_a_file.)"""
    spec = REGISTRY[name]
    for tested in [None, *(w for a in spec.args if a.kind not in ("bool", "map") for w in ctlargs.ways(a))]:
        argv, want = _command_line(spec, tested)
        got_name, got = parse(*argv)
        assert got_name == name, argv
        validate(spec, got)
        for k, v in want.items():
            assert got[k] == (pytest.approx(v) if isinstance(v, (float, list)) else v), (argv, k)
    for flag in (a for a in spec.args if a.kind == "bool"):
        argv, _ = _command_line(spec, None)
        assert parse(*argv, f"--{flag.name.replace('_', '-')}")[1][flag.name] is True


def test_help_lists_every_command_and_argument_with_unit_and_range(capsys: pytest.CaptureFixture[str]) -> None:
    """Oracle: the registry is ctl's single source: `ftelab ctl --help` names every command of the
    registry with every argument, its unit and its range; `ftelab ctl COMMAND --help` gives each
    of its arguments in each of its units with the range in that unit."""
    p = argparse.ArgumentParser(prog="ftelab")
    ctl.add_parser(p.add_subparsers(dest="command"))
    with pytest.raises(SystemExit):
        p.parse_args(["ctl", "--help"])
    top = capsys.readouterr().out
    for spec in REGISTRY.values():
        assert f"  {' '.join(spec.ctl)}" in top, spec.name
        assert spec.help in top
        for a in spec.args:
            w = ctlargs.ways(a)[0]
            assert ctlargs.describe(w) in top, (spec.name, a.name)
            if a.unit:
                assert f"[{a.unit}" in ctlargs.describe(w)
            if a.lo is not None and a.hi is not None:
                assert f"{number_text(a.lo)}..{number_text(a.hi)}" in ctlargs.describe(w)
    for spec in REGISTRY.values():
        words = [*spec.ctl, "--help"] if not spec.ctl[-1].startswith("--") else [spec.ctl[0], "--help"]
        with pytest.raises(SystemExit):
            ctl.parse(words)
        text = "".join(capsys.readouterr().out.split())  # argparse wraps lines (and long words)
        for a in spec.args:
            for w in ctlargs.ways(a):
                if spec.keyvalue and not a.positional:
                    assert "".join(ctlargs.describe(w).split()) in text, (spec.name, w.dest)
                elif len(spec.ctl) == 1 or not spec.ctl[1].startswith("--"):
                    assert (w.flag or w.metavar) in text and "".join(ctlargs.describe(w).split()) in text, (spec.name, w.dest)
        if spec.ctl[-1].startswith("--"):
            assert spec.ctl[-1] in text


def test_tas_in_knots_shows_its_range_in_knots() -> None:
    """Oracle: the exact knot (1852/3600 m/s): the daemon's 1..1500 m/s range reads
    1.94384..2915.77 kt on the --tas-kt option."""
    w = next(w for w in ctlargs.ways(REGISTRY["trim"].arg("tas_mps")) if w.flag == "--tas-kt")
    assert w.si_per_unit == pytest.approx(MPS_PER_KT, rel=1e-15)
    assert "[kt, 1.94384..2915.77]" in ctlargs.describe(w)


def test_a_command_added_to_the_registry_appears_in_ctl() -> None:
    """Oracle: the registry is the single source: a command declared in it (here in a copy of it)
    is on ctl's command line, with its unit conversion, and nothing else is edited."""
    registry = Registry(REGISTRY)
    registry.command(
        "hold_altitude",
        "hold an altitude",
        Arg("alt_m", "number", "altitude", required=True, lo=0.0, hi=20000.0, unit="m"),
        Arg("gently", "bool", "no more than 0.1 g"),
        needs=cap.STEP,
    )
    assert parse("hold-altitude", "--alt-ft", "5000", "--gently", registry=registry) == (
        "hold_altitude",
        {"alt_m": pytest.approx(5000 * M_PER_FT), "gently": True},
    )
    assert "hold-altitude" in ctlargs.summary(registry) and "hold-altitude" not in ctlargs.summary(REGISTRY)


def test_the_role_comes_from_the_registry() -> None:
    """Oracle: docs/protocol.md roles: ctl connects as an instructor exactly for the commands the
    registry marks instructor, as an observer for the others."""
    for name, spec in REGISTRY.items():
        assert ctl.role_for(name) == spec.role
    assert {ctl.role_for(n) for n in ("status", "catalogue", "events", "failures", "weather_get", "snapshot_list")} == {"observer"}
    assert {ctl.role_for(n) for n in ("fail", "weather", "loading", "freeze", "shutdown", "record_start")} == {"instructor"}
