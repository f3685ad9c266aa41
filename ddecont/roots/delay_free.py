"""Whether ``det Delta`` of a linear DDE is a polynomial at given values, and its coefficients.

For ``Delta(lam) = lam I - A_0 - sum_k A_k exp(-lam tau_k)`` (``n x n``, ``tau_k > 0``)
write ``z_k = exp(-lam tau_k)``.  Then

    det Delta = P(lam, z_1, ..., z_m) = sum_{j, alpha} c_{j, alpha} lam^j z^alpha,      (1)

a polynomial of degree ``n`` in ``lam`` (``c_{n, 0} = 1``) and at most ``n`` in each
``z_k``.  Grouping the monomials by their *delay sum* ``s = alpha . tau``,

    det Delta(lam) = sum_s p_s(lam) exp(-lam s),      p_s = sum_{alpha . tau = s} c_{., alpha},

and since exponentials ``exp(-lam s)`` with distinct ``s`` are linearly independent over
the polynomials, ``det Delta`` is a polynomial in ``lam`` exactly when ``p_s = 0`` for
every ``s > 0``.  It then has exactly ``n`` roots (with multiplicity), the roots of
``p_0(lam) = det(lam I - A_0)``: the characteristic polynomial of ``A_0``.  This happens
when every delayed matrix vanishes at the parameter values (a delayed coefficient set to
0), and also with delayed terms present, e.g. ``x' = y(t - tau), y' = 0``
(``det Delta = lam^2``), or when terms of commensurate delays cancel.

:func:`determinant_polynomial` decides it:

* delays equal in floating point are merged (their matrices summed) and exactly zero
  matrices dropped; none left: the polynomial is ``det(lam I - A_0)``
  (``numpy.poly``), with no further work;
* otherwise ``P`` of (1) is interpolated in floating point on a tensor grid of roots of
  unity (``numpy.fft``).  A group sum ``p_s`` (``s > 0``; delay sums equal to a relative
  ``1e-12`` are one group) above ``1e-9`` times the largest Hadamard bound of the
  sampled determinants is non-zero beyond any rounding of the samples: not a polynomial;
* where no group sum is that large, (1) is expanded *exactly* (sympy, the matrix entries
  as the exact rationals their floats are) and the group sums compared with 0.

The grid has ``(n + 1)^(m + 1)`` points; above :data:`MAX_GRID` only the first case (zero
delayed matrices) is recognised and ``None`` is returned for the others.
"""

from __future__ import annotations

import numpy as np

__all__ = ["determinant_polynomial", "MAX_GRID", "SCREEN_TOL", "DELAY_SUM_RTOL"]

#: Largest tensor grid sampled by the floating-point screen.
MAX_GRID = 20_000
#: A delayed group sum above this times the samples' Hadamard bound is certainly non-zero.
SCREEN_TOL = 1e-9
#: Delay sums equal to this relative tolerance are one exponential.
DELAY_SUM_RTOL = 1e-12


def _merged(delays, mats):
    """Equal delays merged (matrices summed), exactly zero matrices dropped."""
    out: dict = {}
    for t, A in zip(delays, mats):
        out[t] = out.get(t, 0) + np.asarray(A, dtype=complex)
    return [(t, A) for t, A in out.items() if np.any(A != 0)]


def _groups(alphas, taus):
    """Index lists of the multi-indices ``alpha`` (rows) with equal delay sum ``s > 0``."""
    s = alphas @ np.asarray(taus, dtype=float)
    order = np.argsort(s)
    groups, cur, last = [], [], None
    for i in order:
        if s[i] <= 0:
            continue
        if last is not None and s[i] - last > DELAY_SUM_RTOL * max(s[i], 1.0):
            groups.append(cur)
            cur = []
        cur.append(i)
        last = s[i]
    if cur:
        groups.append(cur)
    return groups


def _screen(A0, terms) -> bool:
    """True when the floating-point interpolation proves some ``p_s`` (``s > 0``) non-zero."""
    n, m = A0.shape[0], len(terms)
    r = 1.0 + np.abs(A0).sum(axis=1).max() + sum(np.abs(A).sum(axis=1).max() for _, A in terms)
    w = np.exp(2j * np.pi * np.arange(n + 1) / (n + 1))
    grids = np.meshgrid(*([r * w] + [w] * m), indexing="ij")
    M = grids[0][..., None, None] * np.eye(n) - A0
    for g, (_, A) in zip(grids[1:], terms):
        M = M - g[..., None, None] * A
    vals = np.linalg.det(M)
    floor = SCREEN_TOL * np.prod(np.linalg.norm(M, axis=-1), axis=-1).max()
    coef = np.fft.fftn(vals) / vals.size  # coef[j, alpha] = c_{j, alpha} r^j
    idx = np.array(np.unravel_index(np.arange(vals.size), vals.shape)).T  # rows (j, alpha)
    alphas = idx[:, 1:]
    flat = coef.reshape(-1)
    for grp in _groups(alphas, [t for t, _ in terms]):
        by_j = np.zeros(n + 1, dtype=complex)
        np.add.at(by_j, idx[grp, 0], flat[grp])
        if np.abs(by_j).max() > floor:
            return True
    return False


def _exact(A0, terms):
    """Exact group sums of (1): the coefficients of ``p_0`` (highest first) or None."""
    import sympy as sp

    n = A0.shape[0]
    q = lambda v: sp.Rational(v.real) + sp.I * sp.Rational(v.imag)  # noqa: E731 (exact)
    lam = sp.Symbol("lam")
    zs = sp.symbols(f"z0:{len(terms)}")
    M = lam * sp.eye(n) - sp.Matrix(n, n, [q(v) for v in A0.ravel()])
    for z, (_, A) in zip(zs, terms):
        M -= z * sp.Matrix(n, n, [q(v) for v in A.ravel()])
    poly = sp.Poly(sp.expand(M.det(method="berkowitz")), lam, *zs)
    monos = poly.monoms()
    alphas = np.array([mo[1:] for mo in monos], dtype=float).reshape(len(monos), len(zs))
    coeffs = poly.coeffs()
    for grp in _groups(alphas, [t for t, _ in terms]):
        sums: dict = {}
        for i in grp:
            sums[monos[i][0]] = sums.get(monos[i][0], 0) + coeffs[i]
        if any(sp.expand(v) != 0 for v in sums.values()):
            return None
    p0 = [0] * (n + 1)
    for mo, c in zip(monos, coeffs):
        if not any(mo[1:]):
            p0[n - mo[0]] = complex(sp.N(c, 20))
    return np.array(p0, dtype=complex)


def determinant_polynomial(A0, delays, matrices):
    """Coefficients (highest degree first, monic) of ``det Delta`` if it is a polynomial, else None.

    Parameters
    ----------
    A0 : (n, n) array_like
    delays : sequence of float
        ``tau_k > 0``.
    matrices : sequence of (n, n) array_like
        ``A_k``, one per delay.

    Returns
    -------
    ndarray of complex, shape (n + 1,), or None
        ``p_0`` of the module docstring when every delayed group sum vanishes; ``None`` when
        one does not (or the system is too large to screen, see :data:`MAX_GRID`).
    """
    A0 = np.atleast_2d(np.asarray(A0, dtype=complex))
    terms = _merged(delays, matrices)
    if not terms:
        return np.asarray(np.poly(A0), dtype=complex)
    if (A0.shape[0] + 1) ** (len(terms) + 1) > MAX_GRID or _screen(A0, terms):
        return None
    return _exact(A0, terms)
