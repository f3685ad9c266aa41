"""Simulation of the delay-coupled swarm, Eq. (1) of Hindes et al.

* :func:`simulate` — one run from a named state (RK4 with Hermite history, numba kernel);
* :mod:`.initial` — the ring (Eq. 7), the split ring, the rotating state (Eqs. 8-9), random;
* :mod:`.observables` — order parameters, classification, spectra, growth rates;
* :func:`run_sweep` — many runs through a ``concurrent.futures.Executor`` with a resumable
  JSON-lines results file.
"""

from .driver import simulate, choose_steps
from .initial import InitialCondition, initial_condition, STATES
from .observables import classify, growth_rate, peak_frequency, power_spectrum, GrowthFit
from .result import SimulationResult
from .sweep import run_sweep, sweep_points, read_results

__all__ = ["simulate", "choose_steps", "InitialCondition", "initial_condition", "STATES",
           "classify", "growth_rate", "peak_frequency", "power_spectrum", "GrowthFit",
           "SimulationResult", "run_sweep", "sweep_points", "read_results"]
