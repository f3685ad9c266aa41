"""Predictions of the transition delay that :func:`~ddecont.simulate.transitions.find_transition`
compares with: the N >> 1 theory (the ring's Hopf curve or the rotating state's composite
boundary, :func:`ddecont.models.swarm.curves.swarm_curve`) and the finite-N theory of the exact
Eq. 1 (:func:`ddecont.models.swarm.finite_n_curves.finite_n_transition`); and the growth
method's default run length, set by the slowest predicted mode.
"""

from __future__ import annotations

import math

from ..errors import DdecontError
from .transition_result import PREDICTION_BASIS

__all__ = ["predicted_transition", "predicted_transition_finite_n", "prediction",
           "finite_n_basis", "default_growth_t_end", "CURVE", "DEFAULT_GROWTH_T_END",
           "MAX_GROWTH_T_END"]

#: The N >> 1 curve whose point at ``a`` predicts each state's transition.
CURVE = {"ring": "ring-hopf", "ring-split": "ring-hopf", "rotating": "rotating-boundary"}
#: Length of the growth-method runs in units of m/alpha.
DEFAULT_GROWTH_T_END = 200.0
#: Cap of the default growth-run length, in units of m/alpha.
MAX_GROWTH_T_END = 4000.0


def finite_n_basis(N) -> str:
    """``prediction_basis`` of the exact-form runs: ``"finite N (exact Eq. 1, N = ...)"``."""
    return f"finite N (exact Eq. 1, N = {int(N)})"


def predicted_transition(state, a, *, m=1.0, alpha=1.0, beta=1.0):
    """N >> 1 prediction of the transition delay at coupling ``a``.

    Returns
    -------
    (tau or None, info dict)
        ``info`` names the curve (``ring-hopf`` or ``rotating-boundary``) and its point at ``a``.
    """
    from ..models.swarm.curves import swarm_curve

    kind = CURVE[state]
    info = {"curve": kind, "basis": PREDICTION_BASIS}
    if state == "ring-split":
        info["note"] = ("the ring's Hopf curve (all agents co-rotating), which the paper finds a "
                        "good approximation for the split ring")
    try:
        c = swarm_curve(kind, a, a * (1 + 1e-4), m=m, alpha=alpha, beta=beta, n_envelope=51)
    except DdecontError as exc:
        info["message"] = str(exc)
        return None, info
    pts = [p for p in c.points if abs(p["a"] - a) <= 1e-12 * a]
    if not pts:
        info["message"] = f"the {kind} curve has no point at a = {a:g}: {c.message}".strip(": ")
        return None, info
    p = pts[0]
    info["point"] = {k: p[k] for k in ("a", "tau", "omega", "omegas", "locus") if k in p}
    return float(p["tau"]), info


def predicted_transition_finite_n(state, a, N, *, m=1.0, alpha=1.0, beta=1.0):
    """Finite-N prediction (exact Eq. 1 with ``N`` agents) of the transition delay at ``a``.

    Returns
    -------
    (tau or None, info dict)
        ``info``: ``basis``, ``curve`` (the N >> 1 curve the search starts from), ``point``
        (``tau``, ``omega``/``omegas`` of the finite-N crossing), ``finite_n``
        (:meth:`~ddecont.models.swarm.finite_n_curves.FiniteNTransition.to_dict`), or ``message``
        where the finite-N theory gives no answer.
    """
    from ..models.swarm.finite_n_curves import finite_n_transition

    info = {"curve": CURVE[state], "basis": finite_n_basis(N)}
    try:
        r = finite_n_transition(state, a, N, m=m, alpha=alpha, beta=beta)
    except (DdecontError, ValueError) as exc:
        info["message"] = str(exc)
        return None, info
    info["note"] = r.note
    pt = {"a": r.a, "tau": r.tau, "kind": r.kind, "omega": r.omega}
    if state == "rotating":
        pt["omegas"] = list(r.omegas)
    info["point"] = pt
    info["finite_n"] = r.to_dict()
    return r.tau, info


def prediction(state, p, mean_field):
    """The prediction for the simulated form, as :func:`find_transition` reports it.

    Parameters
    ----------
    state : str
    p : dict
        Checked parameters (``a``, ``N``, ``m``, ``alpha``, ``beta``).
    mean_field : bool
        The N >> 1 form: its own theory; else the finite-N theory at ``p["N"]``, or, where that
        has no answer, the N >> 1 one with a basis that says so.

    Returns
    -------
    (tau_predicted, info, basis, tau_predicted_mean_field)
    """
    tau_mf, mfinfo = predicted_transition(state, p["a"], m=p["m"], alpha=p["alpha"],
                                          beta=p["beta"])
    if mean_field or tau_mf is None:
        return tau_mf, mfinfo, PREDICTION_BASIS, tau_mf
    tau_n, ninfo = predicted_transition_finite_n(state, p["a"], p["N"], m=p["m"],
                                                 alpha=p["alpha"], beta=p["beta"])
    if tau_n is not None:
        ninfo["mean_field"] = mfinfo
        return tau_n, ninfo, ninfo["basis"], tau_mf
    # no finite-N answer: say so, keep the N >> 1 one
    pinfo = dict(mfinfo, finite_n_message=ninfo.get("message", ""))
    return tau_mf, pinfo, PREDICTION_BASIS + " (no finite-N prediction)", tau_mf


def default_growth_t_end(t_end, m, alpha, pinfo):
    """``min(t_end, max(200 m/alpha, 20 periods of the slowest predicted mode))``.

    The fit window (second half of the run) then spans at least 10 periods of the slowest
    oscillation at the predicted point, so that beating between two nearly marginal pairs (the
    rotating state near its double-Hopf line) averages out of the log-linear fit.
    """
    t = DEFAULT_GROWTH_T_END * m / alpha
    pt = pinfo.get("point") or {}
    om = [abs(w) for w in ([pt.get("omega")] + list(pt.get("omegas") or []))
          if w is not None and abs(w) > 1e-9]
    if om:
        t = max(t, 20 * 2 * math.pi / min(om))
    return min(t_end, t, MAX_GROWTH_T_END * m / alpha)
