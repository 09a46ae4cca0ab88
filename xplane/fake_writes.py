"""What the fake X-Plane makes of the DREFs written to it: each is stored when that version has
the dataref and it is writable (else ignored, logged), then mapped back onto its flight model (our
engine):

* **failure datarefs** (6 = failed): the reverse of the catalogue's failure writes, whole modes
  only (the largest dataref set that is all failed wins); ``sim.fail`` / ``sim.clear_failure``;
* **weather datarefs**: :func:`xplane.weather.weather_from_datarefs` at the next frame
  (:meth:`FlightModelWrites.apply_weather`), ``sim.set_weather``;
* **loading**: fuel per tank, the payload spread over the stations in proportion, the CG offset
  (m, + aft; XP12 also in % MAC): ``sim.set_loading``;
* **pilot inputs**: the yoke, pedal and throttle ratios;
* **visual mode**: ``override_planepath[0]`` = 1 freezes the flight model at its pose (VEHX too:
  fact ``vehx_sets_override_planepath``); 0 hands the aircraft back, re-trimmed at the pose (same
  airspeed, the pose's heading), or flying on from where it froze when it cannot trim.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

from sim_core.analysis.trim import TrimTarget
from sim_core.environment.earth import north_east_from_lat_lon
from sim_core.environment.weather import weather_from_mapping, weather_to_mapping
from sim_core.errors import SimError
from sim_core.simulation import Simulation
from xplane.catalogue import Catalogue
from xplane.catalogue_schema import ENGINE_ID
from xplane.fake_store import DatarefStore, failure_paths, split, weather_paths
from xplane.messages import Vehs, Vehx

log = logging.getLogger("xplane.fake")

PILOT = ("stick_pitch", "stick_roll", "pedal")
Params = tuple[tuple[str, float], ...]


@dataclass(frozen=True)
class Pose:
    """Where the aircraft is held while X-Plane's flight model is off (X-Plane's units)."""

    lat_deg: float
    lon_deg: float
    ele_msl_m: float
    psi_true_deg: float
    theta_deg: float
    phi_deg: float


@dataclass(frozen=True)
class _FailureCandidate:
    fid: str
    mode: str
    params: Params
    datarefs: frozenset[str]


def failure_table(cat: Catalogue, n_engines: int) -> list[_FailureCandidate]:
    """Every (failure id, mode, params) the catalogue maps, with its dataref set, largest first."""
    out = []
    for (fid, mode), fm in cat.failures.items():
        if fm.unsupported is not None:
            continue
        ids = (
            [(f"engine.{n}", {"n": n, "n0": n - 1}) for n in range(1, min(n_engines, cat.max_engines) + 1)]
            if fid == ENGINE_ID
            else [(fid, {})]
        )
        params = tuple((p, v) for p, (v, _) in fm.requires.items())
        variants = [((), fm.datarefs)] if not fm.positive else [((("direction", 1.0),), fm.positive), ((("direction", -1.0),), fm.negative)]
        for real_id, subs in ids:
            for extra, drefs in variants:
                out.append(_FailureCandidate(real_id, mode, params + extra, frozenset(d.format(**subs) for d in drefs)))
    return sorted(out, key=lambda c: -len(c.datarefs))


class FlightModelWrites:
    """The DREFs of one fake X-Plane onto its flight model ``sim`` (see the module docstring)."""

    def __init__(self, cat: Catalogue, sim: Simulation, store: DatarefStore) -> None:
        self.cat, self.sim, self.store = cat, sim, store
        self.pose: Pose | None = None
        """Set while the flight model is off (visual mode)."""
        self._failure_paths = failure_paths(cat)
        self._weather_paths = weather_paths(cat)
        self._loading_paths = {cat.loading.fuel_tanks.dataref, cat.loading.payload.dataref, cat.loading.cg_offset.dataref}
        self._cg_mac_path = cat.signals["cg_x_mac"].dataref if "cg_x_mac" in cat.signals else None
        self._candidates = failure_table(cat, sim.n_engines)
        self._applied: dict[str, tuple[str, Params]] = {}
        self._cg_offset_m = 0.0
        self._weather_dirty = False

    @property
    def visual(self) -> bool:
        """True while X-Plane's flight model is overridden (``override_planepath[0]`` != 0)."""
        return self.store.read(self.cat.aux_path("override_planepath")) != 0.0

    def reset(self) -> None:
        """The flight model was reset (a start, or a divergence): nothing applied any more; the
        failure datarefs still set are applied again."""
        self._applied.clear()
        self._cg_offset_m = 0.0
        self.pose = None
        self.sync_failures()

    def apply(self, path: str, value: float) -> bool:
        """A DREF: stored when ``path`` exists and is writable, then its effect on the flight;
        returns whether it was taken."""
        base, i = split(path)
        if not self.store.exists(base):
            log.info("DREF %s = %g: X-Plane %d has no such dataref (ignored)", path, value, self.cat.version)
            return False
        if not self.store.writable(base):
            log.info("DREF %s = %g: read-only (ignored)", path, value)
            return False
        if self.store.is_int(base):
            value = float(math.trunc(value)) if math.isfinite(value) else 0.0  # an int dataref takes the integer part
        self.store.write(path, value)
        override = self.cat.aux["override_planepath"]
        if base in self._failure_paths:
            self.sync_failures()
        elif base in self._weather_paths:
            self._weather_dirty = True
        elif base in self._loading_paths or base == self._cg_mac_path:
            self._apply_loading(base, i, value)
        elif path == self.cat.aux_path("override_planepath") or (base == override.dataref and i is None):
            self._set_visual(value != 0.0)
        else:
            self._apply_control(base, i, value)
        return True

    # ------------------------------------------------------------------------------ failures
    def recover_all(self) -> None:
        """RESE: every failure dataref back to working."""
        for p in self._failure_paths:
            self.store.write(p, float(self.cat.ok_value))
        self.sync_failures()

    def sync_failures(self) -> None:
        """The sim's failures to match the failure datarefs (6 = failed, others working)."""
        failed = {p for p in self._failure_paths if self.store.read(p) == float(self.cat.failed_value)}
        chosen: dict[str, tuple[str, Params]] = {}
        covered: set[str] = set()
        for c in self._candidates:
            if c.datarefs <= failed and not (c.datarefs & covered) and c.fid not in chosen:
                chosen[c.fid] = (c.mode, c.params)
                covered |= c.datarefs
        for fid in list(self._applied):
            if chosen.get(fid) != self._applied[fid]:
                del self._applied[fid]
                self.sim.clear_failure(fid)
                log.info("failure cleared: %s", fid)
        for fid, (mode, params) in chosen.items():
            if fid in self._applied:
                continue
            try:
                self.sim.fail({"id": fid, "mode": mode, **dict(params)})
            except SimError as exc:
                log.warning("failure %s %s: the fake's aircraft cannot take it: %s", fid, mode, exc)
                continue
            self._applied[fid] = (mode, params)
            log.info("failure applied: %s %s%s", fid, mode, "".join(f" {k}={v:g}" for k, v in params))
        for p in sorted(failed - covered):
            log.info("failure dataref %s = 6 stored; no whole failure mode of ours matches it", p)

    # ------------------------------------------------------------------------------- weather
    def apply_weather(self) -> None:
        """The weather datarefs written since the last frame, as the flight model's weather."""
        if not self._weather_dirty:
            return
        self._weather_dirty = False
        sim = self.sim
        try:
            m = self.cat.weather_from_datarefs(
                self.store.read, ground_msl_m=sim.scenario.environment.terrain_m, unchanged=weather_to_mapping(sim.weather.spec)
            )
            sim.set_weather(weather_from_mapping(m, f"X-Plane {self.cat.version} weather datarefs"))
        except SimError as exc:
            log.warning("weather datarefs stored; the fake's weather cannot take them: %s", exc)
            return
        log.info("weather applied: %s", next((e["text"] for e in reversed(sim.pop_events()) if e["kind"] == "weather"), "set"))

    # ------------------------------------------------------------------------------- loading
    def _apply_loading(self, base: str, i: int | None, value: float) -> None:
        sim, lm = self.sim, self.cat.loading
        try:
            if base == lm.fuel_tanks.dataref:
                tanks = sim.profile.tanks
                if (i or 0) >= len(tanks):
                    log.info("fuel tank %d: the fake's %s has %d tanks (stored only)", (i or 0) + 1, sim.profile.name, len(tanks))
                    return
                sim.set_loading(fuel_kg={tanks[i or 0].name: lm.fuel_tanks.to_si(value)})
            elif base == lm.payload.dataref:
                total, now = lm.payload.to_si(value), sim.current_loading()["payload_kg"]
                weights = now if sum(now.values()) > 0.0 else {s.name: s.max_kg for s in sim.profile.stations}
                norm = sum(weights.values()) or 1.0
                sim.set_loading(payload_kg={k: total * w / norm for k, w in weights.items()})
            elif base == lm.cg_offset.dataref:
                offset = lm.cg_offset.to_si(value)
                sim.set_loading(cg_x_mac=sim.cg_x_mac + (offset - self._cg_offset_m) / sim.profile.geometry.mac_m)
                self._cg_offset_m = offset
            else:  # XP12 cg_offset_z_mac
                sim.set_loading(cg_x_mac=self.cat.signal("cg_x_mac").to_si(value))
        except SimError as exc:
            log.warning("loading write %s = %g: the fake's aircraft cannot take it: %s", base, value, exc)
            return
        s = sim.signals()
        log.info("loading applied: mass %.1f kg, fuel %.1f kg, CG %.1f %% MAC", s["mass_kg"], s["fuel_kg"], 100.0 * s["cg_x_mac"])

    # -------------------------------------------------------------------------- pilot inputs
    def _apply_control(self, base: str, i: int | None, value: float) -> None:
        """Pilot inputs written to the yoke and throttle ratios reach the sim."""
        cat, sim = self.cat, self.sim
        try:
            for name in PILOT:
                if base == cat.signals[name].dataref:
                    sim.set_pilot(**{name: min(1.0, max(-1.0, value))})
                    return
            if base == cat.signals["throttle_cmd"].dataref:
                sim.set_throttle(min(1.0, max(0.0, value)))
            elif base == cat.signals["throttle_{i}"].dataref and i is not None and i < sim.n_engines:
                levers = [sim.signals()[f"throttle_{k + 1}"] for k in range(sim.n_engines)]
                levers[i] = min(1.0, max(0.0, value))
                sim.set_throttle(levers)
        except SimError as exc:
            log.warning("control write %s = %g refused: %s", base, value, exc)

    # --------------------------------------------------------------------------- visual mode
    def on_pose(self, m: Vehx | Vehs) -> None:
        """VEHX (the flight model off, the aircraft held at the pose) or VEHS (moved once, flying on)."""
        if m.aircraft != 0:
            log.debug("%s for aircraft %d: other aircraft are not emulated", type(m).__name__.upper(), m.aircraft)
            return
        cat, once = self.cat, isinstance(m, Vehs)
        if not once and not self.visual:
            self.store.write(cat.aux_path("override_planepath"), 1.0)  # fact vehx_sets_override_planepath
            log.info("VEHX: the flight model is off (override_planepath[0] = 1)")
        self.pose = Pose(m.lat_deg, m.lon_deg, m.ele_msl_m, m.psi_true_deg, m.theta_deg, m.phi_deg)
        ground = self.sim.scenario.environment.terrain_m
        pose = {"lat_deg": m.lat_deg, "lon_deg": m.lon_deg, "alt_msl_m": m.ele_msl_m, "alt_agl_m": m.ele_msl_m - ground,
                "psi_rad": m.psi_true_deg % 360.0, "theta_rad": m.theta_deg, "phi_rad": m.phi_deg}  # fmt: skip
        for name, v in pose.items():  # in X-Plane's units (degrees), whatever our names say
            self.store.write(cat.signal(name).path, v)
        if once:
            self._retrim_at_pose()
            self.pose = None

    def _set_visual(self, on: bool) -> None:
        if on and self.pose is None:
            s = self.sim.signals()
            self.pose = Pose(s["lat_deg"], s["lon_deg"], s["alt_msl_m"], math.degrees(s["psi_rad"]),
                             math.degrees(s["theta_rad"]), math.degrees(s["phi_rad"]))  # fmt: skip
            log.info("override_planepath[0] = 1: the flight model is off")
        elif not on and self.pose is not None:
            log.info("override_planepath[0] = 0: the flight model flies again from the pose")
            self._retrim_at_pose()
            self.pose = None

    def _retrim_at_pose(self) -> None:
        """Fly on from the pose: trimmed there at the airspeed the aircraft had (or on where it froze)."""
        if self.pose is None:
            return
        p, sim, env = self.pose, self.sim, self.sim.scenario.environment
        north, east = north_east_from_lat_lon(env.origin_lat_rad, env.origin_lon_rad, math.radians(p.lat_deg), math.radians(p.lon_deg))
        heading = math.radians(p.psi_true_deg) % (2.0 * math.pi)
        try:
            sim.trim(TrimTarget(tas_mps=sim.signals()["tas_mps"], alt_m=p.ele_msl_m, heading_rad=heading, north_m=north, east_m=east))
        except SimError as exc:
            log.warning("cannot trim at the pose (%s): flying on from where the flight model stopped", exc)


__all__ = ["FlightModelWrites", "Pose", "failure_table"]
