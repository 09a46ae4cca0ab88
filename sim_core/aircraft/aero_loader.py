"""Read a profile's ``[aero]`` section into an :class:`~sim_core.aircraft.aero.AeroModel`, strictly.

Two kinds (``docs/profiles.md``, "Aerodynamics"): a **derivatives** model (a ``[aero.reference]``
condition and ``[aero.derivatives.<coefficient>]`` tables of derivatives, keyed by the variables
they multiply, ``alpha_deg`` or ``alpha_rad*qhat``), or a **tables** model (``[aero.tables.<name>]``
gridded tables, optional shared ``[aero.breakpoints]``, and ``[[aero.terms]]`` that scale them).
Deflections in a source's own sign convention are converted here (:data:`CONVENTIONS`), never in
the physics.
"""

from __future__ import annotations

import numpy as np

from sim_core.aircraft import aero
from sim_core.aircraft.aero import COEFFICIENT_SLOTS, FORCE_AXES, MODEL_KINDS, MOMENT_AXES, AeroModel, ForceAxes, Term
from sim_core.aircraft.table_loader import Variables, check_breakpoints, read_table
from sim_core.aircraft.tables import Axis, Table
from sim_core.tomlread import Reader

AERO_VARIABLES = Variables.of(aero.AERO_VARIABLES)

CONVENTIONS = {
    "aileron_convention": (aero.AILERON, ("right_te_down", "left_te_down")),
    "rudder_convention": (aero.RUDDER, ("te_left", "te_right")),
    "elevator_convention": (aero.ELEVATOR, ("te_down", "te_up")),
}
"""Sign conventions a source may use for its deflections; the first choice is ftelab's (Etkin):
the loader converts the others, so a profile can hold its source's numbers unchanged."""


def read_aero(r: Reader) -> AeroModel:
    """The ``[aero]`` table."""
    kind = r.choice("kind", MODEL_KINDS)
    force_axes = r.choice("force_axes", FORCE_AXES)
    moment_axes = r.choice("moment_axes", MOMENT_AXES)
    mrp = r.vector("moment_reference", "length")
    flips = {var for key, (var, choices) in CONVENTIONS.items() if r.str(key, choices[0], choices=choices) != choices[0]}
    terms = _table_terms(r, force_axes, flips) if kind == "tables" else _derivative_terms(r, force_axes, flips)
    r.done()
    return AeroModel(kind, force_axes, moment_axes, terms, mrp)


def _table_terms(r: Reader, force_axes: ForceAxes, flips: set[int]) -> tuple[Term, ...]:
    shared = r.table("breakpoints", required=False)
    if shared is not None:
        for key in shared.keys():
            AERO_VARIABLES.parse(key, shared)
            check_breakpoints(shared, key)
        shared.done()
    tables = {key: read_table(t, AERO_VARIABLES, name=key, shared=shared) for key, t in r.table("tables").subtables()}
    slots = COEFFICIENT_SLOTS[force_axes]
    terms = [_table_term(t, tables, slots) for t in r.tables("terms")]
    unused = sorted(set(tables) - {t.label.split(":", 1)[1] for t in terms})
    if unused:
        r.fail(f"table(s) no term uses: {', '.join(unused)}", "tables")
    return tuple(_flip_term(t, flips) for t in terms)


def _table_term(t: Reader, tables: dict[str, Table], slots: dict[str, int]) -> Term:
    coef = t.str("coefficient", choices=tuple(slots))
    table_name = t.str("table", "")
    if table_name and table_name not in tables:
        t.fail(f"no table named {table_name!r}; tables: {', '.join(tables) or 'none'}", "table")
    table = tables[table_name] if table_name else Table.constant(1.0)
    factors, scale = [], t.number("scale", 1.0)
    for n in t.strings("factors", what="variable names"):
        _, var, factor = AERO_VARIABLES.parse(n, t)
        factors.append(var)
        scale /= factor  # the profile's factor is in its own unit: x_unit = x_si / factor
    t.str("note", "")
    try:
        term = Term(slots[coef], table, tuple(factors), scale, f"{coef}:{table_name}")
    except ValueError as exc:
        t.fail(str(exc))
    t.done()
    return term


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


def _derivative_terms(r: Reader, force_axes: ForceAxes, flips: set[int]) -> tuple[Term, ...]:
    ref_r = r.table("reference", required=False)
    reference: dict[int, float] = {}
    if ref_r is not None:
        for key in ref_r.keys():
            base, var, factor = AERO_VARIABLES.parse(key, ref_r)
            if var in reference:
                ref_r.fail(f"{base} is given twice (in two units)", key)
            sign = -1.0 if var in flips else 1.0
            reference[var] = sign * ref_r.number(key) * factor
        ref_r.done()
    deriv_r = r.table("derivatives")
    slots = COEFFICIENT_SLOTS[force_axes]
    derivs: dict[str, dict[tuple[int, ...], float]] = {}
    for coef, c in deriv_r.subtables():
        if coef not in slots:
            deriv_r.fail(f"unknown coefficient {coef!r} for {force_axes} force axes; known: {', '.join(slots)}")
        derivs[coef] = _derivatives(c, flips)
    try:
        return aero.derivative_terms(derivs, reference, force_axes)
    except ValueError as exc:
        r.fail(str(exc), "derivatives")


def _derivatives(c: Reader, flips: set[int]) -> dict[tuple[int, ...], float]:
    """One coefficient's derivatives: ``ref`` (its value at the reference condition) and one entry
    per product of variables (``alpha_deg``, ``alpha_rad*qhat``), in SI and ftelab's signs."""
    entries: dict[tuple[int, ...], float] = {}
    for key in c.keys():
        value = c.number(key)
        if key == "ref":
            entries[()] = value
            continue
        factors, si = [], 1.0
        for part in key.split("*"):
            _, var, factor = AERO_VARIABLES.parse(part.strip(), c)
            factors.append(var)
            si *= factor
        factors_t = tuple(sorted(factors))
        if factors_t in entries:
            c.fail("the same derivative is given twice (in two units or orders)", key)
        sign = (-1.0) ** sum(1 for f in factors_t if f in flips)
        entries[factors_t] = sign * value / si
    c.done()
    return entries
