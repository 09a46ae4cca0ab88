"""Background work of the console's widgets, started one way.

Every worker is started from its coroutine *function*: Textual calls it when the worker starts, so
an exclusive worker replaced before it starts leaves no coroutine unawaited.  A worker that fails
does not close the console: the app logs and shows it (``ConsoleApp.on_worker_state_changed``).
"""

from __future__ import annotations

from typing import Any, Callable, Coroutine, TypeVar

from textual.dom import DOMNode
from textual.worker import Worker, WorkType

R = TypeVar("R")


def start(node: DOMNode, work: Callable[[], Coroutine[Any, Any, R]], *, group: str, exclusive: bool = True) -> Worker[R]:
    """Run ``work()`` in a worker of ``node`` in ``group``; ``exclusive``: it replaces the group's
    running or waiting worker (the newest request wins: a preview, a poll, a refresh)."""
    job: WorkType[R] = work  # the union Textual takes, fixed to R: its inference cannot pick the branch
    return node.run_worker(job, group=group, exclusive=exclusive, exit_on_error=False)
