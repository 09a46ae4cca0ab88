"""Engines: thrust from a table, spool lag, fuel flow, rotor angular momentum.

Each engine pushes along its own thrust axis at its own position, so the thrust moment about the CG
is ``(r_engine - r_cg) x T`` and one engine out yaws the aircraft.  The lever (throttle 0..1) maps to
a power setting in percent (an optional 1-D table; by default ``power = 100 * throttle``); the engine
follows the commanded power with a first-order lag (separate spool-up and spool-down time constants),
discretised exactly for a command held over one step.  Thrust is a table over power, altitude and
Mach (or fewer of them) and is zero when the engine is not running.  Fuel flow is a table over the
same variables, either of the flow itself or of the thrust-specific fuel consumption (then flow =
TSFC * max(thrust, 0)).  The rotor's angular momentum ``h`` (positive along the thrust axis)
adds the gyroscopic moment ``-omega x h`` in the EOM (Stevens, Lewis & Johnson 2016, eq. 1.7-20).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, NamedTuple, Sequence

import numpy as np

from sim_core.aircraft.tables import Table, TablePack, locate_table, pack_tables, padded, table_value
from sim_core.dynamics.jit import kernel

if TYPE_CHECKING:
    from sim_core.tomlread import Kind

# --- the engine variable vector ----------------------------------------------------------
POWER, ALT, MACH, THROTTLE = range(4)
N_VARS = 4
ENGINE_VARIABLES: dict[str, tuple[int, Kind]] = {
    "power_pct": (POWER, "dimensionless"),
    "alt": (ALT, "length"),
    "mach": (MACH, "dimensionless"),
    "throttle": (THROTTLE, "dimensionless"),
}
"""Base name -> (variable index, quantity kind) of the engine tables' inputs."""


@dataclass(frozen=True, eq=False)
class Engine:
    """One engine (SI)."""

    name: str
    position_m: np.ndarray
    """Point of thrust application, profile datum frame (x fwd, y right, z down)."""
    axis: np.ndarray
    """Unit thrust direction in body axes."""
    thrust: Table
    """Thrust (N) over a subset of (power_pct, alt, mach)."""
    power_map: Table | None
    """Power setting (%) over throttle (0..1); None means power = 100 * throttle."""
    spool_up_s: float
    spool_down_s: float
    rotor_angular_momentum: float
    """kg m^2/s, positive along ``axis`` (right-hand rule)."""
    fuel: Table
    """Fuel flow (kg/s), or TSFC (kg/(N s)) when ``fuel_is_tsfc``, over the engine variables."""
    fuel_is_tsfc: bool
    windmill_drag_area_m2: float = 0.0
    """Equivalent flat-plate drag area of the engine when it is dead and windmilling (0 = none)."""


class EnginePack(NamedTuple):
    """Compiled engines."""

    n: int
    position: np.ndarray  # (n, 3)
    axis: np.ndarray  # (n, 3)
    thrust_table: np.ndarray  # int64 (n,)
    map_table: np.ndarray  # int64 (n,), -1 = linear 100 * throttle
    tau_up: np.ndarray
    tau_down: np.ndarray
    h_rotor: np.ndarray
    windmill_area: np.ndarray  # m^2, drag = qbar * area when the engine is not running
    fuel_table: np.ndarray  # int64 (n,)
    fuel_is_tsfc: np.ndarray  # int64 (n,)
    tables: TablePack


def pack_engines(engines: Sequence[Engine]) -> EnginePack:
    """Compile a list of engines."""
    tables: list[Table] = []
    thrust_ids: list[int] = []
    map_ids: list[int] = []
    fuel_ids: list[int] = []
    for e in engines:
        thrust_ids.append(len(tables))
        tables.append(e.thrust)
        fuel_ids.append(len(tables))
        tables.append(e.fuel)
        if e.power_map is None:
            map_ids.append(-1)
        else:
            map_ids.append(len(tables))
            tables.append(e.power_map)
    if not tables:
        tables.append(Table.constant(0.0))
    return EnginePack(
        n=len(engines),
        position=np.array([e.position_m for e in engines] or [np.zeros(3)], dtype=float),
        axis=np.array([e.axis for e in engines] or [np.array([1.0, 0.0, 0.0])], dtype=float),
        thrust_table=padded(thrust_ids, np.int64),
        map_table=padded(map_ids, np.int64, fill=-1),
        tau_up=padded([e.spool_up_s for e in engines], float),
        tau_down=padded([e.spool_down_s for e in engines], float),
        h_rotor=padded([e.rotor_angular_momentum for e in engines], float),
        windmill_area=padded([e.windmill_drag_area_m2 for e in engines], float),
        fuel_table=padded(fuel_ids, np.int64),
        fuel_is_tsfc=padded([1 if e.fuel_is_tsfc else 0 for e in engines], np.int64),
        tables=pack_tables(tables),
    )


@kernel
def commanded_power(pack: EnginePack, i: int, throttle: float, var: np.ndarray, idx: np.ndarray, frac: np.ndarray) -> float:
    """Power setting (%) that engine ``i``'s lever position ``throttle`` asks for."""
    t = pack.map_table[i]
    if t < 0:
        return 100.0 * throttle
    var[THROTTLE] = throttle
    locate_table(pack.tables, t, var, idx, frac)
    return float(table_value(pack.tables, t, idx, frac))


@kernel
def spool(pack: EnginePack, i: int, power: float, power_cmd: float, dt: float) -> float:
    """Power after ``dt`` of first-order lag towards ``power_cmd`` (exact for a held command)."""
    tau = pack.tau_up[i] if power_cmd > power else pack.tau_down[i]
    if tau <= 0.0 or power == power_cmd:
        return power_cmd
    return power_cmd + (power - power_cmd) * math.exp(-dt / tau)


@kernel
def thrust(pack: EnginePack, i: int, power: float, alt: float, mach: float, var: np.ndarray, idx: np.ndarray, frac: np.ndarray) -> float:
    """Thrust (N) of engine ``i`` at a power setting, altitude and Mach number."""
    var[POWER] = power
    var[ALT] = alt
    var[MACH] = mach
    t = pack.thrust_table[i]
    locate_table(pack.tables, t, var, idx, frac)
    return float(table_value(pack.tables, t, idx, frac))


@kernel
def fuel_flow(
    pack: EnginePack,
    i: int,
    power: float,
    alt: float,
    mach: float,
    thrust_n: float,
    var: np.ndarray,
    idx: np.ndarray,
    frac: np.ndarray,
) -> float:
    """Fuel flow (kg/s) of running engine ``i`` at a power setting, altitude, Mach and thrust."""
    var[POWER] = power
    var[ALT] = alt
    var[MACH] = mach
    t = pack.fuel_table[i]
    locate_table(pack.tables, t, var, idx, frac)
    value = max(0.0, float(table_value(pack.tables, t, idx, frac)))
    if pack.fuel_is_tsfc[i] == 1:
        return value * max(thrust_n, 0.0)
    return value


def evaluate_thrust(engine: Engine, *, power_pct: float, alt_m: float, mach: float) -> float:
    """Steady thrust (N) of one engine at a power setting (for tests and tools)."""
    pack = pack_engines([engine])
    n_ax = max(1, pack.tables.axis_var.shape[0])
    var, idx, frac = np.zeros(N_VARS), np.zeros(n_ax, dtype=np.int64), np.zeros(n_ax)
    return float(thrust(pack, 0, power_pct, alt_m, mach, var, idx, frac))
