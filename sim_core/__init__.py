"""sim_core: the data-driven 6-DOF flight-dynamics engine (physics and pure codecs only).

Entry points: :class:`sim_core.simulation.Simulation` (one aircraft), :func:`sim_core.batch.
simulate_batch` (N at once), :func:`sim_core.analysis.trim.trim`, :func:`sim_core.aircraft.loader.
load_profile`, :func:`sim_core.scenario.load_scenario`; the vocabulary is :mod:`sim_core.signals`.
"""

from sim_core.errors import DivergenceError, LoadingError, ProfileError, ScenarioError, SimError, TrimError

__all__ = ["DivergenceError", "LoadingError", "ProfileError", "ScenarioError", "SimError", "TrimError"]
