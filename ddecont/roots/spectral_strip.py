"""Roots left of what spectral collocation resolves, by the argument principle in a strip.

Chebyshev collocation (:mod:`ddecont.roots.spectral`) represents the eigenfunctions
``exp(lam theta)``, ``theta in [-tau_max, 0]``, which vary by ``exp(-Re lam tau_max)`` over
the interval: a root with ``Re lam tau_max`` far below zero (``e^27`` at ``Re lam tau_max =
-27``) is out of its reach at any practical degree ``N``.  Such roots are located here by a
second, certified method:

* the roots already found by collocation are kept right of a line ``Re lam = x`` where the
  certified count right of ``x`` equals their multiplicities (:func:`known_cut`);
* the count ``c(sigma)`` of roots with ``Re lam > -sigma`` is the certified unstable count
  (:func:`~ddecont.roots.count_unstable`) of the shifted function
  ``g(mu) = f(mu - sigma)`` (:func:`~ddecont.characteristic.shifted_function`);
* ``sigma`` grows, each step doubling the modulus bound ``rho_sigma`` of ``g`` (every root
  with ``Re lam >= -sigma`` has ``|lam + sigma| <= rho_sigma``), until ``c(sigma) >= k``;
  when a step overshoots (``c > count_max``) it is bisected back;
* the roots of the strip left of ``x`` are then all located by contour moments and Newton
  (:func:`~ddecont.roots.locate.find_roots`) in the rectangle
  ``[-sigma, x] x [-R, R]``, ``R = 1.05 rho_sigma``; their multiplicities must add up to
  the certified count of the rectangle (a multiple zero is reported only once
  :func:`~ddecont.roots.locate.find_roots` has checked it in small boxes about it,
  :mod:`ddecont.roots.clusters`).

Cost cap: ``rho_sigma <= RHO_MAX`` and at most ``count_max`` roots in the strip (the count
along the left edge grows with ``rho_sigma tau_max``).  Where the cap stops the search,
the certified ``c(sigma) < k`` still says that the missing roots lie left of
``Re lam = -sigma``: :class:`StripSearch` records that ``sigma`` and the roots right of it.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from ..characteristic import SHIFT_PARAMETER, shifted_function
from ..errors import RootCountError
from .spectral_polish import root_order
from .unstable import count_unstable

__all__ = ["StripSearch", "strip_roots", "merge_roots", "RHO_MAX"]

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


def strip_roots(cf, vals, k: int, known, *, count_max: int | None = None,
                rho_max: float = RHO_MAX) -> StripSearch:
    """All roots with ``Re lam > -sigma``, ``sigma`` grown until at least ``k`` distinct ones
    are found (module docstring), within the cost cap.

    The roots ``known`` (collocation's) right of a line ``Re lam = x`` are kept where the
    count right of ``x`` certifies that they are all there (:func:`known_cut`); the
    argument principle then searches only ``-sigma < Re lam < x``.

    Parameters
    ----------
    cf : CharacteristicFunction
    vals : mapping
        Parameter values of ``cf``.
    k : int
        Distinct roots wanted (neutral roots of ``cf`` are divided out and not counted).
    known : list of (complex, int)
        Roots already found, with multiplicities, by decreasing real part.
    count_max : int, optional
        Most roots (with multiplicity) the strip may hold; ``4 k + 16`` by default.
    rho_max : float
        Largest modulus bound searched.
    """
    count_max = 4 * k + 16 if count_max is None else int(count_max)
    vals = dict(zip(cf.parameters, cf.param_values(vals)))
    sh = shifted_function(cf)
    x, keep = known_cut(sh, vals, known)
    n_keep = sum(m for _, m in keep)
    sigma = max(1.0, 1.25 * -x + 0.5) if x is not None else 1.0
    lo, reached, n_reached = None, 0.0, 0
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
            roots, s, n = _locate(cf, vals, sigma, c - n_keep, x)
            if roots is None:
                reason = f"the {c} roots right of Re lam = {-sigma:.6g} could not all be located"
                break
            if len(roots) + len(keep) >= k:
                return StripSearch(_sorted(keep + roots), s, n + n_keep, True, "")
        reached, n_reached, lo = sigma, c, sigma
        sigma = _next_sigma(sh, vals, sigma)
    roots = None
    if n_reached > n_keep:
        roots, reached, n = _locate(cf, vals, reached, n_reached - n_keep, x)
        n_reached = n + n_keep
    elif n_reached:
        roots = []
    if roots is None and keep:  # only the kept roots are certified complete, right of x
        return StripSearch(keep, -x, n_keep, False, reason)
    return StripSearch([] if roots is None else _sorted(keep + roots), reached, n_reached,
                       False, reason)


def _sorted(roots):
    return sorted(roots, key=lambda r: root_order(r[0]))


def known_cut(sh, vals, known):
    """A line ``Re lam = x`` and the roots of ``known`` right of it, where the certified
    count right of ``x`` equals their multiplicities: the longest such prefix of ``known``
    (cut midway to the next root, or ``0.1 (1 + |z|)`` left of the last).  ``(None, [])``
    when no prefix is certified."""
    for j in range(len(known), 0, -1):
        z = known[j - 1][0].real
        x = 0.5 * (z + known[j][0].real) if j < len(known) else z - 0.1 * (1.0 + abs(z))
        if z - x <= 1e-9 * (1.0 + abs(z)):
            continue
        c, s = _probe(sh, vals, -x)
        if c is not None and c == sum(m for _, m in known[:j]):
            return -s, list(known[:j])
    return None, []


def _locate(cf, vals, sigma, c, right=None):
    """All roots with ``-sigma < Re lam < right`` (``c`` of them, with multiplicity, by the
    counts) by :func:`~ddecont.roots.locate.find_roots` in ``[-sigma, right] x [-R, R]``,
    ``R = 1.05 rho_sigma`` (``right = -sigma + R`` when None; the left edge nudged by a
    percent where the count there fails); also the depth used and the rectangle's certified
    count.  The roots are ``None`` when their multiplicities do not add up to that count or
    it is below ``c``."""
    import numpy as np

    from .contours import Rectangle
    from .deflated import DeflatedFunction
    from .locate import find_roots

    ev = DeflatedFunction(cf, vals, [(np.asarray(ln), m) for ln, m in cf.neutral(vals)])
    f, df = ev.scalar_pair()
    R = max(1.05 * _bound(shifted_function(cf), vals, sigma), 0.1 * sigma)
    x1 = -sigma + R if right is None else right
    if c == 0:
        return [], sigma, 0
    for s in (sigma, sigma * 1.013, sigma * 0.987):
        try:
            res = find_roots(f, df, Rectangle(-s, x1, -R, R))
        except RootCountError:
            continue
        roots = [(complex(z), int(m)) for z, m in zip(res.roots, res.multiplicities)]
        if res.status != "ok" or res.count < c or sum(m for _, m in roots) != res.count:
            return None, sigma, c
        return sorted(roots, key=lambda r: root_order(r[0])), s, res.count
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


def merge_roots(found, located):
    """Collocation roots ``found`` with the argument-principle roots ``located``: every located
    root, replaced by collocation's where one lies within ``1e-8 (1 + |z|)``; the method of
    each.  Without located roots, collocation's."""
    if not located:
        return list(found), ["collocation"] * len(found)
    out, methods = [], []
    for z, m in located:
        near = [w for w, _ in found if abs(w - z) <= 1e-8 * (1.0 + abs(z))]
        out.append((near[0] if near else z, m))
        methods.append("collocation" if near else "argument principle")
    order = sorted(range(len(out)), key=lambda i: root_order(out[i][0]))
    return [out[i] for i in order], [methods[i] for i in order]
