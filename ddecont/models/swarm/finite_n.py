"""Finite-N theory: characteristic functions of the exact Eq. (1) (``a/(N-1) sum_{j != i}``).

The paper's functions are the ``N >> 1`` limit.  Keeping the exact coupling,
agent ``i`` does not feel its own delayed position.  For the rotating state
(all summands equal on the state):

* the state (Eqs. 8-9) and the homogeneous family are unchanged;
* the non-homogeneous family gains the self-term
  ``-a/(N-1) e^{-lam tau} (delayed coupling of agent i)``, so the quartic of
  Eq. (11) becomes a quasi-polynomial that tends to it as ``N -> oo``
  (the difference is ``O(1/N)``; checked in the tests).

Derived from :func:`~ddecont.models.swarm.derivation.rotating_family_matrix`
with ``mean_field=False``, not typed in.  The ring's finite-N theory (whose
state itself shifts: ``m W^2 = a (1 + cos(W tau)/(N-1))``) is not built yet.
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

from ...characteristic import CharacteristicFunction
from . import derivation as d
from .derivation import R, lam, tau

__all__ = ["rotating_nonhomogeneous_finite_n"]

_E = sp.Symbol("E_delay")


def _to_E(expr: sp.Expr) -> sp.Expr:
    """Write every ``exp(c lam + rest)`` as ``exp(rest) * E**(-c/tau)`` with ``E = exp(-lam tau)``."""
    def repl(arg):
        arg = sp.expand(arg)
        c = arg.coeff(lam)
        return sp.exp(sp.expand(arg - c * lam)) * _E ** sp.simplify(-c / tau)
    return expr.replace(sp.exp, repl)


def _quasi_polynomial_det(M: sp.Matrix) -> dict:
    """``det M`` of a 2x2 matrix of polynomials in ``lam`` and ``exp(-lam tau)``: ``{k: c_k(lam)}``.

    ``det M = sum_k c_k(lam) exp(-k lam tau)``; exponentials are handled as
    powers of a placeholder ``E`` so that sympy never forms ``1/exp(...)``.
    """
    Q = M.applyfunc(lambda e: sp.expand(_to_E(e)))
    det = sp.expand(Q[0, 0] * Q[1, 1] - Q[0, 1] * Q[1, 0])
    poly = sp.Poly(det, _E)  # raises if negative powers (advanced terms) remain
    return {k: sp.expand(c) for (k,), c in poly.terms()}


@lru_cache(maxsize=None)
def _rotating_finite_n_expr() -> sp.Expr:
    terms = _quasi_polynomial_det(d.rotating_family_matrix("nonhomogeneous", mean_field=False))
    # det / R depends on R only through R^2: eliminate it with Eq. (9)
    terms = {k: sp.expand(sp.expand(c / R).subs(R, sp.sqrt(d.R2_FROM_STATE))) for k, c in terms.items()}
    # clear the lam-free denominators (powers of N - 1): sympy would otherwise fold exp(-k lam tau)
    # into expanded denominators
    fr = {k: sp.fraction(sp.together(c)) for k, c in terms.items()}
    D = sp.lcm_list([den for _, den in fr.values()])
    terms = {k: sp.expand(sp.cancel(num * D / den)) for k, (num, den) in fr.items()}
    return sum(c * sp.exp(-k * lam * tau) for k, c in terms.items())


@lru_cache(maxsize=None)
def rotating_nonhomogeneous_finite_n() -> CharacteristicFunction:
    """Non-homogeneous rotating modes of the exact N-agent equations.

    Parameters ``a, tau, m, alpha, beta, Omega, N`` (``Omega`` from Eq. 8 as
    for ``N >> 1``).  Normalised up to a ``lam``-free factor only (its leading
    coefficient is a polynomial in ``N`` and ``Omega``; denominators cleared).
    """
    expr = _rotating_finite_n_expr()
    expr = expr.subs({s: sp.Symbol(s.name) for s in expr.free_symbols})
    return CharacteristicFunction(expr, ("a", "tau", "m", "alpha", "beta", "Omega", "N"),
                                  name="rotating nonhomogeneous (finite N)",
                                  defaults={"m": 1.0, "alpha": 1.0, "beta": 1.0})
