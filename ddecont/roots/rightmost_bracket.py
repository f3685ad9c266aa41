"""The rightmost non-neutral root of a retarded characteristic function, by counting.

:func:`ddecont.roots.rightmost`
locates *every* root in a strip ``Re lam > -sigma``; for long delays that strip
holds many roots (the asymptotic chains approach the axis) and the search
costs 10^5-10^6 evaluations.  Here only the rightmost root is located:

1. ``N(x)`` = number of non-neutral roots with ``Re lam > x`` is the
   certified unstable count of the *shifted* function ``g(mu) = f(mu + x)``
   with the neutral roots ``lam_n - x`` divided out
   (:func:`~ddecont.roots.count_unstable`; a root on ``Re lam = x`` is
   reported there as on the axis);
2. a bracket ``N(lo) >= 1``, ``N(hi) = 0`` is found and bisected until
   ``N(lo)`` is the size of the top group (1, or 2 for a conjugate pair);
3. those roots are isolated in the thin rectangle ``[lo, hi] x [-R, R]``
   (``R`` from the modulus bound at ``lo``) by halving boxes with certified
   counts (:func:`~ddecont.roots.count_zeros`) until each holds one root,
   which Newton's method then converges to.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from ..characteristic import SHIFT_PARAMETER, merge_params, shifted_function
from ..errors import RootCountError
from .contours import Rectangle
from .counting import count_zeros
from .newton import newton
from .unstable import DeflatedFunction, count_unstable

__all__ = ["rightmost_root", "shifted_function", "SHIFT_PARAMETER"]

#: Deepest bracket tried below the axis (in units of 1, the problem's time scale).
DEPTH_MAX = 32.0
_NUDGES = (0.0, 1.37e-3, -2.11e-3, 4.3e-3)
_FRACTIONS = (0.5, 0.46, 0.54, 0.41, 0.59, 0.37, 0.63)
#: Newton from an isolating box: relative step tolerance and iteration limit.
NEWTON_TOL = 1e-15
NEWTON_MAXIT = 50


def _count(sh, params, x):
    """``(x_used, UnstableCount)``: roots with ``Re lam > x_used``, ``x_used`` = ``x`` nudged if needed."""
    last = None
    for nu in _NUDGES:
        xs = x + nu * (1.0 + abs(x)) if nu else x
        try:
            return xs, count_unstable(sh, params={**params, SHIFT_PARAMETER: xs})
        except RootCountError as err:
            last = err
    raise RootCountError(f"no certified count of roots with Re lam > {x:.6g}: {last}")


def rightmost_root(cf, *, count=None, tol: float = 1e-9, params: Mapping | None = None,
                   **kw) -> complex:
    """The rightmost root of ``cf`` that is not a neutral root.

    Parameters
    ----------
    cf : CharacteristicFunction
    count : UnstableCount, optional
        ``count_unstable(cf, params=params)`` if already computed.
    tol : float
        Bracket width at which bisection stops even if the top group is not
        isolated (roots with equal real parts).
    params : mapping, optional
        Scalar parameters ``{name: value}`` (any names).
    **kw
        The same as keywords (fixed-name callers).

    Returns
    -------
    complex
        Among roots with the same largest real part, the one with the largest
        imaginary part.

    Raises
    ------
    RootCountError
        If no certified bracket or location is obtained (e.g. no root with
        ``Re lam > -DEPTH_MAX``).
    """
    sh = shifted_function(cf)
    vals = dict(zip(cf.parameters, cf.param_values(merge_params(params, kw))))
    if count is None:
        count = count_unstable(cf, params=vals)
    if count.on_axis and count.count == 0:
        return max((z for z, _ in count.on_axis), key=lambda z: (z.real, z.imag))
    group = 2 if cf.real_coefficients else 1
    if count.count > 0:  # the line Re lam = 0 is clean unless roots lie on it
        lo, c_lo, hi, clean = 0.0, count, count.radius, not count.on_axis
    else:
        hi, lo, clean, step = 0.0, None, True, 0.01
        while lo is None:
            x, c = _count(sh, vals, -step)
            if c.count == 0 and c.on_axis:  # roots exactly on Re lam = x: the rightmost
                return max((z + x for z, _ in c.on_axis), key=lambda z: (z.real, z.imag))
            if c.count > 0:
                lo, c_lo, clean = x, c, not c.on_axis
            else:
                hi = x
                step *= 2
                if step > DEPTH_MAX:
                    raise RootCountError(f"no root of {cf.name} with Re lam > -{DEPTH_MAX}")
    while (c_lo.count > group or not clean) and hi - lo > tol * (1.0 + abs(lo)):
        x, c = _count(sh, vals, 0.5 * (lo + hi))
        if c.count == 0 and c.on_axis:
            return max((z + x for z, _ in c.on_axis), key=lambda z: (z.real, z.imag))
        if c.count > 0:
            lo, c_lo, clean = x, c, not c.on_axis
        else:
            hi = x
    R = c_lo.radius
    ev = DeflatedFunction(cf, vals, [(np.asarray(ln), k) for ln, k in cf.neutral(vals)])
    f, df = ev.scalar_pair()

    roots = _isolate(f, df, Rectangle(lo, hi, -R, R), c_lo.count)
    top = max(z.real for z in roots)
    cand = [z for z in roots if abs(z.real - top) <= 1e-10 * (1 + abs(top))]
    return max(cand, key=lambda z: z.imag)


def _count_box(f, df, box):
    return count_zeros(f, box, df).count


def _split(f, df, box, n):
    """Halve ``box`` across its longer side (cut moved off roots); ``[(box, count), ...]``.

    Only the first half is counted: the second holds the rest of the certified ``n``
    (the argument principle is additive, and a root on the cut makes the first count
    fail, so the cut moves).
    """
    wide = (box.x1 - box.x0) >= (box.y1 - box.y0)
    for frac in _FRACTIONS:
        if wide:
            xm = box.x0 + frac * (box.x1 - box.x0)
            kids = [Rectangle(box.x0, xm, box.y0, box.y1), Rectangle(xm, box.x1, box.y0, box.y1)]
        else:
            ym = box.y0 + frac * (box.y1 - box.y0)
            kids = [Rectangle(box.x0, box.x1, box.y0, ym), Rectangle(box.x0, box.x1, ym, box.y1)]
        try:
            first = _count_box(f, df, kids[0])
        except RootCountError:
            continue
        if 0 <= first <= n:
            return [(k, m) for k, m in zip(kids, (first, n - first)) if m]
    raise RootCountError(f"could not split {box!r} holding {n} root(s)")


def _polish(f, df, box, grow=0.1):
    """Newton (:func:`~ddecont.roots.newton.newton`) from the centre of ``box`` (one simple root).

    ``None`` unless the iterate ends in ``box`` grown by ``grow`` times its size, and the
    iteration neither met a non-finite value nor a vanishing derivative.  With ``grow=0``
    a converged iterate inside a box that holds exactly one root *is* that root.
    """
    res = newton(lambda w: complex(f(np.array([w]))[0]), lambda w: complex(df(np.array([w]))[0]),
                 box.center, tol=NEWTON_TOL, maxit=NEWTON_MAXIT)
    if res.status not in ("converged", "max-iterations") or \
            (grow == 0 and res.status != "converged"):
        return None
    hw = grow * max(box.x1 - box.x0, box.y1 - box.y0)
    grown = Rectangle(box.x0 - hw, box.x1 + hw, box.y0 - hw, box.y1 + hw)
    return res.root if grown.contains(res.root) else None


def _isolate(f, df, region, n, max_splits=400):
    """The ``n`` roots inside ``region``: boxes halved by certified counts until each
    holds one simple root that Newton's method converges to inside (or next to) its box."""
    stack, out, splits = [(region, n)], [], 0
    scale = max(region.x1 - region.x0, region.y1 - region.y0)
    while stack:
        box, m = stack.pop()
        size = max(box.x1 - box.x0, box.y1 - box.y0)
        if m == 1:  # early: only a converged iterate inside the box; late: next to it too
            z = _polish(f, df, box, grow=0.1 if size <= 0.05 * scale else 0.0)
            if z is not None:
                out.append(z)
                continue
        if size < 1e-12 * (1 + abs(box.center)):  # cluster: report its centre m times
            out.extend([box.center] * m)
            continue
        splits += 1
        if splits > max_splits:
            raise RootCountError(f"could not isolate {n} root(s) in {region!r}")
        stack.extend(_split(f, df, box, m))
    return out
