"""``ftelab ctl``: one-shot, scriptable commands to a running daemon.

Exit status: 0 done; 1 the daemon refused (the reason on stderr); 2 usage; 3 no daemon to talk to.
``--json`` prints one JSON object (or, for ``watch``, one per line).  FTE units on the command
line (deg, kt, ft where the flag says so); SI on the wire.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from typing import Any

M_PER_FT = 0.3048
MPS_PER_KT = 1852.0 / 3600.0


def add_parser(sub: Any) -> None:
    p = sub.add_parser(
        "ctl", help="send one command to a running daemon", description="Send one command to a running ftelab daemon and print the reply."
    )
    p.add_argument("--socket", metavar="PATH", help="daemon socket (default: $FTELAB_SOCKET or the runtime directory)")
    p.add_argument("--json", action="store_true", help="print the reply as JSON")
    # the same two options after the command name, too (ftelab ctl watch alt_msl_m --json)
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--socket", metavar="PATH", default=argparse.SUPPRESS, help="daemon socket")
    common.add_argument("--json", action="store_true", default=argparse.SUPPRESS, help="print JSON")
    c = p.add_subparsers(dest="ctl_command", metavar="COMMAND", required=True)

    def cmd(name: str, help: str) -> argparse.ArgumentParser:  # noqa: A002 - argparse's word
        return c.add_parser(name, help=help, parents=[common])

    for name, help_ in (
        ("status", "run state, time, pacing, clients, alarms"), ("catalogue", "what the daemon offers (profile, signals, commands)"),
        ("freeze", "stop the clock"), ("run", "restart the clock"), ("reset", "back to the initial condition"),
        ("shutdown", "stop the daemon"),
    ):  # fmt: skip
        cmd(name, help_)
    s = cmd("step", "advance N physics steps while frozen")
    s.add_argument("n", type=int)
    s = cmd("time-scale", "simulated seconds per wall second, or 'max'")
    s.add_argument("scale")
    s = cmd("trim", "trim now (current speed/altitude unless given)")
    s.add_argument("--tas-mps", type=float)
    s.add_argument("--tas-kt", type=float)
    s.add_argument("--alt-m", type=float)
    s.add_argument("--alt-ft", type=float)
    s.add_argument("--gamma-deg", type=float)
    s.add_argument("--turn-rate-dps", type=float)
    s.add_argument("--bank-deg", type=float)
    s = cmd("reposition", "move the aircraft and trim it there")
    s.add_argument("--tas-mps", type=float)
    s.add_argument("--tas-kt", type=float)
    s.add_argument("--alt-m", type=float)
    s.add_argument("--alt-ft", type=float)
    s.add_argument("--heading-deg", type=float)
    s = cmd("snapshot", "save, recall, list or delete named snapshots")
    s.add_argument("action", choices=("save", "recall", "list", "delete"))
    s.add_argument("name", nargs="?")
    s = cmd("loading", "payload per station, fuel per tank, CG position")
    s.add_argument("--cg-x-mac", type=float, help="CG as a fraction of the MAC")
    s.add_argument("--fuel", action="append", default=[], metavar="TANK=KG", help="fuel in a tank, kg (repeatable)")
    s.add_argument("--payload", action="append", default=[], metavar="STATION=KG", help="payload at a station, kg (repeatable)")
    s.add_argument("--confirm", action="store_true", help="apply even if outside the limits")
    s.add_argument("--preview", action="store_true", help="only compute mass, CG and violations")
    s = cmd("controls", "pilot inputs (scripted use)")
    s.add_argument("--stick-pitch", type=float)
    s.add_argument("--stick-roll", type=float)
    s.add_argument("--pedal", type=float)
    s.add_argument("--throttle", type=float, nargs="+")
    s.add_argument("--release", action="store_true", help="forget the command inputs")
    s = cmd("trim-surfaces", "trim (hands-off) deflections, deg")
    for surf in ("elevator", "aileron", "rudder", "flap"):
        s.add_argument(f"--{surf}-deg", type=float)
    s = cmd("manoeuvre", "inject a test input: step, pulse, doublet, 3211, ramp")
    s.add_argument("control")
    s.add_argument("shape")
    s.add_argument("--amplitude-deg", type=float, help="for surfaces")
    s.add_argument("--amplitude", type=float, help="for throttle and stick inputs")
    s.add_argument("--width-s", type=float, default=1.0)
    s.add_argument("--delay-s", type=float, default=0.0)
    s = cmd("record", "start or stop recording")
    s.add_argument("action", choices=("start", "stop"))
    s.add_argument("--path")
    s.add_argument("--rate-hz", type=float)
    s = cmd("seek", "jump to a time of a replayed recording")
    s.add_argument("t_s", type=float)
    s = cmd("events", "recent events")
    s.add_argument("--count", type=int, default=20)
    s = cmd("watch", "print frames of some signals")
    s.add_argument("signals", nargs="*", metavar="SIGNAL", help="signal names (default: a few flight parameters)")
    s.add_argument("--count", type=int, help="stop after N frames")
    s.add_argument("--rate-hz", type=float, default=10.0, help="frame rate (default 10)")
    s = cmd(
        "fail",
        "arm a failure: ID MODE [key=value ...] (docs/failures.md: percent=50, at_s=60, signal=alt_msl_m value=304.8, until_s=300 ...)",
    )
    s.add_argument("id")
    s.add_argument("mode")
    s.add_argument("params", nargs="*", metavar="KEY=VALUE")
    s = cmd("failure-clear", "end the failure of ID (or --all)")
    s.add_argument("id", nargs="?")
    s.add_argument("--all", action="store_true", help="every active and armed failure")
    cmd("failures", "armed and active failures")
    s = cmd("weather", "set the whole weather from a TOML or JSON file (docs/weather.md), or apply a preset with --preset")
    s.add_argument("file", nargs="?", help="a file holding the weather map (a [weather] table in TOML, or a JSON object)")
    s.add_argument("--preset", metavar="NAME", help="a bundled or saved preset")
    s.add_argument("--save", metavar="NAME", help="save the weather now as your preset NAME")
    s = cmd("gust", "a 1-cosine gust: AMPLITUDE_MPS LENGTH_M AXIS (u, v, w)")
    s.add_argument("amplitude_mps", type=float)
    s.add_argument("length_m", type=float)
    s.add_argument("axis", choices=("u", "v", "w"))
    s.add_argument("--hold", action="store_true", help="rise and hold instead of up-and-down")
    s = cmd("raw", "any command by name with JSON arguments")
    s.add_argument("name")
    s.add_argument("args", nargs="?", default="{}", help="JSON object")
    p.set_defaults(handler=cmd_ctl)


def _pairs(items: list[str], what: str) -> dict[str, float]:
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        try:
            if not sep or not name:
                raise ValueError
            out[name] = float(value)
        except ValueError:
            raise SystemExit(f"ftelab ctl: error: --{what} wants NAME=KG, got {item!r}") from None
    return out


def _first(*values: float | None) -> float | None:
    for v in values:
        if v is not None:
            return v
    return None


def request(a: argparse.Namespace) -> tuple[str, dict[str, Any]]:
    """The command name and wire arguments for the parsed ctl command line."""
    cmd = a.ctl_command
    if cmd in ("status", "catalogue", "freeze", "run", "reset", "shutdown"):
        return cmd, {}
    if cmd == "step":
        return "step", {"n": a.n}
    if cmd == "time-scale":
        if a.scale == "max":
            return "time_scale", {"max": True}
        try:
            return "time_scale", {"scale": float(a.scale)}
        except ValueError:
            raise SystemExit(f"ftelab ctl: error: time-scale wants a number or 'max', got {a.scale!r}") from None
    if cmd in ("trim", "reposition"):
        args: dict[str, Any] = {}
        tas = _first(a.tas_mps, a.tas_kt * MPS_PER_KT if a.tas_kt is not None else None)
        alt = _first(a.alt_m, a.alt_ft * M_PER_FT if a.alt_ft is not None else None)
        if tas is not None:
            args["tas_mps"] = tas
        if alt is not None:
            args["alt_m"] = alt
        if cmd == "reposition":
            if a.heading_deg is not None:
                args["heading_rad"] = math.radians(a.heading_deg)
            return "reposition", args
        for flag, key in (("gamma_deg", "gamma_rad"), ("bank_deg", "bank_rad")):
            if getattr(a, flag) is not None:
                args[key] = math.radians(getattr(a, flag))
        if a.turn_rate_dps is not None:
            args["turn_rate_radps"] = math.radians(a.turn_rate_dps)
        return "trim", args
    if cmd == "snapshot":
        if a.action == "list":
            return "snapshot_list", {}
        if not a.name:
            raise SystemExit(f"ftelab ctl: error: snapshot {a.action} needs a NAME")
        return f"snapshot_{a.action}", {"name": a.name}
    if cmd == "loading":
        args = {}
        if a.cg_x_mac is not None:
            args["cg_x_mac"] = a.cg_x_mac
        if a.fuel:
            args["fuel_kg"] = _pairs(a.fuel, "fuel")
        if a.payload:
            args["payload_kg"] = _pairs(a.payload, "payload")
        if a.confirm:
            args["confirm"] = True
        if a.preview:
            args["preview"] = True
        return "loading", args
    if cmd == "controls":
        args = {k: getattr(a, k) for k in ("stick_pitch", "stick_roll", "pedal") if getattr(a, k) is not None}
        if a.throttle is not None:
            args["throttle"] = a.throttle
        if a.release:
            args["release"] = True
        return "controls", args
    if cmd == "trim-surfaces":
        return "trim_surfaces", {
            f"{s}_rad": math.radians(getattr(a, f"{s}_deg"))
            for s in ("elevator", "aileron", "rudder", "flap")
            if getattr(a, f"{s}_deg") is not None
        }
    if cmd == "manoeuvre":
        if (a.amplitude_deg is None) == (a.amplitude is None):
            raise SystemExit("ftelab ctl: error: manoeuvre needs --amplitude-deg (surfaces) or --amplitude (throttle, stick inputs)")
        amp = math.radians(a.amplitude_deg) if a.amplitude_deg is not None else a.amplitude
        return "manoeuvre", {"control": a.control, "shape": a.shape, "amplitude": amp, "width_s": a.width_s, "delay_s": a.delay_s}
    if cmd == "record":
        args = {}
        if a.action == "start":
            if a.path:
                args["path"] = a.path
            if a.rate_hz:
                args["rate_hz"] = a.rate_hz
        return f"record_{a.action}", args
    if cmd == "seek":
        return "seek", {"t_s": a.t_s}
    if cmd == "events":
        return "events", {"count": a.count}
    if cmd == "fail":
        args: dict[str, Any] = {"id": a.id, "mode": a.mode}
        for item in a.params:
            key, sep, value = item.partition("=")
            if not sep or not key:
                raise SystemExit(f"ftelab ctl: error: fail parameters are KEY=VALUE, got {item!r}")
            try:
                args[key] = int(value) if key == "seed" else float(value)
            except ValueError:
                args[key] = value  # signal names, sense
        return "fail", args
    if cmd == "failure-clear":
        if a.all == bool(a.id):
            raise SystemExit("ftelab ctl: error: give a failure id or --all")
        return ("failure_clear_all", {}) if a.all else ("failure_clear", {"id": a.id})
    if cmd == "failures":
        return "failures", {}
    if cmd == "weather":
        if sum(x is not None for x in (a.file, a.preset, a.save)) != 1:
            raise SystemExit("ftelab ctl: error: give a weather file, --preset NAME or --save NAME")
        if a.preset:
            return "weather_preset", {"name": a.preset}
        if a.save:
            return "weather_save", {"name": a.save}
        return "weather", {"weather": _weather_file(a.file)}
    if cmd == "gust":
        return "gust", {"amplitude_mps": a.amplitude_mps, "length_m": a.length_m, "axis": a.axis, "shape": "hold" if a.hold else "full"}
    if cmd == "raw":
        try:
            args = json.loads(a.args)
        except json.JSONDecodeError as exc:
            raise SystemExit(f"ftelab ctl: error: raw arguments are not JSON: {exc}") from None
        if not isinstance(args, dict):
            raise SystemExit("ftelab ctl: error: raw arguments must be a JSON object")
        return a.name, args
    raise AssertionError(cmd)


def _finite(v: Any) -> Any:
    """JSON for strict parsers: NaN and infinities (a signal a source does not give) become null."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: _finite(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_finite(x) for x in v]
    return v


def _weather_file(path: str) -> dict[str, Any]:
    """The weather map in a file: JSON, or TOML with the map at the top or in a [weather] table."""
    import tomllib

    try:
        text = open(path, encoding="utf-8").read()
    except OSError as exc:
        raise SystemExit(f"ftelab ctl: error: cannot read {path}: {exc}") from None
    try:
        data = json.loads(text) if text.lstrip().startswith("{") else tomllib.loads(text)
    except (json.JSONDecodeError, tomllib.TOMLDecodeError) as exc:
        raise SystemExit(f"ftelab ctl: error: {path} is neither a JSON object nor TOML: {exc}") from None
    if not isinstance(data, dict):
        raise SystemExit(f"ftelab ctl: error: {path} must hold a map")
    return data.get("weather", data) if isinstance(data.get("weather", data), dict) else data


INSTRUCTOR = {
    "fail", "failure_clear", "failure_clear_all", "weather", "weather_preset", "weather_save", "gust", "freeze", "run", "reset",
    "shutdown", "step", "time_scale", "trim", "reposition", "snapshot_save", "snapshot_recall", "snapshot_delete", "loading",
    "controls", "trim_surfaces", "manoeuvre", "record_start", "record_stop", "seek",
}  # fmt: skip
DEFAULT_WATCH = ["t_s", "alt_msl_m", "tas_mps", "cas_mps", "vs_mps", "theta_rad", "phi_rad", "psi_rad", "alpha_rad", "nz_g"]


def cmd_ctl(a: argparse.Namespace) -> int:
    from ftelab.client import Client, ClientError, CommandError

    if a.ctl_command == "watch":
        return _watch(a)
    name, args = request(a)
    role = "instructor" if (name in INSTRUCTOR or a.ctl_command == "raw") else "observer"
    try:
        with Client.connect(a.socket, role=role, client="ftelab-ctl", timeout=60.0) as c:
            result = c.command(name, **args)
    except CommandError as exc:
        if a.json:
            print(json.dumps({"ok": False, "error": {"code": exc.code, "message": exc.message}}))
        print(f"ftelab ctl: {name} refused ({exc.code}): {exc.message}", file=sys.stderr)
        return 1
    except ClientError as exc:
        print(f"ftelab ctl: error: {exc}", file=sys.stderr)
        return 3
    if a.json:
        print(json.dumps(_finite({"ok": True, "command": name, "result": result})))
    else:
        print(_human(name, result))
    return 0


def _watch(a: argparse.Namespace) -> int:
    from ftelab.client import Client, ClientError, CommandError

    names = a.signals or DEFAULT_WATCH
    if "t_s" not in names:
        names = ["t_s"] + names
    try:
        with Client.connect(a.socket, role="observer", client="ftelab-ctl-watch") as c:
            c.subscribe(frames_hz=a.rate_hz, signals=names)
            if not a.json:
                print("  ".join(f"{n:>12s}" for n in names) + "  state")
            for frame in c.frames(a.count):
                sig = frame["signals"]
                if a.json:
                    print(json.dumps(_finite({"t_s": frame["t_s"], "state": frame["state"], "seq": frame["seq"], **sig})), flush=True)
                else:
                    print("  ".join(f"{sig[n]:12.5g}" for n in names) + f"  {frame['state']}", flush=True)
    except CommandError as exc:
        print(f"ftelab ctl: watch refused ({exc.code}): {exc.message}", file=sys.stderr)
        return 1
    except ClientError as exc:
        print(f"ftelab ctl: error: {exc}", file=sys.stderr)
        return 3
    except (KeyboardInterrupt, BrokenPipeError):
        return 0
    return 0


def _human(name: str, result: dict[str, Any]) -> str:
    """A short human-readable rendering of a reply (FTE units where they matter)."""
    if name == "status":
        p = result["pacing"]
        lines = [
            f"{result['description']}: {result['state']}, t = {result['t_s']:.2f} "
            f"s, time scale {result['time_scale']}, source {result['source']}",
            f"pacing: {p['overruns']} overruns in {p['ticks']} ticks, jitter "
            f"p50 {p['jitter_p50_ms']:.2f} ms, p99 {p['jitter_p99_ms']:.2f} ms",
            f"recording: {result['recording']['path'] if result['recording']['active'] else 'off'}",
            f"clients: {len(result['clients'])}; snapshots: {', '.join(result['snapshots']) or 'none'}",
        ]
        lines += [f"ALARM {al['id']} ({al['severity']}): {al['message']}" for al in result["alarms"]]
        return "\n".join(lines)
    if name == "loading":
        v = "; ".join(result["violations"]) or "within limits"
        applied = "" if result["applied"] else " (not applied)"
        return f"mass {result['mass_kg']:.1f} kg, CG {100 * result['cg_x_mac']:.2f} % MAC, fuel {result['fuel_kg']:.1f} kg: {v}{applied}"
    if name in ("trim", "reposition"):
        d = math.degrees
        thr = ", ".join(f"{t:.3f}" for t in result["throttle"])
        return (
            f"trimmed: alpha {d(result['alpha_rad']):.3f} deg, theta {d(result['theta_rad']):.3f} deg, "
            f"elevator {d(result['elevator_rad']):.3f} deg, throttle {thr}"
        )
    if name == "catalogue":
        prof = result.get("profile", {})
        commands = ", ".join(c["name"] for c in result["commands"])
        return f"{prof.get('name', '')}: {prof.get('title', '')}\nsignals: {len(result['signals'])}; commands: {commands}"
    return json.dumps(result, indent=1) if result else "ok"
