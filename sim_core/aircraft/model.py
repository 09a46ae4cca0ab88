"""The compiled form of an aircraft for the kernel, and the per-evaluation scratch space.

:class:`KernelModel` is built once from a :class:`~sim_core.aircraft.profile.Profile` and shared (read only)
by every aircraft of a batch; :class:`Scratch` is per aircraft (per thread) working memory, so the
hot loop never allocates.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np

from sim_core.aircraft import aero, propulsion
from sim_core.aircraft.aero import AeroPack
from sim_core.aircraft.mass import MassPack
from sim_core.aircraft.propulsion import EnginePack
from sim_core.aircraft.tables import TablePack
from sim_core.dynamics.jit import kernel

if TYPE_CHECKING:
    from sim_core.aircraft.profile import Profile

# Control surfaces, in kernel order.
SURFACES: tuple[str, ...] = ("elevator", "aileron", "rudder", "flap")
S_ELEVATOR, S_AILERON, S_RUDDER, S_FLAP = range(4)
N_SURF = 4

# Outputs of one force evaluation kept for the signals (layout ``A_*``).
A_ALPHA, A_BETA, A_TAS, A_MACH, A_QBAR = range(5)
A_RHO, A_TEMP, A_PRESSURE, A_SOUND = range(5, 9)
A_FX, A_FY, A_FZ = range(9, 12)  # aero + thrust force at the CG, body axes (N)
A_ALPHADOT = 12
A_WIND_N, A_WIND_E, A_WIND_D = 13, 14, 15
N_AUX = 16


class KernelModel(NamedTuple):
    """Everything constant about one aircraft type, as arrays."""

    aero: AeroPack
    engines: EnginePack
    mass: MassPack
    wing_area: float
    span: float
    mac: float
    mac_le_x: float
    moment_reference: np.ndarray  # (3,)
    surf_min: np.ndarray  # (4,) rad
    surf_max: np.ndarray
    surf_rate: np.ndarray  # rad/s, > 0
    surf_tau: np.ndarray  # s, 0 = no lag (pure rate limit)


class Scratch(NamedTuple):
    """Working memory for one aircraft."""

    aero_var: np.ndarray
    aero_idx: np.ndarray
    aero_frac: np.ndarray
    coef: np.ndarray
    coef_ad: np.ndarray
    eng_var: np.ndarray
    eng_idx: np.ndarray
    eng_frac: np.ndarray
    thrust: np.ndarray  # (n_engines,) N, last evaluation
    aux: np.ndarray  # (N_AUX,)
    k: np.ndarray  # (4, n_state) Runge-Kutta stages
    xt: np.ndarray  # (n_state,) stage state


def build_kernel_model(profile: "Profile") -> KernelModel:
    """Compile a profile for the kernel."""
    s = [profile.surfaces[name] for name in SURFACES]
    return KernelModel(
        aero=profile.aero.pack(),
        engines=propulsion.pack_engines(profile.engines),
        mass=profile.mass.pack(),
        wing_area=profile.geometry.wing_area_m2,
        span=profile.geometry.span_m,
        mac=profile.geometry.mac_m,
        mac_le_x=profile.geometry.mac_le_x_m,
        moment_reference=np.asarray(profile.aero.moment_reference_m, dtype=float),
        surf_min=np.array([x.min_rad for x in s]),
        surf_max=np.array([x.max_rad for x in s]),
        surf_rate=np.array([x.rate_radps for x in s]),
        surf_tau=np.array([x.time_constant_s for x in s]),
    )


def make_scratch(model: KernelModel, n_state: int, n_aircraft: int | None = None) -> Scratch:
    """Fresh working memory sized for ``model``; with ``n_aircraft``, every field gets a leading
    dimension of that size (one row per aircraft, see :func:`scratch_row`)."""
    lead = () if n_aircraft is None else (n_aircraft,)
    n_ax = max(1, model.aero.tables.axis_var.shape[0])
    n_eax = max(1, model.engines.tables.axis_var.shape[0])
    av = np.zeros(lead + (aero.N_VARS,))
    av[..., aero.ALPHADOT_HAT] = 1.0
    return Scratch(
        aero_var=av,
        aero_idx=np.zeros(lead + (n_ax,), dtype=np.int64),
        aero_frac=np.zeros(lead + (n_ax,)),
        coef=np.zeros(lead + (6,)),
        coef_ad=np.zeros(lead + (6,)),
        eng_var=np.zeros(lead + (propulsion.N_VARS,)),
        eng_idx=np.zeros(lead + (n_eax,), dtype=np.int64),
        eng_frac=np.zeros(lead + (n_eax,)),
        thrust=np.zeros(lead + (max(1, model.engines.n),)),
        aux=np.zeros(lead + (N_AUX,)),
        k=np.zeros(lead + (4, n_state)),
        xt=np.zeros(lead + (n_state,)),
    )


@kernel
def scratch_row(s: Scratch, i: int) -> Scratch:
    """Row ``i`` of a per-aircraft scratch made with ``n_aircraft``."""
    return Scratch(s.aero_var[i], s.aero_idx[i], s.aero_frac[i], s.coef[i], s.coef_ad[i], s.eng_var[i],
                   s.eng_idx[i], s.eng_frac[i], s.thrust[i], s.aux[i], s.k[i], s.xt[i])  # fmt: skip


def flatten_model(model: KernelModel) -> tuple[object, ...]:
    """The leaves of the nested model, in field order (numba's parallel loops take flat tuples
    only; :func:`unflatten_model` rebuilds the model inside the loop).  The leaves are arrays,
    ints, floats and a bool, in an order no tuple type can spell: hence ``object``."""
    out: list[object] = []

    def walk(node: object) -> None:
        if isinstance(node, tuple) and hasattr(node, "_fields"):
            for child in node:
                walk(child)
        else:
            out.append(node)

    walk(model)
    return tuple(out)


_NT = len(TablePack._fields)
_NA = len(AeroPack._fields) - 1
_NE = len(EnginePack._fields) - 1
_NM = len(MassPack._fields)
_A0 = _NT
_E0 = _A0 + _NA
_ET0 = _E0 + _NE
_M0 = _ET0 + _NT
_K0 = _M0 + _NM
N_LEAVES = _K0 + len(KernelModel._fields) - 3


@kernel
def unflatten_model(f: tuple[Any, ...]) -> KernelModel:
    """Inverse of :func:`flatten_model` (field order: the pack's tables first, the engine pack's
    tables last, as the NamedTuple definitions have them).  ``f`` is typed ``Any`` per leaf because
    the leaves are of the packs' mixed field types, in field order (see :func:`flatten_model`)."""
    aero = AeroPack(TablePack(*f[0:_NT]), *f[_A0:_E0])
    # the star fills every field but the last (tables); numba needs this positional form
    engines = EnginePack(*f[_E0:_ET0], TablePack(*f[_ET0:_M0]))  # type: ignore[call-arg]
    mass = MassPack(*f[_M0:_K0])
    return KernelModel(aero, engines, mass, *f[_K0:N_LEAVES])
