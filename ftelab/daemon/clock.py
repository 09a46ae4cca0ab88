"""The run state as the commands see it: freeze, run, step, time scale, and jumps of the state.

The :class:`~ftelab.daemon.pacing.Pacer` does the arithmetic of the paced loop; this is what a
command may do to it, with the refusals of ``docs/protocol.md`` (no run or step after the
simulation stopped, no step while the clock runs).  A jump (reset, trim, recall, seek) clears a
stop, re-anchors the pacing and has the frames published at once.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Literal

from ftelab import wire
from ftelab.daemon.events import AlarmBoard
from ftelab.daemon.pacing import Pacer
from ftelab.daemon.schema import CommandError

RunState = Literal["running", "frozen", "stopped"]
STOPPED = "sim_stopped"
"""The alarm raised when the source cannot go on (the engine diverged, the recording ended)."""


class Clock:
    def __init__(
        self,
        pacer: Pacer,
        alarms: AlarmBoard,
        *,
        wall_s: Callable[[], float],
        advance: Callable[[int], None],
        publish: Callable[[], None],
    ) -> None:
        self._pacer = pacer
        self._alarms = alarms
        self._wall_s = wall_s
        self._advance = advance
        self._publish = publish

    def state(self) -> RunState:
        if STOPPED in self._alarms.alarms:
            return "stopped"
        return "running" if self._pacer.running else "frozen"

    def time_scale(self) -> float | Literal["max"]:
        return "max" if self._pacer.max_mode else self._pacer.scale

    def freeze(self) -> None:
        self._pacer.running = False

    def run(self) -> None:
        stopped = self._alarms.message(STOPPED)
        if stopped is not None:
            raise CommandError(wire.UNAVAILABLE, f"the simulation stopped ({stopped}); reset, recall a snapshot or trim first")
        self._pacer.running = True
        self.anchor()

    def toggle(self) -> RunState:
        """Freeze if running, run if frozen (a stopped simulation stays stopped)."""
        if self._pacer.running:
            self.freeze()
        elif self._alarms.message(STOPPED) is None:
            self.run()
        return self.state()

    def step(self, n: int) -> None:
        """Advance ``n`` steps while frozen."""
        if self._pacer.running:
            raise CommandError(wire.UNAVAILABLE, "step needs the clock frozen: freeze first")
        if STOPPED in self._alarms.alarms:
            raise CommandError(wire.UNAVAILABLE, "the simulation stopped; reset, recall a snapshot or trim first")
        self._advance(n)
        self._publish()

    def set_scale(self, scale: float | None) -> None:
        """A time scale (1 = real time), or ``None`` for as fast as possible."""
        self._pacer.set_scale(scale, self._wall_s())

    def anchor(self) -> None:
        """Re-anchor the pacing on now and publish frames at once."""
        self._pacer.anchor(self._wall_s())
        self._publish()

    def jumped(self) -> None:
        """The state jumped (reset, trim, recall, seek): a stop is over, pacing starts afresh."""
        self._alarms.clear_alarm(STOPPED)
        self.anchor()
