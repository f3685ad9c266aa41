"""Contour-integral moments of ``f'/f`` on a rectangle and the zeros they determine.

In normalised coordinates ``u = (z - c) / r`` of a box (centre ``c``, ``r`` its larger
half-width),

    s_p = (1 / 2 pi i) \\oint u^p f'(z) / f(z) dz = sum_k m_k u_k^p,         (1)

the distinct zeros ``u_k`` (multiplicities ``m_k``) are the eigenvalues of the pencil
``H_1 - u H_0`` with the Hankel matrices ``H_0 = [s_{i+j}]``, ``H_1 = [s_{i+j+1}]`` of
size ``n``, the numerical rank of the ``N x N`` Hankel matrix (``N = s_0``); the ``m_k``
solve the Vandermonde system ``sum_k m_k u_k^p = s_p``, ``p < n`` (Delves & Lyness 1967;
Kravanja & Van Barel 2000).  Moments are computed by Gauss-Legendre quadrature on each
side.  Used by :mod:`~ddecont.roots.locate` and :mod:`~ddecont.roots.clusters`.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from .newton import newton

__all__ = ["box_moments", "hankel_roots", "polish", "RANK_TOL", "GAP",
           "NOISE_FACTOR", "NOISE_TOL", "NEWTON_TOL", "NEWTON_MAXIT"]

#: Relative singular value of the Hankel matrix below which a direction is dropped, and the
#: factor a kept value must exceed it by when some are dropped (a clear gap).
RANK_TOL = 1e-8
GAP = 1e4
#: Moments whose error estimate ``eta`` is noise (rounding of ``f``): their rank threshold
#: is ``max(RANK_TOL, NOISE_FACTOR eta)``, and the largest ``eta`` accepted.
NOISE_FACTOR = 100.0
NOISE_TOL = 1e-6
#: Newton polish of a moment estimate: relative step tolerance and iteration limit.
NEWTON_TOL = 4e-16
NEWTON_MAXIT = 60


@lru_cache(maxsize=None)
def _gauss_legendre(n: int):
    """Gauss-Legendre nodes and weights on [-1, 1] (cached: computing them dominates small
    boxes)."""
    x, w = np.polynomial.legendre.leggauss(n)
    x.setflags(write=False)
    w.setflags(write=False)
    return x, w


def _quadrature(f, df, box, nmom, n, counter):
    c = box.center
    r = max(box.half_widths)
    x, w = _gauss_legendre(n)
    s = np.zeros(nmom, dtype=complex)
    for piece in box.pieces:
        z = piece.point((x + 1) / 2)
        dz = piece.tangent((x + 1) / 2) * (w / 2)
        g = df(z) / f(z)
        counter.evaluations += n
        u = (z - c) / r
        s += (u[None, :] ** np.arange(nmom)[:, None] * (g * dz)[None, :]).sum(axis=1)
    return s / (2j * np.pi)


def box_moments(f, df, box, nmom, counter, tol=1e-11, orders=(32, 64, 128, 256, 512, 1024),
                noise_tol=0.0):
    """Normalised moments (1) ``s_0 .. s_{nmom-1}``, quadrature orders doubled until two
    successive ones agree to ``tol max(1, max|s|)``.

    Where ``f`` is evaluated with cancellation near a cluster of zeros, its rounding makes the
    differences stop decreasing (a plateau: the last below ``noise_tol`` and above a tenth
    of the one before, where converging quadrature shrinks them many-fold); the moments are
    then returned with that error too (``noise_tol = 0``: never).

    Returns ``(s, c, r, eta)``: the moments (None if not converged), the box's centre and
    scale, and ``eta``, the last relative difference (their error estimate).
    """
    c = box.center
    r = max(box.half_widths)
    prev, last = None, np.inf
    eta = np.inf
    for n in orders:
        s = _quadrature(f, df, box, nmom, n, counter)
        if not np.all(np.isfinite(s)):
            return None, c, r, np.inf
        if prev is not None:
            eta = float(np.max(np.abs(s - prev)) / max(1.0, np.max(np.abs(s))))
            if eta < tol or (eta < noise_tol and eta > 0.1 * last):
                return s, c, r, eta
            last = eta
        prev = s
    return None, c, r, eta


def hankel_roots(s, N, rank_tol=RANK_TOL):
    """Distinct zeros ``u_k`` (normalised) and integer multiplicities from the moments ``s``
    of a box with ``N`` zeros, or None: no clear numerical rank (a kept relative singular
    value below ``GAP rank_tol`` while some are dropped), eigenvalues not finite, or
    multiplicities not near positive integers adding up to ``N``."""
    import scipy.linalg  # imported here: the warm stability path does not need it

    H0 = scipy.linalg.hankel(s[:N], s[N - 1:2 * N - 1])
    sv = scipy.linalg.svdvals(H0)
    if not sv[0] > 0:
        return None
    rel = sv / sv[0]
    n = int(np.sum(rel > rank_tol))
    if n < N and rel[n - 1] < GAP * rank_tol:  # no clear gap between kept and dropped values
        return None
    H0n = scipy.linalg.hankel(s[:n], s[n - 1:2 * n - 1])
    H1n = scipy.linalg.hankel(s[1:n + 1], s[n:2 * n])
    u = scipy.linalg.eigvals(H1n, H0n)
    if not np.all(np.isfinite(u)):
        return None
    V = u[None, :] ** np.arange(n)[:, None]
    m = np.linalg.solve(V, s[:n])
    mi = np.rint(m.real).astype(int)
    if np.any(np.abs(m - mi) > 0.1) or np.any(mi < 1) or mi.sum() != N:
        return None
    return u, mi


def polish(f, df, z, m):
    """Newton (:func:`~ddecont.roots.newton.newton`, step ``m f / f'``) from a moment estimate.

    ``None`` when ``f`` or ``f'`` is not finite or ``f'`` vanishes on the way; an iterate
    whose step stalls above the tolerance (rounding level near a multiple root or a close
    pair) is kept: the caller checks it stays in its box, and its residual is reported.
    """
    res = newton(lambda w: complex(f(np.array([w]))[0]), lambda w: complex(df(np.array([w]))[0]),
                 z, multiplicity=m, tol=NEWTON_TOL, maxit=NEWTON_MAXIT)
    return res.root if res.status in ("converged", "max-iterations") else None
