"""Periodic orbits of a :class:`~ddecont.models.file.DDEModel` born at a Hopf point
(the API of ``ddecont model orbits``).

:func:`model_orbits` finds the Hopf points of the model's equilibrium along the
free parameter in ``[lo, hi]`` (:func:`ddecont.periodic.hopf.hopf_points`),
starts at the ``from_hopf``-th one (1-based, in increasing parameter) and
continues the orbit branch (:func:`ddecont.periodic.continue_orbits`) in the
direction in which it is born, until it leaves ``[lo, hi]`` or another stop.
For a linear model only the orbit at the Hopf point is returned (the orbits
there form a linear family; status ``"completed"`` says so).  The result is an
:class:`~ddecont.periodic.branch.OrbitBranch` with ``hopf_points`` and the
equilibrium's unstable-root counts on the scan grid (``equilibrium``) attached.
"""

from __future__ import annotations

import numpy as np

from ..errors import ContinuationError
from ..periodic.branch import OrbitBranch
from ..periodic.continuation import ORBIT_PARAMETERS, continue_orbits
from ..periodic.hopf import hopf_points
from ..periodic.start import default_start_amplitude, start_from_hopf
from .parse import ModelError
from .vector_field import vector_field

__all__ = ["model_orbits"]


def model_orbits(model, free: str, lo: float, hi: float, *, from_hopf: int = 1,
                 fixed: dict | None = None, L: int = 40, d: int = 4, eps: float | None = None,
                 max_steps: int = 200, n_grid: int = 41,
                 from_simulation: float | None = None, t_end: float = 400.0,
                 switch_period_doubling: bool = False) -> OrbitBranch:
    """Orbit branch from a Hopf point of ``model`` (module doc), or, with
    ``from_simulation = v``, from the oscillation a simulation at ``free = v``
    settles on (:func:`~ddecont.periodic.start.start_from_simulation`, ``t_end``),
    continued both ways and joined (increasing parameter last).  With
    ``switch_period_doubling`` the doubled-period branch of every located period
    doubling is continued too and attached as ``doubled`` (a list of branches).

    Raises
    ------
    ModelError
        Unknown parameter, empty range, or no ``from_hopf``-th Hopf point in it.
    """
    vf = vector_field(model)
    fixed = {k: float(v) for k, v in (fixed or {}).items()}
    vf.parameter_vector(fixed)
    vf.index(free)
    if free in fixed:
        raise ModelError(f"--set {free}: {free!r} is the free parameter")
    if not lo < hi:
        raise ModelError(f"range: need LO < HI, got {lo:g} {hi:g}")
    if from_simulation is not None and not lo <= from_simulation <= hi:   # before any work
        raise ModelError(f"--from-simulation {from_simulation:g} is outside [{lo:g}, {hi:g}]")
    hopfs, (grid, counts) = hopf_points(model, vf, free, lo, hi, fixed, n_grid)
    eq = {"values": [float(g) for g in grid], "unstable": counts}
    if from_simulation is not None:
        br = _from_simulation(vf, free, lo, hi, fixed, float(from_simulation), L, d,
                              max_steps, t_end)
        br.hopf_points, br.equilibrium = [x.to_dict() for x in hopfs], eq
        return br
    if not hopfs:
        raise ModelError(f"no Hopf point of the equilibrium for {free} in [{lo:g}, {hi:g}]")
    if not 1 <= from_hopf <= len(hopfs):
        raise ModelError(f"--from-hopf {from_hopf}: there are {len(hopfs)} Hopf point(s) in "
                         f"[{lo:g}, {hi:g}]")
    h = hopfs[from_hopf - 1]
    hopf_dicts = [_with_criticality(model, free, fixed, x) for x in hopfs]
    eps_used = default_start_amplitude(h) if eps is None else float(eps)
    guess = _normal_form_guess(hopf_dicts[from_hopf - 1], h, eps_used)
    for hd in hopf_dicts:  # the other Hopf points' normal forms are not output either
        hd.pop("_nf", None)
    try:
        start = start_from_hopf(vf, h, L=L, d=d, eps=eps_used,
                                value=None if guess is None else guess["value"])
        if guess is not None:
            start.info["normal_form_start"] = guess
    except ContinuationError as exc:
        br = OrbitBranch(free, [], [], "failed", str(exc), {"from": "hopf", **h.to_dict()})
        br.hopf_points, br.equilibrium = hopf_dicts, eq
        return br
    if vf.is_linear():
        br = OrbitBranch(free, [], [], "completed",
                         "linear model: at the Hopf point the orbits form a family of every "
                         "amplitude, elsewhere there are none; nothing to continue",
                         start.info)
        from ..periodic.continuation import orbit_point, OrbitRunner
        R = OrbitRunner(start, free, (lo, hi), ORBIT_PARAMETERS, None, True)
        br.points.append(orbit_point(R.system, free, start.p, start.Z, R.floquet(start.Z), 0.0))
    else:
        br = continue_orbits(start, free, (lo, hi),
                             params=ORBIT_PARAMETERS.replace(max_steps=max_steps))
    br.hopf_points = hopf_dicts
    br.equilibrium = eq
    br.doubled = []
    if switch_period_doubling:
        from ..periodic.start import start_from_period_doubling
        for sp in br.special("period_doubling"):
            try:
                st = start_from_period_doubling(vf, sp)
            except ContinuationError as exc:
                br.doubled.append(OrbitBranch(free, [], [], "failed", str(exc)))
                continue
            br.doubled.append(continue_orbits(st, free, (lo, hi),
                                              params=ORBIT_PARAMETERS.replace(max_steps=max_steps)))
    return br


def _from_simulation(vf, free, lo, hi, fixed, value, L, d, max_steps, t_end):
    from ..periodic.start import start_from_simulation
    if not lo <= value <= hi:
        raise ModelError(f"--from-simulation {value:g} is outside [{lo:g}, {hi:g}]")
    p = vf.parameter_vector({**fixed, free: value})
    P = ORBIT_PARAMETERS.replace(max_steps=max_steps)
    try:
        st = start_from_simulation(vf, p, free, t_end=t_end, L=L, d=d)
    except ContinuationError as exc:
        return OrbitBranch(free, [], [], "failed", str(exc), {"from": "simulation"})
    up = continue_orbits(st, free, (lo, hi), params=P)
    st.t = -st.t
    down = continue_orbits(st, free, (lo, hi), params=P)
    n = len(down.points)
    special = [dict(s, index=n - 1 - s["index"]) for s in down.special_points] + \
        [dict(s, index=n - 1 + s["index"]) for s in up.special_points]
    status = up.status if up.status == down.status else f"{down.status}+{up.status}"
    status = status if status in ("bounds", "max_steps", "completed", "failed") else \
        ("failed" if "failed" in status else "completed")
    msg = f"decreasing {free}: {down.message}; increasing {free}: {up.message}"
    return OrbitBranch(free, down.points[::-1] + up.points[1:], special, status, msg, st.info)


def _with_criticality(model, free, fixed, hopf) -> dict:
    """``hopf.to_dict()`` with ``l1``, ``criticality`` (or ``normal_form_error``) and the
    normal form itself under ``"_nf"`` (removed before output)."""
    from ..bifurcation.normal_form import NormalFormError
    from .normal_form import first_lyapunov

    out = hopf.to_dict()
    try:
        nf = first_lyapunov(model, {**fixed, free: hopf.value}, hopf.omega,
                            equilibrium=dict(zip(model.variables, map(float, hopf.equilibrium))),
                            parameter=free)
    except (NormalFormError, ArithmeticError, ValueError) as exc:
        out.update(l1=None, criticality=None, normal_form_error=str(exc))
        return out
    out.update(l1=float(nf.l1), criticality=nf.criticality)
    out["_nf"] = nf
    return out


def _normal_form_guess(hd: dict, hopf, eps: float) -> dict | None:
    """The parameter at which the normal form predicts an orbit of amplitude ``eps``
    (the first guess's size: ``max_j |x_j - x*_j| = eps``): ``|z| = eps / (2 max|q_j|)``,
    ``dmu = -|z|^2 Re c1 / Re lam'(mu)`` (:mod:`ddecont.bifurcation.orbit_estimate`).
    ``None`` where the normal form is undefined or degenerate."""
    import math

    from ..bifurcation.orbit_estimate import amplitude_estimate

    nf = hd.pop("_nf", None)
    if nf is None or nf.criticality == "degenerate":
        return None
    lam_prime = nf.transversality.get(hopf.name)
    if lam_prime is None or complex(lam_prime).real == 0:
        return None
    z = eps / (2 * float(np.max(np.abs(nf.eigenvector))))
    dmu = -z ** 2 * nf.c1.real / complex(lam_prime).real
    est = amplitude_estimate(nf, dmu, hopf.name)
    if not (est.exists and math.isfinite(dmu)):
        return None
    return {"value": hopf.value + dmu, "dmu": dmu, "predicted_amplitude": est.amplitude.tolist()}
