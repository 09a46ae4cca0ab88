"""Named snapshots of the full state (the source's own snapshot and the pilot's command inputs)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ftelab import wire
from ftelab.daemon.schema import CommandError

if TYPE_CHECKING:
    from sim_core.simulation import Snapshot

MAX_SNAPSHOTS = 100


@dataclass(frozen=True)
class Saved:
    state: Snapshot
    controls: Mapping[str, float | list[float]]
    t_s: float


class SnapshotStore:
    def __init__(self) -> None:
        self._saved: dict[str, Saved] = {}

    def names(self) -> list[str]:
        return sorted(self._saved)

    def listing(self) -> list[dict[str, object]]:
        return [{"name": n, "t_s": s.t_s} for n, s in sorted(self._saved.items())]

    def save(self, name: str, saved: Saved) -> None:
        if name not in self._saved and len(self._saved) >= MAX_SNAPSHOTS:
            raise CommandError(wire.BAD_ARGS, f"at most {MAX_SNAPSHOTS} snapshots: delete one first")
        self._saved[name] = saved

    def get(self, name: str) -> Saved:
        if name not in self._saved:
            raise CommandError(wire.NOT_FOUND, f"no snapshot {name!r}; snapshots: {', '.join(self.names()) or 'none'}")
        return self._saved[name]

    def delete(self, name: str) -> None:
        if self._saved.pop(name, None) is None:
            raise CommandError(wire.NOT_FOUND, f"no snapshot {name!r}")
