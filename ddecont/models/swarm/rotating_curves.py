"""Bifurcation loci of the rotating state in the ``(a, tau)`` plane (Eqs. 8, 11, 12).

Every locus is a curve of the defining system in the unknowns ``(a, tau, Omega)``::

    g(a, tau, Omega) = m Omega^2 - a (1 - cos(Omega tau)) = 0        (Eq. 8)
    h(a, tau, Omega) = 0                                              (the locus)

continued by pseudo-arclength (:func:`ddecont.bifurcation.locus_system`), with
``h`` taken from :mod:`.conditions` (lambdified, never retyped):

=========================  ==========================================================
``rotating-saddle-node``   ``h = c0`` (Eq. 12; a real root through 0)
``rotating-double-hopf``   ``h = alpha Omega - 2 a sin(Omega tau)`` (``c3 = c1 = 0``)
``rotating-hopf``          ``h = m^2 kappa^2 - c2 kappa + c0``, ``omega = sqrt(kappa)``
=========================  ==========================================================

Starts are found automatically: for a few values of ``a`` the rotating states
are the one-parameter family ``x = Omega tau`` in ``(2 pi n, 2 pi (n+1))``
(``Omega^2 = a (1 - cos x)/m``, ``tau = x/Omega``; for the primary branch
``tau`` increases with ``x``), ``h`` is scanned along it and its sign changes
solved by ``brentq``.  Only states with ``R^2 > 0`` (Eq. 9) count; leaving the
existence region ends a branch (terminal event ``existence``).

Special points (events on the branches): ``turning-point`` (in ``a``),
``zero-hopf`` (``c0 = 0`` on a Hopf-type locus, or ``c3 = 0`` / Hopf on the
saddle-node locus: at ``c0 = c3 = 0`` also ``c1 = 0``, so ``lam = 0`` is a
*double* root -- a Bogdanov-Takens-type degeneracy, recorded in the data),
``type-change`` (on the double-Hopf locus: ``c2^2 - 4 m^2 c0 = 0`` (1:1),
``c2 = 0``, and the meeting with the single-Hopf locus ``kappa = w_k^2``).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import sympy as sp

from ...bifurcation import locus_system
from ...bifurcation.envelope import line_crossings  # noqa: F401  (kept importable from here)
from ...bifurcation.start import box_lines, continue_from_starts, scan_lines
from ...continuation import ContinuationParameters, Event, turning_point_event
from ...errors import RootCountError
from ...roots.polynomial import companion_roots, count_polynomial_unstable
from . import conditions as cond
from . import derivation as d

__all__ = ["line_crossings", "ROTATING_LOCI", "rotating_functions", "quartic_roots",
           "quartic_coefficients", "rotating_unstable_count", "side_count",
           "locus_branches", "locus_starts", "omega_for"]

VARS = (d.a, d.tau, d.m, d.alpha, d.Omega)
ROTATING_LOCI = ("rotating-saddle-node", "rotating-double-hopf", "rotating-hopf")


_FUNCTION_NAMES = ("eq8", "c4", "c3", "c2", "c1", "c0", "sn", "dh", "hopf", "disc", "R2", "kappa")
_PARTIALS = ("a", "tau", "Omega")


@lru_cache(maxsize=None)
def rotating_functions() -> dict:
    """Lambdified conditions: name -> ``(f, grad)`` with ``f(a, tau, m, alpha, Omega)``.

    ``grad`` returns the partials with respect to ``(a, tau, Omega)``.  Names:
    ``eq8``, ``c4 c3 c2 c1 c0``, ``sn`` (= c0), ``dh`` (double-Hopf),
    ``hopf``, ``disc`` (``c2^2 - 4 m^2 c0``), ``R2`` (Eq. 9 times ``beta``),
    ``kappa``.  The generated numpy code goes through the derivation cache
    (:func:`.characteristic.load_cached`), so that a warm run does no symbolic work.
    """
    from .characteristic import cached_functions

    expected = {}
    for k in _FUNCTION_NAMES:
        expected[k] = len(VARS)
        expected.update({f"{k}__d{v}": len(VARS) for v in _PARTIALS})
    fns = cached_functions("rotating/condition-functions", expected, _condition_source)

    def grad(k):
        ga, gt, go = (fns[f"{k}__d{v}"] for v in _PARTIALS)
        return lambda *x: [ga(*x), gt(*x), go(*x)]

    return {k: (fns[k], grad(k)) for k in _FUNCTION_NAMES}


def _condition_source() -> str:
    """Numpy source of the conditions and their partials (printed as lambdify prints them)."""
    from ...symbolic.codegen import numpy_source

    rel = d.rotating_state_relations()
    c4, c3, c2, c1, c0 = cond.quartic_coefficients()
    exprs = {"eq8": rel["omega_equation"], "c4": c4, "c3": c3, "c2": c2, "c1": c1, "c0": c0,
             "sn": cond.saddle_node_condition(), "dh": cond.double_hopf_condition(),
             "hopf": cond.hopf_condition(), "disc": sp.expand(c2**2 - 4 * c4 * c0),
             "R2": rel["R2"] * d.beta, "kappa": cond.kappa}
    table = {}
    for k in _FUNCTION_NAMES:
        e = sp.sympify(exprs[k])
        table[k] = (VARS, e, False)
        for v, sym in zip(_PARTIALS, (d.a, d.tau, d.Omega)):
            table[f"{k}__d{v}"] = (VARS, sp.diff(e, sym), False)
    return numpy_source(table)


def condition_value(name, v):
    """The rotating-state function ``name`` (``eq8``, ``R2``, ``c0``..``c4``, ``kappa``, a
    locus condition) at ``v = {a, tau, m, alpha, Omega}``, in double precision."""
    f = rotating_functions()[name][0]
    return float(f(v["a"], v["tau"], v["m"], v["alpha"], v["Omega"]))


def _grad(name, v):
    g = rotating_functions()[name][1]
    ga, gt, go = (float(x) for x in g(v["a"], v["tau"], v["m"], v["alpha"], v["Omega"]))
    return {"a": ga, "tau": gt, "Omega": go}


def quartic_coefficients(a, tau, Omega, m=1.0, alpha=1.0) -> list:
    """``[c4, c3, c2, c1, c0]`` of Eq. (11)'s quartic on the state ``(a, tau, Omega)``."""
    v = {"a": a, "tau": tau, "Omega": Omega, "m": m, "alpha": alpha}
    return [condition_value(k, v) for k in ("c4", "c3", "c2", "c1", "c0")]


def quartic_roots(a, tau, Omega, m=1.0, alpha=1.0) -> np.ndarray:
    """The four roots of Eq. (11)'s quartic on the state ``(a, tau, Omega)``: the engine's
    companion-matrix eigenvalues (:func:`ddecont.roots.polynomial.companion_roots`)."""
    return companion_roots(quartic_coefficients(a, tau, Omega, m, alpha))[0]


def omega_for(a, tau, m, branch, near=None):
    """``Omega`` of the rotating state on ``branch`` at ``(a, tau)`` (closest to ``near``) or None."""
    from .states import rotating_omegas
    sols = rotating_omegas(a=a, tau=tau, m=m, branch=branch)
    if not sols:
        return None
    if near is None:
        return sols[-1]
    return min(sols, key=lambda w: abs(w - near))


def rotating_unstable_count(a, tau, m=1.0, alpha=1.0, branch=0, near=None):
    """Roots with ``Re lam > 0`` of the quartic at ``(a, tau)``; None where no state exists.

    The engine's certified polynomial count
    (:func:`ddecont.roots.polynomial.count_polynomial_unstable`, band
    ``|Re lam| <= 1e-10 (1 + max |lam|)`` on the axis); a count that cannot be
    certified (a root too near the axis for the coefficients' rounding) raises
    :class:`~ddecont.errors.RootCountError`.
    """
    Om = omega_for(a, tau, m, branch, near)
    if Om is None or condition_value("R2", {"a": a, "tau": tau, "m": m, "alpha": alpha, "Omega": Om}) <= 0:
        return None
    return count_polynomial_unstable(quartic_coefficients(a, tau, Om, m, alpha),
                                     axis_tol=1e-10).count


def side_count(a, tau, m=1.0, alpha=1.0, branch=0, near=None):
    """:func:`rotating_unstable_count` for the side counts of a locus: ``None`` where no
    state exists *or* where the count cannot be certified (unknown, never guessed)."""
    try:
        return rotating_unstable_count(a, tau, m, alpha, branch, near)
    except RootCountError:
        return None


_LOCUS_H = {"rotating-saddle-node": "sn", "rotating-double-hopf": "dh", "rotating-hopf": "hopf"}


def _system(kind, m, alpha):
    eqs = [(lambda v: condition_value("eq8", v), lambda v: _grad("eq8", v)),
           (lambda v, h=_LOCUS_H[kind]: condition_value(h, v), lambda v, h=_LOCUS_H[kind]: _grad(h, v))]
    return locus_system(("a", "tau", "Omega"), eqs, {"m": m, "alpha": alpha}, kind=kind)


def locus_starts(kind, a_values, tau_max, m=1.0, alpha=1.0, branch=0, n_scan=1500) -> list:
    """Points ``(a, tau, Omega)`` of the locus on vertical lines ``a = const`` (sign changes of h).

    On each line the rotating states are ``x = Omega tau`` in ``(2 pi n, 2 pi (n+1))``
    (``Omega^2 = a (1 - cos x)/m``, ``tau = x/Omega``); ``h`` is sampled at ``n_scan`` values
    of ``x`` where ``tau <= tau_max`` and ``R^2 > 0`` (Eq. 9), and each sign change is solved
    by Brent's method (:func:`ddecont.bifurcation.start.scan_lines`).
    """
    f, _ = rotating_functions()[_LOCUS_H[kind]]
    fR = rotating_functions()["R2"][0]
    lo, hi = 2 * math.pi * branch, 2 * math.pi * (branch + 1)
    x = np.linspace(lo, hi, n_scan + 2)[1:-1]

    def state(A, xx):
        Om = np.sqrt(A * (1 - np.cos(xx)) / m)
        return Om, xx / Om

    def h(A, xx):
        Om, T = state(A, xx)
        return f(A, T, m, alpha, Om)

    def exists(A, xx):
        Om, T = state(A, xx)
        return (T <= tau_max) & (fR(A, T, m, alpha, Om) > 0)

    def point(A, xs):
        o, t = state(A, xs)
        return (float(A), float(t), float(o))

    return scan_lines(a_values, x, h, valid=exists, point=point, xtol=1e-15, rtol=1e-15)


def _events(system, kind, m, alpha, branch):
    """Terminal existence/branch events and the special-point test functions."""
    def fn(name):
        return lambda x: condition_value(name, system.values(x))
    ev = [Event("existence", lambda x: -condition_value("R2", system.values(x)), terminal=True),
          Event("branch-edge", lambda x: -(x[2] * x[1] - 2 * math.pi * branch)
                * (2 * math.pi * (branch + 1) - x[2] * x[1]), terminal=True),
          turning_point_event(0, "a")]  # data: {"parameter": "a", "coordinate": 0}
    if kind == "rotating-saddle-node":
        ev += [Event("zero-hopf", fn("dh"), classify=lambda x, t: {"with": "rotating-double-hopf",
                                                                     "double_zero_root": True}),
               Event("zero-hopf", fn("hopf"), classify=lambda x, t: {"with": "rotating-hopf"})]
    elif kind == "rotating-double-hopf":
        ev += [Event("zero-hopf", fn("c0"), classify=lambda x, t: {
                   "with": "rotating-saddle-node", "double_zero_root": True,
                   "condition": "c0 = 0 (type change: one pair <-> two pairs on the axis)"}),
               Event("type-change", fn("disc"), classify=lambda x, t: {"condition": "c2^2 = 4 m^2 c0"}),
               Event("type-change", fn("c2"), classify=lambda x, t: {"condition": "c2 = 0"}),
               Event("type-change", fn("hopf"), classify=lambda x, t: {
                   "condition": "kappa = w^2 (meets rotating-hopf)", "with": "rotating-hopf"})]
    else:
        ev += [Event("zero-hopf", fn("c0"), classify=lambda x, t: {"with": "rotating-saddle-node"}),
               Event("type-change", fn("dh"), classify=lambda x, t: {
                   "condition": "c3 = 0 (meets rotating-double-hopf)",
                   "with": "rotating-double-hopf"})]
    return ev


def locus_branches(kind, a_min, a_max, tau_max, m=1.0, alpha=1.0, branch=0, n_lines=17,
                   progress=None):
    """Continue every branch of a rotating locus that crosses one of ``n_lines`` lines ``a = const``.

    Returns ``(system, branches, messages)``; ``branches`` are
    :class:`~ddecont.continuation.Branch` objects in ``(a, tau, Omega)``.
    A branch that fails keeps what it has (its ``status``/``message``).
    """
    system = _system(kind, m, alpha)
    span = a_max - a_min
    params = ContinuationParameters(h_initial=span / 400, h_max=span / 80, h_min=1e-9,
                                    max_steps=4000, tol_residual=1e-12, tol_step=1e-12,
                                    max_angle=0.2)
    starts = locus_starts(kind, box_lines(a_min, a_max, n_lines), tau_max, m, alpha, branch)
    events = _events(system, kind, m, alpha, branch)
    bounds = {"a": (a_min, a_max), "tau": (0.0, tau_max), "Omega": (1e-9, None)}
    say = (lambda s: progress(f"{kind}: {s}")) if progress else None
    # a start within 2e-3 in tau of a branch crossing its line a = const is on that branch
    branches, messages = continue_from_starts(
        system, starts, line=0, tol=(0.0, 2e-3, math.inf),
        describe=lambda x: f"a={x[0]:.6g}, tau={x[1]:.6g}", progress=say, params=params,
        events=events, bounds=bounds)
    return system, branches, messages
