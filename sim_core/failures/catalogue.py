"""Failures: the catalogue an aircraft profile offers, failure specifications with their triggers,
and how an active failure acts on the model.

Identifiers name the failed item (``engine.1``, ``elevator``, ``elevator.left``, ``aileron``,
``rudder``, ``flaps``, ``flaps.right``, ``pitot``, ``static``, ``attitude``, ``heading``), modes what
happens to it.  The catalogue is derived from the profile: an engine per engine, a surface per
actuated surface, and the split-surface failures only where the profile carries the geometry that
gives their rolling moment (see :func:`split_roll_gain`).  The runtime side (arming, triggers,
clearing, events) is :class:`sim_core.failures.manager.FailureManager`.

How each mode acts (all in SI; the kernel hooks are the ``E_SURF_*``/``E_ASYM_*`` entries of
:mod:`sim_core.environment.vector` and the per-engine ``running`` fraction):

* engine ``flameout``: no thrust, no rotor momentum; a dead engine windmills with the drag
  ``qbar * windmill_drag_area`` of its profile.  ``power_loss``: that percentage of the thrust is
  lost.  ``stuck_throttle``: the lever stays where it was (or at a given position).
* surface ``jam``: the surface stays at its position (or a given one) whatever the commands;
  ``hardover``: it runs at its rate limit to a travel limit and stays there; ``float``: the
  surface is disconnected and trails at its neutral position (the profiles carry no hinge-moment
  data, so the trail angle is taken as zero deflection); ``loss_of_effectiveness``: the
  aerodynamics see only the remaining percentage of the deflection; ``runaway_trim``: the trim
  runs at a rate until the travel limit.
* split ``jam`` (``elevator.left``, ...): that half stays put while the other half follows the
  commands: the aerodynamics see the mean deflection and a rolling moment from the difference.
* ``pitot`` / ``static`` ``blocked``: the total / static pressure the instruments see is frozen
  (indicated airspeed then rises in a climb with a blocked pitot, like an altimeter);
  ``attitude`` / ``heading`` ``frozen`` or ``drift``: the indication stops or drifts at a rate.
  Instrument failures change only the ``*_ind_*`` signals; the true state stays visible.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal, TypedDict

import numpy as np

from sim_core.aircraft.model import SURFACES
from sim_core.errors import FailureError, SimError
from sim_core.fte_units import fte_text, label
from sim_core.tomlread import Reader
from sim_core.units import DEG_PER_RAD

if TYPE_CHECKING:
    from sim_core.aircraft.profile import Profile

System = Literal["engines", "flight controls", "instruments"]
Sense = Literal["rising", "falling"]
SENSES: tuple[Sense, ...] = ("rising", "falling")
SURFACE_IDS = {"elevator": "elevator", "aileron": "aileron", "rudder": "rudder", "flaps": "flap"}
"""Failure id of a surface -> the surface's name in the model."""
TRIM_SURFACES = ("elevator", "aileron", "rudder")
CROSSING_SIGNALS = ("alt_msl_m", "alt_agl_m", "cas_mps", "tas_mps", "alpha_rad", "t_s")
INSTRUMENT_MODES = {"pitot": ("blocked",), "static": ("blocked",), "attitude": ("frozen", "drift"), "heading": ("frozen", "drift")}
INSTRUMENT_SIGNALS = ("ias_ind_mps", "alt_ind_m", "vs_ind_mps", "phi_ind_rad", "theta_ind_rad", "psi_ind_rad")


class ParamInfo(TypedDict):
    """A mode parameter as the wire describes it (:meth:`Param.describe`)."""

    name: str
    unit: str
    min: float
    max: float
    required: bool
    help: str


class FailureInfo(TypedDict):
    """A failable item as the wire describes it (:meth:`FailureDef.describe`)."""

    id: str
    system: System
    label: str
    modes: dict[str, list[ParamInfo]]


FailureMapping = dict[str, str | float]
"""A failure as a plain map (:func:`failure_to_mapping`): id, mode, parameters and trigger keys."""


@dataclass(frozen=True)
class Param:
    """A parameter a mode takes (SI)."""

    name: str
    unit: str
    lo: float
    hi: float
    required: bool
    help: str

    def describe(self) -> ParamInfo:
        return {"name": self.name, "unit": self.unit, "min": self.lo, "max": self.hi, "required": self.required, "help": self.help}


PERCENT = Param("percent", "%", 0.0, 100.0, True, "how much is lost")
LEVER = Param("position", "1", 0.0, 1.0, False, "lever position it sticks at (default: where it is)")
DIRECTION = Param("direction", "1", -1.0, 1.0, True, "+1 to the positive travel limit, -1 to the negative one")
RATE_TRIM = Param("rate_radps", "rad/s", -0.5, 0.5, True, "how fast the trim runs (+ trailing edge down / positive)")
DRIFT = Param("rate_radps", "rad/s", -0.1, 0.1, True, "drift rate of the indication")


def _position(lo: float, hi: float) -> Param:
    return Param("position_rad", "rad", lo, hi, False, "position it jams at (default: where it is)")


@dataclass(frozen=True)
class FailureDef:
    """One failable item of an aircraft and its modes (mode -> parameters)."""

    id: str
    system: System
    label: str
    modes: dict[str, tuple[Param, ...]]
    index: int = -1
    """Engine number - 1, or the surface's kernel index; -1 for instruments."""
    side: int = 0
    """Split surfaces: +1 left half, -1 right half (the sign of its rolling-moment gain)."""
    roll_gain: float = 0.0
    """Split surfaces: rolling-moment coefficient per rad of (left - right) deflection."""

    def describe(self) -> FailureInfo:
        return {
            "id": self.id,
            "system": self.system,
            "label": self.label,
            "modes": {m: [p.describe() for p in ps] for m, ps in self.modes.items()},
        }


def tail_lift_per_rad(profile: "Profile", derivatives: dict[str, float]) -> float:
    """Lift coefficient of the horizontal tail per rad of elevator: the profile's own lift
    increment with elevator where its data have one, else from the pitching moment the elevator
    makes, ``-Cm_de * cbar / l_t`` (``l_t`` the profile's tail arm; NaN when it gives none)."""
    cl = derivatives.get("cl_elevator", 0.0)
    if abs(cl) > 1e-6:
        return cl
    g = profile.geometry
    return -derivatives.get("cm_elevator", 0.0) * g.mac_m / g.htail_arm_m if g.htail_arm_m > 0.0 else math.nan


def split_roll_gain(profile: "Profile", surface: str, lift_per_rad: float) -> float:
    """Rolling-moment coefficient per rad of (left half - right half) deflection.

    Each half of a split surface carries half the lift increment of the whole; the increments act
    at the spanwise centroid of their half, so ``Cl = (dCL/2) (y / b) (delta_left - delta_right)``
    (lift up on the left half rolls right, positive).  For the elevator ``dCL`` is the tail's lift
    per rad (:func:`tail_lift_per_rad`) and ``y`` the centroid of an elliptically loaded half span,
    ``4/(3 pi) * b_t / 2``; for flaps ``dCL`` is the profile's lift slope with flap and ``y`` the
    flap centroid of the profile's geometry."""
    g = profile.geometry
    y = 4.0 / (3.0 * math.pi) * g.htail_span_m / 2.0 if surface == "elevator" else g.flap_centroid_y_m
    return 0.5 * lift_per_rad * y / g.span_m


def catalogue(profile: "Profile", derivatives: dict[str, float]) -> dict[str, FailureDef]:
    """Every failure this aircraft offers, by id.  ``derivatives`` holds ``cm_elevator``,
    ``cl_elevator`` and ``cl_flap`` (per rad, at the initial condition;
    :func:`sim_core.failures.manager.control_derivatives`)."""
    out: dict[str, FailureDef] = {}
    for i, e in enumerate(profile.engines):
        fid = f"engine.{i + 1}"
        out[fid] = FailureDef(
            fid, "engines", f"engine {i + 1} ({e.name})",
            {"flameout": (), "power_loss": (PERCENT,), "stuck_throttle": (LEVER,)}, index=i,
        )  # fmt: skip
    g = profile.geometry
    for fid, name in SURFACE_IDS.items():
        if name not in profile.surfaces:
            continue
        s = profile.surfaces[name]
        k = SURFACES.index(name)
        modes: dict[str, tuple[Param, ...]] = {
            "jam": (_position(s.min_rad, s.max_rad),),
            "hardover": (DIRECTION,),
            "float": (),
            "loss_of_effectiveness": (PERCENT,),
        }
        if fid in TRIM_SURFACES:
            modes["runaway_trim"] = (RATE_TRIM,)
        out[fid] = FailureDef(fid, "flight controls", fid, modes, index=k)
        if fid == "elevator":
            d = tail_lift_per_rad(profile, derivatives)
            has_geometry = math.isfinite(g.htail_span_m)
        elif fid == "flaps":
            d = derivatives.get("cl_flap", 0.0)
            has_geometry = math.isfinite(g.flap_centroid_y_m)
        else:
            continue
        if not has_geometry or not math.isfinite(d) or d == 0.0:
            continue  # the profile cannot say what a split does: not offered
        gain = split_roll_gain(profile, fid, d)
        for side, sign in (("left", 1), ("right", -1)):
            sid = f"{fid}.{side}"
            out[sid] = FailureDef(
                sid,
                "flight controls",
                f"{fid}, {side} half",
                {"jam": (_position(s.min_rad, s.max_rad),)},
                index=k,
                side=sign,
                roll_gain=gain,
            )
    for fid, modes_ in INSTRUMENT_MODES.items():
        out[fid] = FailureDef(fid, "instruments", fid, {m: ((DRIFT,) if m == "drift" else ()) for m in modes_})
    return out


# ----------------------------------------------------------------------------- specifications
@dataclass(frozen=True)
class Trigger:
    """When a failure starts and (optionally) ends.

    Exactly one start: ``now``; ``at_s`` (a sim time); ``after_s`` (a delay from arming);
    ``signal`` crossing ``value`` in ``sense`` (rising or falling) (a signal of :data:`CROSSING_SIGNALS`, SI);
    or ``mtbf_s`` (random, exponential with that mean time between failures, seeded).
    An end: ``until_s`` (a sim time) or ``for_s`` (a duration after it starts)."""

    at_s: float | None = None
    after_s: float | None = None
    signal: str | None = None
    value: float | None = None
    sense: Sense = "rising"
    mtbf_s: float | None = None
    seed: int | None = None
    """Random start: the seed (None: derived from the failure's number)."""
    until_s: float | None = None
    for_s: float | None = None

    @property
    def kind(self) -> str:
        if self.at_s is not None:
            return "at"
        if self.after_s is not None:
            return "after"
        if self.signal is not None:
            return "crossing"
        if self.mtbf_s is not None:
            return "random"
        return "now"

    def describe(self) -> str:
        k = self.kind
        if k == "at":
            start = f"at t = {self.at_s:g} s"
        elif k == "after":
            start = f"after {self.after_s:g} s"
        elif k == "crossing":
            signal, value = str(self.signal), float(self.value if self.value is not None else 0.0)
            start = f"when {label(signal)} {'rises above' if self.sense == 'rising' else 'falls below'} {fte_text(signal, value)}"
        elif k == "random":
            start = f"at random (MTBF {self.mtbf_s:g} s" + (f", seed {self.seed})" if self.seed is not None else ")")
        else:
            start = "now"
        if self.until_s is not None:
            start += f", until t = {self.until_s:g} s"
        elif self.for_s is not None:
            start += f", for {self.for_s:g} s"
        return start


@dataclass(frozen=True)
class FailureSpec:
    """A failure to inject: which item, which mode, its parameters (SI) and its trigger."""

    id: str
    mode: str
    params: dict[str, float] = field(default_factory=dict)
    trigger: Trigger = field(default_factory=Trigger)

    def describe(self) -> str:
        """``elevator jam (at 2.9 deg)``, ``engine.1 power_loss (50 %)``: in FTE units, for people."""
        p = ", ".join(_param_text(k, v) for k, v in sorted(self.params.items()))
        return f"{self.id} {self.mode}" + (f" ({p})" if p else "")


def _param_text(name: str, value: float) -> str:
    """A mode parameter as an FTE reads it (the parameters are SI: rad, rad/s, %, a fraction)."""
    if name == "position_rad":
        return f"at {value * DEG_PER_RAD:.1f} deg"
    if name == "rate_radps":
        return f"{value * DEG_PER_RAD:+.2f} deg/s"
    if name == "percent":
        return f"{value:g} %"
    if name == "direction":
        return "to the positive limit" if value > 0 else "to the negative limit"
    if name == "position":
        return f"lever at {value:.2f}"
    return f"{name}={value:g}"


TRIGGER_KEYS = ("at_s", "after_s", "signal", "value", "sense", "mtbf_s", "seed", "until_s", "for_s")


def failure_from_mapping(
    data: object, known: dict[str, FailureDef], *, where: str = "", source: str = "failure", error: type[SimError] = FailureError
) -> FailureSpec:
    """Parse and validate a failure given as a plain map (a scenario's ``[[failures]]`` entry or a
    daemon command): ``{"id": "engine.1", "mode": "flameout", "signal": "alt_msl_m", "value":
    304.8, "sense": "rising", "until_s": 300}``; parameters by name (``percent``, ``position_rad``, ...).  Raises
    :class:`FailureError` naming the key."""
    r = Reader(data, where, source, error)
    fid = r.str("id")
    if fid not in known:
        r.fail(f"unknown failure id {fid!r}; this aircraft offers: {', '.join(known)}", "id")
    d = known[fid]
    mode = r.str("mode", choices=tuple(d.modes))
    params: dict[str, float] = {}
    for p in d.modes[mode]:
        if p.required or r.has(p.name):
            params[p.name] = r.number(p.name, lo=p.lo, hi=p.hi)
    if mode == "hardover" and params.get("direction", 1.0) == 0.0:
        r.fail("direction must be +1 or -1", "direction")
    if "direction" in params:
        params["direction"] = 1.0 if params["direction"] > 0 else -1.0
    starts = [k for k in ("at_s", "after_s", "signal", "mtbf_s") if r.has(k)]
    if len(starts) > 1:
        r.fail(f"give one start of at_s, after_s, signal (with value) or mtbf_s, not {' and '.join(starts)}")
    at_s, after_s, until_s = (_optional_number(r, k, lo=0.0, hi=1e7) for k in ("at_s", "after_s", "until_s"))
    for_s = _optional_number(r, "for_s", lo=1e-3, hi=1e7)
    mtbf_s = _optional_number(r, "mtbf_s", lo=1.0, hi=1e9)
    seed = r.int("seed", lo=0) if mtbf_s is not None and r.has("seed") else None
    signal, value, sense = None, None, SENSES[0]
    if r.has("signal"):
        signal, value, sense = r.str("signal", choices=CROSSING_SIGNALS), r.number("value"), r.choice("sense", SENSES, SENSES[0])
    elif r.has("value") or r.has("sense"):
        r.fail("value and sense go with signal (a crossing trigger)")
    if until_s is not None and for_s is not None:
        r.fail("give until_s or for_s, not both")
    if until_s is not None and at_s is not None and until_s <= at_s:
        r.fail(f"until_s ({until_s:g} s) must be after at_s ({at_s:g} s)", "until_s")
    r.done()
    trigger = Trigger(
        at_s=at_s, after_s=after_s, signal=signal, value=value, sense=sense, mtbf_s=mtbf_s, seed=seed, until_s=until_s, for_s=for_s
    )
    return FailureSpec(fid, mode, params, trigger)


def _optional_number(r: Reader, key: str, *, lo: float, hi: float) -> float | None:
    return r.number(key, lo=lo, hi=hi) if r.has(key) else None


def failure_to_mapping(spec: FailureSpec) -> FailureMapping:
    """The inverse of :func:`failure_from_mapping` (for recordings and the wire)."""
    out: FailureMapping = {"id": spec.id, "mode": spec.mode, **spec.params}
    t = spec.trigger
    for k in TRIGGER_KEYS:
        v = getattr(t, k)
        if v is not None and not (k == "sense" and t.signal is None):
            out[k] = v
    return out


def catalogue_entries(known: dict[str, FailureDef]) -> list[FailureInfo]:
    """The catalogue for the wire: every failure id with its system, modes and parameters, plus
    the trigger keys."""
    return [d.describe() for d in known.values()]


def empty_overrides(n_engines: int) -> dict[str, np.ndarray]:
    """Effects of no failure at all (the shape :meth:`FailureManager.overrides` fills)."""
    return {
        "running": np.ones(max(n_engines, 1)),
        "lever": np.full(max(n_engines, 1), np.nan),  # NaN: the lever is free
        "surf_cmd": np.full(len(SURFACES), np.nan),  # NaN: the commands reach the surface
        "gain": np.ones(len(SURFACES)),
        "bias": np.zeros(len(SURFACES)),
        "asym_gain": np.zeros(len(SURFACES)),
        "asym_pos": np.zeros(len(SURFACES)),
    }
