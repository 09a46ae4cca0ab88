"""Scenarios: initial condition, environment, loading and scripted pilot inputs (TOML data).

A scenario file is read strictly (every key known, every value checked; errors name the file and
key path).  The format is documented in ``docs/scenarios.md``.  Scripted inputs are the classic
handling-qualities test inputs: step, pulse, doublet, 3-2-1-1 and ramp, added on top of the trim.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np

from sim_core.dynamics.state import AttitudeMode
from sim_core.environment.vector import Environment
from sim_core.errors import ScenarioError
from sim_core.tomlread import Reader, load_toml
from sim_core.units import KG_PER_LB

Integrator = Literal["rk4", "adaptive"]
InputShape = Literal["step", "pulse", "doublet", "3211", "ramp"]
SHAPES: tuple[str, ...] = ("step", "pulse", "doublet", "3211", "ramp")
SURFACE_CONTROLS = ("elevator", "aileron", "rudder", "flap")
UNIT_CONTROLS = ("throttle", "stick_pitch", "stick_roll", "pedal")
CONTROLS = SURFACE_CONTROLS + UNIT_CONTROLS


@dataclass(frozen=True)
class ScriptedInput:
    """One test input on one control, added to its trim value."""

    control: str
    shape: InputShape
    start_s: float
    amplitude: float
    """SI (rad for surfaces; fraction for throttle and the pilot's -1..1 inputs)."""
    width_s: float = 1.0
    """Duration of one unit of the shape (doublet: each half; 3-2-1-1: the "1"; ramp: the rise)."""

    def value(self, t: np.ndarray) -> np.ndarray:
        """The input's value at times ``t`` (vectorised)."""
        tau = (np.asarray(t, dtype=float) - self.start_s) / self.width_s
        a = self.amplitude
        if self.shape == "step":
            return np.where(tau >= 0.0, a, 0.0)
        if self.shape == "pulse":
            return np.where((tau >= 0.0) & (tau < 1.0), a, 0.0)
        if self.shape == "doublet":
            return np.select([(tau >= 0) & (tau < 1), (tau >= 1) & (tau < 2)], [a, -a], 0.0)
        if self.shape == "3211":
            return np.select(
                [(tau >= 0) & (tau < 3), (tau >= 3) & (tau < 5), (tau >= 5) & (tau < 6), (tau >= 6) & (tau < 7)],
                [a, -a, a, -a],
                0.0,
            )
        return a * np.clip(tau, 0.0, 1.0)  # ramp


@dataclass(frozen=True)
class InitialCondition:
    """Where and how the run starts.  ``None`` means "the profile's cruise value"."""

    trim: bool = True
    alt_m: float | None = None
    tas_mps: float | None = None
    north_m: float = 0.0
    east_m: float = 0.0
    heading_rad: float = 0.0
    gamma_rad: float = 0.0
    """Trim: air-relative flight-path angle."""
    turn_rate_radps: float | None = None
    """Trim: coordinated turn at this rate (mutually exclusive with ``bank_rad``)."""
    bank_rad: float | None = None
    """Trim: bank angle (a coordinated turn when non-zero)."""
    flap_rad: float = 0.0
    # --- used only when trim is false ---------------------------------------------------
    roll_rad: float = 0.0
    pitch_rad: float = 0.0
    alpha_rad: float = 0.0
    beta_rad: float = 0.0
    velocity_body_mps: tuple[float, float, float] | None = None
    """Explicit body-axis velocity relative to the Earth (overrides tas/alpha/beta)."""
    rates_radps: tuple[float, float, float] = (0.0, 0.0, 0.0)
    throttle: float = 0.0
    elevator_rad: float = 0.0
    aileron_rad: float = 0.0
    rudder_rad: float = 0.0


@dataclass(frozen=True)
class Loading:
    """Payload per station and fuel per tank (kg); ``None`` entries keep the profile defaults."""

    payload_kg: dict[str, float] = field(default_factory=dict)
    fuel_kg: dict[str, float] = field(default_factory=dict)
    cg_x_mac: float | None = None
    """Move the CG (without changing mass or inertia) to this fraction of the MAC."""


@dataclass(frozen=True)
class Scenario:
    name: str = "default"
    description: str = ""
    path: str = ""
    initial: InitialCondition = field(default_factory=InitialCondition)
    environment: Environment = field(default_factory=Environment)
    loading: Loading = field(default_factory=Loading)
    inputs: tuple[ScriptedInput, ...] = ()
    attitude: AttitudeMode = "euler"
    integrator: Integrator = "rk4"
    dt_s: float | None = None
    weather: Any = None
    """A :class:`~sim_core.environment.weather.WeatherSpec` (the ``[weather]`` table), or None for the
    ``[environment]`` wind alone."""
    failures: tuple[tuple[dict[str, Any], str], ...] = ()
    """The ``[[failures]]`` entries as given, with their key path; they are checked against the
    aircraft's failure catalogue when a simulation starts (:mod:`sim_core.failures.catalogue`)."""


def load_scenario(path: str | Path) -> Scenario:
    """Read and validate a scenario file."""
    path = Path(path)
    top = Reader(load_toml(path, ScenarioError), "", str(path), ScenarioError)
    meta = top.table("scenario", required=False)
    name, description, attitude, integrator, dt = path.stem, "", "euler", "rk4", None
    if meta is not None:
        name = meta.str("name", name)
        description = meta.str("description", "")
        attitude = meta.str("attitude", "euler", choices=("euler", "quaternion"))
        integrator = meta.str("integrator", "rk4", choices=("rk4", "adaptive"))
        dt = meta.quantity("dt", "time", None, lo=1e-6) if meta.unit_key("dt", "time", required=False) else None
        meta.done()
    ic_r = top.table("initial", required=False)
    initial = _initial(ic_r) if ic_r is not None else InitialCondition()
    env_r = top.table("environment", required=False)
    environment = _environment(env_r) if env_r is not None else Environment()
    ld_r = top.table("loading", required=False)
    loading = _loading(ld_r) if ld_r is not None else Loading()
    inputs = tuple(_input(r) for r in top.tables("inputs"))
    weather = None
    if top.has("weather"):
        from sim_core.environment.weather import weather_from_mapping
        from sim_core.errors import WeatherError

        try:
            weather = weather_from_mapping(top.raw("weather"), f"{path}: weather")
        except WeatherError as exc:
            raise ScenarioError(str(exc)) from None
        if env_r is not None and (environment.wind_ned_mps != (0.0, 0.0, 0.0) or environment.isa_dev_k != 0.0):
            top.fail("give the wind and the ISA deviation in [weather] or in [environment], not both", "weather")
    raw_failures = top.raw("failures", [])
    if not isinstance(raw_failures, list) or not all(isinstance(f, dict) for f in raw_failures):
        top.fail("must be an array of tables ([[failures]])", "failures")
    failures = tuple((dict(f), f"failures[{i}]") for i, f in enumerate(raw_failures))
    top.done()
    return Scenario(
        name=name,
        description=description,
        path=str(path),
        initial=initial,
        environment=environment,
        loading=loading,
        inputs=inputs,
        attitude=attitude,  # type: ignore[arg-type]
        integrator=integrator,  # type: ignore[arg-type]
        dt_s=dt,
        weather=weather,
        failures=failures,
    )


def _opt(r: Reader, base: str, kind: str) -> float | None:
    return r.quantity(base, kind) if r.unit_key(base, kind, required=False) else None


def _initial(r: Reader) -> InitialCondition:
    trim = r.bool("trim", True)
    rates = r.vector("rates", "angular_rate", (0.0, 0.0, 0.0))
    vel = r.vector("velocity_body", "speed", None) if r.unit_key("velocity_body", "speed", required=False) else None
    turn = _opt(r, "turn_rate", "angular_rate")
    bank = _opt(r, "bank", "angle")
    if turn is not None and bank is not None:
        r.fail("give turn_rate or bank, not both")
    alt = _opt(r, "alt", "length")
    if alt is not None and not -5000.0 <= alt <= 86000.0:
        r.fail(f"altitude {alt:.1f} m is outside the 1976 atmosphere's -5..86 km range", next(k for k in r.keys() if k.startswith("alt_")))
    tas = _opt(r, "tas", "speed")
    if tas is not None and tas < 0.0:
        r.fail(f"true airspeed must not be negative, got {tas:g} m/s", next(k for k in r.keys() if k.startswith("tas_")))
    ic = InitialCondition(
        trim=trim,
        alt_m=alt,
        tas_mps=tas,
        north_m=r.quantity("north", "length", 0.0),
        east_m=r.quantity("east", "length", 0.0),
        heading_rad=r.quantity("heading", "angle", 0.0),
        gamma_rad=r.quantity("gamma", "angle", 0.0, lo=-math.pi / 2, hi=math.pi / 2),
        turn_rate_radps=turn,
        bank_rad=bank,
        flap_rad=r.quantity("flap", "angle", 0.0),
        roll_rad=r.quantity("roll", "angle", 0.0),
        pitch_rad=r.quantity("pitch", "angle", 0.0),
        alpha_rad=r.quantity("alpha", "angle", 0.0),
        beta_rad=r.quantity("beta", "angle", 0.0),
        velocity_body_mps=tuple(vel) if vel is not None else None,  # type: ignore[arg-type]
        rates_radps=tuple(rates),  # type: ignore[arg-type]
        throttle=r.number("throttle", 0.0, lo=0.0, hi=1.0),
        elevator_rad=r.quantity("elevator", "angle", 0.0),
        aileron_rad=r.quantity("aileron", "angle", 0.0),
        rudder_rad=r.quantity("rudder", "angle", 0.0),
    )
    if trim:
        for key in ("roll", "pitch", "alpha", "beta", "velocity_body", "rates", "throttle", "elevator", "aileron", "rudder"):
            if any(k == key or k.startswith(key + "_") for k in r.keys()):
                r.fail(f"{key} is solved by the trim; set trim = false to give it yourself")
    else:
        for key in ("gamma", "turn_rate", "bank"):
            if any(k.startswith(key + "_") for k in r.keys()):
                r.fail(f"{key} is a trim target; it has no meaning with trim = false (give roll, pitch and rates instead)")
    r.done()
    return ic


def _environment(r: Reader) -> Environment:
    gravity = r.str("gravity", "constant", choices=("constant", "inverse_square"))
    kwargs: dict[str, float] = {}
    if gravity == "constant":
        for key in ("mu", "radius"):
            if r.unit_key(key, "gravitational_parameter" if key == "mu" else "length", required=False):
                r.fail(f"{key} applies to gravity = 'inverse_square' only")
        g0 = _opt(r, "g0", "acceleration")
        if g0 is not None:
            if not g0 > 0.0:
                r.fail(f"g0 must be positive, got {g0:g} m/s^2")
            kwargs["g0_mps2"] = g0
    else:
        if r.unit_key("g0", "acceleration", required=False):
            r.fail("g0 applies to gravity = 'constant' only (inverse-square gravity uses mu and radius)")
        mu = _opt(r, "mu", "gravitational_parameter")
        radius = _opt(r, "radius", "length")
        for name, v in (("mu", mu), ("radius", radius)):
            if v is not None and not v > 0.0:
                r.fail(f"{name} must be positive, got {v:g}")
        if mu is not None:
            kwargs["mu_m3ps2"] = mu
        if radius is not None:
            kwargs["radius_m"] = radius
    wind = (0.0, 0.0, 0.0)
    has_from = r.unit_key("wind_from", "angle", required=False) is not None
    has_speed = r.unit_key("wind_speed", "speed", required=False) is not None
    if r.unit_key("wind_ned", "speed", required=False):
        if has_from or has_speed:
            r.fail("give wind_ned or wind_from/wind_speed, not both")
        wind = tuple(r.vector("wind_ned", "speed"))  # type: ignore[assignment]
    elif has_from or has_speed:
        if not (has_from and has_speed):
            r.fail("a wind needs both wind_from (where it blows from) and wind_speed")
        speed = r.quantity("wind_speed", "speed", lo=0.0)
        wfrom = r.quantity("wind_from", "angle")
        # meteorological: wind *from* wfrom, so the air moves towards wfrom + 180 deg
        wind = (-speed * math.cos(wfrom), -speed * math.sin(wfrom), 0.0)
    env = Environment(
        wind_ned_mps=wind,  # type: ignore[arg-type]
        isa_dev_k=r.quantity("isa_dev", "temperature_delta", 0.0, lo=-100.0, hi=100.0),
        gravity=gravity,  # type: ignore[arg-type]
        terrain_m=r.quantity("terrain", "length", 0.0),
        origin_lat_rad=math.radians(r.number("origin_lat_deg", 0.0, lo=-89.0, hi=89.0)),
        origin_lon_rad=math.radians(r.number("origin_lon_deg", 0.0, lo=-180.0, hi=180.0)),
        **kwargs,  # type: ignore[arg-type]
    )
    r.done()
    return env


def _masses(r: Reader | None) -> dict[str, float]:
    if r is None:
        return {}
    out = {}
    for name in r.keys():
        out[name] = r.number(name, lo=0.0)
    r.done()
    return out


def _loading(r: Reader) -> Loading:
    def per(base: str) -> dict[str, float]:
        hits = [(u, f) for u, f in (("kg", 1.0), ("lb", KG_PER_LB)) if r.has(f"{base}_{u}")]
        if len(hits) > 1:
            r.fail(f"give {base}_kg or {base}_lb, not both")
        if not hits:
            return {}
        unit, factor = hits[0]
        return {k: v * factor for k, v in _masses(r.table(f"{base}_{unit}")).items()}

    ld = Loading(
        payload_kg=per("payload"),
        fuel_kg=per("fuel"),
        cg_x_mac=r.number("cg_x_mac", lo=-1.0, hi=2.0) if r.has("cg_x_mac") else None,
    )
    r.done()
    return ld


def _input(r: Reader) -> ScriptedInput:
    control = r.str("control", choices=CONTROLS)
    shape = r.str("shape", choices=SHAPES)
    if control in SURFACE_CONTROLS:
        amplitude = r.quantity("amplitude", "angle")
    else:
        amplitude = r.number("amplitude", lo=-2.0, hi=2.0)
    si = ScriptedInput(
        control=control,
        shape=shape,  # type: ignore[arg-type]
        start_s=r.quantity("start", "time", lo=0.0),
        amplitude=amplitude,
        width_s=r.quantity("width", "time", 1.0, lo=1e-6),
    )
    r.done()
    return si
