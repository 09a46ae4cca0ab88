"""Joysticks in the daemon, through pygame (SDL), headless (dummy video driver).

The first connected device that a mapping matches drives the pilot inputs it maps.  Hot-plug:
when that device is unplugged the last inputs are held and a critical alarm is raised; when a
device comes back (or another matching one appears) the alarm clears.  The device layer is a small
backend interface so the logic is tested with synthetic devices (tests use :class:`FakeBackend`).
"""

from __future__ import annotations

import logging
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

from ftelab.daemon import capabilities as cap
from ftelab.daemon.capabilities import AlarmSink, StateSource
from ftelab.daemon.controls import Pilot
from ftelab.inputs.mapping import DEFAULT, DeviceMap, load_mapping

log = logging.getLogger(__name__)


class Events(Protocol):
    def emit(self, kind: str, message: str, *, t_s: float | None = None, **data: object) -> object: ...


class Toggle(Protocol):
    def toggle(self) -> str:
        """Freeze if running, run if frozen."""
        ...


class Cockpit(Protocol):
    """What a joystick drives in the daemon: the pilot's inputs, the trim of a source that has
    one, the freeze; and where it reports a device plugged or unplugged."""

    @property
    def source(self) -> StateSource: ...

    @property
    def pilot(self) -> Pilot: ...

    @property
    def clock(self) -> Toggle: ...

    @property
    def alarms(self) -> AlarmSink: ...

    @property
    def events(self) -> Events: ...


class _Stick(Protocol):
    """The part of a pygame joystick used here (pygame ships no type information)."""

    def get_instance_id(self) -> int: ...

    def get_name(self) -> str: ...

    def get_numaxes(self) -> int: ...

    def get_axis(self, axis: int) -> float: ...

    def get_numbuttons(self) -> int: ...

    def get_button(self, button: int) -> bool: ...


class Backend(Protocol):
    def refresh(self) -> None:
        """Process device events (plug, unplug)."""

    def devices(self) -> dict[int, str]:
        """Connected devices: instance id -> name."""

    def axis(self, device: int, axis: int) -> float: ...

    def button(self, device: int, button: int) -> bool: ...


class PygameBackend:
    """SDL joysticks via pygame, without a window."""

    def __init__(self) -> None:
        os.environ.setdefault("SDL_VIDEODRIVER", "dummy")
        os.environ.setdefault("SDL_AUDIODRIVER", "dummy")
        os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
        import pygame

        self._pg = pygame
        pygame.display.init()
        pygame.joystick.init()
        self._sticks: dict[int, _Stick] = {}
        self._scan()

    def _scan(self) -> None:
        pg = self._pg
        for i in range(pg.joystick.get_count()):
            js = pg.joystick.Joystick(i)
            self._sticks[js.get_instance_id()] = js

    def refresh(self) -> None:
        pg = self._pg
        for ev in pg.event.get((pg.JOYDEVICEADDED, pg.JOYDEVICEREMOVED)):
            if ev.type == pg.JOYDEVICEADDED:
                js = pg.joystick.Joystick(ev.device_index)
                self._sticks[js.get_instance_id()] = js
            else:
                self._sticks.pop(ev.instance_id, None)
        pg.event.pump()

    def devices(self) -> dict[int, str]:
        return {k: js.get_name() for k, js in self._sticks.items()}

    def axis(self, device: int, axis: int) -> float:
        js = self._sticks[device]
        return float(js.get_axis(axis)) if axis < js.get_numaxes() else 0.0

    def button(self, device: int, button: int) -> bool:
        js = self._sticks[device]
        return bool(js.get_button(button)) if button < js.get_numbuttons() else False


@dataclass
class FakeBackend:
    """Synthetic devices for tests: set ``axes[(dev, i)]`` and plug/unplug by editing ``names``."""

    names: dict[int, str] = field(default_factory=dict)
    axes: dict[tuple[int, int], float] = field(default_factory=dict)
    buttons: dict[tuple[int, int], bool] = field(default_factory=dict)

    def refresh(self) -> None:
        pass

    def devices(self) -> dict[int, str]:
        return dict(self.names)

    def axis(self, device: int, axis: int) -> float:
        return self.axes.get((device, axis), 0.0)

    def button(self, device: int, button: int) -> bool:
        return self.buttons.get((device, button), False)


class JoystickInput:
    """Reads the active device each tick and feeds the daemon's control inputs."""

    def __init__(self, backend: Backend, mappings: tuple[DeviceMap, ...] = (DEFAULT,)) -> None:
        self.backend = backend
        self.mappings = mappings
        self.active: tuple[int, str, DeviceMap] | None = None
        self.lost: str | None = None
        self._last: dict[str, float] = {}
        self._buttons: dict[str, bool] = {}

    @classmethod
    def create(cls, mapping_path: Path | None) -> "JoystickInput | None":
        mappings = load_mapping(mapping_path) if mapping_path else (DEFAULT,)
        try:
            backend = PygameBackend()
        except Exception as exc:  # noqa: BLE001 - no SDL, no pygame: the daemon runs without a joystick
            log.warning("joysticks unavailable (%s); pilot inputs come from commands only", exc)
            return None
        return cls(backend, mappings)

    def _choose(self, daemon: Cockpit) -> None:
        devices = self.backend.devices()
        if self.active is not None and self.active[0] in devices:
            return
        if self.active is not None:
            self.lost = self.active[1]
            self.active = None
            daemon.alarms.raise_alarm("joystick", "critical", f"joystick {self.lost!r} unplugged: holding the last input")
        for dev, name in sorted(devices.items()):
            for m in self.mappings:
                if m.matches(name):
                    self.active = (dev, name, m)
                    daemon.events.emit("input", f"joystick {name!r} in use", device=name)
                    if self.lost is not None:
                        daemon.alarms.clear_alarm("joystick")
                        self.lost = None
                    return

    def poll(self, daemon: Cockpit) -> bool:
        """Read the device; returns True when the pilot inputs changed."""
        self.backend.refresh()
        self._choose(daemon)
        if self.active is None:
            return False
        dev, _name, m = self.active
        values = {a.control: a.shape(self.backend.axis(dev, a.axis)) for a in m.axes}
        changed = any(abs(values[k] - self._last.get(k, math.nan)) > 1e-4 or k not in self._last for k in values)
        if changed:
            self._last = values
            daemon.pilot.joystick(values)
        for b in m.buttons:
            pressed = self.backend.button(dev, b.button)
            if b.action == "freeze_toggle" and pressed and not self._buttons.get(b.action):
                daemon.clock.toggle()
                daemon.events.emit("input", "freeze toggled from the joystick")
            elif b.action in ("trim_nose_up", "trim_nose_down") and pressed:
                self._trim(daemon, m, up=b.action == "trim_nose_up")
            self._buttons[b.action] = pressed
        return changed

    def _trim(self, daemon: Cockpit, m: DeviceMap, *, up: bool) -> None:
        src = cap.CONTROLS.of(daemon.source)
        if src is None:
            return
        step = math.radians(m.trim_rate_dps) * src.dt * (-1.0 if up else 1.0)  # nose up = trailing edge up
        src.set_trim_surfaces({"elevator": src.trim_surfaces()["elevator"] + step})
