"""Discrete Fourier modes on ``N`` equally spaced phases.

For ``theta_j = 2 pi (j - 1)/N`` the orthogonality relation

    sum_{j=1}^{N} exp(i q theta_j) = N  if q = 0 (mod N),  0 otherwise,

(integer ``q``) is the geometric series; :func:`root_of_unity_sum` evaluates it
with sympy and :func:`reduce_phase_sum` applies it to a summand that depends
on ``j`` only through ``theta_j``.
"""

from __future__ import annotations

import sympy as sp

__all__ = ["root_of_unity_sum", "reduce_phase_sum", "geometric_sum_proof"]


def geometric_sum_proof(q: sp.Expr, N: sp.Symbol, j: sp.Symbol) -> sp.Expr:
    """Evaluate ``sum_{j=1}^N exp(2 pi i q (j-1)/N)`` in closed form with sympy.

    Returns sympy's result (a ``Piecewise``: ``N`` when ``exp(2 pi i q/N) = 1``,
    else ``(1 - exp(2 pi i q))/(1 - exp(2 pi i q/N))``, which vanishes for
    integer ``q``).  Used in the tests as the independent proof of
    :func:`root_of_unity_sum`.
    """
    s = sp.Sum(sp.exp(2 * sp.pi * sp.I * q * (j - 1) / N), (j, 1, N)).doit()
    return sp.simplify(s)


def root_of_unity_sum(q: int, N: int | sp.Symbol, *, residues_zero: set | None = None) -> sp.Expr:
    """``sum_j exp(i q theta_j)``: ``N`` if ``q`` is ``0 mod N`` else ``0``.

    Parameters
    ----------
    q : int or sympy integer expression
        The total harmonic.  For a symbolic harmonic number ``k`` pass the
        integer offset evaluated in the case at hand.
    N : int or Symbol
        Number of agents (``N >= 2``).  With a symbolic ``N`` only ``q = 0``
        is treated as ``0 mod N`` unless listed in ``residues_zero``.
    """
    q = sp.sympify(q)
    if residues_zero and q in residues_zero:
        return sp.sympify(N)
    if q == 0:
        return sp.sympify(N)
    if isinstance(N, int) or (isinstance(N, sp.Integer)):
        return sp.sympify(N) if int(q) % int(N) == 0 else sp.Integer(0)
    return sp.Integer(0)


def reduce_phase_sum(summand: sp.Expr, theta_j: sp.Symbol, N, *, residues_zero=None) -> sp.Expr:
    """Evaluate ``sum_j summand`` when ``summand`` depends on ``j`` only via ``theta_j``.

    The summand is rewritten in exponentials, expanded into terms
    ``c * exp(i q theta_j)`` with integer ``q``, and each term summed by
    orthogonality.  Raises ``ValueError`` if a term is not of that form.
    """
    expr = sp.expand(summand.rewrite(sp.exp), power_exp=True)
    total = sp.Integer(0)
    for term in sp.Add.make_args(expr):
        q = sp.Integer(0)
        coeff = sp.Integer(1)
        for fac in sp.Mul.make_args(term):
            if isinstance(fac, sp.exp) and fac.has(theta_j):
                arg = sp.expand(fac.args[0])
                qi = sp.simplify(arg.coeff(theta_j) / sp.I)
                rest = sp.simplify(arg - qi * sp.I * theta_j)
                if rest.has(theta_j) or not qi.is_integer:
                    raise ValueError(f"term {fac} is not exp(i q theta_j) with integer q")
                q += qi
                coeff *= sp.exp(rest)
            elif fac.has(theta_j):
                raise ValueError(f"factor {fac} depends on theta_j other than through exp(i q theta_j)")
            else:
                coeff *= fac
        total += coeff * root_of_unity_sum(q, N, residues_zero=residues_zero)
    return total
