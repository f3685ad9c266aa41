"""Defining systems of the swarm's special points, in mpmath (used by :mod:`.special_points`).

Rotating state, unknowns ``x = (a, tau, Omega)``, parameters ``(m, alpha)``;
every equation is a sympy expression of :mod:`.conditions` (Eq. 8 and the
quartic coefficients of Eq. 11 on the state), differentiated by sympy and
lambdified with ``modules="mpmath"`` -- nothing is retyped:

=====================  ====================================================================
turning point of ``h``  ``{Eq. 8, h = 0, det d(Eq. 8, h)/d(tau, Omega) = 0}`` -- the tangent
                        of the curve ``{Eq. 8, h}`` has no ``a``-component
crossing ``h1, h2``     ``{Eq. 8, h1 = 0, h2 = 0}`` (zero-Hopf: ``h1 = c0``, ``h2 = c3``)
=====================  ====================================================================

with ``h`` one of ``c0`` (saddle-node, Eq. 12), ``c3`` (double-Hopf locus,
``c3 = c1 = 0``), ``hopf`` (``m^2 kappa^2 - c2 kappa + c0``), ``disc``
(``c2^2 - 4 m^2 c0``, 1:1 resonance), ``c2``.

Ring state (first harmonic ``f``, Eq. 6), in the co-rotating frame:

=====================  ====================================================================
double-Hopf            ``f(i w1) = f(i w2) = 0``: 4 real equations in ``(a, tau, w1, w2)``
turning point          ``{Re f(i w), Im f(i w), det d(Re f, Im f)/d(w, tau) = 0}`` in
                        ``(a, tau, w)``
=====================  ====================================================================

The systems are the engine's (:mod:`ddecont.bifurcation.codim2`): the
rotating turning point is :func:`~ddecont.bifurcation.codim2.turning_point_system`
of the locus with its determinant and gradient from sympy; the ring's are
:func:`~ddecont.bifurcation.codim2.double_hopf_system` and the turning point of
:func:`~ddecont.bifurcation.codim2.hopf_curve` for the first harmonic (complex
coefficients), with the analytic ``df/dlam``, ``df/dp`` and the determinant's
gradient by central differences at twice the working precision.  This module
holds only the swarm's configuration: which expressions, which unknowns.
Ring systems take ``params = {"m", "alpha", "beta"}`` (:func:`ring_params`).
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

from ...bifurcation.codim2 import MpSystem, double_hopf_system, hopf_curve, turning_point_system
from . import conditions as cond
from . import derivation as d

__all__ = ["MpSystem", "ROTATING_EXPRS", "rotating_expressions", "rotating_eval",
           "rotating_grad", "rotating_turning_system", "rotating_crossing_system",
           "rotating_tangent",
           "ring_double_hopf_system", "ring_turning_system", "ring_tangent", "ring_params"]

ROT_VARS = (d.a, d.tau, d.Omega)
ROT_ARGS = (d.a, d.tau, d.Omega, d.m, d.alpha)
ROT_VARS_NAMES = ("a", "tau", "Omega")

#: Names of the rotating-state expressions and what they are.
ROTATING_EXPRS = {
    "eq8": "Eq. (8): m Omega^2 - a (1 - cos(Omega tau))",
    "c4": "quartic coefficient of lam^4 (Eq. 11)", "c3": "quartic coefficient of lam^3",
    "c2": "quartic coefficient of lam^2", "c1": "quartic coefficient of lam",
    "c0": "quartic constant term (saddle-node, Eq. 12)",
    "hopf": "m^2 kappa^2 - c2 kappa + c0 (single Hopf, w^2 = kappa)",
    "disc": "c2^2 - 4 m^2 c0 (1:1 resonance on the double-Hopf locus)",
    "R2": "beta R^2 (Eq. 9)", "kappa": "Omega^2 + a/m",
}
#: How each condition reads in a report.
CONDITION_TEXT = {"eq8": "Eq. 8", "c0": "c0 = 0", "c3": "c3 = 0", "c2": "c2 = 0",
                  "hopf": "m^2 kappa^2 - c2 kappa + c0 = 0", "disc": "c2^2 - 4 m^2 c0 = 0"}


@lru_cache(maxsize=None)
def rotating_expressions() -> dict:
    """Sympy expressions (name -> expr) in ``a, tau, Omega, m, alpha``, from :mod:`.conditions`."""
    rel = d.rotating_state_relations()
    c4, c3, c2, c1, c0 = cond.quartic_coefficients()
    return {"eq8": rel["omega_equation"], "c4": c4, "c3": c3, "c2": c2, "c1": c1, "c0": c0,
            "hopf": cond.hopf_condition(), "disc": sp.expand(c2**2 - 4 * c4 * c0),
            "R2": rel["R2"] * d.beta, "kappa": cond.kappa}


@lru_cache(maxsize=None)
def _mp_fn(key):
    """Lambdified (mpmath) expression or list of expressions, cached by a hashable key."""
    kind, names = key[0], key[1:]
    e = rotating_expressions()
    if kind == "value":
        exprs = [e[n] for n in names]
    elif kind == "grad":
        exprs = [sp.diff(e[names[0]], v) for v in ROT_VARS]
    elif kind == "det":  # d(eq8, h)/d(tau, Omega) and its gradient
        g, h = e["eq8"], e[names[0]]
        det = sp.diff(g, d.tau) * sp.diff(h, d.Omega) - sp.diff(g, d.Omega) * sp.diff(h, d.tau)
        exprs = [det] + [sp.diff(det, v) for v in ROT_VARS]
    else:  # pragma: no cover - internal
        raise ValueError(kind)
    return sp.lambdify(ROT_ARGS, exprs, modules="mpmath")


def rotating_eval(names, x, params) -> list:
    """Values of the named rotating expressions at ``x = (a, tau, Omega)``, ``params = (m, alpha)``."""
    return list(_mp_fn(("value",) + tuple(names))(*x, *params))


def rotating_grad(name, x, params) -> list:
    """Gradient ``d/d(a, tau, Omega)`` of the named rotating expression."""
    return list(_mp_fn(("grad", name))(*x, *params))


def _rotating_locus(h: str) -> MpSystem:
    """The curve ``{Eq. 8, h = 0}`` in ``(a, tau, Omega)``."""
    def F(x, p):
        return rotating_eval(("eq8", h), x, p)

    def J(x, p):
        return [rotating_grad("eq8", x, p), rotating_grad(h, x, p)]

    return MpSystem(ROT_VARS_NAMES, (CONDITION_TEXT["eq8"], CONDITION_TEXT[h]), F, J)


def rotating_turning_system(h: str) -> MpSystem:
    """Turning point (in ``a``) of the locus ``{Eq. 8, h = 0}``."""
    def det(x, p):
        v = _mp_fn(("det", h))(*x, *p)
        return v[0], list(v[1:])

    return turning_point_system(_rotating_locus(h), "a", det,
                                f"det d(Eq. 8, {h})/d(tau, Omega) = 0")


def rotating_crossing_system(h1: str, h2: str) -> MpSystem:
    """Crossing of the loci ``{Eq. 8, h1}`` and ``{Eq. 8, h2}``: ``{Eq. 8, h1 = 0, h2 = 0}``."""
    def F(x, p):
        return rotating_eval(("eq8", h1, h2), x, p)

    def J(x, p):
        return [rotating_grad("eq8", x, p), rotating_grad(h1, x, p), rotating_grad(h2, x, p)]

    return MpSystem(("a", "tau", "Omega"),
                    (CONDITION_TEXT["eq8"], CONDITION_TEXT[h1], CONDITION_TEXT[h2]), F, J)


def rotating_tangent(h: str, x, params):
    """``(t_a, t_tau)``: the ``(a, tau)`` part of the tangent of ``{Eq. 8, h}`` (cross product)."""
    return tuple(_rotating_locus(h).tangent(x, params)[:2])


# ---------------------------------------------------------------------------------- ring
RING_ORDER = ("a", "tau", "omega")


def ring_params(p) -> dict:
    """``{"m", "alpha", "beta"}`` from ``p = (m, alpha, beta)``."""
    return {"m": p[0], "alpha": p[1], "beta": p[2]}


def ring_double_hopf_system(cf) -> MpSystem:
    """``f(i w1) = f(i w2) = 0`` in ``(a, tau, w1, w2)`` (4 real equations)."""
    return double_hopf_system(cf, ("a", "tau"), real=False,
                              order=("a", "tau", "omega1", "omega2"))


def _ring_hopf_curve(cf) -> MpSystem:
    return hopf_curve(cf, ("a", "tau"), real=False, order=RING_ORDER,
                      labels=("Re f(i w) = 0", "Im f(i w) = 0"))


def ring_turning_system(cf) -> MpSystem:
    """Turning point (in ``a``) of a ring Hopf curve: unknowns ``(a, tau, omega)``."""
    return turning_point_system(_ring_hopf_curve(cf), "a",
                                label="det d(Re f, Im f)/d(w, tau) = 0")


def ring_tangent(cf, w, a, tau, p):
    """``(t_a, t_tau)`` of the ring Hopf curve ``{Re f, Im f} = 0`` in ``(a, tau, w)``
    (``p = (m, alpha, beta)``)."""
    return tuple(_ring_hopf_curve(cf).tangent([a, tau, w], ring_params(p))[:2])
