"""The result of :func:`~ddecont.simulate.transitions.find_transition`, and the conventions it
names: which states exist, which final state counts as "returned", which side of the transition
each state is stable on (Hindes et al., Fig. 1a and Sec. II).
"""

from __future__ import annotations

from .._result import JsonResult
from .result import to_jsonable

__all__ = ["TransitionResult", "STATES", "METHODS", "RETURNS_TO", "STABLE_BELOW",
           "PREDICTION_BASIS", "CONVENTION"]

STATES = ("ring", "ring-split", "rotating")
METHODS = ("classify", "growth")
#: Final state a run must reach to count as "returned".
RETURNS_TO = {"ring": "ring", "ring-split": "ring", "rotating": "rotating"}
#: States stable at small tau (the rest are stable at large tau).
STABLE_BELOW = {"ring": True, "ring-split": True, "rotating": False}
PREDICTION_BASIS = "mean-field (N >> 1)"

CONVENTION = {
    True: "smallest tau at which the perturbed state does not return (stable below: the ring "
          "returns at every tau below the transition, within tol)",
    False: "smallest tau at which the perturbed state returns (stable above: the rotating state "
           "returns at tau above the transition, not below, within tol)",
}


class TransitionResult(JsonResult):
    """Outcome of :func:`find_transition`.

    Attributes
    ----------
    state, method : str
    a : float
    tau_transition : float
        Simulated transition (see :mod:`ddecont.simulate.transitions` for the convention of each
        method).
    tau_predicted : float or None
        Prediction for the simulated form (``None`` where there is none at this ``a``): finite-N
        theory at the run's ``N`` for the exact form, N >> 1 theory for the mean-field form
        (``prediction_basis`` says which).
    tau_predicted_mean_field : float or None
        The N >> 1 prediction (equal to ``tau_predicted`` for the mean-field form).
    difference : float or None
        ``tau_transition - tau_predicted``.
    difference_mean_field : float or None
        ``tau_transition - tau_predicted_mean_field``.
    bracket : (float, float)
        Final ``(below, above)``: low-``tau`` outcome at ``below``, high-``tau`` outcome at ``above``.
    tau_uncertainty : float
        classify: ``above - below``; growth: ``max(|tau_transition - last run's tau|,
        growth stderr / |slope|)``, the last correction (an a-posteriori error estimate).
    slope : float or None
        growth: secant slope ``d growth / d tau`` over the final bracket.
    simulated_time : float
        Total simulated time over all runs (replayed ones included).
    runs : list of dict
        ``{"tau", "result", "cached"}`` in the order the search used them.
    parameters : dict
    prediction_basis, convention : str
    converged : bool
    """

    def __init__(self, *, state, a, method, tau_transition, tau_predicted, bracket,
                 tau_uncertainty, slope, simulated_time, runs, parameters, converged,
                 prediction_info, prediction_basis=PREDICTION_BASIS,
                 tau_predicted_mean_field=None):
        self.state, self.a, self.method = state, float(a), method
        self.tau_transition = float(tau_transition)
        self.tau_predicted = None if tau_predicted is None else float(tau_predicted)
        self.difference = (None if self.tau_predicted is None
                           else self.tau_transition - self.tau_predicted)
        self.bracket = (float(bracket[0]), float(bracket[1]))
        self.tau_uncertainty = float(tau_uncertainty)
        self.slope = None if slope is None else float(slope)
        self.simulated_time = float(simulated_time)
        self.runs = list(runs)
        self.parameters = dict(parameters)
        self.converged = bool(converged)
        self.prediction_basis = prediction_basis
        self.tau_predicted_mean_field = (None if tau_predicted_mean_field is None
                                         else float(tau_predicted_mean_field))
        self.difference_mean_field = (None if self.tau_predicted_mean_field is None
                                      else self.tau_transition - self.tau_predicted_mean_field)
        self.prediction_info = dict(prediction_info)
        self.convention = CONVENTION[STABLE_BELOW[state]]

    @property
    def simulated_time_new(self) -> float:
        """Simulated time of the runs made by this call (not replayed from ``out``)."""
        return sum(r["result"]["simulated_time"] for r in self.runs if not r["cached"])

    def to_dict(self) -> dict:
        """JSON-serialisable dict (the ``ddecont transitions --json`` object)."""
        return to_jsonable({
            "state": self.state, "a": self.a, "method": self.method,
            "tau_transition": self.tau_transition, "tau_predicted": self.tau_predicted,
            "difference": self.difference,
            "tau_predicted_mean_field": self.tau_predicted_mean_field,
            "difference_mean_field": self.difference_mean_field, "bracket": list(self.bracket),
            "tau_uncertainty": self.tau_uncertainty, "slope": self.slope,
            "converged": self.converged, "convention": self.convention,
            "prediction_basis": self.prediction_basis, "prediction": self.prediction_info,
            "simulated_time": self.simulated_time, "simulated_time_new": self.simulated_time_new,
            "n_runs": len(self.runs), "runs": self.runs, "parameters": self.parameters})

    def __repr__(self):
        pred = "None" if self.tau_predicted is None else f"{self.tau_predicted:.6g}"
        diff = "None" if self.difference is None else f"{self.difference:+.3g}"
        return (f"TransitionResult(state={self.state!r}, a={self.a:g}, method={self.method!r}, "
                f"tau_transition={self.tau_transition:.6g} +/- {self.tau_uncertainty:.2g}, "
                f"tau_predicted={pred}, difference={diff}, runs={len(self.runs)}, "
                f"simulated_time={self.simulated_time:.6g}, converged={self.converged})")
