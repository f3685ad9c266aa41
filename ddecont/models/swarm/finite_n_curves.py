"""Finite-N stability transitions at fixed ``a``: :func:`finite_n_transition`.

The predicted transition delay of the exact N-agent Eq. (1) (``a/(N-1) sum_{j != i}``), from the
finite-N characteristic functions of :mod:`.finite_n`, next to the N >> 1 value of
:func:`~ddecont.models.swarm.curves.swarm_curve`.

``ring`` (and ``ring-split``)
    Lowest Hopf crossing of the finite-N first harmonic
    (:func:`~.finite_n.ring_first_harmonic_finite_n`): Newton on ``Re, Im f_N(i omega; tau) = 0``
    in ``(omega, tau)``, where the ring state ``W(tau)`` itself moves with ``tau``
    (``m W^2 = a (1 + cos(W tau)/(N-1))``, :func:`~.finite_n.ring_state_finite_n`), started from
    the N >> 1 ``ring-hopf`` point at this ``a``.  ``omega`` is in the frame rotating with ``W``;
    the lab centre-of-mass frequency is ``W + omega`` (``omega_lab``).  Confirmed by
    :func:`~ddecont.roots.count_unstable`: no unstable root just below, at least one just above.
    The split ring uses the ring's theory (all agents co-rotating), as the N >> 1 prediction does:
    there is no separate theory of the split ring.  Only the first harmonic is followed; the other
    harmonics are delay-free and stable for N >> 1 and change by O(1/N).
``rotating``
    Largest ``tau`` with an unstable root of the finite-N non-homogeneous function
    (:func:`~.finite_n.rotating_nonhomogeneous_finite_n`; ``Omega(tau)`` from Eq. 8, which does
    not depend on N).  At finite N the N >> 1 double-Hopf point splits into two separate Hopf
    crossings: Newton from each N >> 1 frequency ``omega_1, omega_2`` (and, where the N >> 1
    boundary is the saddle-node, from ``lam = 0`` in ``tau`` alone); the largest ``tau`` found is
    the prediction, confirmed by counts on both sides (unstable below, none above).  The
    homogeneous family is N-independent (the exact coupling changes only the non-homogeneous
    modes), so it is not recomputed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..._result import JsonResult, float_or_nan
from ..._validation import check_params
from ...errors import DdecontError
from ...roots.newton import newton_ratio, newton_real

__all__ = ["finite_n_transition", "FiniteNTransition", "STATES", "REL_STEP"]

STATES = ("ring", "ring-split", "rotating")
#: Relative offset ``tau (1 +- REL_STEP)`` of the confirming counts.
REL_STEP = 1e-3
_NEWTON_TOL = 1e-13
_NEWTON_MAX = 60


@dataclass
class FiniteNTransition(JsonResult):
    """Outcome of :func:`finite_n_transition`.

    Attributes
    ----------
    state : str
    a : float
    N : int
    tau : float
        Predicted transition delay of the exact N-agent equations.
    kind : str
        ``"hopf"`` or ``"saddle-node"`` (the crossing that sets ``tau``).
    omega : float
        Frequency of the crossing that sets ``tau`` (ring: frame rotating with ``W``;
        rotating: co-rotating frame of the state; 0 for a saddle-node).
    omegas : list of float
        Frequencies of all crossings found (rotating: one per start that converged).
    crossings : list of dict
        ``{"kind", "tau", "omega", "start"}`` for every converged Newton start.
    tau_mean_field : float
        The N >> 1 value (``swarm_curve`` at this ``a``) the search started from.
    mean_field_point : dict
        That N >> 1 point (``tau, omega`` or ``omegas, locus``).
    counts : dict
        ``{"below": n, "above": n, "tau_below", "tau_above"}``: unstable roots of the finite-N
        function at ``tau (1 -+ REL_STEP)``.
    state_values : dict
        Ring: ``{"W", "rho", "omega_lab"}`` at ``tau``; rotating: ``{"Omega"}``.
    note : str
    """

    state: str
    a: float
    N: int
    tau: float
    kind: str
    omega: float
    omegas: list
    crossings: list
    tau_mean_field: float
    mean_field_point: dict
    counts: dict
    state_values: dict
    params: dict = field(default_factory=dict)
    note: str = ""

    @property
    def shift(self) -> float:
        """``tau - tau_mean_field``."""
        return self.tau - self.tau_mean_field

    def to_dict(self) -> dict:
        return {"state": self.state, "a": self.a, "N": self.N, "tau": self.tau, "kind": self.kind,
                "omega": self.omega, "omegas": list(self.omegas), "crossings": list(self.crossings),
                "tau_mean_field": self.tau_mean_field, "shift": self.shift,
                "mean_field_point": dict(self.mean_field_point), "counts": dict(self.counts),
                "state_values": dict(self.state_values), "params": dict(self.params),
                "note": self.note}

    @classmethod
    def from_dict(cls, d: dict) -> "FiniteNTransition":
        """Rebuild from :meth:`to_dict` (``shift`` is derived, not read)."""
        out = {k: d[k] for k in ("state", "a", "N", "tau", "kind", "omega", "omegas",
                                 "crossings", "tau_mean_field", "mean_field_point", "counts",
                                 "state_values", "params", "note")}
        for k in ("a", "tau", "omega", "tau_mean_field"):
            out[k] = float_or_nan(out[k])
        return cls(**out)


def _mean_field_point(kind, a, m, alpha, beta):
    from .curves import swarm_curve

    c = swarm_curve(kind, a, a * (1 + 1e-4), m=m, alpha=alpha, beta=beta, n_envelope=51)
    pts = [p for p in c.points if abs(p["a"] - a) <= 1e-12 * a]
    if not pts:
        raise DdecontError(f"the N >> 1 {kind} curve has no point at a = {a:g}"
                           + (f": {c.message}" if getattr(c, "message", "") else ""))
    return {k: pts[0][k] for k in ("a", "tau", "omega", "omegas", "locus") if k in pts[0]}


def _newton2(F, J, omega, tau):
    """Newton on the real 2x2 system ``Re F = Im F = 0`` in ``(omega, tau)``; None if no convergence.

    :func:`~ddecont.roots.newton.newton_real`, damped so that ``tau`` changes by at most half
    its value a step (it stays positive, and the iterate near the start).
    """
    res = newton_real(F, J, [omega, tau], tol=_NEWTON_TOL, maxit=_NEWTON_MAX,
                      max_relative_step=(np.inf, 0.5))
    return (float(res.root[0]), float(res.root[1])) if res.converged else None


def _dtau(f, lam, tau):
    """Total ``d f(lam; tau, state(tau)) / d tau`` by a central difference (the state moves with tau).

    Only the Newton Jacobian uses it: the residual, and so the root, is exact.
    """
    h = 1e-6 * tau
    return (f(lam, tau + h) - f(lam, tau - h)) / (2 * h)


# ------------------------------------------------------------------------------------ ring
def _ring(a, N, m, alpha, beta, mf):
    from ...roots import count_unstable
    from .finite_n import ring_first_harmonic_finite_n, ring_state_finite_n

    cf = ring_first_harmonic_finite_n()
    fixed = dict(a=a, m=m, alpha=alpha, beta=beta, N=N)

    def W_of(tau):
        return ring_state_finite_n(a=a, tau=tau, N=N, m=m, alpha=alpha, beta=beta)["W"]

    def f(lam, tau):
        return complex(cf(lam, tau=tau, W=W_of(tau), **fixed))

    def F(omega, tau):
        return f(1j * omega, tau)

    def J(omega, tau):
        lam = 1j * omega
        dw = 1j * complex(cf.dlam(lam, tau=tau, W=W_of(tau), **fixed))
        return dw, _dtau(f, lam, tau)

    sol = _newton2(F, J, mf["omega"], mf["tau"])
    if sol is None:
        raise DdecontError(f"no finite-N ring Hopf point found from the N >> 1 point "
                           f"(omega, tau) = ({mf['omega']:.6g}, {mf['tau']:.6g}) at a = {a:g}, N = {N}")
    omega, tau = sol
    counts = {}
    for side, t in (("below", tau * (1 - REL_STEP)), ("above", tau * (1 + REL_STEP))):
        counts[side] = int(count_unstable(cf, tau=t, W=W_of(t), **fixed).count)
        counts["tau_" + side] = t
    if not (counts["below"] == 0 and counts["above"] > 0):
        raise DdecontError(f"the finite-N ring Hopf point tau = {tau:.8g} (a = {a:g}, N = {N}) is not "
                           f"the stability boundary: {counts['below']} unstable roots just below, "
                           f"{counts['above']} just above")
    st = ring_state_finite_n(a=a, tau=tau, N=N, m=m, alpha=alpha, beta=beta)
    crossing = {"kind": "hopf", "tau": tau, "omega": omega, "start": "ring-hopf (N >> 1)"}
    return tau, "hopf", omega, [omega], [crossing], counts, dict(st, omega_lab=st["W"] + omega)


# ------------------------------------------------------------------------------------ rotating
def _rotating(a, N, m, alpha, beta, mf):
    from ...roots import count_unstable
    from .finite_n import rotating_nonhomogeneous_finite_n
    from .states import rotating_omega

    cf = rotating_nonhomogeneous_finite_n()
    fixed = dict(a=a, m=m, alpha=alpha, beta=beta, N=N)

    def Om_of(tau):
        return rotating_omega(a=a, tau=tau, m=m)

    def f(lam, tau):
        return complex(cf(lam, tau=tau, Omega=Om_of(tau), **fixed))

    def derivs(lam, tau):
        return complex(cf.dlam(lam, tau=tau, Omega=Om_of(tau), **fixed)), _dtau(f, lam, tau)

    def F(omega, tau):
        return f(1j * omega, tau)

    def J(omega, tau):
        dl, dt = derivs(1j * omega, tau)
        return 1j * dl, dt

    tau0 = mf["tau"]
    starts = [w for w in (mf.get("omegas") or []) if w is not None]
    if mf.get("omega") is not None and abs(mf["omega"]) > 1e-12:
        starts.append(mf["omega"])
    crossings = []
    for w0 in starts:
        sol = _newton2(F, J, w0, tau0)
        if sol is not None and abs(sol[0]) > 1e-8:
            crossings.append({"kind": "hopf", "tau": sol[1], "omega": abs(sol[0]),
                              "start": f"omega = {w0:.6g} (N >> 1)"})
    if mf.get("locus") == "rotating-saddle-node" or (mf.get("omega") is not None
                                                     and abs(mf["omega"]) <= 1e-12):
        def ratio(z):  # f_N(0; tau) is real: Newton in tau alone (on the real line)
            t = z.real
            return complex(cf(0.0, tau=t, Omega=Om_of(t), **fixed)).real, derivs(0.0, t)[1].real

        sn = newton_ratio(ratio, tau0, tol=_NEWTON_TOL, maxit=_NEWTON_MAX)
        if sn.converged:
            crossings.append({"kind": "saddle-node", "tau": sn.root.real, "omega": 0.0,
                              "start": "lam = 0 (N >> 1 saddle-node)"})
    if not crossings:
        raise DdecontError(f"no finite-N crossing of the rotating state found from the N >> 1 "
                           f"point {mf} at a = {a:g}, N = {N}")
    best = max(crossings, key=lambda c: c["tau"])
    tau = best["tau"]
    counts = {}
    for side, t in (("below", tau * (1 - REL_STEP)), ("above", tau * (1 + REL_STEP))):
        counts[side] = int(count_unstable(cf, tau=t, Omega=Om_of(t), **fixed).count)
        counts["tau_" + side] = t
    if not (counts["below"] > 0 and counts["above"] == 0):
        raise DdecontError(f"the largest finite-N crossing tau = {tau:.8g} of the rotating state "
                           f"(a = {a:g}, N = {N}) is not the stability boundary: {counts['below']} "
                           f"unstable roots just below, {counts['above']} just above")
    return (tau, best["kind"], best["omega"], [c["omega"] for c in crossings], crossings, counts,
            {"Omega": Om_of(tau)})


_NOTES = {
    "ring": "lowest Hopf crossing of the exact N-agent ring's first harmonic",
    "ring-split": "the ring's finite-N theory (all agents co-rotating), as for N >> 1: there is no "
                  "separate theory of the split ring",
    "rotating": "largest tau with an unstable root of the exact N-agent non-homogeneous function; "
                "the homogeneous family does not depend on N",
}


def finite_n_transition(state, a, N, *, m=1, alpha=1, beta=1) -> FiniteNTransition:
    """Predicted transition delay of the exact N-agent Eq. (1) at coupling ``a``.

    Parameters
    ----------
    state : {'ring', 'ring-split', 'rotating'}
        ``ring-split`` uses the ring's theory (see the module docstring).
    a : float > 0
    N : int
        Agents (ring: ``N >= 3``; rotating: ``N >= 2``).
    m, alpha, beta : float > 0

    Returns
    -------
    FiniteNTransition

    Raises
    ------
    ValueError
        Bad input.
    DdecontError
        No N >> 1 point at this ``a``, Newton did not converge, or the counts do not confirm the
        crossing as the stability boundary.
    """
    if state not in STATES:
        raise ValueError(f"parameter 'state' must be one of {', '.join(STATES)}, got {state!r}")
    p = check_params(a=a, m=m, alpha=alpha, beta=beta)
    n_min = 2 if state == "rotating" else 3
    if isinstance(N, bool) or not float(N).is_integer() or N < n_min:
        raise ValueError(f"parameter 'N' must be an integer >= {n_min}, got {N!r}")
    N = int(N)
    a, m, alpha, beta = p["a"], p["m"], p["alpha"], p["beta"]
    curve = "rotating-boundary" if state == "rotating" else "ring-hopf"
    mf = _mean_field_point(curve, a, m, alpha, beta)
    fn = _rotating if state == "rotating" else _ring
    tau, kind, omega, omegas, crossings, counts, sv = fn(a, N, m, alpha, beta, mf)
    return FiniteNTransition(state=state, a=a, N=N, tau=tau, kind=kind, omega=omega, omegas=omegas,
                             crossings=crossings, tau_mean_field=float(mf["tau"]),
                             mean_field_point=mf, counts=counts, state_values=sv,
                             params={"m": m, "alpha": alpha, "beta": beta}, note=_NOTES[state])
