"""Profiles built in code for first-principles tests."""

from __future__ import annotations

from typing import Callable

import numpy as np
import pytest

from sim_core.aircraft.aero import AeroModel, ForceAxes, MomentAxes, Term
from sim_core.aircraft.mass import MassModel, inertia_tensor
from sim_core.aircraft.profile import CgEnvelope, Cruise, Geometry, Limits, Profile, Surface, Tank
from sim_core.aircraft.propulsion import Engine
from sim_core.aircraft.tables import Axis, Table


def make_engine(
    *, name: str = "e", y: float = 0.0, thrust_n: float = 0.0, h_rotor: float = 0.0, tsfc: float = 0.0, tau: float = 0.0
) -> Engine:
    """An engine whose thrust is ``thrust_n * power / 100`` everywhere, at (0, y, 0)."""
    thrust = Table((Axis(0, np.array([0.0, 100.0])),), np.array([0.0, thrust_n]), f"{name} thrust")
    return Engine(
        name=name, position_m=np.array([0.0, y, 0.0]), axis=np.array([1.0, 0.0, 0.0]), thrust=thrust, power_map=None,
        spool_up_s=tau, spool_down_s=tau, rotor_angular_momentum=h_rotor, fuel=Table.constant(tsfc), fuel_is_tsfc=True,
    )  # fmt: skip


def make_profile(
    *,
    mass_kg: float = 1000.0,
    inertia: tuple[float, float, float, float] = (1000.0, 2000.0, 2500.0, 0.0),
    terms: tuple[Term, ...] = (),
    force_axes: ForceAxes = "body",
    moment_axes: MomentAxes = "body",
    engines: tuple[Engine, ...] = (),
    tanks: tuple[Tank, ...] = (),
    moment_reference: tuple[float, float, float] = (0.0, 0.0, 0.0),
    surfaces: dict[str, Surface] | None = None,
) -> Profile:
    """A profile with its CG at the datum origin (empty aircraft = everything)."""
    ixx, iyy, izz, ixz = inertia
    no = Surface(-0.5, 0.5, 10.0, 0.0)
    tank_positions = np.array([t.position_m for t in tanks]).reshape(-1, 3)
    return Profile(
        name="test", title="test body", source="tests", path="",
        geometry=Geometry(wing_area_m2=10.0, span_m=10.0, mac_m=1.0, mac_le_x_m=0.25),
        mass=MassModel(mass_kg, np.zeros(3), inertia_tensor(ixx, iyy, izz, ixz), np.zeros((0, 3)), tank_positions),
        stations=(), tanks=tanks, engines=engines,
        surfaces=surfaces or {"elevator": no, "aileron": no, "rudder": no, "flap": no},
        aero=AeroModel("tables", force_axes, moment_axes, terms, np.array(moment_reference)),
        limits=Limits(1e9, 1e9, 1e9, 1.0, CgEnvelope(np.array([0.0]), np.array([-10.0]), np.array([10.0]))),
        cruise=Cruise(alt_m=1000.0, tas_mps=50.0),
    )  # fmt: skip


@pytest.fixture
def profile_factory() -> Callable[..., Profile]:
    return make_profile
