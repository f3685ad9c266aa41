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
   reported is always the certified one;
4. where at ``max_nodes`` the counts agree but fewer than ``K`` roots are resolved (or
   the ``K``-th is not certified) -- roots with ``Re lam tau_max`` far below zero, whose
   eigenfunctions ``exp(lam theta)`` vary too much over ``[-tau_max, 0]`` -- the strip
   left of the certified collocation roots is searched by the argument principle
   (:mod:`~ddecont.roots.spectral_strip`, cost capped), and the list is certified as in 2.
   Short of ``K`` even so: a partial result (``status="partial"``, a ``note`` with how many
   were resolved and how far left the others lie) or an error, as the caller asks.

Proposals are polished as :mod:`~ddecont.roots.spectral_polish` describes: a
cluster of ``m`` proposals (a multiple root) by Newton with multiplicity ``m``, the
multiplicity certified by a small-disc count; a simple root of a real system whose
imaginary part is below its certified error bound is reported real (``Im = 0``).

Where ``det Delta`` is a polynomial in ``lam`` at the given values
(:func:`~ddecont.roots.delay_free.determinant_polynomial`: every delayed matrix zero,
or delayed terms cancelling), there are only its ``n`` roots: they are all reported
(fewer than ``K`` when ``K > n``, with ``roots_exist`` and a ``note``), polished from the
companion matrix's eigenvalues, and the count is certified twice -- by
:func:`~ddecont.roots.polynomial.count_polynomial_unstable` and by the
argument-principle count -- which must agree.

Neutral roots of ``cf`` (forced by symmetries and divided out of ``cf``) are
removed from the list, as everywhere in the engine.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import numpy as np

from .._result import JsonResult
from ..characteristic import SHIFT_PARAMETER, shifted_function
from ..errors import RootCountError
from .delay_free import determinant_polynomial
from .polynomial import count_polynomial_unstable
from .spectral_polish import (NEWTON_MAXIT, NEWTON_TOL, check_system, polish_root,
                              polished_set, snap_real)
from .spectral_strip import merge_roots, strip_roots
from .unstable import AXIS_TOL, count_unstable

__all__ = ["chebyshev_generator", "spectral_eigenvalues", "polish_root", "rightmost_roots",
           "SpectralRoots", "N_INITIAL", "N_MAX", "NEWTON_TOL", "NEWTON_MAXIT"]

#: Chebyshev degree tried first, and the largest tried.
N_INITIAL = 24
N_MAX = 384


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
    A0, delays, mats = check_system(A0, delays, matrices)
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
    A0, delays, mats = check_system(A0, delays, matrices)
    if not delays:
        return np.linalg.eigvals(A0)
    return np.linalg.eigvals(chebyshev_generator(A0, delays, mats, N))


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
        Chebyshev degree ``N`` that gave agreement (0 where ``det Delta`` is a polynomial:
        no collocation).
    neutral : list of (complex, int)
        Neutral roots removed.
    multiplicities : list of int
        Multiplicity of each root (the number of proposals converging to it, certified by
        a small-disc count for a cluster, :mod:`~ddecont.roots.spectral_polish`); ``roots``
        lists distinct roots, the counts are with multiplicity.
    roots_exist : int or None
        When ``det Delta`` is a polynomial at these values
        (:func:`~ddecont.roots.delay_free.determinant_polynomial`): how many roots it has
        besides the neutral ones, with multiplicity (all of them are in ``roots`` when
        fewer than ``k`` exist); ``None`` when there are infinitely many.
    note : str
        Why fewer than ``k`` roots are listed (empty otherwise).
    status : str
        ``"ok"``, or ``"partial"`` when fewer than ``k`` roots could be resolved although
        more exist (only with ``partial=True``; ``note`` says how many and why).  The count
        ``unstable`` is certified either way.
    methods : list of str
        How each root was found: ``"collocation"`` (Chebyshev proposals polished on
        ``det Delta``), ``"argument principle"`` (the strip search of
        :mod:`~ddecont.roots.spectral_strip`, for roots too far left for collocation) or
        ``"polynomial"`` (companion roots of a polynomial ``det Delta``).
    """

    roots: list
    unstable: int
    on_axis: list
    certified_list: bool
    nodes: int
    neutral: list = field(default_factory=list)
    multiplicities: list = field(default_factory=list)
    roots_exist: int | None = None
    note: str = ""
    status: str = "ok"
    methods: list = field(default_factory=list)

    @property
    def stable(self) -> bool:
        return self.unstable == 0 and not self.on_axis

    def to_dict(self) -> dict:
        c = lambda z: [complex(z).real, complex(z).imag]  # noqa: E731
        return {"roots": [c(z) for z in self.roots], "unstable": self.unstable,
                "on_axis": [[c(z), k] for z, k in self.on_axis],
                "certified_list": self.certified_list, "nodes": self.nodes,
                "multiplicities": list(self.multiplicities),
                "neutral": [[c(z), k] for z, k in self.neutral],
                "roots_exist": self.roots_exist, "note": self.note, "status": self.status,
                "methods": list(self.methods)}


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
                    max_nodes: int = N_MAX, partial: bool = False) -> SpectralRoots:
    """The ``k`` rightmost roots of (1) and the certified unstable count.

    Parameters
    ----------
    A0 : (n, n) array_like
    delays : sequence of float
        ``tau_k > 0``.
    matrices : sequence of (n, n) array_like
        ``A_k``, one per delay.
    k : int
        Number of roots reported.  Fewer only where ``det Delta`` is a polynomial at these
        values (an ODE, every delayed matrix zero, or delayed terms that cancel:
        :func:`~ddecont.roots.delay_free.determinant_polynomial`) and has fewer than ``k``
        distinct roots: then all of them, with ``roots_exist`` and ``note`` saying so.
        Otherwise ``N`` grows until ``k`` roots are resolved; where collocation at
        ``max_nodes`` resolves fewer (roots with ``Re lam tau_max`` far below zero), the strip
        left of them is searched by the argument principle
        (:mod:`~ddecont.roots.spectral_strip`, cost capped); if that falls short too, a
        partial result (``partial``) or :class:`~ddecont.errors.RootCountError` with its note.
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
    partial : bool
        Where fewer than ``k`` roots can be resolved by either method although the counts
        agree, return the certified ones with ``status="partial"`` and a ``note`` instead of
        raising.

    Raises
    ------
    RootCountError
        If the proposals never agree with the certified counts (or, unless ``partial``,
        fewer than ``k`` roots are resolved).
    """
    if cf is None:
        raise ValueError("rightmost_roots needs the characteristic function 'cf' to certify")
    sys_ = check_system(A0, delays, matrices)
    A0, delays, mats = sys_
    k = int(k)
    if k < 1:
        raise ValueError(f"parameter 'k' (number of roots) must be at least 1, got {k}")
    params = dict(params or {})
    cnt = count_unstable(cf, params=params)
    neutral = [(complex(z), m) for z, m in cf.neutral(params)]
    poly = determinant_polynomial(A0, delays, mats)
    if poly is not None:
        return _finite_roots(poly, sys_, k, cnt, neutral, params)
    tol = AXIS_TOL * cnt.radius
    n_axis = sum(m for _, m in cnt.on_axis)
    n = A0.shape[0]
    N = max(int(n_nodes), -(-(2 * k + 8) // n))
    while True:
        eigs = spectral_eigenvalues(A0, delays, mats, N)
        need = k + cnt.count + n_axis + sum(m for _, m in neutral) + 4
        found = polished_set(eigs, sys_, neutral, max(2 * need, need + 8), first=k,
                             right_of=-tol)
        roots = [z for z, _ in found]
        n_right = sum(m for z, m in found if z.real > tol)
        n_on = sum(m for z, m in found if abs(z.real) <= tol)
        ok = n_right == cnt.count and n_on >= n_axis and len(roots) >= k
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
        if ok:
            mult = [m for _, m in found[:k]]
            return SpectralRoots(snap_real(roots[:k], mult, sys_), cnt.count, list(cnt.on_axis),
                                 certified, N, neutral, mult, methods=["collocation"] * k)
        if 2 * N > max_nodes:
            if n_right == cnt.count and n_on >= n_axis:  # only roots further left are missing
                return _with_strip(found, sys_, k, cf, params, cnt, neutral, N, partial)
            raise RootCountError(_failure(n_right, n_on, len(roots), k, N, cnt, n_axis, params))
        N *= 2


def _failure(n_right, n_on, n_roots, k, N, cnt, n_axis, params) -> str:
    """The message of a collocation whose roots right of the axis never agreed with the
    certified count."""
    return (f"{cnt.count} roots have Re lam > 0 (certified count, {n_axis} more on the axis), "
            f"but spectral collocation at its largest Chebyshev degree N = {N} resolves "
            f"{n_right} there ({n_on} on the axis): at {params} the roots right of the axis "
            f"are too many or too large for it (the delays times the coefficients' size are "
            f"too large)")


def _with_strip(found, s, k, cf, params, cnt, neutral, N, partial) -> SpectralRoots:
    """The ``k`` rightmost roots when collocation at degree ``N`` resolved fewer (or could not
    certify the ``k``-th): the strip left of them searched by the argument principle
    (:func:`~ddecont.roots.spectral_strip.strip_roots`), collocation's roots kept where both
    found one.  Short of ``k``: the certified roots and a note (``status="partial"``), or,
    unless ``partial``, :class:`RootCountError` with that note."""
    tol = AXIS_TOL * cnt.radius
    res = strip_roots(cf, params, k, found)
    merged, methods = merge_roots(found, res.roots)
    n_right = sum(m for z, m in merged if z.real > tol)
    if res.roots and n_right != cnt.count:
        raise RootCountError(f"the argument-principle roots right of the axis ({n_right}) "
                             f"disagree with the certified count {cnt.count} at {params}")
    if res.complete:
        x = _cut([z for z, _ in merged], k)
        certified = x is None and len(merged) == k  # all roots right of -sigma are these
        if x is not None:
            sh = shifted_function(cf)
            c2 = count_unstable(sh, params={**params, SHIFT_PARAMETER: x})
            certified = c2.count + sum(m for _, m in c2.on_axis) == sum(
                m for z, m in merged if z.real > x)
        mult = [m for _, m in merged[:k]]
        return SpectralRoots(snap_real([z for z, _ in merged[:k]], mult, s), cnt.count,
                             list(cnt.on_axis), certified, N, neutral, mult,
                             methods=methods[:k])
    got = [(z, m) for z, m in merged if z.real > -res.sigma] if res.roots else []
    note = (f"only {len(got)} of the {k} requested roots were resolved: the others lie left "
            f"of Re lam = {-res.sigma:.6g} (certified count: {res.count} root(s), with "
            f"multiplicity, right of that line), beyond spectral collocation at the largest "
            f"Chebyshev degree N = {N} and the argument-principle search ({res.reason}); "
            f"ask for fewer roots (--n-roots {max(len(got), 1)})")
    if not partial:
        raise RootCountError(f"{note}, at {params}")
    mult = [m for _, m in got]
    return SpectralRoots(snap_real([z for z, _ in got], mult, s), cnt.count, list(cnt.on_axis),
                         bool(got), N, neutral, mult, note=note, status="partial",
                         methods=methods[:len(got)])


def _finite_roots(poly, s, k, cnt, neutral, params) -> SpectralRoots:
    """All roots when ``det Delta`` is the polynomial ``poly``: companion roots polished on
    ``det Delta``, the count certified twice (:func:`count_polynomial_unstable` of ``poly``
    with the neutral roots divided out, and the argument-principle ``cnt``)."""
    c = poly.real if s.real else poly
    for ln, m in neutral:
        for _ in range(m):
            c, rem = np.polydiv(c, np.array([1.0, -ln]) if np.iscomplexobj(c) or ln.imag
                                else np.array([1.0, -ln.real]))
            if abs(rem[-1]) > 1e-8 * np.abs(poly).sum():
                raise RootCountError(f"the declared neutral root {ln:.6g} is not a root of the "
                                     f"polynomial det Delta at {params}")
    with np.errstate(invalid="ignore", divide="ignore"):  # 0/0 margins of on-axis roots
        pc = count_polynomial_unstable(c)
    n_axis = sum(m for _, m in cnt.on_axis)
    d = len(c) - 1
    found = polished_set(np.roots(poly), s, neutral, len(poly) - 1)
    tol = AXIS_TOL * cnt.radius
    n_right = sum(m for z, m in found if z.real > tol)
    n_on = sum(m for z, m in found if abs(z.real) <= tol)
    total = sum(m for _, m in found)
    if not (pc.count == cnt.count == n_right and len(pc.on_axis) == n_axis <= n_on and total == d):
        raise RootCountError(
            f"det Delta is a polynomial of degree {d} (neutral roots divided out) at {params}, "
            f"but its counts disagree: polynomial count {pc.count} ({len(pc.on_axis)} on the "
            f"axis), argument principle {cnt.count} ({n_axis}), polished roots {n_right} right "
            f"of the axis and {total} in all")
    mult = [m for _, m in found[:k]]
    roots = snap_real([z for z, _ in found[:k]], mult, s)
    note = "" if len(found) >= k else (
        f"det Delta is a polynomial of degree {d} in lam here (no exp(-lam tau) term survives "
        f"in it): "
        f"only {len(found)} distinct root(s), {d} with multiplicity, exist"
        + (" besides the neutral ones" if neutral else "") + f"; {k} were asked for")
    return SpectralRoots(roots, cnt.count, list(cnt.on_axis), True, 0, neutral, mult, d, note,
                         methods=["polynomial"] * len(roots))
