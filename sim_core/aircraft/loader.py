"""Read an aircraft profile (TOML) into a :class:`~sim_core.aircraft.profile.Profile`, strictly.

An unknown key, a missing key or a bad value is a :class:`~sim_core.errors.ProfileError` naming the
file and the key path.  The format is documented in ``docs/profiles.md``.
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path

import numpy as np

from sim_core.aircraft import aero as aero_mod
from sim_core.aircraft import propulsion
from sim_core.aircraft.aero import COEFFICIENT_SLOTS, AeroModel, Term
from sim_core.aircraft.mass import MassModel, inertia_tensor
from sim_core.aircraft.model import SURFACES
from sim_core.aircraft.profile import CgEnvelope, Cruise, Geometry, Limits, Profile, Station, Surface, Tank
from sim_core.aircraft.propulsion import Engine
from sim_core.aircraft.tables import Axis, Table
from sim_core.errors import ProfileError
from sim_core.tomlread import Reader, load_toml

AERO_KINDS = {base: ("angle" if kind == "angle" else "dimensionless") for base, (_, kind) in aero_mod.AERO_VARIABLES.items()}
INF = float("inf")
NO_LIMITS = Limits(
    max_mass_kg=INF,
    vne_mps=INF,
    mmo=INF,
    stall_alpha_rad=np.pi / 2,
    cg_envelope=CgEnvelope(np.array([0.0]), np.array([-INF]), np.array([INF])),
)
"""What a profile without a [limits] table gets (the check-case vehicles)."""
ENGINE_KINDS = {"power_pct": "dimensionless", "alt": "length", "mach": "dimensionless", "throttle": "dimensionless"}


def bundled_profiles() -> list[str]:
    """Names of the profiles shipped with ftelab."""
    return sorted(p.name[:-5] for p in resources.files("profiles").iterdir() if p.name.endswith(".toml"))


def resolve_profile(name_or_path: str | Path) -> Path:
    """A profile path from a path or the name of a bundled profile."""
    p = Path(name_or_path)
    if p.suffix == ".toml" or p.exists():
        if not p.exists():
            raise ProfileError(f"{p}: no such profile file")
        return p
    candidate = resources.files("profiles") / f"{name_or_path}.toml"
    if candidate.is_file():
        return Path(str(candidate))
    raise ProfileError(f"no profile named {str(name_or_path)!r}; bundled profiles: {', '.join(bundled_profiles())}")


def load_profile(name_or_path: str | Path) -> Profile:
    """Load and validate a profile."""
    path = resolve_profile(name_or_path)
    top = Reader(load_toml(path, ProfileError), "", str(path), ProfileError)
    meta = top.table("profile")
    name = meta.str("name")
    title = meta.str("title")
    source = meta.str("source")
    raw_notes = meta.raw("notes", [])
    if not isinstance(raw_notes, list) or not all(isinstance(n, str) for n in raw_notes):
        meta.fail("expected a list of strings", "notes")
    notes = tuple(raw_notes)
    meta.done()

    geometry = _geometry(top.table("geometry"))
    stations = tuple(_station(r) for r in top.tables("stations"))
    tanks = tuple(_tank(r) for r in top.tables("tanks"))
    _unique(top, "stations", [s.name for s in stations])
    _unique(top, "tanks", [t.name for t in tanks])
    mass = _mass(top.table("mass"), geometry, stations, tanks)
    engines = tuple(_engine(r) for r in top.tables("engines"))
    if engines and not tanks:
        top.fail("a profile with engines needs at least one fuel tank", "tanks")
    surfaces = _surfaces(top.table("surfaces", required=False))
    aero = _aero(top.table("aero"))
    lim_r = top.table("limits", required=False)
    limits = _limits(lim_r) if lim_r is not None else NO_LIMITS
    cr_r = top.table("cruise", required=False)
    cruise = _cruise(cr_r) if cr_r is not None else Cruise(alt_m=0.0, tas_mps=0.0)
    top.done()
    return Profile(
        name=name,
        title=title,
        source=source,
        path=str(path),
        geometry=geometry,
        mass=mass,
        stations=stations,
        tanks=tanks,
        engines=engines,
        surfaces=surfaces,
        aero=aero,
        limits=limits,
        cruise=cruise,
        notes=notes,
    )


def _unique(r: Reader, key: str, names: list[str]) -> None:
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        r.fail(f"duplicate name(s): {', '.join(dup)}", key)


def _geometry(r: Reader) -> Geometry:
    g = Geometry(
        wing_area_m2=r.quantity("wing_area", "area", lo=1e-9),
        span_m=r.quantity("span", "length", lo=1e-9),
        mac_m=r.quantity("mac", "length", lo=1e-9),
        mac_le_x_m=r.quantity("mac_le_x", "length", 0.0),
        htail_arm_m=r.quantity("htail_arm", "length", math.nan, lo=1e-3),
        htail_span_m=r.quantity("htail_span", "length", math.nan, lo=1e-3),
        flap_centroid_y_m=r.quantity("flap_centroid_y", "length", math.nan, lo=0.0),
    )
    r.done()
    return g


def _station(r: Reader) -> Station:
    s = Station(
        name=r.str("name"),
        position_m=r.vector("position", "length"),
        max_kg=r.quantity("max", "mass", lo=0.0),
        default_kg=r.quantity("default", "mass", 0.0, lo=0.0),
    )
    if s.default_kg > s.max_kg:
        r.fail(f"default load {s.default_kg:g} kg exceeds the station maximum {s.max_kg:g} kg")
    r.done()
    return s


def _tank(r: Reader) -> Tank:
    t = Tank(
        name=r.str("name"),
        position_m=r.vector("position", "length"),
        capacity_kg=r.quantity("capacity", "mass", lo=0.0),
        default_kg=r.quantity("default", "mass", 0.0, lo=0.0),
    )
    if t.default_kg > t.capacity_kg:
        r.fail(f"default fuel {t.default_kg:g} kg exceeds the tank capacity {t.capacity_kg:g} kg")
    r.done()
    return t


def _mass(r: Reader, geo: Geometry, stations: tuple[Station, ...], tanks: tuple[Tank, ...]) -> MassModel:
    """The empty aircraft, backed out of the published whole-aircraft values at the default loading."""
    m_ref = r.quantity("reference_mass", "mass", lo=1e-9)
    cg_mac = r.number("reference_cg_x_mac")
    cg = np.array(
        [
            geo.mac_le_x_m - cg_mac * geo.mac_m,
            r.quantity("reference_cg_y", "length", 0.0),
            r.quantity("reference_cg_z", "length", 0.0),
        ]
    )
    ri = r.table("reference_inertia")
    j_ref = inertia_tensor(
        ri.quantity("ixx", "inertia", lo=0.0),
        ri.quantity("iyy", "inertia", lo=0.0),
        ri.quantity("izz", "inertia", lo=0.0),
        ri.quantity("ixz", "inertia", 0.0),
        ri.quantity("ixy", "inertia", 0.0),
        ri.quantity("iyz", "inertia", 0.0),
    )
    ri.done()
    r.done()
    points = [(s.default_kg, s.position_m) for s in stations] + [(t.default_kg, t.position_m) for t in tanks]
    m_e = m_ref - sum(m for m, _ in points)
    if m_e <= 0.0:
        r.fail(f"the default loading ({m_ref - m_e:g} kg) is not less than the reference mass ({m_ref:g} kg)")
    cg_e = (m_ref * cg - sum(m * p for m, p in points)) / m_e
    j_e = j_ref - _point_inertia(m_e, cg_e - cg) - sum((_point_inertia(m, p - cg) for m, p in points), np.zeros((3, 3)))
    if np.any(np.linalg.eigvalsh(j_e) <= 0.0):
        r.fail("the reference inertia is smaller than the default payload and fuel alone imply")
    return MassModel(
        empty_mass_kg=m_e,
        empty_cg_m=cg_e,
        empty_inertia_kgm2=j_e,
        station_position_m=np.array([s.position_m for s in stations]).reshape(-1, 3),
        tank_position_m=np.array([t.position_m for t in tanks]).reshape(-1, 3),
    )


def _point_inertia(m: float, d: np.ndarray) -> np.ndarray:
    return m * (float(d @ d) * np.eye(3) - np.outer(d, d))


def _table(r: Reader, kinds: dict[str, str], index: dict[str, int], value_kind: str | None, shared: Reader | None, name: str) -> Table:
    """A gridded table: ``inputs``, one breakpoint list per input, ``data`` (or ``data_<unit>``)."""
    inputs = r.raw("inputs", [])
    if not isinstance(inputs, list) or not all(isinstance(i, str) for i in inputs):
        r.fail("expected a list of variable names", "inputs")
    if len(inputs) > 3:
        r.fail(f"at most 3 inputs, got {len(inputs)}", "inputs")
    extrap = r.raw("extrapolate", False)
    if isinstance(extrap, bool):
        extrap = [extrap] * len(inputs)
    if not isinstance(extrap, list) or len(extrap) != len(inputs) or not all(isinstance(e, bool) for e in extrap):
        r.fail("expected true/false, or one per input", "extrapolate")
    axes = []
    for inp, ex in zip(inputs, extrap):
        base, factor = _parse(inp, kinds, r)
        if r.has(inp):
            bp = r.numbers(inp)
        elif shared is not None and shared.has(inp):
            bp = shared.numbers(inp)
        else:
            r.fail(f"no breakpoints for input {inp!r} (give {inp} = [...] here or in the shared breakpoints)")
        if bp.size < 2 or not np.all(np.diff(bp) > 0):
            r.fail("breakpoints must be at least two strictly increasing values", inp)
        axes.append(Axis(index[base], bp * factor, ex))
    if value_kind is None:
        data_key, scale = "data", 1.0
    else:
        data_key, scale = r.unit_key("data", value_kind)  # type: ignore[misc]
    if not axes:  # a constant: data is one number
        data = np.array(r.number(data_key) * scale)
        r.done()
        return Table((), data, name)
    data = r.array(data_key) * scale
    shape = tuple(len(a.breakpoints) for a in axes)
    if data.shape != shape:
        r.fail(f"expected shape {shape} (one nesting level per input, first input outermost), got {data.shape}", data_key)
    r.done()
    return Table(tuple(axes), data, name)


def _parse(name: str, kinds: dict[str, str], r: Reader) -> tuple[str, float]:
    from sim_core.tomlread import parse_unit_name

    return parse_unit_name(name, kinds, lambda msg: r.fail(f"{msg}; known: {', '.join(_spellings(kinds))}"))


def _spellings(kinds: dict[str, str]) -> list[str]:
    from sim_core.tomlread import UNITS

    return [f"{b}_{u}" if u else b for b, k in kinds.items() for u in UNITS[k]]


def _engine(r: Reader) -> Engine:
    index = {k: v[0] for k, v in propulsion.ENGINE_VARIABLES.items()}
    name = r.str("name")
    axis = r.numbers("axis", n=3)
    big = float(np.max(np.abs(axis)))
    if not big > 0.0:
        r.fail("the thrust axis must not be zero", "axis")
    axis = axis / big  # scale first: no overflow or underflow in the norm
    thrust = _table(r.table("thrust"), ENGINE_KINDS, index, "force", None, f"{name} thrust")
    pm = r.table("power_map", required=False)
    power_map = _table(pm, ENGINE_KINDS, index, None, None, f"{name} power map") if pm is not None else None
    if power_map is not None and (len(power_map.axes) != 1 or power_map.axes[0].var != propulsion.THROTTLE):
        r.fail("the power map's only input is 'throttle'", "power_map.inputs")
    if power_map is not None and np.any(np.diff(power_map.data) < 0.0):
        r.fail("the power setting must not decrease as the throttle opens", "power_map.data")
    ff = r.table("fuel_flow", required=False)
    ts = r.table("tsfc", required=False)
    if (ff is None) == (ts is None):
        r.fail("give exactly one of [fuel_flow] or [tsfc]")
    if ff is not None:
        fuel, is_tsfc = _table(ff, ENGINE_KINDS, index, "mass_flow", None, f"{name} fuel flow"), False
    else:
        fuel, is_tsfc = _table(ts, ENGINE_KINDS, index, "tsfc", None, f"{name} tsfc"), True  # type: ignore[arg-type]
    for t in (thrust, fuel):
        if any(a.var == propulsion.THROTTLE for a in t.axes):
            r.fail(f"table {t.name!r} cannot use 'throttle' (it is a function of power_pct)")
    e = Engine(
        name=name,
        position_m=r.vector("position", "length"),
        axis=axis / np.linalg.norm(axis),
        thrust=thrust,
        power_map=power_map,
        spool_up_s=r.quantity("spool_up_time", "time", lo=0.0),
        spool_down_s=r.quantity("spool_down_time", "time", lo=0.0),
        rotor_angular_momentum=r.quantity("rotor_angular_momentum", "angular_momentum", 0.0),
        windmill_drag_area_m2=r.quantity("windmill_drag_area", "area", 0.0, lo=0.0),
        fuel=fuel,
        fuel_is_tsfc=is_tsfc,
    )
    r.done()
    return e


def _surfaces(r: Reader | None) -> dict[str, Surface]:
    out: dict[str, Surface] = {}
    for name in SURFACES:
        s = r.table(name, required=False) if r is not None else None
        if s is None:
            out[name] = Surface(0.0, 0.0, 1.0, 0.0)  # absent: no travel
            continue
        surf = Surface(
            min_rad=s.quantity("min", "angle"),
            max_rad=s.quantity("max", "angle"),
            rate_radps=s.quantity("rate", "angular_rate", lo=1e-9),
            time_constant_s=s.quantity("time_constant", "time", 0.0, lo=0.0),
        )
        if surf.min_rad > surf.max_rad:
            s.fail("min must not exceed max")
        s.done()
        out[name] = surf
    if r is not None:
        r.done()
    return out


CONVENTIONS = {
    "aileron_convention": (aero_mod.AILERON, ("right_te_down", "left_te_down")),
    "rudder_convention": (aero_mod.RUDDER, ("te_left", "te_right")),
    "elevator_convention": (aero_mod.ELEVATOR, ("te_down", "te_up")),
}
"""Sign conventions a source may use for its deflections; the first choice is ftelab's (Etkin):
the loader converts the others, so a profile can hold its source's numbers unchanged."""


def _aero(r: Reader) -> AeroModel:
    kind = r.str("kind", choices=("derivatives", "tables"))
    force_axes = r.str("force_axes", choices=("body", "stability", "wind"))
    moment_axes = r.str("moment_axes", choices=("body", "stability"))
    mrp = r.vector("moment_reference", "length")
    flips = {var for key, (var, choices) in CONVENTIONS.items() if r.str(key, choices[0], choices=choices) != choices[0]}
    slots = COEFFICIENT_SLOTS[force_axes]
    index = {k: v[0] for k, v in aero_mod.AERO_VARIABLES.items()}
    if kind == "tables":
        shared = r.table("breakpoints", required=False)
        if shared is not None:
            for key in shared.keys():
                _parse(key, AERO_KINDS, shared)
                bp = shared.numbers(key)
                if bp.size < 2 or not np.all(np.diff(bp) > 0):
                    shared.fail("breakpoints must be at least two strictly increasing values", key)
            shared.done()
        tables_r = r.table("tables")
        tables = {key: _table(t, AERO_KINDS, index, None, shared, key) for key, t in tables_r.subtables()}
        terms = []
        for t in r.tables("terms"):
            terms.append(_table_term(t, tables, slots))
            t.done()
        unused = sorted(set(tables) - {t.label.split(":", 1)[1] for t in terms})
        if unused:
            r.fail(f"table(s) no term uses: {', '.join(unused)}", "tables")
        terms = [_flip_term(t, flips) for t in terms]
    else:
        ref_r = r.table("reference", required=False)
        reference: dict[int, float] = {}
        if ref_r is not None:
            for key in ref_r.keys():
                base, factor = _parse(key, AERO_KINDS, ref_r)
                if index[base] in reference:
                    ref_r.fail(f"{base} is given twice (in two units)", key)
                sign = -1.0 if index[base] in flips else 1.0
                reference[index[base]] = sign * ref_r.number(key) * factor
            ref_r.done()
        deriv_r = r.table("derivatives")
        derivs: dict[str, dict[tuple[int, ...], float]] = {}
        for coef, c in deriv_r.subtables():
            if coef not in slots:
                deriv_r.fail(f"unknown coefficient {coef!r} for {force_axes} force axes; known: {', '.join(slots)}")
            entries: dict[tuple[int, ...], float] = {}
            for key in c.keys():
                value = c.number(key)
                if key == "ref":
                    entries[()] = value
                    continue
                factors, si = [], 1.0
                for part in key.split("*"):
                    base, factor = _parse(part.strip(), AERO_KINDS, c)
                    factors.append(index[base])
                    si *= factor
                factors_t = tuple(sorted(factors))
                if factors_t in entries:
                    c.fail("the same derivative is given twice (in two units or orders)", key)
                sign = (-1.0) ** sum(1 for f in factors_t if f in flips)
                entries[factors_t] = sign * value / si
            c.done()
            derivs[coef] = entries
        try:
            terms = list(aero_mod.derivative_terms(derivs, reference, force_axes))  # type: ignore[arg-type]
        except ValueError as exc:
            r.fail(str(exc), "derivatives")
    r.done()
    return AeroModel(kind, force_axes, moment_axes, tuple(terms), mrp)  # type: ignore[arg-type]


def _flip_term(term: Term, flips: set[int]) -> Term:
    """The term in ftelab's sign convention for the flipped deflection variables."""
    if not flips:
        return term
    scale = term.scale * (-1.0) ** sum(1 for f in term.factors if f in flips)
    axes, data = [], term.table.data
    for d, a in enumerate(term.table.axes):
        if a.var in flips:
            axes.append(Axis(a.var, -a.breakpoints[::-1], a.extrapolate))
            data = np.flip(data, axis=d)
        else:
            axes.append(a)
    return Term(term.slot, Table(tuple(axes), np.ascontiguousarray(data), term.table.name), term.factors, scale, term.label)


def _table_term(t: Reader, tables: dict[str, Table], slots: dict[str, int]) -> Term:
    coef = t.str("coefficient", choices=tuple(slots))
    table_name = t.str("table", "")
    if table_name and table_name not in tables:
        t.fail(f"no table named {table_name!r}; tables: {', '.join(tables) or 'none'}", "table")
    table = tables[table_name] if table_name else Table.constant(1.0)
    names = t.raw("factors", [])
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        t.fail("expected a list of variable names", "factors")
    factors, scale = [], t.number("scale", 1.0)
    index = {k: v[0] for k, v in aero_mod.AERO_VARIABLES.items()}
    for n in names:
        base, factor = _parse(n, AERO_KINDS, t)
        factors.append(index[base])
        scale /= factor  # the profile's factor is in its own unit: x_unit = x_si / factor
    t.str("note", "")
    try:
        return Term(slots[coef], table, tuple(factors), scale, f"{coef}:{table_name}")
    except ValueError as exc:
        t.fail(str(exc))
        raise


def _limits(r: Reader) -> Limits:
    env_r = r.table("cg_envelope")
    hit = env_r.unit_key("mass", "mass")
    assert hit is not None
    masses = env_r.numbers(hit[0]) * hit[1]
    if masses.size < 1 or np.any(np.diff(masses) <= 0):
        env_r.fail("masses must be one or more strictly increasing values", hit[0])
    fwd = env_r.numbers("forward_mac", n=masses.size)
    aft = env_r.numbers("aft_mac", n=masses.size)
    if np.any(fwd > aft):
        env_r.fail("the forward limit must not be aft of the aft limit", "forward_mac")
    env_r.done()
    lim = Limits(
        max_mass_kg=r.quantity("max_mass", "mass", lo=1e-9),
        vne_mps=r.quantity("vne", "speed", lo=1e-9),
        mmo=r.number("mmo", float("inf"), lo=0.0) if r.has("mmo") else float("inf"),
        stall_alpha_rad=r.quantity("stall_alpha", "angle"),
        cg_envelope=CgEnvelope(masses, fwd, aft),
    )
    r.done()
    return lim


def _cruise(r: Reader) -> Cruise:
    c = Cruise(alt_m=r.quantity("alt", "length", lo=-5000.0, hi=86000.0), tas_mps=r.quantity("tas", "speed", lo=0.0))
    r.done()
    return c
