"""The state-vector layouts: defined once, here; names, units and indices derive from them.

Two attitude variants share one rigid-body model (see :mod:`sim_core.dynamics.eom`):

* ``euler``: the classic 12-state flat-earth vector ``[u v w p q r phi theta psi north east alt]``;
* ``quaternion``: 13 states, ``[u v w p q r q0 q1 q2 q3 north east alt]`` (scalar first), valid
  through theta = +/-90 deg.  Observers still get Euler angles from :mod:`sim_core.signals`.

Velocities are body-axis velocities of the CG relative to the (flat, non-rotating) Earth; rates are
body-axis angular rates relative to the NED frame (inertial here).  ``alt`` is geometric altitude
above mean sea level (= -down).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

AttitudeMode = Literal["euler", "quaternion"]


@dataclass(frozen=True, slots=True)
class StateSlot:
    """One element of a state vector."""

    name: str
    """Signal-style name (unit suffix included)."""
    unit: str
    """SI unit, for display and documentation."""
    meaning: str


_BODY = (
    StateSlot("u_mps", "m/s", "body-x velocity relative to the Earth"),
    StateSlot("v_mps", "m/s", "body-y velocity relative to the Earth"),
    StateSlot("w_mps", "m/s", "body-z velocity relative to the Earth"),
    StateSlot("p_radps", "rad/s", "body roll rate"),
    StateSlot("q_radps", "rad/s", "body pitch rate"),
    StateSlot("r_radps", "rad/s", "body yaw rate"),
)
_POSITION = (
    StateSlot("north_m", "m", "north position from the scenario origin"),
    StateSlot("east_m", "m", "east position from the scenario origin"),
    StateSlot("alt_msl_m", "m", "geometric altitude above mean sea level"),
)
EULER_STATES: tuple[StateSlot, ...] = (
    _BODY
    + (
        StateSlot("phi_rad", "rad", "roll angle (3-2-1 Euler)"),
        StateSlot("theta_rad", "rad", "pitch angle (3-2-1 Euler)"),
        StateSlot("psi_rad", "rad", "heading / yaw angle (3-2-1 Euler)"),
    )
    + _POSITION
)
QUATERNION_STATES: tuple[StateSlot, ...] = (
    _BODY
    + (
        StateSlot("q0", "1", "attitude quaternion, scalar part (body relative to NED)"),
        StateSlot("q1", "1", "attitude quaternion, x part"),
        StateSlot("q2", "1", "attitude quaternion, y part"),
        StateSlot("q3", "1", "attitude quaternion, z part"),
    )
    + _POSITION
)

LAYOUTS: dict[str, tuple[StateSlot, ...]] = {"euler": EULER_STATES, "quaternion": QUATERNION_STATES}
"""Attitude mode -> its state layout."""

ATTITUDE_CODES: dict[str, int] = {"euler": 0, "quaternion": 1}
"""Attitude mode -> the integer the compiled kernel branches on."""


def _index(layout: tuple[StateSlot, ...], name: str) -> int:
    return [s.name for s in layout].index(name)


# Integer indices for the compiled kernel (numba freezes module-level ints as constants).
U = _index(EULER_STATES, "u_mps")
V = _index(EULER_STATES, "v_mps")
W = _index(EULER_STATES, "w_mps")
P = _index(EULER_STATES, "p_radps")
Q = _index(EULER_STATES, "q_radps")
R = _index(EULER_STATES, "r_radps")
ATT = _index(EULER_STATES, "phi_rad")  # first attitude slot, both layouts
PHI, THETA, PSI = ATT, ATT + 1, ATT + 2
Q0, Q1, Q2, Q3 = ATT, ATT + 1, ATT + 2, ATT + 3
POS = _index(EULER_STATES, "north_m")
"""First position slot (north, east, alt) of the Euler layout; the quaternion layout has it at
``POS + 1``: in kernel code ``POS + mode`` with the attitude code ``mode`` (0 Euler, 1 quaternion)."""
ALT = POS + 2
N_EULER = len(EULER_STATES)
N_QUAT = len(QUATERNION_STATES)
VEL = slice(U, W + 1)
RATES = slice(P, R + 1)
assert _index(QUATERNION_STATES, "q0") == ATT and _index(QUATERNION_STATES, "north_m") == POS + 1


def state_names(mode: AttitudeMode) -> tuple[str, ...]:
    """The state names of a layout, in order."""
    return tuple(s.name for s in LAYOUTS[mode])
