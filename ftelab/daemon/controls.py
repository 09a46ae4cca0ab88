"""The pilot's inputs and where each comes from.

Sources, in order of precedence per input: a joystick axis mapped to it (when a device is
connected), then the last ``controls`` command (scripted use, the console's nudge keys), then
nothing (the trim alone).  Each frame says which source drives each input.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from ftelab.daemon.capabilities import Controls, PilotInputs

INPUTS = ("stick_pitch", "stick_roll", "pedal", "throttle")


@dataclass
class ControlInputs:
    """Current command values and joystick values, and the effective result."""

    command: dict[str, float | list[float]] = field(default_factory=dict)
    joystick: dict[str, float] = field(default_factory=dict)

    def effective(self) -> tuple[dict[str, float | list[float]], dict[str, str]]:
        """(values to apply, source of each input)."""
        values: dict[str, float | list[float]] = {}
        sources: dict[str, str] = {}
        for name in INPUTS:
            if name in self.joystick:
                values[name] = self.joystick[name]
                sources[name] = "joystick"
            elif name in self.command:
                values[name] = self.command[name]
                sources[name] = "command"
            else:
                sources[name] = "trim"
        return values, sources

    def clear(self) -> None:
        self.command.clear()


class Pilot:
    """The pilot's inputs of the daemon: what commands and the joystick set, pushed into a
    source that takes them (our equations; the others fly without our inputs)."""

    def __init__(self, source: Controls | None) -> None:
        self.inputs = ControlInputs()
        self._source = source
        self.sources: dict[str, str] = self.inputs.effective()[1]
        """Where each input comes from now (``joystick``, ``command`` or ``trim``)."""

    def command(self, values: Mapping[str, float | list[float]]) -> None:
        """Inputs from a command (they hold until released or replaced)."""
        self.inputs.command.update(values)

    def release(self) -> None:
        """Forget the command inputs (back to the trim and the joystick)."""
        self.inputs.clear()

    def joystick(self, values: Mapping[str, float]) -> None:
        self.inputs.joystick.update(values)

    def saved(self) -> dict[str, float | list[float]]:
        """The command inputs, to restore with a snapshot."""
        return dict(self.inputs.command)

    def restore(self, command: Mapping[str, float | list[float]]) -> None:
        self.inputs.command = dict(command)

    def apply(self) -> None:
        """Push the effective inputs into the source."""
        values, self.sources = self.inputs.effective()
        if self._source is None:
            return
        inputs: PilotInputs = {}
        for k in ("stick_pitch", "stick_roll", "pedal"):
            if isinstance(v := values.get(k), float):
                inputs[k] = v
        if (thr := values.get("throttle")) is not None:
            inputs["throttle"] = thr[0] if isinstance(thr, list) and len(thr) == 1 else thr
        if inputs:
            self._source.set_inputs(inputs)
