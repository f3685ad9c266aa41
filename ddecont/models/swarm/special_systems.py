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

The ring's Jacobians use the generated ``df/dlam`` and ``df/dp``; the
turning-point determinant is differentiated by central differences at twice
the working precision (Newton only needs an approximate Jacobian; the
residual is exact).
"""

from __future__ import annotations

from functools import lru_cache

import mpmath
import sympy as sp

from . import conditions as cond
from . import derivation as d

__all__ = ["MpSystem", "ROTATING_EXPRS", "rotating_expressions", "rotating_eval",
           "rotating_turning_system", "rotating_crossing_system", "rotating_tangent",
           "ring_double_hopf_system", "ring_turning_system", "ring_f", "ring_tangent"]

ROT_VARS = (d.a, d.tau, d.Omega)
ROT_ARGS = (d.a, d.tau, d.Omega, d.m, d.alpha)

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


class MpSystem:
    """A square system ``F(x) = 0`` with Jacobian ``J``, both evaluated in mpmath.

    Attributes
    ----------
    unknowns : tuple of str
    equations : tuple of str
        What each component of ``F`` is.
    F, J : callable
        ``F(x, params) -> list``, ``J(x, params) -> list of lists`` (``x`` a
        sequence of mpmath numbers in the order of ``unknowns``).
    """

    def __init__(self, unknowns, equations, F, J):
        self.unknowns = tuple(unknowns)
        self.equations = tuple(equations)
        self.F = F
        self.J = J

    def __repr__(self):
        return f"MpSystem(unknowns={self.unknowns}, equations={self.equations})"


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


def _grad(name, x, params):
    return list(_mp_fn(("grad", name))(*x, *params))


def rotating_turning_system(h: str) -> MpSystem:
    """Turning point (in ``a``) of the locus ``{Eq. 8, h = 0}``."""
    def F(x, p):
        g, hv = rotating_eval(("eq8", h), x, p)
        return [g, hv, _mp_fn(("det", h))(*x, *p)[0]]

    def J(x, p):
        return [_grad("eq8", x, p), _grad(h, x, p), list(_mp_fn(("det", h))(*x, *p)[1:])]

    return MpSystem(("a", "tau", "Omega"),
                    (CONDITION_TEXT["eq8"], CONDITION_TEXT[h],
                     f"det d(Eq. 8, {h})/d(tau, Omega) = 0"), F, J)


def rotating_crossing_system(h1: str, h2: str) -> MpSystem:
    """Crossing of the loci ``{Eq. 8, h1}`` and ``{Eq. 8, h2}``: ``{Eq. 8, h1 = 0, h2 = 0}``."""
    def F(x, p):
        return rotating_eval(("eq8", h1, h2), x, p)

    def J(x, p):
        return [_grad("eq8", x, p), _grad(h1, x, p), _grad(h2, x, p)]

    return MpSystem(("a", "tau", "Omega"),
                    (CONDITION_TEXT["eq8"], CONDITION_TEXT[h1], CONDITION_TEXT[h2]), F, J)


def rotating_tangent(h: str, x, params):
    """``(t_a, t_tau)``: the ``(a, tau)`` part of the tangent of ``{Eq. 8, h}`` (cross product)."""
    g1, g2 = _grad("eq8", x, params), _grad(h, x, params)
    return (g1[1] * g2[2] - g1[2] * g2[1], g1[2] * g2[0] - g1[0] * g2[2])


# ---------------------------------------------------------------------------------- ring
def ring_f(cf, w, a, tau, p):
    """``(f, df/dw, df/da, df/dtau)`` at ``lam = i w`` (``p = (m, alpha, beta)``)."""
    kw = {"a": a, "tau": tau, "m": p[0], "alpha": p[1], "beta": p[2]}
    lam = mpmath.mpc(0, w)
    return (cf.mp(lam, **kw), 1j * cf.mp_dlam(lam, **kw), cf.mp_dparam("a", lam, **kw),
            cf.mp_dparam("tau", lam, **kw))


def ring_double_hopf_system(cf) -> MpSystem:
    """``f(i w1) = f(i w2) = 0`` in ``(a, tau, w1, w2)`` (4 real equations)."""
    def F(x, p):
        a, tau, w1, w2 = x
        f1, f2 = cf.mp(mpmath.mpc(0, w1), **_kw(a, tau, p)), cf.mp(mpmath.mpc(0, w2), **_kw(a, tau, p))
        return [f1.real, f1.imag, f2.real, f2.imag]

    def J(x, p):
        a, tau, w1, w2 = x
        r1, r2 = ring_f(cf, w1, a, tau, p), ring_f(cf, w2, a, tau, p)
        rows = []
        for (f, fw, fa, ft), k in ((r1, 0), (r2, 1)):
            dw = [fw if j == k else 0 for j in (0, 1)]
            for part in (lambda z: mpmath.re(z), lambda z: mpmath.im(z)):
                rows.append([part(fa), part(ft)] + [part(v) for v in dw])
        return rows

    return MpSystem(("a", "tau", "omega1", "omega2"),
                    ("Re f(i w1) = 0", "Im f(i w1) = 0", "Re f(i w2) = 0", "Im f(i w2) = 0"), F, J)


def _kw(a, tau, p):
    return {"a": a, "tau": tau, "m": p[0], "alpha": p[1], "beta": p[2]}


def _ring_det(cf, x, p):
    a, tau, w = x
    _, fw, _, ft = ring_f(cf, w, a, tau, p)
    return mpmath.im(mpmath.conj(fw) * ft)  # Re f_w Im f_tau - Re f_tau Im f_w


def ring_turning_system(cf) -> MpSystem:
    """Turning point (in ``a``) of a ring Hopf curve: unknowns ``(a, tau, omega)``."""
    def F(x, p):
        a, tau, w = x
        f = cf.mp(mpmath.mpc(0, w), **_kw(a, tau, p))
        return [f.real, f.imag, _ring_det(cf, x, p)]

    def J(x, p):
        a, tau, w = x
        f, fw, fa, ft = ring_f(cf, w, a, tau, p)
        row3 = []
        with mpmath.extradps(mpmath.mp.dps):
            h = mpmath.mpf(10) ** (-(mpmath.mp.dps // 2))
            for k in range(3):
                xp = list(x)
                xm = list(x)
                xp[k] += h
                xm[k] -= h
                row3.append((_ring_det(cf, xp, p) - _ring_det(cf, xm, p)) / (2 * h))
        return [[fa.real, ft.real, fw.real], [fa.imag, ft.imag, fw.imag], row3]

    return MpSystem(("a", "tau", "omega"), ("Re f(i w) = 0", "Im f(i w) = 0",
                                             "det d(Re f, Im f)/d(w, tau) = 0"), F, J)


def ring_tangent(cf, w, a, tau, p):
    """``(t_a, t_tau)`` of the ring Hopf curve ``{Re f, Im f} = 0`` in ``(w, a, tau)``."""
    _, fw, fa, ft = ring_f(cf, w, a, tau, p)
    gr = (fw.real, fa.real, ft.real)
    gi = (fw.imag, fa.imag, ft.imag)
    # cross product gr x gi, components (a, tau)
    return (gr[2] * gi[0] - gr[0] * gi[2], gr[0] * gi[1] - gr[1] * gi[0])
