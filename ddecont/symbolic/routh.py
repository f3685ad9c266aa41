"""Routh–Hurwitz conditions for polynomials with symbolic coefficients.

A real polynomial ``c_n x^n + ... + c_0`` with ``c_n > 0`` has every root in
``Re x < 0`` iff all leading principal minors of its Hurwitz matrix are
positive.  For ``n <= 4`` these are equivalent to the familiar lists
(e.g. cubic: ``c_i > 0`` and ``c_2 c_1 > c_3 c_0``).
"""

from __future__ import annotations

import sympy as sp

__all__ = ["hurwitz_matrix", "hurwitz_minors", "prove_hurwitz_stable"]


def hurwitz_matrix(coeffs: list[sp.Expr]) -> sp.Matrix:
    """Hurwitz matrix of ``coeffs`` (highest degree first, ``c_n`` first).

    Entry ``(i, j)`` (0-based) is ``c_{n - (2j - i + 1)}`` in the usual
    convention ``H_{ij} = a_{2j-i+1}`` with ``a_k`` the coefficient of
    ``x^{n-k}``; out-of-range indices are 0.
    """
    n = len(coeffs) - 1
    H = sp.zeros(n, n)
    for i in range(n):
        for j in range(n):
            k = 2 * j - i + 1
            if 0 <= k <= n:
                H[i, j] = coeffs[k]
    return H


def hurwitz_minors(coeffs: list[sp.Expr]) -> list[sp.Expr]:
    """Leading principal minors ``Delta_1 .. Delta_n`` of the Hurwitz matrix."""
    H = hurwitz_matrix(coeffs)
    return [sp.factor(sp.expand(H[:k, :k].det())) for k in range(1, H.shape[0] + 1)]


def prove_hurwitz_stable(poly: sp.Expr, x: sp.Symbol) -> dict:
    """Try to prove that ``poly(x)`` has all roots in ``Re x < 0``.

    The proof is by sympy's sign inference on the coefficient's symbols (which
    should carry ``positive=True``): the leading coefficient and every Hurwitz
    minor must be provably positive.

    Returns
    -------
    dict
        ``{"proved": bool, "leading": c_n, "minors": [...], "signs": [...]}``
        where ``signs`` holds sympy's verdict (True / None) for each minor.
    """
    p = sp.Poly(sp.expand(poly), x)
    coeffs = [sp.factor(c) for c in p.all_coeffs()]
    minors = hurwitz_minors(coeffs)
    signs = [sp.simplify(d).is_positive for d in minors]
    lead_pos = sp.simplify(coeffs[0]).is_positive
    return {"proved": bool(lead_pos) and all(s is True for s in signs),
            "leading": coeffs[0], "coefficients": coeffs, "minors": minors, "signs": signs}
