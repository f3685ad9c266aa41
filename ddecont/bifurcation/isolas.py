"""Isolas: closed curves that no scan line meets, found from counts on a grid (model-free).

Curves of a box are continued from the points where they cross a few scan lines
(:mod:`ddecont.bifurcation.curve_search`).  A closed Hopf or fold curve lying wholly
between two neighbouring lines is met by none of them.  The check here: sample the
box on a grid finer than the lines; a curve of the kind sought separates two
neighbouring grid points when

* Hopf: their certified unstable counts differ, unless the change is one real root
  through 0 (counts differ by 1 and ``g(0)`` -- the deflated characteristic function
  at ``lam = 0`` -- changes sign: a fold curve, not a Hopf one);
* fold: ``g(0)`` changes sign (an odd number of real roots through 0).

A grid segment with such a change that no continued curve crosses is *unexplained*:
a curve of the kind crosses it that the scan lines missed.  The caller locates a
start on the segment (a line search) and continues from it.

Resolution limit (stated, not hidden): a loop is found only if some grid point lies
inside it and a neighbour outside, so a loop smaller than a grid cell (one that
contains no grid point) can still be missed, as can two curves crossing the same
segment (their changes cancel) or a loop whose inside and outside have equal counts.
Refining the grid (``n`` points per axis) moves this limit; it never removes it.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from .double_hopf import intersect_polylines
from .start import box_lines

__all__ = ["grid_lines", "unexplained_segments"]


def grid_lines(lo: float, hi: float, n: int) -> np.ndarray:
    """``n`` grid values over ``[lo, hi]``, the ends moved in by ``1e-9 (hi - lo)``
    (as the scan lines are, so that a curve ending on the box's edge is inside)."""
    e = 1e-9 * (hi - lo)
    return box_lines(lo + e, hi - e, int(n), inset=0.0)


def _separated(kind, c0, c1, s0, s1) -> bool:
    """Whether a curve of ``kind`` separates two grid points (counts ``c``, signs ``s``
    of ``g(0)``; ``None`` where unknown)."""
    fold_between = s0 is not None and s1 is not None and s0 != 0 and s1 != 0 and s0 != s1
    if kind == "fold":
        return fold_between
    if c0 is None or c1 is None or c0 == c1:
        return False
    return not (abs(c1 - c0) == 1 and fold_between)


def unexplained_segments(kind: str, curves_xy: Sequence[np.ndarray], g1, g2, counts,
                         signs=None) -> list:
    """Grid segments that a ``kind`` curve crosses (see module doc) but no given curve does.

    Parameters
    ----------
    kind : {"hopf", "fold"}
    curves_xy : sequence of arrays (m, 2)
        The continued curves as polylines in ``(p1, p2)``.
    g1, g2 : arrays (n1,), (n2,)
        Grid values of ``p1`` and ``p2``.
    counts : array-like (n1, n2) of int or None
        Unstable counts at the grid points (``None``: not certified); unused for folds.
    signs : array-like (n1, n2) of float or None, optional
        Signs of ``g(0)`` at the grid points.

    Returns
    -------
    list of ``(axis, value, lo, hi)``
        ``axis`` 0: the segment ``p2 = value``, ``p1`` in ``[lo, hi]``; axis 1:
        ``p1 = value``, ``p2`` in ``[lo, hi]``.
    """
    g1, g2 = np.asarray(g1, dtype=float), np.asarray(g2, dtype=float)
    n1, n2 = len(g1), len(g2)
    cnt = np.full((n1, n2), None, dtype=object) if counts is None else \
        np.asarray(counts, dtype=object).reshape(n1, n2)
    sg = np.full((n1, n2), None, dtype=object) if signs is None else \
        np.asarray(signs, dtype=object).reshape(n1, n2)
    polys = [np.asarray(P, dtype=float) for P in curves_xy if len(P) >= 2]
    out = []
    for axis, (di, dj) in enumerate(((1, 0), (0, 1))):
        for i in range(n1 - di):
            for j in range(n2 - dj):
                a, b = (i, j), (i + di, j + dj)
                if not _separated(kind, cnt[a], cnt[b], sg[a], sg[b]):
                    continue
                seg = np.array([[g1[a[0]], g2[a[1]]], [g1[b[0]], g2[b[1]]]])
                if any(intersect_polylines(P, seg) for P in polys):
                    continue
                out.append((0, float(g2[j]), float(g1[i]), float(g1[i + 1])) if axis == 0
                           else (1, float(g1[i]), float(g2[j]), float(g2[j + 1])))
    return out
