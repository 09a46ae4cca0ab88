"""The failures of one flying aircraft: armed ones waiting for their trigger, active ones acting on
the model, and the events of their activation and clearing (definitions in :mod:`sim_core.failures.catalogue`).

:class:`FailureManager` is plain Python, advanced once per step by the executive
(:class:`~sim_core.simulation.Simulation`): :meth:`FailureManager.update` fires the triggers that are
due (from the signals at the start of the step), ends the failures whose ``until``/``for`` has come,
and :meth:`FailureManager.overrides` says what the active ones do to the commands, the engines and
the aerodynamics.  :meth:`FailureManager.indicated` turns the true signals into what the failed
instruments show.
"""

from __future__ import annotations

import copy
import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from sim_core.environment.atmosphere import cas_from_impact_pressure, impact_pressure
from sim_core.errors import FailureError
from sim_core.failures.catalogue import FailureDef, FailureSpec, empty_overrides, failure_to_mapping

ListingEntry = dict[str, object]
"""An armed or active failure as :meth:`FailureManager.listing` gives it (plain values, SI)."""
FailureEvent = dict[str, object]
"""An event of a failure (``kind``, ``t_s``, ``failure`` as :func:`failure_to_mapping` writes it, ``text``):
a plain map, for the executive's event list and the wire."""

if TYPE_CHECKING:
    from sim_core.aircraft.model import KernelModel


@dataclass
class Armed:
    uid: int
    spec: FailureSpec
    armed_s: float
    fire_s: float | None
    """Sim time it fires at (at/after/random); None for now (next update) and crossings."""
    prev: float = math.nan
    """Crossings: the signal at the previous check since arming (NaN before the first)."""


@dataclass
class Active:
    uid: int
    spec: FailureSpec
    on_s: float
    ends_s: float | None
    held: dict[str, float] = field(default_factory=dict)
    """What the failure froze when it started (positions, pressures, indications)."""


def _signal(row: dict[str, float], name: str) -> float:
    return float(row.get(name, math.nan))


class FailureManager:
    """Armed and active failures of one aircraft, and their events."""

    def __init__(self, known: dict[str, FailureDef], n_engines: int, *, first_uid: int = 1) -> None:
        """``first_uid``: the number of the first failure armed (a reset goes on numbering
        where the manager it replaces stopped, so a number names one failure for the session)."""
        self.known = known
        self.n_engines = n_engines
        self.armed: list[Armed] = []
        self.active: dict[str, Active] = {}
        self._next_uid = first_uid

    @property
    def next_uid(self) -> int:
        return self._next_uid

    def carry_over(self, old: FailureManager, old_t_s: float, t_s: float) -> list[FailureEvent]:
        """Take over the failures of ``old`` (a reset that keeps them, the clock going from
        ``old_t_s`` to ``t_s``): each active one stays active, holding what it held, for the rest
        of its duration; each armed one is armed again as it was given (an ``after_s`` counts
        from now, an ``at_s`` is a time of the new clock).  Returns the arming events."""
        events: list[FailureEvent] = []
        for fid, act in old.active.items():
            ends = None if act.ends_s is None else t_s + max(0.0, act.ends_s - old_t_s)
            self.active[fid] = Active(act.uid, act.spec, t_s, ends, dict(act.held))
            until = "" if ends is None else f" (until t = {ends:.1f} s)"
            kept = self._event("failure_active", act.spec, t_s, f"{act.spec.describe()} kept over the reset{until}", act.uid)
            kept["why"] = "kept"  # still active, not fired again: no "fired" mark, history "kept"
            events.append(kept)
        for a in old.armed:
            try:
                events += self.arm(a.spec, t_s, stack=True)[1]
            except FailureError as exc:  # its interval is past on the new clock: say so, do not fail the reset
                events.append(self._event("failure_disarmed", a.spec, t_s, f"{a.spec.describe()} not kept: {exc}", a.uid))
        self._next_uid = max(self._next_uid, old.next_uid)
        return events

    # --- commands -----------------------------------------------------------------------------
    def arm(self, spec: FailureSpec, t_s: float, *, replace: bool = False, stack: bool = False) -> tuple[int, list[FailureEvent]]:
        """Arm ``spec`` (validated by :func:`~sim_core.failures.catalogue.failure_from_mapping`); it fires at
        the next :meth:`update` whose conditions hold.  An item holds one pending arm: a second
        one is refused, naming the first and its fire time (an FTE who armed engine.1 for t = 45 s
        must not lose that by arming it again), unless ``replace``: then the first is disarmed
        (a ``failure_replaced`` event) and the new one armed.  ``stack``: keep both (a scenario's
        schedule may fail one item twice).  Returns its number and the events."""
        if spec.id not in self.known:
            raise FailureError(f"unknown failure id {spec.id!r}")
        pending = [] if stack else [a for a in self.armed if a.spec.id == spec.id]
        if pending and not replace:
            a = pending[0]
            when = (
                f"fires at t = {a.fire_s:.1f} s" if a.fire_s is not None and a.spec.trigger.kind != "random" else a.spec.trigger.describe()
            )
            raise FailureError(f"{spec.id} is already armed (uid {a.uid}, {when}): disarm it or send replace = true")
        self._check_combination(spec, ignore=[a.uid for a in pending])
        t = spec.trigger
        if t.kind == "at" and t.at_s is not None and t.at_s < t_s and t.until_s is not None and t.until_s <= t_s:
            raise FailureError(f"{spec.id}: its whole interval ({t.at_s:g}..{t.until_s:g} s) is already past (t = {t_s:.2f} s)")
        if t.until_s is not None and t.until_s <= t_s:
            raise FailureError(f"{spec.id}: until_s = {t.until_s:g} s is already past (t = {t_s:.2f} s)")
        fire: float | None = None
        if t.kind == "at":
            fire = t.at_s
        elif t.kind == "after":
            fire = t_s + float(t.after_s or 0.0)
        uid = self._next_uid
        if t.kind == "random" and t.mtbf_s is not None:  # kind "random" means mtbf_s is given
            # no seed given: one from the failure's number, so two random failures differ
            rng = np.random.default_rng(t.seed if t.seed is not None else 7919 * uid)
            fire = t_s + float(rng.exponential(t.mtbf_s))
        start = fire if fire is not None else (t_s if t.kind == "now" else None)
        if start is not None and t.until_s is not None and t.until_s <= start:
            raise FailureError(f"{spec.id}: it would start at t = {start:g} s, after its end until_s = {t.until_s:g} s")
        self._next_uid += 1
        events = []
        for a in pending:
            self.armed.remove(a)
            events.append(
                self._event("failure_replaced", a.spec, t_s, f"{a.spec.describe()} (uid {a.uid}) disarmed: replaced by uid {uid}", a.uid)
            )
        self.armed.append(Armed(uid, spec, t_s, fire))
        when = f" (fires at t = {fire:.1f} s)" if fire is not None and t.kind not in ("at", "random") else ""
        events.append(self._event("failure_armed", spec, t_s, f"{spec.describe()} armed: {t.describe()}{when}", uid))
        return uid, events

    def _check_combination(self, spec: FailureSpec, *, ignore: list[int]) -> None:
        """One surface cannot be failed whole and split, nor both halves at once: refuse."""
        base, _, side = spec.id.partition(".")
        if spec.id.startswith("engine.") or base not in ("elevator", "aileron", "rudder", "flaps"):
            return
        others = {f"{base}.left", f"{base}.right"} - {spec.id} if side else {f"{base}.left", f"{base}.right"}
        if side:
            others.add(base)
        busy = sorted({a.spec.id for a in self.armed if a.uid not in ignore} | set(self.active))
        clash = [o for o in busy if o in others]
        if clash:
            raise FailureError(f"{spec.id} cannot be combined with {', '.join(clash)} (armed or active): clear it first")

    def disarm(self, uid: int, t_s: float) -> FailureEvent:
        """Disarm the armed failure number ``uid``; returns its event."""
        for a in self.armed:
            if a.uid == uid:
                self.armed.remove(a)
                return self._event("failure_disarmed", a.spec, t_s, f"{a.spec.describe()} (uid {a.uid}) disarmed", a.uid)
        raise FailureError(f"no armed failure number {uid}; armed: {', '.join(str(a.uid) for a in self.armed) or 'none'}")

    def clear(self, fid: str, t_s: float, *, why: str = "cleared") -> list[FailureEvent]:
        """End the active failure of ``fid`` and disarm any armed one on it."""
        if fid not in self.active and not any(a.spec.id == fid for a in self.armed):
            raise FailureError(f"{fid} has no active or armed failure; active: {', '.join(self.active) or 'none'}")
        events = []
        for a in [a for a in self.armed if a.spec.id == fid]:
            self.armed.remove(a)
            events.append(self._event("failure_disarmed", a.spec, t_s, f"{a.spec.describe()} (uid {a.uid}) disarmed", a.uid))
        if fid in self.active:
            act = self.active.pop(fid)
            ev = self._event("failure_cleared", act.spec, t_s, f"{act.spec.describe()} {why} after {t_s - act.on_s:.1f} s", act.uid)
            ev["why"] = why  # "ended": its until/for came; "cleared": a command or a reset
            events.append(ev)
        return events

    def clear_all(self, t_s: float) -> list[FailureEvent]:
        events = []
        for fid in sorted(set(self.active) | {a.spec.id for a in self.armed}):
            events += self.clear(fid, t_s)
        return events

    @property
    def busy(self) -> bool:
        """Anything armed or active (the executive then steps one step at a time)."""
        return bool(self.armed or self.active)

    # --- stepping -----------------------------------------------------------------------------
    def update(self, t_s: float, row: dict[str, float], surf: np.ndarray, lever: np.ndarray, *, eps_s: float = 0.0) -> list[FailureEvent]:
        """Fire what is due and end what has run its time, at sim time ``t_s`` with the signals
        ``row`` and the surface positions / levers now.  Times within ``eps_s`` (half a step) count
        as reached, so a time on a step boundary is not missed by rounding.  Returns the events."""
        events: list[FailureEvent] = []
        for fid, act in list(self.active.items()):
            if act.ends_s is not None and t_s + eps_s >= act.ends_s:
                events += self.clear(fid, t_s, why="ended")
        for a in list(self.armed):
            t = a.spec.trigger
            if t.until_s is not None and t_s + eps_s >= t.until_s:
                self.armed.remove(a)  # its whole interval passed before it fired (a crossing never came)
                events.append(
                    self._event(
                        "failure_disarmed",
                        a.spec,
                        t_s,
                        f"{a.spec.describe()} (uid {a.uid}) disarmed: until t = {t.until_s:g} s passed before it fired",
                        a.uid,
                    )
                )
                continue
            if not self._due(a, t_s + eps_s, row):
                continue
            self.armed.remove(a)
            spec = a.spec
            if spec.id in self.active:
                old = self.active[spec.id]
                events.append(
                    self._event("failure_replaced", old.spec, t_s, f"{old.spec.describe()} replaced by {spec.describe()}", old.uid)
                )
            t = spec.trigger
            ends = t.until_s if t.until_s is not None else (t_s + t.for_s if t.for_s is not None else None)
            act = Active(a.uid, spec, t_s, ends, self._capture(spec, row, surf, lever))
            self.active[spec.id] = act
            events.append(self._event("failure_active", spec, t_s, f"{spec.describe()} active ({t.describe()})", a.uid))
        return events

    def _due(self, a: Armed, t_s: float, row: dict[str, float]) -> bool:
        t = a.spec.trigger
        if t.kind == "now":
            return True
        if t.kind == "crossing":
            prev = a.prev
            now = _signal(row, str(t.signal))
            a.prev = now
            v = float(t.value if t.value is not None else 0.0)
            if not (math.isfinite(prev) and math.isfinite(now)):
                return False
            return prev < v <= now if t.sense == "rising" else prev > v >= now
        return a.fire_s is not None and t_s >= a.fire_s

    def _capture(self, spec: FailureSpec, row: dict[str, float], surf: np.ndarray, lever: np.ndarray) -> dict[str, float]:
        d = self.known[spec.id]
        held: dict[str, float] = {}
        if d.system == "engines":
            held["lever"] = float(spec.params.get("position", lever[d.index]))
        elif d.system == "flight controls":
            if spec.mode == "jam":  # the one mode that holds a position (the others: _position)
                held["position"] = float(spec.params.get("position_rad", surf[d.index]))
        else:
            ps = _signal(row, "pressure_pa")
            held["ps"] = ps
            held["pt"] = ps + impact_pressure(ps, _signal(row, "mach"))
            for k in ("alt_ind_m", "phi_ind_rad", "theta_ind_rad", "psi_ind_rad", "ias_ind_mps"):
                held[k] = _signal(row, k)
            held["t0"] = _signal(row, "t_s")
        return held

    def _event(self, kind: str, spec: FailureSpec, t_s: float, text: str, uid: int) -> FailureEvent:
        return {"kind": kind, "t_s": t_s, "uid": uid, "failure": failure_to_mapping(spec), "text": text}

    # --- effects ------------------------------------------------------------------------------
    def overrides(self, model_min: np.ndarray, model_max: np.ndarray, dt: float, trim: np.ndarray) -> dict[str, np.ndarray]:
        """What the active failures do this step: engine ``running`` fractions, stuck ``lever``
        positions (NaN = free), surface command overrides (NaN = the commands pass), the
        aerodynamic gain/bias and asymmetric rolling-moment terms per surface.  A runaway trim
        moves ``trim`` (the executive's trim array) by one step, up to the travel limit."""
        o = empty_overrides(self.n_engines)
        for act in self.active.values():
            d = self.known[act.spec.id]
            m, p = act.spec.mode, act.spec.params
            k = d.index
            if d.system == "engines":
                if m == "flameout":
                    o["running"][k] = 0.0
                elif m == "power_loss":
                    o["running"][k] = max(1e-9, 1.0 - p["percent"] / 100.0) if p["percent"] < 100.0 else 0.0
                else:
                    o["lever"][k] = act.held["lever"]
            elif d.system == "flight controls" and d.side != 0:
                pos = act.held["position"]
                o["gain"][k] *= 0.5
                o["bias"][k] += 0.5 * pos
                o["asym_gain"][k] = d.side * d.roll_gain
                o["asym_pos"][k] = pos
            elif d.system == "flight controls":
                if m == "jam":
                    o["surf_cmd"][k] = act.held["position"]
                elif m == "hardover":
                    o["surf_cmd"][k] = model_max[k] if p["direction"] > 0 else model_min[k]
                elif m == "float":
                    o["surf_cmd"][k] = 0.0
                elif m == "loss_of_effectiveness":
                    o["gain"][k] *= 1.0 - p["percent"] / 100.0
                elif m == "runaway_trim":
                    trim[k] = min(max(trim[k] + p["rate_radps"] * dt, model_min[k]), model_max[k])
        return o

    def indicated(self, row: dict[str, float]) -> dict[str, float]:
        """The indicated signals (``*_ind_*``) the failed instruments show, from the true ``row``
        (which already holds the healthy indications).  Only the failed ones are returned."""
        out: dict[str, float] = {}
        pitot = self.active.get("pitot")
        static = self.active.get("static")
        if pitot or static:
            ps_true = _signal(row, "pressure_pa")
            pt_true = ps_true + impact_pressure(ps_true, _signal(row, "mach"))
            pt = pitot.held["pt"] if pitot else pt_true
            ps = static.held["ps"] if static else ps_true
            out["ias_ind_mps"] = cas_from_impact_pressure(pt - ps)
            if static:
                out["alt_ind_m"] = static.held["alt_ind_m"]
                out["vs_ind_mps"] = 0.0
        t = _signal(row, "t_s")
        att = self.active.get("attitude")
        if att:
            drift = att.spec.params.get("rate_radps", 0.0) * (t - att.held["t0"]) if att.spec.mode == "drift" else 0.0
            if att.spec.mode == "frozen":
                out["phi_ind_rad"], out["theta_ind_rad"] = att.held["phi_ind_rad"], att.held["theta_ind_rad"]
            else:
                out["phi_ind_rad"] = _signal(row, "phi_rad") + drift
                out["theta_ind_rad"] = _signal(row, "theta_rad") + drift
        hdg = self.active.get("heading")
        if hdg:
            if hdg.spec.mode == "frozen":
                out["psi_ind_rad"] = hdg.held["psi_ind_rad"]
            else:
                out["psi_ind_rad"] = (_signal(row, "psi_rad") + hdg.spec.params.get("rate_radps", 0.0) * (t - hdg.held["t0"])) % (
                    2.0 * math.pi
                )
        return out

    # --- observation ----------------------------------------------------------------------------
    def listing(self, t_s: float, row: dict[str, float] | None = None, surf: np.ndarray | None = None) -> dict[str, list[ListingEntry]]:
        """Armed failures (their fire time and the time to go where it is known, not for a random
        one, drawn at arming but meant to surprise; for a crossing
        the signal's value now and the distance to its threshold, from ``row``) and active ones
        (since when, until when, and the position a surface is held at: the jam's, or where a
        hardover or a floating surface is now, from ``surf``).  SI, like the wire."""
        armed: list[ListingEntry] = []
        for a in self.armed:
            e: ListingEntry = {"uid": a.uid, **failure_to_mapping(a.spec), "trigger": a.spec.trigger.describe()}
            t = a.spec.trigger
            if t.kind == "random":  # drawn at arming, but not shown: a random failure is meant to surprise
                e["fires_at_t_s"] = None
            elif a.fire_s is not None:
                e["fires_in_s"] = max(0.0, a.fire_s - t_s)
                e["fires_at_t_s"] = a.fire_s
            elif t.kind == "now":
                e["fires_in_s"], e["fires_at_t_s"] = 0.0, t_s
            else:
                e["fires_at_t_s"] = None
            if t.kind == "crossing" and t.signal is not None:
                now = _signal(row or {}, t.signal)
                threshold = float(t.value if t.value is not None else 0.0)
                e["watch"] = {"signal": t.signal, "now": now, "threshold": threshold, "direction": t.sense, "to_go": threshold - now}
            armed.append(e)
        active: list[ListingEntry] = []
        for act in self.active.values():
            e = {"uid": act.uid, **failure_to_mapping(act.spec), "trigger": act.spec.trigger.describe(), "since_s": act.on_s}
            if act.ends_s is not None:
                e["ends_in_s"] = max(0.0, act.ends_s - t_s)
                e["ends_at_t_s"] = act.ends_s
            position = self._position(act, surf)
            if position is not None:
                e["position_rad"] = position
            active.append(e)
        return {"armed": armed, "active": active}

    def _position(self, act: Active, surf: np.ndarray | None) -> float | None:
        """The ``position_rad`` of an active surface failure, for the FTE who reads where the
        failed surface is: a ``jam`` the position it holds (its given one, or where the surface was
        when it jammed); a ``hardover`` or a ``float`` the surface's position now, from ``surf``
        (it runs at its rate to the stop or to neutral: the onset position would be wrong a moment
        later).  None for the modes that hold no position: ``loss_of_effectiveness`` (the surface
        still follows the commands, only its effect is reduced) and ``runaway_trim`` (the trim
        moves on, with the pilot's input on top): the surface signals (``elevator_rad``, ...) show
        where they are, and a listed position would read as a surface held there.  None too for
        engines and instruments."""
        d = self.known.get(act.spec.id)
        if d is None or d.system != "flight controls":
            return None
        if act.spec.mode == "jam":
            return act.held.get("position")
        if act.spec.mode in ("hardover", "float") and surf is not None:
            return float(surf[d.index])
        return None

    def snapshot(self) -> dict[str, object]:
        return copy.deepcopy({"armed": self.armed, "active": self.active, "next": self._next_uid})

    def restore(self, snap: dict[str, object]) -> None:
        s = copy.deepcopy(snap)
        armed, active, next_uid = s.get("armed"), s.get("active"), s.get("next")
        if not (isinstance(armed, list) and isinstance(active, dict) and isinstance(next_uid, int)):
            raise FailureError("not a snapshot of the failures (FailureManager.snapshot)")
        # the numbering goes on: a failure armed after a recall must not take the number of one
        # armed since the snapshot (the session's history still names it)
        self.armed, self.active, self._next_uid = armed, active, max(self._next_uid, next_uid)


def control_derivatives(sim_model: KernelModel, alpha_rad: float, mach: float, surf: np.ndarray) -> dict[str, float]:
    """``cm_elevator``, ``cl_elevator`` and ``cl_flap`` (per rad) of a compiled model by central
    differences of its aerodynamic coefficients at ``alpha_rad``, ``mach`` and the surface
    positions ``surf``.  Lift is the stability-axis CL, or -CZ for body-axis force data (the
    difference is of order alpha^2 at these angles)."""
    from sim_core.aircraft import aero as aero_mod
    from sim_core.aircraft.model import S_AILERON, S_ELEVATOR, S_FLAP, S_RUDDER, make_scratch

    scr = make_scratch(sim_model, 12)
    am = sim_model.aero
    h = 0.01

    def coef(var: int, value: float) -> np.ndarray:
        av = scr.aero_var
        av[:] = 0.0
        av[aero_mod.ALPHADOT_HAT] = 1.0
        av[aero_mod.ALPHA] = alpha_rad
        av[aero_mod.SIGN_BETA] = 1.0
        av[aero_mod.MACH] = mach
        av[aero_mod.ELEVATOR] = surf[S_ELEVATOR]
        av[aero_mod.AILERON] = surf[S_AILERON]
        av[aero_mod.RUDDER] = surf[S_RUDDER]
        av[aero_mod.FLAP] = surf[S_FLAP]
        av[var] += value
        aero_mod.coefficients(am, av, scr.aero_idx, scr.aero_frac, scr.coef, scr.coef_ad)
        return scr.coef.copy()

    dm = (coef(aero_mod.ELEVATOR, h) - coef(aero_mod.ELEVATOR, -h)) / (2 * h)  # the whole vector
    df = (coef(aero_mod.FLAP, h) - coef(aero_mod.FLAP, -h)) / (2 * h)
    # lift slope with flap: stability-axis CL is slot 2; body-axis CZ (slot 2) is -CL near alpha 0
    lift = 1.0 if am.force_axes != 0 else -1.0
    return {"cm_elevator": float(dm[4]), "cl_elevator": lift * float(dm[2]), "cl_flap": lift * float(df[2])}
