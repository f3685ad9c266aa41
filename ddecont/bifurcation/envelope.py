"""Views of a set of polyline curves in a plane (model-free).

A continued curve is a polyline: the rows ``P[k]`` of a branch's points in a
system's unknowns, or arrays ``(x, y)`` of its two plotted coordinates.  This
module derives from a *set* of such curves:

* :func:`line_crossings` -- the linear interpolants of a polyline on a line
  (hyperplane) ``P[:, col] = value``;
* :func:`refined_crossings` -- those crossings refined by Newton on the
  defining system with the line's unknown held fixed (points *of the curve*,
  not of its polyline);
* :func:`deciding_crossing` / :func:`deciding_view` -- the *stability-deciding*
  view: on each line ``p1 = v`` of a grid the lowest (``how="min"``) or
  highest (``"max"``) refined crossing ``p2`` over all curves, among those
  accepted by a caller's test (e.g. "the side below is unstable"), with the
  index of the curve that gives it; :func:`view_switches` lists where that
  curve changes between neighbouring grid lines (a codimension-two point or
  a jump of the view);
* :func:`polyline_pieces` -- a polyline split at non-finite points and at
  changes of a label (connected pieces);
* :func:`monotone_runs` -- a piece split where ``x`` turns back;
* :func:`polyline_envelope` -- the lower (or upper) envelope of a set of
  pieces on a grid of ``x``: each monotone run is interpolated linearly in
  ``x`` and the runs are combined pointwise, ``nan`` where no run covers
  ``x``.

Conventions: ``x`` (the line's coordinate, ``p1``) is the abscissa, ``y``
(``p2``) the ordinate; the envelope and the deciding view are functions of
``x`` even where a curve turns back in ``x`` (a fold of the curve gives two
values at one ``x``; the envelope takes the lower or upper one).
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from ..errors import ContinuationError

__all__ = ["line_crossings", "refined_crossings", "deciding_crossing", "deciding_view",
           "view_switches", "polyline_pieces", "monotone_runs", "polyline_envelope"]


def line_crossings(P, col: int, value: float, *, tol: float = 1e-9, scale: float | None = None):
    """Linear interpolants of the polyline ``P`` (rows) on the hyperplane ``P[:, col] = value``.

    On a segment ``P[i] -> P[i+1]`` with ``(P[i, col] - value) (P[i+1, col] - value) < 0``
    the crossing is ``(1 - u) P[i] + u P[i+1]``, ``u = d_i / (d_i - d_{i+1})``.  An end point
    within ``tol * scale`` of the line (default ``scale = max(1, |value|)``) is the crossing
    itself (continuation points located on a bound sit there to rounding); repeated points
    (within ``1e-12``) are merged.

    Returns
    -------
    list of ndarray
        Rows of ``P``'s width, in the order of the polyline.
    """
    P = np.asarray(P, dtype=float)
    eps = tol * (max(1.0, abs(value)) if scale is None else scale)
    out: list = []
    for i in range(len(P) - 1):
        a0, a1 = P[i, col] - value, P[i + 1, col] - value
        if abs(a0) <= eps:
            q = P[i]
        elif abs(a1) <= eps:
            q = P[i + 1]
        elif a0 * a1 < 0:
            u = a0 / (a0 - a1)
            q = (1 - u) * P[i] + u * P[i + 1]
        else:
            continue
        if not any(np.allclose(q, o, rtol=0, atol=1e-12) for o in out):
            out.append(q)
    return out


def refined_crossings(system, P, name: str, value: float, *, ordinate: str | None = None,
                      max_shift: float | None = None, dedupe: float = 1e-9,
                      scale: float | None = None, errors=(ContinuationError,)) -> list:
    """Points of a continued curve on the line ``name = value``, refined by Newton.

    Each crossing of the polyline ``P`` (rows in ``system.unknowns``) with the line
    (:func:`line_crossings`) is the guess of Newton on ``system.fix({name: value})``, the
    square system left when ``name`` is held.  A Newton that raises one of ``errors`` drops
    that crossing.  With ``ordinate`` (an unknown's name), a solution whose ordinate moved by
    more than ``max_shift`` from the guess (Newton went to another curve) is dropped, and so
    is one within ``dedupe`` of a point already found.

    Returns
    -------
    list of ndarray
        Solutions in ``system.unknowns`` order, ``name`` exactly ``value``.
    """
    col = system.index(name)
    fixed = system.fix({name: value})
    io = None if ordinate is None else system.index(ordinate)
    out: list = []
    for q in line_crossings(P, col, value, scale=scale):
        guess = {k: q[j] for j, k in enumerate(system.unknowns) if k != name}
        try:
            xs = fixed.solve(guess)
        except errors:
            continue
        vals = dict(zip(fixed.unknowns, xs))
        vals[name] = value
        x = np.array([vals[u] for u in system.unknowns], dtype=float)
        if io is not None:
            if max_shift is not None and abs(x[io] - q[io]) > max_shift:
                continue
            if any(abs(x[io] - o[io]) < dedupe for o in out):
                continue
        out.append(x)
    return out


def deciding_crossing(curves: Sequence, crossings: Callable, io: int, *, how: str = "min",
                      accept: Callable | None = None):
    """The lowest (``how="min"``) or highest (``"max"``) accepted crossing over a set of curves.

    Parameters
    ----------
    curves : sequence
        Anything ``crossings`` takes.
    crossings : callable
        ``crossings(curve) -> list of points`` (e.g. :func:`refined_crossings` on one line).
    io : int
        Index of the ordinate in a point.
    how : ``"min"`` or ``"max"``
    accept : callable, optional
        ``accept(k, x) -> bool``: whether the crossing ``x`` of curve ``k`` counts (e.g. the
        region on one side is unstable).  Called in the order of the curves and their
        crossings.

    Returns
    -------
    (int, point) or None
        The curve's index and the crossing; on a tie the first one found.
    """
    if how not in ("min", "max"):
        raise ValueError(f"how must be 'min' or 'max', got {how!r}")
    best = None
    for k, c in enumerate(curves):
        for x in crossings(c):
            if accept is not None and not accept(k, x):
                continue
            if best is None or (x[io] < best[1][io] if how == "min" else x[io] > best[1][io]):
                best = (k, x)
    return best


def deciding_view(curves: Sequence, grid, crossings: Callable, io: int, *, how: str = "min",
                  accept: Callable | None = None) -> list:
    """The stability-deciding view of a set of curves on the lines ``p1 = v`` of a grid.

    ``crossings(curve, v)`` gives the points of one curve on the line ``v``; for each ``v``
    the :func:`deciding_crossing` is taken.  Returns ``[(v, k, x) or (v, None, None)]`` per
    grid value (``k`` the index of the deciding curve).
    """
    out = []
    for v in grid:
        best = deciding_crossing(curves, lambda c, v=v: crossings(c, v), io, how=how,
                                 accept=None if accept is None else
                                 (lambda k, x, v=v: accept(k, x, v)))
        out.append((v, None, None) if best is None else (v, best[0], best[1]))
    return out


def view_switches(keys: Sequence) -> list:
    """Indices ``i`` where ``keys[i] != keys[i + 1]`` and neither is ``None``.

    ``keys`` are the deciding curves of neighbouring grid lines (:func:`deciding_view`): a
    switch is where the view passes from one curve to another between two lines.
    """
    return [i for i in range(len(keys) - 1)
            if keys[i] is not None and keys[i + 1] is not None and keys[i] != keys[i + 1]]


def polyline_pieces(x, y, labels=None) -> list:
    """Connected pieces of a polyline: ``slice`` objects of consecutive finite points.

    A point with a non-finite ``x`` or ``y`` breaks the line (and belongs to no piece); with
    ``labels`` (one per point) a change of label breaks it too.  A piece may have one point.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.shape != y.shape or x.ndim != 1:
        raise ValueError(f"x and y must be 1-d arrays of one length, got {x.shape}, {y.shape}")
    if labels is not None and len(labels) != x.size:
        raise ValueError(f"{len(labels)} labels for {x.size} points")
    ok = np.isfinite(x) & np.isfinite(y)
    out, start = [], None
    for i in range(x.size + 1):
        cut = i == x.size or not ok[i] or (
            labels is not None and start is not None and labels[i] != labels[i - 1])
        if cut and start is not None:
            out.append(slice(start, i))
            start = None
        if i < x.size and ok[i] and start is None:
            start = i
    return out


def monotone_runs(x) -> list:
    """``(lo, hi)`` index ranges ``x[lo:hi]`` on which ``x`` is monotone (a piece's turns).

    Consecutive runs share their turning point; a run of two points or more whose ``x``
    does not change at all is left out (it has no extent in ``x``).
    """
    x = np.asarray(x, dtype=float)
    if x.size < 2:
        return []
    d = np.sign(np.diff(x))
    cuts = [0] + [i + 1 for i in range(1, d.size) if d[i] != d[i - 1] and d[i] != 0] + [x.size]
    out = []
    for lo, hi in zip(cuts[:-1], cuts[1:]):
        lo = max(lo - 1, 0)
        if hi - lo >= 2 and x[hi - 1] != x[lo]:
            out.append((lo, hi))
    return out


def polyline_envelope(pieces: Sequence, grid, how: str = "min") -> np.ndarray:
    """Lower (``how="min"``) or upper (``"max"``) envelope ``y(x)`` of polylines on a grid.

    ``pieces`` is a sequence of ``(x, y)`` arrays (connected pieces, e.g. from
    :func:`polyline_pieces`); each is split into :func:`monotone_runs`, each run interpolated
    linearly in ``x`` on the grid values it covers (ends included), and the runs combined by
    ``min`` or ``max``.  ``nan`` where no run covers a grid value.
    """
    if how not in ("min", "max"):
        raise ValueError(f"how must be 'min' or 'max', got {how!r}")
    grid = np.asarray(grid, dtype=float)
    best = np.full(grid.shape, np.nan)
    pick = np.fmin if how == "min" else np.fmax
    for x, y in pieces:
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        for lo, hi in monotone_runs(x):
            xx, yy = x[lo:hi], y[lo:hi]
            if xx[-1] < xx[0]:
                xx, yy = xx[::-1], yy[::-1]
            inside = (grid >= xx[0]) & (grid <= xx[-1])
            vals = np.full(grid.shape, np.nan)
            vals[inside] = np.interp(grid[inside], xx, yy)
            best = pick(best, vals)
    return best
