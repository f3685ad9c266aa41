"""Rightmost characteristic roots of a linear DDE system by spectral collocation, certified.

For the linear retarded system with constant delays ``0 < tau_1, ..., tau_m``::

    x'(t) = A_0 x(t) + sum_k A_k x(t - tau_k),        x in C^n,
    Delta(lam) = lam I - A_0 - sum_k A_k exp(-lam tau_k),                  (1)

the roots of ``det Delta`` are the eigenvalues of the infinitesimal generator
of the solution semigroup on ``C([-tau_max, 0], C^n)``.  Its Chebyshev
collocation (Breda, Maset and Vermiglio, SIAM J. Sci. Comput. 27, 2005) on the
``N + 1`` nodes ``theta_j = tau_max (cos(j pi / N) - 1) / 2`` (``theta_0 = 0``)
is the ``n (N + 1)`` square matrix whose block rows are

* ``j = 0``:  ``A_0 u_0 + sum_k A_k sum_l ell_l(-tau_k) u_l`` (the equation at
  ``theta = 0``, the delayed values by Lagrange interpolation ``ell_l``);
* ``j >= 1``: ``sum_l D_jl u_l`` (differentiation, ``D`` the Chebyshev
  differentiation matrix scaled to ``[-tau_max, 0]``).

Its eigenvalues converge spectrally (geometrically in ``N``) to the roots of
(1) of moderate modulus, all at once.  Here they only *propose*:

1. each proposal is polished by Newton's method on ``det Delta``, with the
   Newton step ``1 / tr(Delta(lam)^-1 Delta'(lam))``
   (``Delta' = I + sum_k tau_k A_k exp(-lam tau_k)``), and kept only if it
   converges;
2. the number of polished roots with ``Re lam > 0`` must equal the certified
   argument-principle count :func:`~ddecont.roots.count_unstable` of the
   characteristic function ``cf``, and -- with ``certify_list`` -- the number
   of polished roots right of a line between the ``K``-th and the next root
   must equal the certified count of the shifted function there, so that the
   ``K`` roots reported are the ``K`` rightmost ones;
3. on disagreement ``N`` is doubled (up to ``max_nodes``); if it still
   disagrees, :class:`~ddecont.errors.RootCountError` is raised.  The count
   reported is always the certified one.

Neutral roots of ``cf`` (forced by symmetries and divided out of ``cf``) are
removed from the list, as everywhere in the engine.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from .._result import JsonResult
from ..characteristic import SHIFT_PARAMETER, shifted_function
from ..errors import RootCountError
from .newton import newton_ratio
from .unstable import AXIS_TOL, count_unstable

__all__ = ["chebyshev_generator", "spectral_eigenvalues", "polish_root", "rightmost_roots",
           "SpectralRoots", "N_INITIAL", "N_MAX"]

#: Chebyshev degree tried first, and the largest tried.
N_INITIAL = 24
N_MAX = 384
#: Newton: relative step at which a root counts as converged, and iterations allowed.
NEWTON_TOL = 1e-13
NEWTON_MAXIT = 40


def _check_system(A0, delays, matrices):
    A0 = np.atleast_2d(np.asarray(A0, dtype=complex))
    n = A0.shape[0]
    if A0.shape != (n, n) or not np.all(np.isfinite(A0)):
        raise ValueError("A0 must be a finite square matrix")
    delays = [float(t) for t in delays]
    mats = [np.atleast_2d(np.asarray(A, dtype=complex)) for A in matrices]
    if len(mats) != len(delays):
        raise ValueError("one matrix per delay is needed")
    for t, A in zip(delays, mats):
        if not (math.isfinite(t) and t > 0):
            raise ValueError(f"delays must be finite and positive, got {t!r}")
        if A.shape != (n, n) or not np.all(np.isfinite(A)):
            raise ValueError("each delayed matrix must be finite and of A0's shape")
    return A0, delays, mats


def _cheb(N: int):
    """Chebyshev points ``x_j = cos(j pi / N)`` and the differentiation matrix on them."""
    j = np.arange(N + 1)
    x = np.cos(np.pi * j / N)
    c = np.where((j == 0) | (j == N), 2.0, 1.0) * (-1.0) ** j
    dx = x[:, None] - x[None, :] + np.eye(N + 1)
    D = np.outer(c, 1.0 / c) / dx
    D -= np.diag(D.sum(axis=1))
    return x, D


def _lagrange_row(x, t):
    """``[ell_l(t)]`` of the Chebyshev points ``x`` (barycentric weights ``(-1)^l``, halved at ends)."""
    N = x.size - 1
    w = (-1.0) ** np.arange(N + 1)
    w[0] *= 0.5
    w[-1] *= 0.5
    d = t - x
    hit = np.flatnonzero(np.abs(d) <= 1e-15)
    if hit.size:
        row = np.zeros(N + 1)
        row[hit[0]] = 1.0
        return row
    q = w / d
    return q / q.sum()


def chebyshev_generator(A0, delays, matrices, N: int) -> np.ndarray:
    """The collocation matrix of the infinitesimal generator (module docstring), ``n(N+1)`` square."""
    A0, delays, mats = _check_system(A0, delays, matrices)
    n = A0.shape[0]
    tmax = max(delays) if delays else 1.0
    x, D = _cheb(int(N))
    G = np.zeros((n * (N + 1), n * (N + 1)), dtype=complex)
    G[n:, :] = np.kron(D[1:, :] * (2.0 / tmax), np.eye(n))
    G[:n, :n] += A0
    for t, A in zip(delays, mats):
        row = _lagrange_row(x, 1.0 - 2.0 * t / tmax)  # theta = -t  <->  x = 1 - 2 t / tmax
        G[:n, :] += np.kron(row[None, :], A)
    return G


def spectral_eigenvalues(A0, delays, matrices, N: int = N_INITIAL) -> np.ndarray:
    """Eigenvalues of :func:`chebyshev_generator` (uncertified approximations of the roots of (1))."""
    A0, delays, mats = _check_system(A0, delays, matrices)
    if not delays:
        return np.linalg.eigvals(A0)
    return np.linalg.eigvals(chebyshev_generator(A0, delays, mats, N))


def polish_root(z, A0, delays, matrices, *, tol: float = NEWTON_TOL, maxit: int = NEWTON_MAXIT,
                multiplicity: int = 1):
    """Newton on ``det Delta``: ``(root, converged)`` from the start ``z``.

    The step is ``multiplicity / tr(Delta^-1 Delta')`` (Newton for a root of that multiplicity,
    :func:`~ddecont.roots.newton.newton_ratio`); a singular ``Delta(z)`` makes ``z`` a root to
    working precision (converged), a non-finite ``Delta`` (a spurious far-left proposal
    overflowing) or a vanishing trace does not converge.
    """
    A0, delays, mats = _check_system(A0, delays, matrices)
    eye = np.eye(A0.shape[0])
    with np.errstate(all="ignore"):
        res = newton_ratio(lambda w: _det_ratio(w, A0, delays, mats, eye), complex(z),
                           multiplicity=multiplicity, tol=tol, maxit=maxit)
    return res.root, res.converged


def _det_ratio(z, A0, delays, mats, eye):
    """``(1, tr(Delta(z)^-1 Delta'(z)))``: ``det Delta / (det Delta)'`` as a quotient."""
    n = eye.shape[0]
    e = [np.exp(-z * t) for t in delays]
    Dl = z * eye - A0 - sum((A * ei for A, ei in zip(mats, e)), np.zeros((n, n)))
    Dp = eye + sum((t * A * ei for t, A, ei in zip(delays, mats, e)), np.zeros((n, n)))
    if not (np.all(np.isfinite(Dl)) and np.all(np.isfinite(Dp))):
        return math.nan, math.nan
    try:
        return 1, np.trace(np.linalg.solve(Dl, Dp))
    except np.linalg.LinAlgError:
        return 0, 1  # Delta(z) singular: z is a root to working precision


@dataclass
class SpectralRoots(JsonResult):
    """Rightmost roots of a linear DDE and the certified unstable count.

    Attributes
    ----------
    roots : list of complex
        The ``k`` rightmost distinct non-neutral roots, by decreasing real part
        (then imaginary part), each polished by Newton on ``det Delta``.
    unstable : int
        Certified number of roots with ``Re lam > 0`` (:func:`count_unstable`).
    on_axis : list of (complex, int)
        Roots on the imaginary axis (certified count's list).
    certified_list : bool
        Whether the roots were certified to be the ``k`` rightmost ones.
    nodes : int
        Chebyshev degree ``N`` that gave agreement.
    neutral : list of (complex, int)
        Neutral roots removed.
    multiplicities : list of int
        Multiplicity of each root (the number of proposals converging to it); ``roots``
        lists distinct roots, the counts are with multiplicity.
    """

    roots: list
    unstable: int
    on_axis: list
    certified_list: bool
    nodes: int
    neutral: list = field(default_factory=list)
    multiplicities: list = field(default_factory=list)

    @property
    def stable(self) -> bool:
        return self.unstable == 0 and not self.on_axis

    def to_dict(self) -> dict:
        c = lambda z: [complex(z).real, complex(z).imag]  # noqa: E731
        return {"roots": [c(z) for z in self.roots], "unstable": self.unstable,
                "on_axis": [[c(z), k] for z, k in self.on_axis],
                "certified_list": self.certified_list, "nodes": self.nodes,
                "multiplicities": list(self.multiplicities),
                "neutral": [[c(z), k] for z, k in self.neutral]}


def _polished_set(eigs, A0, delays, mats, neutral, keep: int):
    """Polish the ``keep`` rightmost proposals: ``[(root, multiplicity)]`` minus neutral roots.

    Proposals converging to one root count as its multiplicity (a semisimple multiple root,
    e.g. of a determinant that is a square, appears that many times among the eigenvalues);
    such a root is re-polished by Newton's step times the multiplicity (quadratic again).
    """
    order = np.lexsort((-eigs.imag, -eigs.real))
    found: list = []
    for z0 in eigs[order][:keep]:
        z, ok = polish_root(z0, A0, delays, mats)
        if not ok or not np.isfinite(z):
            continue
        if abs(z - z0) > 0.1 * (1.0 + abs(z0)):  # jumped to another root: its own proposal finds it
            continue
        hit = next((r for r in found if abs(z - r[0]) <= 1e-7 * (1.0 + abs(z))), None)
        if hit is not None:
            hit[1] += 1
            continue
        found.append([z, 1])
    for r in found:
        if r[1] > 1:
            r[0], _ = polish_root(r[0], A0, delays, mats, multiplicity=r[1])
    left = {i: k for i, (_, k) in enumerate(neutral)}
    roots = []
    for z, m in found:
        hit = next((i for i, (ln, _) in enumerate(neutral)
                    if left[i] > 0 and abs(z - ln) <= 1e-6 * (1.0 + abs(ln))), None)
        if hit is not None:
            used = min(m, left[hit])
            left[hit] -= used
            m -= used
            if m == 0:
                continue
        roots.append((z, m))
    roots.sort(key=lambda r: _order(r[0]))
    return roots


def _order(z):
    """Decreasing real part (ties to 10 digits: conjugate pairs), then decreasing imaginary part."""
    return (-float(f"{z.real:.10e}"), -z.imag)


def _cut(roots, k):
    """A line ``Re lam = x`` strictly between the ``k``-th root and the next (None if none)."""
    if len(roots) <= k:
        return None
    hi, lo = roots[k - 1].real, roots[k].real
    if hi - lo <= 1e-9 * (1.0 + abs(hi)):
        return None
    return 0.5 * (hi + lo)


def rightmost_roots(A0, delays: Sequence[float], matrices, k: int = 6, *, cf=None, params=None,
                    certify_list: bool = True, n_nodes: int = N_INITIAL,
                    max_nodes: int = N_MAX) -> SpectralRoots:
    """The ``k`` rightmost roots of (1) and the certified unstable count.

    Parameters
    ----------
    A0 : (n, n) array_like
    delays : sequence of float
        ``tau_k > 0``.
    matrices : sequence of (n, n) array_like
        ``A_k``, one per delay.
    k : int
        Number of roots reported (fewer only for an ODE with fewer than ``k``
        eigenvalues; otherwise ``N`` grows until ``k`` roots are resolved, or
        :class:`~ddecont.errors.RootCountError`).
    cf : CharacteristicFunction
        ``det Delta`` as a characteristic function (neutral roots declared);
        its :func:`count_unstable` at ``params`` is the certified count.
    params : mapping
        Parameter values of ``cf``.
    certify_list : bool
        Also certify, by the count of the shifted function
        (:meth:`~ddecont.characteristic.CharacteristicFunction.shifted`), that
        no root is missing right of the ``k``-th.
    n_nodes, max_nodes : int
        First and largest Chebyshev degree ``N`` (doubled on disagreement).

    Raises
    ------
    RootCountError
        If the proposals never agree with the certified counts.
    """
    if cf is None:
        raise ValueError("rightmost_roots needs the characteristic function 'cf' to certify")
    A0, delays, mats = _check_system(A0, delays, matrices)
    k = int(k)
    if k < 1:
        raise ValueError(f"parameter 'k' (number of roots) must be at least 1, got {k}")
    params = dict(params or {})
    cnt = count_unstable(cf, params=params)
    neutral = [(complex(z), m) for z, m in cf.neutral(params)]
    tol = AXIS_TOL * cnt.radius
    n_axis = sum(m for _, m in cnt.on_axis)
    n = A0.shape[0]
    N, last = max(int(n_nodes), -(-(2 * k + 8) // n)), None
    while True:
        eigs = spectral_eigenvalues(A0, delays, mats, N)
        need = k + cnt.count + n_axis + sum(m for _, m in neutral) + 4
        found = _polished_set(eigs, A0, delays, mats, neutral, max(2 * need, need + 8))
        roots = [z for z, _ in found]
        n_right = sum(m for z, m in found if z.real > tol)
        n_on = sum(m for z, m in found if abs(z.real) <= tol)
        ok = n_right == cnt.count and n_on >= n_axis and (len(roots) >= k or not delays)
        certified = False
        if ok and certify_list:
            x = _cut(roots, k)
            if x is not None and x < -tol:
                sh = shifted_function(cf)
                c2 = count_unstable(sh, params={**params, SHIFT_PARAMETER: x})
                n_x = sum(m for z, m in found if z.real > x)
                ok = (c2.count + sum(m for _, m in c2.on_axis)) == n_x
                certified = ok
            elif x is not None:
                certified = True  # the cut lies right of the axis: the certified count covers it
            elif len(roots) < k and not delays:
                certified = True  # an ODE: every root is an eigenvalue of A0
        if ok:
            return SpectralRoots(roots[:k], cnt.count, list(cnt.on_axis), certified, N, neutral,
                                 [m for _, m in found[:k]])
        last = (n_right, n_on)
        if not delays or 2 * N > max_nodes:
            raise RootCountError(
                f"spectral proposals ({last[0]} with Re lam > 0, {last[1]} on the axis, "
                f"{len(roots)} of {k} roots resolved, N = {N}) disagree with the certified "
                f"count {cnt.count} (on axis {n_axis}) or fall short of {k} at {params}")
        N *= 2


