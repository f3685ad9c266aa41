"""Roots left of what spectral collocation resolves, by the argument principle in a strip.

Chebyshev collocation (:mod:`ddecont.roots.spectral`) represents the eigenfunctions
``exp(lam theta)``, ``theta in [-tau_max, 0]``, which vary by ``exp(-Re lam tau_max)`` over
the interval: a root with ``Re lam tau_max`` far below zero (``e^27`` at ``Re lam tau_max =
-27``) is out of its reach at any practical degree ``N``.  Such roots are located here by a
second, certified method:

* the count ``c(sigma)`` of roots with ``Re lam > -sigma`` is the certified unstable count
  (:func:`~ddecont.roots.count_unstable`) of the shifted function
  ``g(mu) = f(mu - sigma)`` (:func:`~ddecont.characteristic.shifted_function`);
* ``sigma`` grows, each step doubling the modulus bound ``rho_sigma`` of ``g`` (every root
  with ``Re lam >= -sigma`` has ``|lam + sigma| <= rho_sigma``), until ``c(sigma) >= k``;
  when a step overshoots (``c > count_max``) it is bisected back;
* the roots of the strip are then all located by contour moments and Newton in the
  rectangle ``[-sigma, -sigma + R] x [-R, R]``, ``R >= rho_sigma``
  (:func:`~ddecont.roots.locate.rightmost`); their multiplicities must add up to the
  certified count of the rectangle.

Cost cap: ``rho_sigma <= RHO_MAX`` and at most ``count_max`` roots in the strip (the count
along the left edge grows with ``rho_sigma tau_max``).  Where the cap stops the search,
the certified ``c(sigma) < k`` still says that the missing roots lie left of
``Re lam = -sigma``: :class:`StripSearch` records that ``sigma``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from ..characteristic import SHIFT_PARAMETER, shifted_function
from ..errors import RootCountError
from .unstable import count_unstable

__all__ = ["StripSearch", "strip_roots", "RHO_MAX"]

#: Largest modulus bound of the shifted function (half-height of the rectangle) searched.
RHO_MAX = 1e3
#: Bisection steps of ``sigma`` after an overshoot, and doubling steps in all.
_BISECT = 24
_STEPS = 60


class StripSearch(NamedTuple):
    """Outcome of :func:`strip_roots`.

    ``roots``: ``[(root, multiplicity)]`` of every root with ``Re lam > -sigma``, by
    decreasing real part (empty when they could not be located); ``sigma``: the depth
    reached, certified to hold ``count`` roots (with multiplicity) right of ``-sigma``;
    ``complete``: whether ``roots`` are all of them and hold at least ``k`` distinct ones;
    ``reason``: why the search stopped short (empty when complete).
    """

    roots: list
    sigma: float
    count: int
    complete: bool
    reason: str


def _probe(sh, vals, sigma):
    """Certified number of roots of ``f`` with ``Re lam > -sigma`` (None if not certified:
    tried at ``sigma`` and nudged by 1.3 %), and the ``sigma`` used."""
    for s in (sigma, sigma * 1.013):
        try:
            c = count_unstable(sh, params={**vals, SHIFT_PARAMETER: -s})
        except RootCountError:
            continue
        if not c.on_axis:  # no root on the line Re lam = -s itself
            return c.count, s
    return None, sigma


def _bound(sh, vals, sigma):
    """Modulus bound of the shifted function at ``-sigma``; ``inf`` where it overflows."""
    import numpy as np

    with np.errstate(all="ignore"):
        try:
            b = float(sh.modulus_bound({**vals, SHIFT_PARAMETER: -sigma}))
        except (ValueError, ArithmeticError, np.linalg.LinAlgError):
            return math.inf
    return b if math.isfinite(b) else math.inf


def _next_sigma(sh, vals, sigma):
    """The ``sigma' > sigma`` where the modulus bound is twice that at ``sigma`` (bisection)."""
    target = 2.0 * max(_bound(sh, vals, sigma), 1e-300)
    lo, hi = sigma, 2.0 * sigma + 1.0
    while _bound(sh, vals, hi) < target and hi < 1e300:
        lo, hi = hi, 2.0 * hi
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _bound(sh, vals, mid) < target else (lo, mid)
    return hi


def strip_roots(cf, vals, k: int, sigma0: float, *, count_max: int | None = None,
                rho_max: float = RHO_MAX) -> StripSearch:
    """All roots with ``Re lam > -sigma``, ``sigma >= sigma0`` grown until at least ``k``
    distinct ones are found (module docstring), within the cost cap.

    Parameters
    ----------
    cf : CharacteristicFunction
    vals : mapping
        Parameter values of ``cf``.
    k : int
        Distinct roots wanted (neutral roots of ``cf`` are divided out and not counted).
    sigma0 : float
        First depth tried (``> 0``): just left of the roots already known.
    count_max : int, optional
        Most roots (with multiplicity) a strip may hold; ``4 k + 16`` by default.
    rho_max : float
        Largest modulus bound searched.
    """
    count_max = 4 * k + 16 if count_max is None else int(count_max)
    vals = dict(zip(cf.parameters, cf.param_values(vals)))
    sh = shifted_function(cf)
    sigma, lo, reached, n_reached = max(float(sigma0), 1e-3), None, 0.0, 0
    reason = f"{_STEPS} steps were not enough"
    for _ in range(_STEPS):
        if not math.isfinite(sigma) or _bound(sh, vals, sigma) > rho_max:
            reason = (f"the contour needed left of Re lam = {-sigma:.6g} exceeds the cap "
                      f"{rho_max:g} on the modulus bound")
            break
        c, sigma = _probe(sh, vals, sigma)
        if c is not None and c > count_max:
            if lo is None:
                reason = (f"{c} roots lie right of Re lam = {-sigma:.6g}, more than the cap "
                          f"{count_max}")
                break
            sigma, c = _bisect(sh, vals, lo, sigma, k, count_max)
            if c is not None and c > count_max:
                reason = (f"no line with {k} to {count_max} roots right of it was found "
                          f"left of Re lam = {-reached:.6g}")
                break
        if c is None:
            reason = f"the count of roots right of Re lam = {-sigma:.6g} is not certified"
            break
        if c >= k:
            roots, s, n = _locate(cf, vals, sigma, c)
            if roots is None:
                reason = f"the {c} roots right of Re lam = {-sigma:.6g} could not all be located"
                break
            if len(roots) >= k:
                return StripSearch(roots, s, n, True, "")
        reached, n_reached, lo = sigma, c, sigma
        sigma = _next_sigma(sh, vals, sigma)
    roots = None
    if n_reached:
        roots, reached, n_reached = _locate(cf, vals, reached, n_reached)
    return StripSearch(roots or [], reached, n_reached, False, reason)


def _locate(cf, vals, sigma, c):
    """All roots right of ``Re lam = -sigma`` (``c`` of them, with multiplicity, by the
    count) by :func:`~ddecont.roots.locate.find_roots` in ``[-sigma, -sigma + R] x [-R, R]``,
    ``R = 1.05 rho_sigma`` (the left edge nudged by a percent where the count there fails),
    neutral roots divided out; also the depth used and the rectangle's certified count.
    The roots are ``None`` when their multiplicities do not add up to that count."""
    import numpy as np

    from .contours import Rectangle
    from .deflated import DeflatedFunction
    from .locate import find_roots

    ev = DeflatedFunction(cf, vals, [(np.asarray(ln), m) for ln, m in cf.neutral(vals)])
    f, df = ev.scalar_pair()
    R = max(1.05 * _bound(shifted_function(cf), vals, sigma), 0.1 * sigma)
    for s in (sigma, sigma * 1.013, sigma * 0.987):
        try:
            res = find_roots(f, df, Rectangle(-s, -sigma + R, -R, R))
        except RootCountError:
            continue
        roots = [(complex(z), int(m)) for z, m in zip(res.roots, res.multiplicities)]
        if res.status != "ok" or res.count < c or sum(m for _, m in roots) != res.count:
            return None, sigma, c
        return roots, s, res.count
    return None, sigma, c


def _bisect(sh, vals, lo, hi, k, count_max):
    """A ``sigma`` in ``(lo, hi)`` with ``k <= c(sigma) <= count_max`` (``lo`` has fewer than
    ``k``, ``hi`` more than ``count_max``), and its count (None if not certified)."""
    c = None
    for _ in range(_BISECT):
        mid = 0.5 * (lo + hi)
        c, mid = _probe(sh, vals, mid)
        if c is None:
            return mid, None
        if c < k:
            lo = mid
        elif c > count_max:
            hi = mid
        else:
            return mid, c
    return hi, c
