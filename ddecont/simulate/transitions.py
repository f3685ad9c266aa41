"""Simulation-determined stability transitions in ``tau`` at fixed ``a``: :func:`find_transition`.

Conventions (Hindes et al., Fig. 1a and Sec. II):

* The **ring** (and the split ring) is stable at SMALL ``tau``, below its Hopf curve.  Its
  transition is the smallest ``tau`` at which a perturbed ring does **not** return to a ring
  (equivalently, just above the largest ``tau`` at which it returns).
* The **rotating** state is stable at LARGE ``tau``, above its composite saddle-node/double-Hopf
  boundary.  Its transition is, in the paper's words, "the smallest ``tau`` for which a swarm
  ... initially prepared in the rotating state with a small, random perturbation, returns to a
  rotating state".

In both cases the transition is where the outcome switches from the low-``tau`` one (ring:
returns; rotating: does not) to the high-``tau`` one, assumed to happen once in the bracket.

Two methods:

``classify`` (the paper's protocol)
    Bisection on ``tau``: each run starts from the perturbed state (uniform ``A_j, B_j`` in
    ``[-1e-5, 1e-5]``), is classified after ``t_end`` (:func:`~ddecont.simulate.observables.classify`)
    and the bracket ``[below, above]`` (low-``tau`` outcome at ``below``, high-``tau`` outcome at
    ``above``) is halved until ``above - below <= tol``.  ``tau_transition = above``: the smallest
    delay tried with the high-``tau`` outcome.  The protocol is biased towards the unstable side:
    a perturbation growing at rate ``g`` is only seen to leave after ``t_end`` when
    ``g t_end > ln(0.1 / 1e-5)``, i.e. ``g >~ 9 / t_end``.
``growth``
    The zero of the measured growth rate (ring: centre-of-mass speed ``|R'|``; rotating: the
    spread, see :class:`~ddecont.simulate.SimulationResult`) from short runs (``growth_t_end``),
    by regula falsi (Illinois) on a sign-changing bracket, stopped when a step moves ``tau`` by
    less than ``tol``.  ``tau_transition`` is the zero of the secant through the final bracket
    (measured rates), no further run.  Ring: growth < 0 below; rotating: growth > 0 below.

The prediction (``tau_predicted``) depends on the simulated form:

* ``mean_field=True`` (the N >> 1 form): the N >> 1 theory of the paper, the ring's Hopf curve
  (``ring-hopf``; also used for the split ring, which the paper says it approximates) or the
  rotating state's composite boundary (``rotating-boundary``), both from
  :func:`ddecont.models.swarm.curves.swarm_curve` at this ``a``
  (``prediction_basis = "mean-field (N >> 1)"``);
* ``mean_field=False`` (the exact Eq. 1, the default): the finite-N theory at the run's ``N``,
  :func:`ddecont.models.swarm.finite_n_curves.finite_n_transition`
  (``prediction_basis = "finite N (exact Eq. 1, N = ...)"``; the split ring again uses the ring's
  theory).  The N >> 1 value is reported as well (``tau_predicted_mean_field``).  Where the
  finite-N theory has no answer (ring with ``N < 3``, no convergence) the N >> 1 prediction is
  used and the basis says so.

With ``out`` every run is appended to a JSON-lines file as soon as it finishes; calling
:func:`find_transition` again with the same arguments replays the finished runs from the file
(the search is deterministic) and continues.  Records of the ``classify`` method carry
``state, a, tau, final_state`` at the top level, the format of
:func:`ddecont.models.swarm.diagram.read_points` (``ddecont diagram --points FILE``); ``growth``
records keep the outcome of their short runs under ``result`` only, so the diagram ignores them.
"""

from __future__ import annotations

import math
import os

from .._validation import check_params, check_int
from ..errors import DdecontError
# The names below lived here before the split; they stay importable from this module.
from .transition_prediction import (CURVE, DEFAULT_GROWTH_T_END, MAX_GROWTH_T_END,  # noqa: F401
                                    default_growth_t_end, finite_n_basis, predicted_transition,
                                    predicted_transition_finite_n, prediction)
from .transition_result import (CONVENTION, METHODS, PREDICTION_BASIS, RETURNS_TO,  # noqa: F401
                                STABLE_BELOW, STATES, TransitionResult)
from .transition_runs import TransitionRuns, check_resume_path

__all__ = ["find_transition", "predicted_transition", "TransitionResult", "STATES", "METHODS",
           "RETURNS_TO", "PREDICTION_BASIS", "DEFAULT_GROWTH_T_END", "DEFAULT_BRACKET",
           "default_growth_t_end", "finite_n_basis", "predicted_transition_finite_n"]

#: Default bracket: tau_predicted * (1 - DEFAULT_BRACKET), tau_predicted * (1 + 1.25 DEFAULT_BRACKET).
DEFAULT_BRACKET = 0.02
MAX_EXPAND = 6
MAX_RUNS = 60


# ---------------------------------------------------------------------------- checks
def _check(state, method, a, N, t_end, tol, seed, m, alpha, beta, tau_lo, tau_hi, growth_t_end):
    if state not in STATES:
        raise ValueError(f"parameter 'state' must be one of {', '.join(STATES)}, got {state!r}")
    if method not in METHODS:
        raise ValueError(f"parameter 'method' must be one of {', '.join(METHODS)}, got {method!r}")
    p = check_params(a=a, t_end=t_end, tol=tol, m=m, alpha=alpha, beta=beta)
    p["N"] = check_int("N", N, 2)
    p["seed"] = check_int("seed", seed, 0)
    for name, v in (("tau_lo", tau_lo), ("tau_hi", tau_hi)):
        p[name] = None if v is None else check_params(**{name: v})[name]
    if (p["tau_lo"] is None) != (p["tau_hi"] is None):
        raise ValueError("parameters 'tau_lo' and 'tau_hi' must be given together")
    if p["tau_lo"] is not None and not p["tau_lo"] < p["tau_hi"]:
        raise ValueError(f"parameter 'tau_lo' must be smaller than tau_hi, got tau_lo="
                         f"{p['tau_lo']!r}, tau_hi={p['tau_hi']!r}")
    if growth_t_end is not None:
        growth_t_end = check_params(growth_t_end=growth_t_end)["growth_t_end"]
    p["growth_t_end"] = growth_t_end
    _check_limits(p)
    return p


def _check_limits(p) -> None:
    """The simulator's bounds (:mod:`.limits`) that can be checked before the predictions:
    ``N``, and ``t_end/dt`` with the largest step the runs may take (the default step rule
    ``dt <= DEFAULT_DT_FACTOR min(sqrt(m/a), m/alpha)`` of :func:`~.driver.choose_steps`)."""
    from . import limits
    from .driver import DEFAULT_DT_FACTOR

    if p["N"] > limits.MAX_N:
        raise ValueError(f"parameter 'N' = {p['N']} is over the limit of {limits.MAX_N} agents "
                         "(the exact form costs N**2 per step)")
    dt_max = DEFAULT_DT_FACTOR * min(math.sqrt(p["m"] / p["a"]), p["m"] / p["alpha"])
    limits.check_steps(p["t_end"] / dt_max, t_end=p["t_end"], dt=dt_max)


def _nan(x):
    return math.nan if x is None else float(x)


# ---------------------------------------------------------------------------- search
def find_transition(state, a, *, N=600, t_end=20000, method="classify", mean_field=False,
                    tau_lo=None, tau_hi=None, tol=1e-3, seed=0, m=1, alpha=1, beta=1, out=None,
                    progress=None, growth_t_end=None) -> TransitionResult:
    """Find the delay at which a perturbed state changes stability, by simulation.

    Parameters
    ----------
    state : {'ring', 'ring-split', 'rotating'}
        Initial state; the ring is stable below its transition, the rotating state above.
    a : float > 0
        Coupling (fixed).
    N : int >= 2
        Agents (paper: 600).
    t_end : float > 0
        Integration time before classification (``classify``; paper: 20000).
    method : {'classify', 'growth'}
        See the module docstring.
    mean_field : bool
        Simulate the N >> 1 form ``a [Rcm(t - tau) - r_i]`` (the theory's limit).
    tau_lo, tau_hi : float, optional
        Initial bracket (both or neither); default ``tau_predicted * (1 - 0.02)``, ``tau_predicted * (1 + 0.025)``.  A bracket
        without the switch of outcome is moved outwards (at most 6 times).
    tol : float > 0
        classify: final bracket width; growth: last secant step.
    seed : int >= 0
        Seed of every run's perturbation (the same for all ``tau``).
    m, alpha, beta : float > 0
    out : path, optional
        JSON-lines file: every run is appended as it finishes; finished runs are replayed.
    progress : callable, optional
        ``progress(run)`` after each run, ``run = {"tau", "result", "cached"}``.
    growth_t_end : float, optional
        Run length of the growth method (default :func:`default_growth_t_end`: at least
        ``200 m/alpha`` and 20 periods of the slowest predicted mode, at most ``t_end``).

    Returns
    -------
    TransitionResult

    Raises
    ------
    ValueError
        Bad input (the message names the parameter); no bracket without a prediction.
    DdecontError
        No switch of outcome found after moving the bracket.
    """
    p = _check(state, method, a, N, t_end, tol, seed, m, alpha, beta, tau_lo, tau_hi,
               growth_t_end)
    if out is not None:                      # before the (costly) predictions
        check_resume_path(out)
    tau_p, pinfo, basis, tau_mf = prediction(state, p, mean_field)
    lo, hi = _initial_bracket(p, tau_p, pinfo)
    if p["growth_t_end"] is None:
        p["growth_t_end"] = default_growth_t_end(p["t_end"], p["m"], p["alpha"], pinfo)
    run = TransitionRuns(state, method, p, mean_field, out, progress)
    below = STABLE_BELOW[state]
    high_side = _high_side_test(method, below)
    lo, r_lo, hi, r_hi = _bracket(run, high_side, lo, hi)
    if method == "classify":
        tau_t, unc, slope, lo, hi, converged = _bisect(run, high_side, lo, hi, p["tol"])
    else:
        tau_t, unc, slope, lo, hi, converged = _regula_falsi(run, high_side, lo, r_lo, hi, r_hi,
                                                             p["tol"], below)
    params = dict(p, state=state, method=method, mean_field=bool(mean_field),
                  form="mean-field" if mean_field else "exact",
                  tau_lo=p["tau_lo"], tau_hi=p["tau_hi"],
                  run_t_end=run.common["t_end"], out=None if out is None else os.fspath(out))
    return TransitionResult(
        state=state, a=p["a"], method=method, tau_transition=tau_t, tau_predicted=tau_p,
        bracket=(lo, hi), tau_uncertainty=unc, slope=slope,
        simulated_time=sum(r["result"]["simulated_time"] for r in run.runs), runs=run.runs,
        parameters=params, converged=converged, prediction_info=pinfo,
        prediction_basis=basis, tau_predicted_mean_field=tau_mf)


def _initial_bracket(p, tau_p, pinfo):
    """``(tau_lo, tau_hi)`` as given, or about the prediction (asymmetric, so that no run lands
    on the prediction itself)."""
    if p["tau_lo"] is not None:
        return p["tau_lo"], p["tau_hi"]
    if tau_p is None:
        raise ValueError(f"parameters 'tau_lo' and 'tau_hi' are required: no prediction at "
                         f"a = {p['a']:g} ({pinfo.get('message', '')})")
    return tau_p * (1 - DEFAULT_BRACKET), tau_p * (1 + 1.25 * DEFAULT_BRACKET)


def _high_side_test(method, below):
    """``high_side(result)``: whether a run's outcome is the one of the high-``tau`` side."""
    if method == "classify":
        def high_side(r):
            return (not r["returned"]) if below else r["returned"]
    else:
        def high_side(r):
            g = _nan(r["growth_rate"])
            if not math.isfinite(g):         # rotating state absent / no fit: unstable side
                return below
            return (g > 0) if below else (g < 0)
    return high_side


def _bisect(run, high_side, lo, hi, tol):
    """The paper's protocol: halve ``[lo, hi]`` until ``hi - lo <= tol``; the transition is
    ``hi``, the smallest delay tried with the high-``tau`` outcome."""
    while hi - lo > tol and len(run.runs) < MAX_RUNS:
        mid = 0.5 * (lo + hi)
        if high_side(run(mid)):
            hi = mid
        else:
            lo = mid
    return hi, hi - lo, None, lo, hi, hi - lo <= tol


def _bracket(run, high_side, lo, hi):
    """Move ``[lo, hi]`` until ``lo`` has the low-tau outcome and ``hi`` the high-tau one."""
    r_lo, r_hi = run(lo), run(hi)
    for _ in range(MAX_EXPAND):
        if not high_side(r_lo) and high_side(r_hi):
            return lo, r_lo, hi, r_hi
        w = hi - lo
        if high_side(r_lo):                  # the switch lies below lo
            hi, r_hi = lo, r_lo
            lo = max(lo - 2 * w, 0.5 * lo)
            r_lo = run(lo)
        else:                                # the switch lies above hi
            lo, r_lo = hi, r_hi
            hi = hi + 2 * w
            r_hi = run(hi)
    if not high_side(r_lo) and high_side(r_hi):
        return lo, r_lo, hi, r_hi
    raise DdecontError(f"no transition found: the outcome does not switch between tau = {lo:g} "
                       f"and tau = {hi:g} after moving the bracket {MAX_EXPAND} times "
                       f"(give --tau-lo/--tau-hi)")


def _regula_falsi(run, high_side, lo, r_lo, hi, r_hi, tol, below):
    """Illinois regula falsi on the growth rate; bisection where a rate is not finite."""
    fa, fb = _nan(r_lo["growth_rate"]), _nan(r_hi["growth_rate"])
    side, prev, c, step = 0, None, None, math.inf
    while len(run.runs) < MAX_RUNS:
        if math.isfinite(fa) and math.isfinite(fb) and fa != fb:
            c = (lo * fb - hi * fa) / (fb - fa)
            c = min(max(c, lo + 1e-3 * (hi - lo)), hi - 1e-3 * (hi - lo))
        else:
            c = 0.5 * (lo + hi)
        r = run(c)
        fc = _nan(r["growth_rate"])
        step = abs(c - prev) if prev is not None else hi - lo
        prev = c
        if high_side(r):
            hi, fb = c, fc
            if side == 1:
                fa *= 0.5
            side = 1
        else:
            lo, fa = c, fc
            if side == -1:
                fb *= 0.5
            side = -1
        if step < tol or hi - lo < tol or fc == 0.0:
            break
    gl, sl = _rate_at(run, lo)
    gh, sh = _rate_at(run, hi)
    converged = step < tol or hi - lo < tol
    if not (math.isfinite(gl) and math.isfinite(gh) and gh != gl):
        return c, min(step, hi - lo), None, lo, hi, converged
    slope = (gh - gl) / (hi - lo)
    root = (lo * gh - hi * gl) / (gh - gl)   # secant through the final bracket, true rates
    g_err = max(sl, sh)
    err = g_err / abs(slope) if math.isfinite(g_err) else 0.0
    return root, max(abs(root - c), err), slope, lo, hi, converged


def _rate_at(run, tau):
    r = next(x["result"] for x in reversed(run.runs) if x["tau"] == tau)
    return _nan(r["growth_rate"]), _nan(r.get("growth_rate_stderr"))
