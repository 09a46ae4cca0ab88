"""Aerodynamic models: two kinds behind one interface, compiled to one term program.

Every model is a sum of *terms* per coefficient: ``term = scale * table(inputs) * factor1 * ...``.

* A **derivatives** model (stability and control derivatives about a reference condition, e.g.
  Nelson's or Roskam's data) becomes terms with constant tables: ``C = C_ref + C_alpha (alpha -
  alpha_ref) + ...`` (see :func:`derivative_terms`).
* A **tables** model (coefficient build-up over alpha, beta, Mach and deflections plus rate-damping
  terms, e.g. the Stevens & Lewis F-16) gives its terms directly.

Force coefficients are body axes (CX, CY, CZ), stability axes (CD, CY, CL: drag along
-x_stability, lift along -z_stability, side force along body y) or wind axes (CD, CC, CL: drag
exactly against the relative wind, side force along y_wind); moment coefficients body or
stability axes (stability axes are the body axes turned by the instantaneous alpha about y; see
Stevens, Lewis & Johnson 2016, sec. 2.3).  They act at the model's moment reference point; the
equations of motion transfer them to the CG.  Angular-rate factors are the usual normalised rates
``phat = p b / 2V``, ``qhat = q cbar / 2V``, ``rhat = r b / 2V`` and ``alphadot_hat = alphadot
cbar / 2V``; terms in ``alphadot_hat`` are kept apart so the EOM can solve for alpha-dot exactly.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Literal, NamedTuple

import numpy as np

from sim_core.aircraft.tables import Table, TablePack, locate, pack_tables, padded, table_value
from sim_core.dynamics.jit import kernel

if TYPE_CHECKING:
    from sim_core.tomlread import Kind

# --- the aero variable vector (table inputs and term factors), SI --------------------------
ALPHA, BETA, ABS_BETA, SIGN_BETA, PHAT, QHAT, RHAT, ALPHADOT_HAT = range(8)
ELEVATOR, AILERON, RUDDER, FLAP, MACH = range(8, 13)
N_VARS = 13

AERO_VARIABLES: dict[str, tuple[int, Kind]] = {
    "alpha": (ALPHA, "angle"),
    "beta": (BETA, "angle"),
    "abs_beta": (ABS_BETA, "angle"),
    "sign_beta": (SIGN_BETA, "dimensionless"),
    "phat": (PHAT, "dimensionless"),
    "qhat": (QHAT, "dimensionless"),
    "rhat": (RHAT, "dimensionless"),
    "alphadot_hat": (ALPHADOT_HAT, "dimensionless"),
    "elevator": (ELEVATOR, "angle"),
    "aileron": (AILERON, "angle"),
    "rudder": (RUDDER, "angle"),
    "flap": (FLAP, "angle"),
    "mach": (MACH, "dimensionless"),
}
"""Base name -> (variable index, quantity kind).  Angles take a ``_deg`` or ``_rad`` suffix in profiles."""

AeroKind = Literal["derivatives", "tables"]
ForceAxes = Literal["body", "stability", "wind"]
MomentAxes = Literal["body", "stability"]
MODEL_KINDS: tuple[AeroKind, ...] = ("derivatives", "tables")
FORCE_AXES: tuple[ForceAxes, ...] = ("body", "stability", "wind")
MOMENT_AXES: tuple[MomentAxes, ...] = ("body", "stability")

COEFFICIENT_SLOTS: dict[ForceAxes, dict[str, int]] = {
    "body": {"CX": 0, "CY": 1, "CZ": 2, "Cl": 3, "Cm": 4, "Cn": 5},
    "stability": {"CD": 0, "CY": 1, "CL": 2, "Cl": 3, "Cm": 4, "Cn": 5},
    "wind": {"CD": 0, "CC": 1, "CL": 2, "Cl": 3, "Cm": 4, "Cn": 5},
}
"""Force-axes kind -> coefficient name -> output slot (moments always Cl, Cm, Cn)."""

MAX_FACTORS = 4


@dataclass(frozen=True, eq=False)
class Term:
    """``scale * table(...) * prod(variables[factors])`` added to coefficient ``slot``."""

    slot: int
    table: Table
    factors: tuple[int, ...] = ()
    scale: float = 1.0
    label: str = ""

    def __post_init__(self) -> None:
        if len(self.factors) > MAX_FACTORS:
            raise ValueError(f"term {self.label!r}: at most {MAX_FACTORS} factors")
        if self.factors.count(ALPHADOT_HAT) > 1:
            raise ValueError(f"term {self.label!r}: alphadot_hat may appear once (the model is linear in it)")
        if any(a.var == ALPHADOT_HAT for a in self.table.axes):
            raise ValueError(f"term {self.label!r}: alphadot_hat cannot be a table input")


@dataclass(frozen=True, eq=False)
class AeroModel:
    """An aerodynamic model: its terms, axes and reference geometry."""

    kind: AeroKind
    force_axes: ForceAxes
    moment_axes: MomentAxes
    terms: tuple[Term, ...]
    moment_reference_m: np.ndarray = field(default_factory=lambda: np.zeros(3))
    """Moment reference point, body-frame coordinates from the profile datum (m)."""

    def pack(self) -> "AeroPack":
        """The compiled form of this model (arrays of one entry for a model without terms)."""
        terms = self.terms
        fac = np.full((max(len(terms), 1), MAX_FACTORS), -1, dtype=np.int64)
        for i, t in enumerate(terms):
            fac[i, : len(t.factors)] = t.factors
        alphadot = padded([1 if ALPHADOT_HAT in t.factors else 0 for t in terms], np.int64)
        return AeroPack(
            tables=pack_tables([t.table for t in terms]),
            n_terms=len(terms),
            term_slot=padded([t.slot for t in terms], np.int64),
            term_scale=padded([t.scale for t in terms], float),
            term_nfac=padded([len(t.factors) for t in terms], np.int64),
            term_fac=fac,
            term_alphadot=alphadot,
            force_axes=FORCE_AXES.index(self.force_axes),
            moment_axes=MOMENT_AXES.index(self.moment_axes),
            has_alphadot=bool(alphadot.any()),
        )


class AeroPack(NamedTuple):
    """Compiled aero model."""

    tables: TablePack
    n_terms: int
    term_slot: np.ndarray
    term_scale: np.ndarray
    term_nfac: np.ndarray
    term_fac: np.ndarray
    term_alphadot: np.ndarray
    force_axes: int  # 0 body (CX CY CZ), 1 stability (CD CY CL), 2 wind (CD CC CL)
    moment_axes: int  # 0 body, 1 stability
    has_alphadot: bool


@kernel
def coefficients(pack: AeroPack, variables: np.ndarray, idx: np.ndarray, frac: np.ndarray, coef: np.ndarray, coef_ad: np.ndarray) -> None:
    """Sum the terms into ``coef[6]``; ``coef_ad[6]`` gets the coefficients per unit alphadot_hat.

    ``variables[ALPHADOT_HAT]`` must be 1.  ``idx``/``frac`` are scratch of the pack's axis count.
    """
    locate(pack.tables, variables, idx, frac)
    for k in range(6):
        coef[k] = 0.0
        coef_ad[k] = 0.0
    for t in range(pack.n_terms):
        v = pack.term_scale[t] * table_value(pack.tables, t, idx, frac)
        for f in range(pack.term_nfac[t]):
            v *= variables[pack.term_fac[t, f]]
        if pack.term_alphadot[t] == 1:
            coef_ad[pack.term_slot[t]] += v
        else:
            coef[pack.term_slot[t]] += v


def derivative_terms(
    derivatives: dict[str, dict[tuple[int, ...], float]],
    reference: dict[int, float],
    force_axes: ForceAxes,
) -> tuple[Term, ...]:
    """Terms of a derivatives model.

    ``derivatives[coef][factors] = value``: ``factors == ()`` is the reference value C_ref; a tuple
    of variable indices is the derivative with respect to the product of their *deviations* from
    ``reference`` (e.g. ``(ALPHA, ALPHA)`` for a d2C/dalpha2-style quadratic term).  Deviations are
    expanded into plain products here, so the kernel only ever sees ``scale * prod(variables)``.
    """
    slots = COEFFICIENT_SLOTS[force_axes]
    terms: list[Term] = []
    for coef, entries in derivatives.items():
        slot = slots[coef]
        for factors, value in entries.items():
            # expand prod(x_i - r_i) into sum over subsets S of prod_{i in S} x_i * prod_{i not in S}(-r_i)
            n = len(factors)
            for mask in range(1 << n):
                chosen = tuple(factors[i] for i in range(n) if mask >> i & 1)
                const = 1.0
                for i in range(n):
                    if not mask >> i & 1:
                        const *= -reference.get(factors[i], 0.0)
                if const == 0.0:
                    continue
                label = f"{coef}:{'*'.join(str(f) for f in chosen) or 'ref'}"
                terms.append(Term(slot, Table.constant(1.0), chosen, value * const, label))
    return tuple(terms)


def evaluate(
    model: AeroModel,
    *,
    span_m: float,
    mac_m: float,
    tas_mps: float,
    alpha_rad: float,
    beta_rad: float = 0.0,
    p_radps: float = 0.0,
    q_radps: float = 0.0,
    r_radps: float = 0.0,
    elevator_rad: float = 0.0,
    aileron_rad: float = 0.0,
    rudder_rad: float = 0.0,
    flap_rad: float = 0.0,
    mach: float = 0.0,
    alphadot_radps: float = 0.0,
) -> np.ndarray:
    """The six coefficients (in the model's own axes, about its moment reference point) at one
    condition, through the compiled kernel (for tests, tools and the console's displays)."""
    pack = model.pack()
    v = np.zeros(N_VARS)
    v[ALPHA], v[BETA], v[ABS_BETA] = alpha_rad, beta_rad, abs(beta_rad)
    v[SIGN_BETA] = -1.0 if beta_rad < 0.0 else 1.0
    v[PHAT] = p_radps * span_m / (2.0 * tas_mps)
    v[QHAT] = q_radps * mac_m / (2.0 * tas_mps)
    v[RHAT] = r_radps * span_m / (2.0 * tas_mps)
    v[ALPHADOT_HAT] = 1.0
    v[ELEVATOR], v[AILERON], v[RUDDER], v[FLAP], v[MACH] = elevator_rad, aileron_rad, rudder_rad, flap_rad, mach
    n_ax = max(1, pack.tables.axis_var.shape[0])
    idx, frac = np.zeros(n_ax, dtype=np.int64), np.zeros(n_ax)
    coef, coef_ad = np.zeros(6), np.zeros(6)
    coefficients(pack, v, idx, frac, coef, coef_ad)
    return coef + coef_ad * alphadot_radps * mac_m / (2.0 * tas_mps)
