"""The exception root of ``sim_core`` and its children.

Every error raised on purpose by the engine is a :class:`SimError`, so callers (CLI, daemon) can
catch one type and show its message; the message always names what was wrong.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # numpy is not imported for the errors alone: ftelab ctl and --help use them
    import numpy as np


class SimError(Exception):
    """Root of every error the flight-dynamics engine raises on purpose."""


class ProfileError(SimError):
    """An aircraft profile is malformed: the message names the file and the key path."""


class ScenarioError(SimError):
    """A scenario file (or a scenario given on the command line) is malformed."""


class LoadingError(SimError):
    """A loading (payload, fuel, CG shift) is impossible for this aircraft."""


class TrimError(SimError):
    """The trim solver found no equilibrium; the message says why (bound hit, residuals)."""

    def __init__(self, message: str, *, result: object = None) -> None:
        super().__init__(message)
        self.result = result
        """The solver's result (:class:`sim_core.analysis.lsq.Solution`), for diagnosis; None when
        the trim stopped before solving."""


class DivergenceError(SimError):
    """The state became non-finite or physically absurd; the message names the time and state."""

    def __init__(self, message: str, *, rows: np.ndarray | None = None) -> None:
        super().__init__(message)
        if rows is None:
            import numpy

            rows = numpy.zeros((0, 0))
        self.rows: np.ndarray = rows
        """The signal rows recorded before the stop, one per row (so a run loses nothing; empty when
        none were)."""


class AltitudeError(SimError, ValueError):
    """An altitude outside the atmosphere model's -5..86 km."""


class FailureError(SimError):
    """A failure specification is malformed or cannot apply (unknown id, bad mode or value)."""


class WeatherError(SimError):
    """A weather specification (wind layers, turbulence, gust, storm, preset) is malformed: the
    message names the key path or the item and what is wrong."""
