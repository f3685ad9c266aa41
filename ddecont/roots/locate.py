"""Locating the zeros of an analytic function inside a rectangle.

Contour-integral moments (Delves & Lyness 1967; Kravanja & Van Barel 2000):
in normalised coordinates ``u = (z - c) / r`` of a box,

    s_p = (1 / 2 pi i) \\oint u^p f'(z) / f(z) dz = sum_k m_k u_k^p,         (1)

the zeros ``u_k`` (multiplicities ``m_k``) are the eigenvalues of the pencil
``H_1 - u H_0`` with the Hankel matrices ``H_0 = [s_{i+j}]``,
``H_1 = [s_{i+j+1}]`` of size ``n`` = number of distinct zeros (the numerical
rank of the ``N x N`` Hankel matrix, ``N = s_0``); the ``m_k`` solve the
Vandermonde system ``sum_k m_k u_k^p = s_p``, ``p < n``
(:mod:`~ddecont.roots.moments`).  Moments are computed by Gauss-Legendre quadrature
on each side, doubled until converged (or, where the rounding of ``f`` near close
zeros stops them converging, until their differences level off below ``1e-6``; the
rank threshold then grows with that error).

A box whose count exceeds ``max_per_box``, whose moments do not converge, or
whose Hankel matrix has no clear numerical rank is split (the cut is moved
when a zero lies near it).  Each simple zero is polished by Newton's method and
must stay in its box.  A zero the moments call ``k``-fold (``k >= 2``) is only a
candidate: zeros closer than about ``1e-4`` of the box look like one.  It is checked
by :func:`~ddecont.roots.clusters.resolve_cluster` in nested small squares about it
(certified count ``k``, moments rescaled to the square), which returns the simple
zeros it resolves or the ``k``-fold zero that stays one point down to the rounding
of ``f``; a cluster it can resolve neither way is a problem (status
``"incomplete"``, its radius in the message), never a multiple zero.  The
multiplicities must add up to the certified count.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from .._result import JsonResult, float_or_nan
from ..errors import RootCountError
from .contours import Rectangle
from .clusters import CLUSTER_BOX, resolve_cluster
from .counting import count_zeros
from .moments import (NEWTON_MAXIT, NEWTON_TOL, NOISE_FACTOR, NOISE_TOL,  # noqa: F401
                      RANK_TOL, box_moments, hankel_roots, polish)

__all__ = ["RootResult", "find_roots", "rightmost"]

_FRACTIONS = (0.5, 0.46, 0.54, 0.42, 0.58, 0.37, 0.63)


class RootResult(JsonResult):
    """Zeros located in a region.

    Attributes
    ----------
    roots : complex ndarray
        Distinct zeros, sorted by decreasing real part.
    multiplicities : int ndarray
    residuals : float ndarray
        ``|f|`` at each polished zero.
    region : Rectangle
    count : int
        Certified number of zeros (with multiplicity) in the region.
    evaluations : int
    status : str
        ``"ok"`` when the multiplicities add up to ``count``, else ``"incomplete"``.
    message : str
    """

    def __init__(self, roots, multiplicities, residuals, region=None, count=None,
                 evaluations=0, status="ok", message=""):
        roots = np.asarray(roots, dtype=complex).ravel()
        order = np.lexsort((-roots.imag, -roots.real))
        self.roots = roots[order]
        self.multiplicities = np.asarray(multiplicities, dtype=int).ravel()[order]
        self.residuals = np.asarray(residuals, dtype=float).ravel()[order]
        self.region = region
        self.count = int(self.multiplicities.sum()) if count is None else int(count)
        self.evaluations = int(evaluations)
        self.status = status
        self.message = message

    def __len__(self):
        return self.roots.size

    def __repr__(self):
        lines = [f"RootResult(status={self.status!r}, count={self.count}, "
                 f"distinct={self.roots.size}, evaluations={self.evaluations})"]
        for z, m, r in zip(self.roots, self.multiplicities, self.residuals):
            lines.append(f"  {z.real:+.12e} {z.imag:+.12e}i  mult {m}  |f| {r:.1e}")
        return "\n".join(lines)

    def to_dict(self) -> dict:
        """Plain dict: ``roots`` as ``[re, im]`` pairs, ``region`` as ``[x0, x1, y0, y1]``."""
        reg = None if self.region is None else [self.region.x0, self.region.x1,
                                                self.region.y0, self.region.y1]
        return {"roots": [[z.real, z.imag] for z in self.roots],
                "multiplicities": self.multiplicities.tolist(),
                "residuals": self.residuals.tolist(), "region": reg,
                "count": self.count, "evaluations": self.evaluations,
                "status": self.status, "message": self.message}

    @classmethod
    def from_dict(cls, d: dict) -> "RootResult":
        """Inverse of :meth:`to_dict` (a ``null`` residual is ``nan``)."""
        d = dict(d)
        d["roots"] = [complex(x, y) for x, y in d["roots"]]
        d["residuals"] = [float_or_nan(r) for r in d["residuals"]]
        d["region"] = None if d["region"] is None else Rectangle(*d["region"])
        return cls(**d)

    def plot(self, ax=None):
        """Roots in the complex plane (marker size grows with multiplicity)."""
        if ax is None:
            import matplotlib.pyplot as plt
            _, ax = plt.subplots()
        if self.region is not None:
            self.region.plot(ax, color="0.6")
        ax.scatter(self.roots.real, self.roots.imag, s=20 * self.multiplicities, c="C3",
                   zorder=3)
        ax.axvline(0, color="k", lw=0.5)
        ax.set_xlabel("Re λ")
        ax.set_ylabel("Im λ")
        return ax


class _Counter:
    def __init__(self, f, df, min_distance):
        self.f, self.df, self.min_distance = f, df, min_distance
        self.evaluations = 0

    def count(self, box):
        res = count_zeros(self.f, box, self.df, min_distance=self.min_distance)
        self.evaluations += res.evaluations
        return res.count


def _box_roots(f, df, box, N, counter, problems, notes_out):
    """Roots of one box with certified count ``N``, or None to ask for a split.

    A zero the moments call ``k``-fold (``k >= 2``) is checked by
    :func:`~ddecont.roots.clusters.resolve_cluster`; a cluster it cannot resolve is left
    out and described in ``problems``; ``notes_out`` gets its notes on multiple zeros.
    """
    s, c, r, eta = box_moments(f, df, box, 2 * N, counter, noise_tol=NOISE_TOL)
    if s is None or abs(s[0] - N) > max(1e-6, 10 * eta):
        return None
    got = hankel_roots(s, N, max(RANK_TOL, NOISE_FACTOR * eta))
    if got is None:
        return None
    u, mi = got
    zs = c + r * u
    out, mine, mine_notes, reps = [], [], [], []
    for i, (z, k) in enumerate(zip(zs, mi)):
        if k > 1:
            others = np.delete(zs, i)
            h = min(CLUSTER_BOX * r, 0.3 * np.min(np.abs(others - z))) if others.size else \
                CLUSTER_BOX * r
            roots, problem, notes = resolve_cluster(f, df, complex(z), int(k), h, counter)
            if problem and box.distance(complex(z)) < 3.1 * h:
                return None  # its squares reached outside the box: a split may help
            if problem:
                mine.append(problem)
            elif not all(box.contains(w) for w, _ in roots):
                return None
            mine_notes.extend(notes)
            out.extend(roots)
            reps.append(complex(z))  # its zeros are certified apart by resolve_cluster
            continue
        zp = polish(f, df, complex(z), 1)
        counter.evaluations += 2
        if zp is None or not box.contains(zp) or abs(zp - z) > 0.1 * r:
            return None
        out.append((zp, 1))
        reps.append(zp)
    zz = np.array(reps)
    if zz.size > 1:
        d = np.abs(zz[:, None] - zz[None, :])
        np.fill_diagonal(d, np.inf)
        if np.min(d) < 1e-10 * r:
            return None
    problems.extend(mine)
    notes_out.extend(mine_notes)
    return out


def _split(box, N, counter):
    for frac in _FRACTIONS:
        kids = box.subdivide(frac)
        try:
            counts = [counter.count(k) for k in kids]
        except RootCountError:
            continue
        if sum(counts) == N:
            return list(zip(kids, counts))
    return None


def find_roots(f, df, region: Rectangle, *, max_per_box: int = 4, max_depth: int = 40,
               min_distance: float = 1e-10) -> RootResult:
    """All zeros of ``f`` inside the rectangle ``region``, with multiplicities.

    Parameters
    ----------
    f, df : callable
        Vectorised ``f(z)`` and ``f'(z)``.
    region : Rectangle
    max_per_box : int
        Largest count handled by one moment computation.
    max_depth : int
        Subdivision depth limit (a box still unresolved there is a problem).

    Returns
    -------
    RootResult
        ``status == "ok"`` when the located multiplicities add up to the
        certified count; otherwise ``"incomplete"`` with a message.  A
        multiplicity ``k >= 2`` means ``k`` zeros certified in a small square
        whose moments see one point at the accuracy ``f`` allows there
        (:mod:`~ddecont.roots.clusters`): a genuine multiple zero, or zeros closer
        than double precision can tell apart (about ``1e-8`` relative for two
        zeros of an ``f`` evaluated with cancellation).

    Raises
    ------
    RootCountError
        If the count on ``region`` itself cannot be certified.
    """
    if not isinstance(region, Rectangle):
        raise ValueError(f"region must be a Rectangle, got {type(region).__name__}")
    counter = _Counter(f, df, min_distance)
    total = counter.count(region)
    stack = [(region, total, 0)]
    found: list[tuple[complex, int]] = []
    problems, notes = [], []
    while stack:
        box, N, depth = stack.pop()
        if N == 0:
            continue
        if N <= max_per_box:
            got = _box_roots(f, df, box, N, counter, problems, notes)
            if got is not None:
                found.extend(got)
                continue
        if depth >= max_depth:
            problems.append(f"unresolved cluster of {N} zeros near {box.center:.6g}")
            continue
        kids = _split(box, N, counter)
        if kids is None:
            problems.append(f"could not split {box!r} holding {N} zeros")
            continue
        stack.extend((k, n, depth + 1) for k, n in kids)
    roots = [z for z, _ in found]
    mult = [k for _, k in found]
    res = np.abs(f(np.array(roots, dtype=complex))) if roots else np.array([])
    ok = sum(mult) == total and not problems
    return RootResult(roots, mult, res, region, total, counter.evaluations,
                      "ok" if ok else "incomplete", "; ".join(problems + _notes(notes)))


def _notes(notes):
    """One line on the multiple zeros kept at the rounding level of ``f``."""
    if not notes:
        return []
    z, k, rad = max(notes, key=lambda n: n[2] / (1.0 + abs(n[0])))
    one = f"{k} zeros within about {rad:.2g} of {z:.12g} taken as one {k}-fold zero"
    if len(notes) > 1:
        one = f"{len(notes)} multiple zeros each taken as one, the widest: {one}"
    return [one + " (f is at its rounding level on smaller squares)"]


def rightmost(cf, n: int = 5, *, sigma: float = 1.0, sigma_max: float = 64.0,
              deflate: bool = True, params: Mapping | None = None, **kw) -> RootResult:
    """The ``n`` rightmost roots of a retarded characteristic function.

    Every root with ``Re lam >= -sigma`` obeys ``|lam + sigma| <= rho_sigma``,
    the modulus bound of ``f(mu - sigma)`` on ``Re mu >= 0`` (the shifted function
    :func:`~ddecont.characteristic.shifted_function` at shift ``-sigma``); all of them are
    located in the rectangle ``[-sigma, -sigma + R] x [-R, R]``
    (``R = 1.05 rho_sigma``), doubling ``sigma`` until ``n`` are found.

    Parameters
    ----------
    cf : CharacteristicFunction
    n : int
        Number of roots wanted (counted without multiplicity).
    sigma, sigma_max : float
        First and largest depth of the strip searched.
    deflate : bool
        Divide out the neutral roots first (they are then not returned).
    params : mapping, optional
        Scalar parameter values ``{name: value}`` (any names; model code).
    **kw
        The same as keywords (fixed-name callers); they override ``params``.

    Returns
    -------
    RootResult
        The (up to) ``n`` rightmost distinct roots; ``status="incomplete"`` if
        fewer than ``n`` were found with ``Re lam >= -sigma_max``.
    """
    from .unstable import DeflatedFunction

    if int(n) != n or n < 1:
        raise ValueError(f"n must be a positive integer, got {n!r}")
    if not (np.isfinite(sigma) and sigma > 0 and sigma_max >= sigma):
        raise ValueError(f"need 0 < sigma <= sigma_max, got sigma={sigma!r}, "
                         f"sigma_max={sigma_max!r}")
    from ..characteristic import SHIFT_PARAMETER, merge_params, shifted_function

    vals = dict(zip(cf.parameters, cf.param_values(merge_params(params, kw))))
    neutral = cf.neutral(vals) if deflate else []
    ev = DeflatedFunction(cf, vals, [(np.asarray(ln), k) for ln, k in neutral])
    f, df = ev.scalar_pair()

    sh = shifted_function(cf)
    evals = 0
    while True:
        rho_s = sh.modulus_bound({**vals, SHIFT_PARAMETER: -sigma})
        # any R >= rho_s is valid; the floor keeps the rectangle non-degenerate when
        # rho_s ~ 0 (a polynomial -- an ODE -- with its only root at -sigma)
        R = max(1.05 * rho_s, 0.1 * sigma)
        res = None
        for nudge in (1.0, 1.013, 0.987, 1.029):
            try:
                res = find_roots(f, df, Rectangle(-sigma * nudge, -sigma + R, -R, R))
                break
            except RootCountError:
                continue
        if res is None:
            raise RootCountError(f"could not certify a count in the strip Re > -{sigma}")
        evals += res.evaluations
        if res.status != "ok" or len(res) >= n or sigma >= sigma_max:
            break
        sigma = min(2 * sigma, sigma_max)
    k = min(n, len(res))
    status = res.status if len(res) >= n else "incomplete"
    msg = res.message or ("" if len(res) >= n else
                          f"only {len(res)} roots with Re lam > -{sigma}")
    return RootResult(res.roots[:k], res.multiplicities[:k], res.residuals[:k], res.region,
                      int(res.multiplicities[:k].sum()), evals, status, msg)
