"""Joystick mapping: which device axis drives which pilot input, and how it is shaped.

A mapping file (TOML, format in ``docs/joystick.md``) has one ``[[device]]`` per kind of device,
matched by a substring of its name.  Each axis is inverted if asked, given a dead zone around its
centre (the rest rescaled to keep full travel) and an exponential curve ``y = (1 - e) x + e x^3``;
the throttle maps the axis's -1..1 onto 0..1.  Buttons trigger actions (pitch trim, freeze).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from sim_core.errors import SimError
from sim_core.tomlread import Reader, load_toml

CONTROLS = ("stick_pitch", "stick_roll", "pedal", "throttle")
ACTIONS = ("trim_nose_up", "trim_nose_down", "freeze_toggle")


class MappingError(SimError):
    """A joystick mapping file is malformed."""


@dataclass(frozen=True)
class AxisMap:
    control: str
    axis: int
    invert: bool = False
    dead_zone: float = 0.0
    expo: float = 0.0

    def shape(self, raw: float) -> float:
        """Device value (-1..1) -> pilot input (-1..1, or 0..1 for the throttle)."""
        x = float(raw)
        if x != x:  # NaN from a broken driver: treat as centred
            x = 0.0
        x = max(-1.0, min(1.0, x))
        if self.invert:
            x = -x
        if self.control == "throttle":
            return (x + 1.0) / 2.0
        ax = abs(x)
        if ax <= self.dead_zone:
            return 0.0
        x = (ax - self.dead_zone) / (1.0 - self.dead_zone) * (1.0 if x > 0 else -1.0)
        return (1.0 - self.expo) * x + self.expo * x**3


@dataclass(frozen=True)
class ButtonMap:
    action: str
    button: int


@dataclass(frozen=True)
class DeviceMap:
    match: str
    axes: tuple[AxisMap, ...]
    buttons: tuple[ButtonMap, ...] = ()
    trim_rate_dps: float = 1.0
    """Elevator trim rate while a trim button is held, deg/s."""

    def matches(self, device_name: str) -> bool:
        return self.match.lower() in device_name.lower()


DEFAULT = DeviceMap(
    match="",
    axes=(
        AxisMap("stick_roll", 0, dead_zone=0.02),
        AxisMap("stick_pitch", 1, invert=True, dead_zone=0.02),  # stick forward reads negative on most devices
        AxisMap("throttle", 2, invert=True),
        AxisMap("pedal", 3, dead_zone=0.05),
    ),
    buttons=(ButtonMap("trim_nose_down", 4), ButtonMap("trim_nose_up", 5)),
)
"""A generic four-axis joystick: roll, pitch, throttle slider, twist rudder."""


def load_mapping(path: Path) -> tuple[DeviceMap, ...]:
    """Read a mapping file (strictly: errors name the file and the key)."""
    top = Reader(load_toml(path, MappingError), "", str(path), MappingError)
    devices = []
    for d in top.tables("device"):
        axes = []
        ax_r = d.table("axes")
        assert ax_r is not None  # a required table: table() raises when it is missing
        for control, a in ax_r.subtables():
            if control not in CONTROLS:
                ax_r.fail(f"unknown control {control!r}; controls: {', '.join(CONTROLS)}")
            axes.append(
                AxisMap(
                    control,
                    a.int("axis", lo=0),
                    a.bool("invert", False),
                    a.number("dead_zone", 0.0, lo=0.0, hi=0.5),
                    a.number("expo", 0.0, lo=0.0, hi=1.0),
                )
            )
            a.done()
        ax_r.done()
        buttons = []
        b_r = d.table("buttons", required=False)
        if b_r is not None:
            for action in b_r.keys():
                if action not in ACTIONS:
                    b_r.fail(f"unknown action {action!r}; actions: {', '.join(ACTIONS)}")
                buttons.append(ButtonMap(action, b_r.int(action, lo=0)))
            b_r.done()
        devices.append(DeviceMap(d.str("match", ""), tuple(axes), tuple(buttons), d.number("trim_rate_dps", 1.0, lo=0.0, hi=20.0)))
        d.done()
    top.done()
    if not devices:
        raise MappingError(f"{path}: no [[device]] entries")
    return tuple(devices)
