"""Joystick mapping and hot-plug, with synthetic devices."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ftelab.daemon.controls import Pilot
from ftelab.daemon.events import AlarmBoard, EventLog
from ftelab.inputs.joystick import FakeBackend, JoystickInput
from ftelab.inputs.mapping import AxisMap, ButtonMap, DeviceMap, MappingError, load_mapping


def test_axis_shaping() -> None:
    """Oracle: the documented shaping: inversion, a dead zone rescaled to keep full travel, the
    cubic expo y = (1 - e) x + e x^3, and the throttle's -1..1 -> 0..1 (hand-computed values)."""
    a = AxisMap("stick_roll", 0, dead_zone=0.1, expo=0.5)
    assert a.shape(0.05) == 0.0
    x = (0.55 - 0.1) / 0.9
    assert a.shape(0.55) == pytest.approx(0.5 * x + 0.5 * x**3)
    assert a.shape(1.0) == pytest.approx(1.0) and a.shape(-1.0) == pytest.approx(-1.0)
    assert AxisMap("stick_pitch", 1, invert=True).shape(-0.4) == pytest.approx(0.4)
    t = AxisMap("throttle", 2, invert=True)
    assert t.shape(1.0) == 0.0 and t.shape(-1.0) == 1.0 and t.shape(0.0) == 0.5
    assert a.shape(float("nan")) == 0.0 and a.shape(7.0) == pytest.approx(1.0)


class _Cockpit:
    """The part of the daemon a joystick drives (ftelab.inputs.joystick.Cockpit), with the
    daemon's own event log, alarm board and pilot inputs."""

    def __init__(self) -> None:
        self.events = EventLog(now_s=lambda: 0.0, deliver=lambda e: None)
        self.alarms = AlarmBoard(self.events, now_s=lambda: 0.0, deliver=lambda a: None)
        self.pilot = Pilot(None)
        self.source = object()
        self.toggles = 0

    @property
    def clock(self) -> "_Cockpit":
        return self

    def toggle(self) -> str:
        self.toggles += 1
        return "frozen"


def test_device_drives_the_inputs_and_hot_plug_holds_the_last_input() -> None:
    """Oracle: the hot-plug contract: the matching device drives the mapped inputs (precedence
    over commands); unplugged, the last input is held and a critical alarm raised; plugged back,
    the alarm clears and the device drives again."""
    backend = FakeBackend(names={7: "Thrustmaster T.16000M"})
    mapping = DeviceMap("t.16000", (AxisMap("stick_pitch", 1, invert=True), AxisMap("throttle", 3)), ())
    js = JoystickInput(backend, (mapping,))
    d = _Cockpit()
    d.pilot.command({"stick_pitch": -0.9})
    backend.axes[(7, 1)] = -0.25
    assert js.poll(d)  # type: ignore[arg-type]
    values, sources = d.pilot.inputs.effective()
    assert values["stick_pitch"] == pytest.approx(0.25) and sources["stick_pitch"] == "joystick"
    assert values["throttle"] == pytest.approx(0.5)
    backend.names.clear()
    backend.axes[(7, 1)] = 0.9
    js.poll(d)  # type: ignore[arg-type]
    assert "unplugged" in (d.alarms.message("joystick") or "")
    assert d.pilot.inputs.effective()[0]["stick_pitch"] == pytest.approx(0.25)
    backend.names[8] = "Thrustmaster T.16000M"
    backend.axes[(8, 1)] = 0.5
    js.poll(d)  # type: ignore[arg-type]
    assert "joystick" not in d.alarms.alarms
    assert d.pilot.inputs.effective()[0]["stick_pitch"] == pytest.approx(-0.5)


def test_unmatched_devices_are_ignored() -> None:
    """Oracle: device selection by name: a device no mapping matches drives nothing."""
    js = JoystickInput(FakeBackend(names={1: "Gamepad"}), (DeviceMap("yoke", (AxisMap("stick_roll", 0),)),))
    d = _Cockpit()
    assert not js.poll(d)  # type: ignore[arg-type]
    assert d.pilot.inputs.effective()[1]["stick_roll"] == "trim"


class _Trimmed:
    """A source with the controls capability (ftelab.daemon.capabilities.Controls): it keeps the
    trim it is given."""

    kind = "engine"
    dt = 0.01
    signal_names = ("t_s",)
    reasons: dict[str, str] = {}
    n_engines = 1

    def __init__(self) -> None:
        self.trims = {"elevator": 0.0, "aileron": 0.0, "rudder": 0.0, "flap": 0.0}

    def current(self) -> np.ndarray:
        return np.zeros(1)

    def time_s(self) -> float:
        return 0.0

    def describe(self) -> dict[str, object]:
        return {}

    def set_inputs(self, inputs: dict[str, object]) -> None:
        pass

    def trim_surfaces(self) -> dict[str, float]:
        return dict(self.trims)

    def set_trim_surfaces(self, deflections_rad: dict[str, float]) -> dict[str, float]:
        self.trims.update(deflections_rad)
        return dict(self.trims)


def test_buttons_trim_and_toggle_the_freeze() -> None:
    """Oracle: docs/joystick.md: while a trim button is held the elevator trim moves at
    trim_rate_dps (nose up = trailing edge up, negative; 10 ticks of 0.01 s at 2 deg/s: -0.2 deg),
    and freeze_toggle toggles once per press, not once per tick held."""
    backend = FakeBackend(names={1: "Saitek Pro Flight Yoke"})
    js = JoystickInput(backend, (DeviceMap("saitek", (), (ButtonMap("trim_nose_up", 2), ButtonMap("freeze_toggle", 3)), 2.0),))
    d = _Cockpit()
    d.source = _Trimmed()  # type: ignore[assignment]
    backend.buttons[(1, 2)] = True
    for _ in range(10):
        js.poll(d)  # type: ignore[arg-type]
    assert d.source.trims["elevator"] == pytest.approx(math.radians(-0.2))  # type: ignore[attr-defined]
    backend.buttons[(1, 2)] = False
    backend.buttons[(1, 3)] = True
    for _ in range(5):
        js.poll(d)  # type: ignore[arg-type]
    assert d.toggles == 1
    backend.buttons[(1, 3)] = False
    js.poll(d)  # type: ignore[arg-type]
    backend.buttons[(1, 3)] = True
    js.poll(d)  # type: ignore[arg-type]
    assert d.toggles == 2 and d.source.trims["elevator"] == pytest.approx(math.radians(-0.2))  # type: ignore[attr-defined]


def test_mapping_file(tmp_path: Path) -> None:
    """Oracle: the documented mapping format (docs/joystick.md), read strictly."""
    path = tmp_path / "map.toml"
    path.write_text(
        """
[[device]]
match = "Saitek"
trim_rate_dps = 2.0
[device.axes]
stick_roll = { axis = 0, dead_zone = 0.05 }
stick_pitch = { axis = 1, invert = true, expo = 0.3 }
[device.buttons]
trim_nose_up = 3
"""
    )
    (dev,) = load_mapping(path)
    assert dev.matches("Saitek Pro Flight Yoke") and dev.trim_rate_dps == 2.0
    assert dev.axes[1] == AxisMap("stick_pitch", 1, True, 0.0, 0.3)
    path.write_text("[[device]]\n[device.axes]\nstick_yaw = { axis = 0 }\n")
    with pytest.raises(MappingError, match="unknown control 'stick_yaw'"):
        load_mapping(path)
