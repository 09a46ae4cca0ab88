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
PHYSICS = "physics"
"""The alarm raised when the physics tick failed (a fault of ours, not of the flight): the
simulation is frozen until a reset, a trim or a snapshot recall."""
HALTS = (STOPPED, PHYSICS)
"""The alarms that stop the simulation until the state jumps."""
STEP_SLICE = 120
"""Physics steps run between checks of the wall clock while a step command is worked off."""
STEP_BUDGET = 0.5
"""The share of a tick's wall time a step command's slices may take (the rest is the loop's:
frames, commands, other clients), so that a long step never blocks the daemon."""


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
        self._resume = False
        self._pending = 0
        """Steps of a step command still to run (worked off in slices at each tick)."""
        """Whether the clock ran when the simulation halted (a jump that ends the halt runs it again)."""

    def halted(self) -> str | None:
        """Why the simulation cannot go on (the message of a halting alarm), or ``None``."""
        for alarm_id in HALTS:
            message = self._alarms.message(alarm_id)
            if message is not None:
                return message
        return None

    def state(self) -> RunState:
        if self.halted() is not None:
            return "stopped"
        return "running" if self._pacer.running else "frozen"

    def time_scale(self) -> float | Literal["max"]:
        return "max" if self._pacer.max_mode else self._pacer.scale

    def freeze(self) -> None:
        self._pacer.running = False

    def run(self) -> None:
        stopped = self.halted()
        if stopped is not None:
            raise CommandError(wire.UNAVAILABLE, f"the simulation stopped ({stopped}); reset, recall a snapshot or trim first")
        self._pacer.running = True
        self._pending = 0  # running supersedes a step in progress
        self.anchor()

    def toggle(self) -> RunState:
        """Freeze if running, run if frozen (a stopped simulation stays stopped)."""
        if self._pacer.running:
            self.freeze()
        elif self.halted() is None:
            self.run()
        return self.state()

    @property
    def pending_steps(self) -> int:
        """Steps of a step command not yet run."""
        return self._pending

    def step(self, n: int) -> None:
        """Advance ``n`` steps while frozen: as many as fit in a share of a tick now, the rest in
        slices between the loop's ticks (:meth:`work`), so that frames and commands go on."""
        if self._pacer.running:
            raise CommandError(wire.UNAVAILABLE, "step needs the clock frozen: freeze first")
        stopped = self.halted()
        if stopped is not None:
            raise CommandError(wire.UNAVAILABLE, f"the simulation stopped ({stopped}); reset, recall a snapshot or trim first")
        if self._pending:
            raise CommandError(wire.UNAVAILABLE, f"a step is in progress ({self._pending} steps to go): wait for it, or run or reset")
        self._pending = n
        self.work()

    def work(self) -> None:
        """Run pending steps of a step command for at most :data:`STEP_BUDGET` of a tick."""
        if not self._pending:
            return
        t_end = self._wall_s() + STEP_BUDGET * self._pacer.tick_s
        while self._pending:
            k = min(self._pending, STEP_SLICE)
            self._advance(k)
            self._pending = 0 if self.halted() is not None else self._pending - k
            if self._wall_s() >= t_end:
                break
        self._publish()

    def set_scale(self, scale: float | None) -> None:
        """A time scale (1 = real time), or ``None`` for as fast as possible."""
        self._pacer.set_scale(scale, self._wall_s())

    def anchor(self) -> None:
        """Re-anchor the pacing on now and publish frames at once."""
        self._pacer.anchor(self._wall_s())
        self._publish()

    def halt(self, alarm_id: str, message: str) -> None:
        """The simulation cannot go on: freeze it under a critical alarm (one of :data:`HALTS`)
        until the state jumps."""
        if self.halted() is None:
            self._resume = self._pacer.running
        self._pacer.running = False
        if alarm_id not in self._alarms.alarms:
            self._alarms.raise_alarm(alarm_id, "critical", message)
        self._publish()

    def jumped(self) -> None:
        """The state jumped (reset, trim, recall, seek): a halt is over (the clock runs again if it
        ran when the simulation halted), pacing starts afresh."""
        self._pending = 0
        if self.halted() is not None:
            for alarm_id in HALTS:
                self._alarms.clear_alarm(alarm_id)
            self._pacer.running, self._resume = self._resume or self._pacer.running, False
        self.anchor()
