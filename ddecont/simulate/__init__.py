"""Simulation of the delay-coupled swarm, Eq. (1) of Hindes et al.

* :func:`simulate` — one run from a named state (RK4 with Hermite history, numba kernel);
* :func:`simulate_model` — one run of any model file (:mod:`.model_run`, the engine's generic
  RK4; the swarm kernel is its fast special case);
* :mod:`.initial` — the ring (Eq. 7), the split ring, the rotating state (Eqs. 8-9), random;
* :mod:`.observables` — order parameters, classification, spectra, growth rates;
* :mod:`.switching` — noise-induced switches between ring and rotating states (hysteresis on the
  polarization), escape rates;
* :mod:`.transitions` — the transition tau by the paper's protocol or by growth rates;
* :func:`run_sweep` — many runs through a ``concurrent.futures.Executor`` with a resumable
  JSON-lines results file.
"""

from .driver import simulate, choose_steps
from .initial import InitialCondition, initial_condition, STATES
from .model_run import ModelSimulation, simulate_model
from .observables import classify, growth_rate, peak_frequency, power_spectrum, GrowthFit
from .result import SimulationResult
from .sweep import run_sweep, sweep_points, read_results
from .switching import Switching, detect_switches, polarization_switches

__all__ = ["simulate", "choose_steps", "simulate_model", "ModelSimulation", "InitialCondition",
           "initial_condition", "STATES",
           "classify", "growth_rate", "peak_frequency", "power_spectrum", "GrowthFit",
           "SimulationResult", "run_sweep", "sweep_points", "read_results",
           "Switching", "detect_switches", "polarization_switches"]
