"""Bifurcation conditions of the swarm, derived and simplified symbolically.

Built on :mod:`ddecont.models.swarm.derivation`.  Conventions as there.

Rotating state, non-homogeneous family (Eq. 11): the quartic
``p(lam) = m^2 lam^4 + c3 lam^3 + c2 lam^2 + c1 lam + c0`` has real
coefficients.  On the state (Eq. 8, ``a cos(Omega tau) = a - m Omega^2``):

* saddle-node: ``c0 = 0``, equivalent to Eq. (12);
* ``c1 = kappa * c3`` with ``kappa = Omega^2 + a/m > 0`` -- proved here.
  Hence a Hopf point ``p(i w) = 0`` has ``w^2 = c1/c3 = kappa`` unless
  ``c3 = c1 = 0``, and then ``p(lam) = m^2 lam^4 + c2 lam^2 + c0`` is even:
  two imaginary pairs at once.  The double-Hopf locus is therefore the single
  equation ``c3 = 0``, i.e. ``alpha Omega = 2 a sin(Omega tau)``
  (``beta R^2 Omega^2 = alpha/2``), a curve -- not the codimension-two set
  that two pairs on the axis would be for a generic quartic;
* the frequencies there solve ``m^2 w^4 - c2 w^2 + c0 = 0``; the locus is a
  true double-Hopf (``0 < w1 < w2``) where ``c2 > 0``, ``c0 > 0`` and
  ``c2^2 > 4 m^2 c0``; it changes type where one of these fails;
* single Hopf: ``m^2 kappa^2 - c2 kappa + c0 = 0`` (``w^2 = kappa``);
  the quartic then factors as ``(lam^2 + kappa)(m^2 lam^2 + c3 lam + c2 - m^2 kappa)``.
* all four roots have ``Re lam < 0`` iff ``c3 > 0``, ``c0 > 0``, ``c2 > 0`` and
  ``c2 kappa - m^2 kappa^2 - c0 > 0`` (Routh-Hurwitz with ``c1 = kappa c3``).
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

from . import derivation as d
from .derivation import Omega, R, a, alpha, beta, lam, m, tau

__all__ = [
    "state_cos_rule", "on_state", "quartic_coefficients", "kappa", "saddle_node_condition",
    "saddle_node_paper", "double_hopf_condition", "hopf_condition", "double_hopf_frequency_polynomial",
    "rotating_hurwitz_conditions",
]

#: kappa = Omega^2 + a/m, the ratio c1/c3 on the state.
kappa = Omega**2 + a / m


def state_cos_rule() -> dict:
    """``cos(Omega tau) -> 1 - m Omega^2 / a`` from Eq. (8) (derived, not typed in)."""
    eq8 = d.rotating_state_relations()["omega_equation"]
    c = sp.Symbol("c")
    sol = sp.solve(eq8.subs(sp.cos(Omega * tau), c), c)
    return {sp.cos(Omega * tau): sp.simplify(sol[0])}


def on_state(expr: sp.Expr) -> sp.Expr:
    """Simplify ``expr`` on the rotating state: ``cos(Omega tau)`` eliminated via Eq. (8).

    Exponentials ``exp(+-i Omega tau)`` are rewritten as trigonometric
    functions, the result is reduced modulo ``sin^2 + cos^2 = 1`` (so at most
    linear in ``sin(Omega tau)``), and ``cos(Omega tau)`` is replaced by
    ``1 - m Omega^2/a``.
    """
    S, C = sp.Symbol("S_"), sp.Symbol("C_")
    x = Omega * tau
    e = sp.expand(sp.expand_trig(sp.expand(sp.sympify(expr).rewrite(sp.cos))))
    e = e.subs({sp.sin(x): S, sp.cos(x): C})
    num, den = sp.fraction(sp.together(e))
    num = sp.reduced(sp.expand(num), [S**2 + C**2 - 1], S, C)[1]
    den = sp.reduced(sp.expand(den), [S**2 + C**2 - 1], S, C)[1]
    rule = state_cos_rule()[sp.cos(x)]
    e = (num / den).subs({C: rule}).subs({S: sp.sin(x)})
    return sp.simplify(e)


@lru_cache(maxsize=None)
def quartic_coefficients() -> tuple[sp.Expr, ...]:
    """``(c4, c3, c2, c1, c0)`` of Eq. (11) (R eliminated, on the state)."""
    P = sp.Poly(d.rotating_quartic(True), lam)
    return tuple(sp.factor(on_state(c)) for c in P.all_coeffs())


@lru_cache(maxsize=None)
def saddle_node_condition() -> sp.Expr:
    """``c0`` (= ``p(0)``): the saddle-node condition ``c0 = 0`` (R eliminated, on the state)."""
    return quartic_coefficients()[4]


def saddle_node_paper() -> sp.Expr:
    """Eq. (12) as printed, rearranged: ``tan(Omega tau) - (m Omega^2 - a)/(Omega (alpha - 3 beta R^2 Omega^2))``."""
    return sp.tan(Omega * tau) - (m * Omega**2 - a) / (Omega * (alpha - 3 * beta * R**2 * Omega**2))


@lru_cache(maxsize=None)
def double_hopf_condition() -> sp.Expr:
    """Simplest form of ``c3`` up to a positive factor: ``alpha Omega - 2 a sin(Omega tau)``.

    Derived: ``c3`` is factored and its positive factors (``m``, ``Omega``,
    numbers) removed.  The proof that ``c1 = kappa c3`` is in
    :func:`c1_over_c3`.
    """
    c3 = quartic_coefficients()[1]
    num = sp.Integer(1)
    for f in sp.Mul.make_args(sp.factor(c3)):
        if not (f.is_positive or f.is_number or (f.is_Pow and f.base.is_positive)):
            num *= f
    num = sp.expand(num)
    # normalise the sign so that the coefficient of alpha*Omega is +1
    if num.coeff(alpha * Omega) < 0 or (num.coeff(alpha) != 0 and (num.coeff(alpha).could_extract_minus_sign())):
        num = -num
    return num


@lru_cache(maxsize=None)
def c1_over_c3() -> sp.Expr:
    """``c1 / c3`` on the state; equals ``kappa = Omega^2 + a/m`` (tests check it)."""
    _, c3, _, c1, _ = quartic_coefficients()
    return sp.simplify(c1 / c3)


@lru_cache(maxsize=None)
def hopf_condition() -> sp.Expr:
    """Single-Hopf condition ``m^2 kappa^2 - c2 kappa + c0`` (= ``Re p(i sqrt(kappa))``)."""
    c4, _, c2, _, c0 = quartic_coefficients()
    return sp.factor(on_state(c4 * kappa**2 - c2 * kappa + c0))


@lru_cache(maxsize=None)
def double_hopf_frequency_polynomial() -> sp.Expr:
    """``m^2 W^2 - c2 W + c0`` in ``W = w^2``: its roots are ``w1^2, w2^2`` on the locus."""
    W = sp.Symbol("W")
    c4, _, c2, _, c0 = quartic_coefficients()
    return c4 * W**2 - c2 * W + c0


def rotating_hurwitz_conditions() -> dict:
    """Routh–Hurwitz conditions of the quartic on the state (all must be > 0 for stability)."""
    c4, c3, c2, c1, c0 = quartic_coefficients()
    return {"c3": c3, "c2": c2, "c0": c0,
            "delta3_over_c3sq": sp.factor(on_state(c2 * kappa - c4 * kappa**2 - c0))}
