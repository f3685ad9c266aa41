"""Starting points for bifurcation curves, and the continuation of every curve they meet.

* From a user guess: :meth:`DefiningSystem.solve` (Newton onto the curve).
* On lines across a box (:func:`scan_lines`): along each line ``p1 = v`` a
  scalar indicator ``g(v, s)`` is sampled on a grid of a line coordinate
  ``s`` (a parameter, or any parametrisation of a family of states); each
  sign change is refined by Brent's method (which converges to a jump of a
  discontinuous indicator as well) and mapped to a point of the curve.
  Integer indicators (unstable counts) change rather than change sign:
  :func:`locate_count_changes` brackets each jump by bisection.
* On one line of a defining system (:func:`find_starts`): the same scan in
  one unknown at fixed values of others, then Newton on the square system.
* :func:`continue_from_starts` continues the curve from each start in turn and
  skips a start that lies on a branch already continued (:func:`covered`:
  the branch's polyline crosses the start's line within a tolerance of it),
  so that each curve of the box is continued once however many lines it
  crosses.

Sign changes (:func:`sign_change_brackets`): a grid value where the indicator
is exactly zero is a start by itself (bracket ``(i, i)``); otherwise two
neighbouring valid values of opposite signs give the bracket ``(i, i + 1)``.
"""

from __future__ import annotations

from typing import Callable, Mapping, Sequence

import numpy as np

from .._validation import check_finite
from ..errors import ContinuationError
from .envelope import line_crossings

__all__ = ["StartPoint", "box_lines", "sign_change_brackets", "scan_sign_changes",
           "locate_sign_changes", "locate_count_changes", "scan_lines", "find_starts",
           "covered", "continue_from_starts"]

#: scipy's default relative tolerance of ``brentq`` (4 machine epsilons).
BRENT_RTOL = 4 * np.finfo(float).eps


def box_lines(lo: float, hi: float, n: int, inset: float = 1e-9) -> np.ndarray:
    """``n`` equally spaced lines across ``[lo, hi]``, the end ones moved in by ``inset * (hi - lo)``.

    A line on the box's edge would meet the curves where their continuation stops (bound
    events), so the end lines sit just inside.
    """
    span = hi - lo
    return np.clip(np.linspace(lo, hi, n), lo + inset * span, hi - inset * span)


def sign_change_brackets(values, valid=None) -> list:
    """Index brackets ``(i, j)`` of the sign changes of sampled values.

    ``(i, i)`` where ``values[i] == 0``; ``(i, i + 1)`` where both values are non-zero,
    of opposite signs.  Only valid points count: finite ones, and where ``valid`` (a boolean
    array) is true.
    """
    v = np.asarray(values, dtype=float)
    ok = np.isfinite(v)
    if valid is not None:
        ok &= np.asarray(valid, dtype=bool)
    s = np.where(ok, np.sign(v), np.nan)
    zero = np.flatnonzero(s == 0)
    pair = np.flatnonzero(s[:-1] * s[1:] < 0)
    out = [(int(i), int(i)) for i in zero] + [(int(i), int(i) + 1) for i in pair]
    return sorted(out)


def scan_sign_changes(fn: Callable[[float], float], grid) -> list:
    """Brackets ``(lo, hi)`` of consecutive grid values where ``fn`` changes sign.

    A grid value where ``fn`` is exactly zero gives the bracket ``(c, c)``.
    Non-finite values of ``fn`` raise ``ValueError`` (the indicator must be
    defined on the whole line).
    """
    grid = np.asarray(grid, dtype=float)
    vals = []
    for c in grid:
        s = float(fn(float(c)))
        if not np.isfinite(s):
            raise ValueError(f"indicator is not finite at {c!r}: {s!r}")
        vals.append(s)
    return [(grid[i], grid[j]) for i, j in sign_change_brackets(vals)]


def locate_sign_changes(fn: Callable[[float], float], grid, *, values=None, valid=None,
                        xtol: float | None = None, rtol: float = BRENT_RTOL) -> list:
    """Zeros of ``fn`` at its sign changes on ``grid``, refined by Brent's method.

    ``values`` are ``fn`` on the grid when already computed (vectorised), else ``fn`` is
    called at each grid value; ``valid`` as in :func:`sign_change_brackets`.  ``xtol``
    defaults to ``1e-12 (1 + |lo|)`` of each bracket ``[lo, hi]``.
    """
    return [z for z, _, _, _ in _sign_zeros(fn, grid, values, valid, xtol, rtol)]


def _sign_zeros(fn, grid, values=None, valid=None, xtol=None, rtol=BRENT_RTOL) -> list:
    """``[(zero, lo, hi, i)]``: :func:`locate_sign_changes` with each zero's grid bracket
    ``[lo, hi] = [grid[i], grid[j]]``."""
    grid = np.asarray(grid, dtype=float)
    if values is None:
        values = [float(fn(float(c))) for c in grid]
    from scipy.optimize import brentq  # here: importing the engine costs no scipy.optimize

    out = []
    for i, j in sign_change_brackets(values, valid):
        a, b = float(grid[i]), float(grid[j])
        if i == j:
            out.append((a, a, b, i))
            continue
        tol = 1e-12 * (1 + abs(a)) if xtol is None else xtol
        out.append((float(brentq(fn, a, b, xtol=tol, rtol=rtol)), a, b, i))
    return out


def locate_count_changes(count: Callable[[float], int | None], grid, *,
                         xtol: float = 1e-10, values=None) -> list:
    """Jumps of an integer indicator (e.g. an unstable count) on ``grid``, bracketed by bisection.

    ``count(s)`` may return ``None`` where it is unknown; such points bracket nothing.
    Returns ``[(lo, hi, count_lo, count_hi)]`` with ``hi - lo <= xtol (1 + |lo|)`` and
    ``count(lo) == count_lo != count_hi == count(hi)``; a bisection point where the count is
    unknown or is a third value stops that bracket where it is (still a change).
    ``values``: the counts on the grid when already computed (all at once).
    """
    grid = np.asarray(grid, dtype=float)
    vals = [count(float(c)) for c in grid] if values is None else list(values)
    out = []
    for k in range(len(grid) - 1):
        lo, hi, clo, chi = float(grid[k]), float(grid[k + 1]), vals[k], vals[k + 1]
        if clo is None or chi is None or clo == chi:
            continue
        while hi - lo > xtol * (1 + abs(lo)):
            mid = 0.5 * (lo + hi)
            cm = count(mid)
            if cm == clo:
                lo = mid
            elif cm == chi:
                hi = mid
            else:
                break
        out.append((lo, hi, clo, chi))
    return out


def scan_lines(lines, grid, indicator: Callable, *, valid: Callable | None = None,
               point: Callable | None = None, xtol: float | None = None,
               rtol: float = BRENT_RTOL) -> list:
    """Starts on lines across a box: the sign changes of ``indicator(v, s)`` along each line.

    Parameters
    ----------
    lines : sequence of float
        Values ``v`` of the line parameter (e.g. :func:`box_lines`).
    grid : array
        Samples of the line coordinate ``s``.
    indicator : callable
        ``indicator(v, s)``, vectorised in ``s`` (a scalar result is broadcast); its zeros
        are the curve's points on the line.
    valid : callable, optional
        ``valid(v, s) -> bool array``: where a sample counts (e.g. inside the box, where the
        state exists).
    point : callable, optional
        ``point(v, s) -> start`` for a located zero ``s`` (default ``(v, s)``).
    xtol, rtol : float
        Brent tolerances (:func:`locate_sign_changes`).

    Returns
    -------
    list
        Starts, line by line, ``s`` ascending on each line.
    """
    grid = np.asarray(grid, dtype=float)
    starts = []
    for v in lines:
        vals = np.broadcast_to(np.asarray(indicator(v, grid), dtype=float), grid.shape)
        ok = None if valid is None else valid(v, grid)
        for s in locate_sign_changes(lambda s, v=v: float(indicator(v, s)), grid, values=vals,
                                     valid=ok, xtol=xtol, rtol=rtol):
            starts.append((v, s) if point is None else point(v, s))
    return starts


class StartPoint:
    """A starting point found by :func:`find_starts`.

    Attributes
    ----------
    x : ndarray or None
        The solution in the system's unknowns (``None`` when Newton failed).
    values : dict
        ``x`` by name.
    crossing : float
        Where the indicator changes sign along the scanned line.
    converged : bool
    message : str
    """

    def __init__(self, x, values, crossing, converged, message):
        self.x = x
        self.values = values
        self.crossing = float(crossing)
        self.converged = bool(converged)
        self.message = message

    def __repr__(self):
        vals = ", ".join(f"{k}={v:.8g}" for k, v in (self.values or {}).items())
        return (f"StartPoint({vals or 'none'}, crossing={self.crossing:.8g}, "
                f"converged={self.converged}, message={self.message!r})")


def find_starts(system, line: str, span, at: Mapping[str, float], indicator: Callable | None,
                guess: Callable | None, *, n: int = 41, refine: bool = True, params=None,
                count: bool = False, values=None, bracket_guess: Callable | None = None,
                within: float | None = None, accept: Callable | None = None) -> list:
    """Scan ``line`` over ``span`` at fixed ``at`` and solve the system at each sign change.

    Parameters
    ----------
    system : DefiningSystem
        A curve system (one more unknown than equations).
    line : str
        The unknown scanned (e.g. ``"b"``).
    span : (float, float)
        Range of ``line``; the grid is ``numpy.linspace(*span, n)``.
    at : mapping
        Values of the unknowns held fixed during the scan (``len(at)`` must
        make the system square once fixed: usually one, e.g. ``{"a": 0.5}``).
    indicator : callable or None
        ``indicator(values) -> float`` whose sign changes across the curve;
        ``values`` maps every fixed parameter, ``at`` and ``line`` to floats.
        With ``count=True`` an integer that changes across the curve (an
        unstable count; ``None`` where unknown).  May be ``None`` when ``values``
        is given and nothing is refined.
    guess : callable or None
        ``guess(values) -> {name: value}`` for the unknowns not in ``at`` and
        not ``line`` (e.g. ``{"omega": ...}``), at the crossing.
    n : int
        Grid points on the line.
    refine : bool
        Refine brackets by Brent's method before Newton (else the bracket's lower end);
        with ``count=True`` by bisection (:func:`locate_count_changes`) to ``1e-10``
        relative, the crossing being the bracket's midpoint (else the grid bracket's).
    count : bool
        ``indicator`` is a count: its changes, not its sign changes, mark the curve.
    values : sequence, optional
        The indicator on the grid, computed by the caller (e.g. all counts at once).
    bracket_guess : callable, optional
        ``bracket_guess(lo, hi, i) -> [{name: value}]`` replaces ``guess``: the guesses
        (``line`` included) tried in turn on the bracket ``[lo, hi]`` (in the grid interval
        ``i``); the first kept is the start, an empty list gives none.
    within, accept : optional
        Keep a solution only if ``lo - within <= line <= hi + within``, and if
        ``accept(values)`` is true.

    Returns
    -------
    list of StartPoint
        One per sign change (per bracket with a guess), converged or not (with the reason).
    """
    lo, hi, square = _line_system(system, line, span, at, n)
    base = dict(system.fixed)
    base.update(at)

    def ind(c):
        v = dict(base)
        v[line] = c
        k = indicator(v)
        return (None if k is None else int(k)) if count else float(k)

    grid = np.linspace(lo, hi, n)
    out = []
    for c, a, b, i in _line_crossings(ind, grid, refine, count, values):
        if bracket_guess is not None:
            guesses = bracket_guess(a, b, i)
        else:
            v = dict(base)
            v[line] = c
            guesses = [{**guess(v), line: c}]
        sp_ = _solve_start(system, square, at, line, c, guesses, params, within, accept, a, b)
        if sp_ is not None:
            out.append(sp_)
    return out


def _line_system(system, line, span, at, n):
    """``(lo, hi, square)``: the checked span and the system with ``at`` fixed (square)."""
    lo, hi = (check_finite(f"{line} lower end", span[0]), check_finite(f"{line} upper end",
                                                                       span[1]))
    if not lo < hi:
        raise ValueError(f"span of {line!r} must be increasing, got {span!r}")
    if not isinstance(n, int) or n < 2:
        raise ValueError(f"n must be an integer >= 2, got {n!r}")
    square = system.fix({k: check_finite(k, v) for k, v in at.items()})
    if square.n_equations != square.n_unknowns:
        raise ValueError(f"fixing {list(at)} leaves {square.n_unknowns} unknowns for "
                         f"{square.n_equations} equations; not square")
    return lo, hi, square


def _solve_start(system, square, at, line, c, guesses, params, within, accept, a, b):
    """The first of ``guesses`` that Newton takes onto the curve (and that is kept), as a
    StartPoint; a non-converged one with the last reason; None without guesses."""
    msg = None
    for g in guesses:
        try:
            xs = square.solve(g, params=params)
        except (ContinuationError, ValueError, ArithmeticError) as exc:
            msg = str(exc)
            continue
        vals = dict(zip(square.unknowns, xs))
        vals.update(at)
        if within is not None and not a - within <= vals[line] <= b + within:
            msg = f"Newton left the bracket [{a:.8g}, {b:.8g}]: {line} = {vals[line]:.8g}"
            continue
        if accept is not None and not accept(vals):
            msg = "solution not accepted"
            continue
        x = system.vector(vals)
        return StartPoint(x, {u: float(vals[u]) for u in system.unknowns}, c, True, "converged")
    return None if msg is None else StartPoint(None, None, c, False, msg)


def _line_crossings(ind, grid, refine, count, values=None) -> list:
    """``[(crossing, lo, hi, i)]`` where ``ind`` changes sign (or, ``count``, value) on
    ``grid`` (see :func:`find_starts`); ``values``: ``ind`` on the grid, if known."""
    def cell(a):  # the grid interval [grid[i], grid[i + 1]] holding a
        return int(min(max(np.searchsorted(grid, a, side="right") - 1, 0), len(grid) - 2))

    if count:
        return [(0.5 * (a + b), a, b, cell(a)) for a, b, _, _ in
                locate_count_changes(ind, grid, xtol=1e-10 if refine else np.inf,
                                     values=values)]
    if values is None and not refine:  # every value finite (scan_sign_changes refuses others)
        return [(a, a, b, cell(a)) for a, b in scan_sign_changes(ind, grid)]
    if refine:
        return _sign_zeros(ind, grid, values)
    return [(a, a, b, i) for i, j in sign_change_brackets(values)
            for a, b in [(float(grid[i]), float(grid[j]))]]


def covered(x, branches: Sequence, col: int, tol) -> bool:
    """Whether the point ``x`` lies on one of the continued ``branches``.

    ``x`` is on a branch when the branch's polyline crosses the line ``u[col] = x[col]``
    (:func:`~.envelope.line_crossings`) at a point ``q`` with ``|q[j] - x[j]| < tol[j]`` for
    every ``j != col`` (``tol`` one entry per unknown; ``inf`` ignores that unknown).
    """
    x = np.asarray(x, dtype=float)
    others = [j for j in range(x.size) if j != col]
    return any(all(abs(q[j] - x[j]) < tol[j] for j in others)
               for br in branches for q in line_crossings(br.points, col, x[col]))


def continue_from_starts(system, starts: Sequence, *, line: int, tol, describe: Callable = None,
                         progress: Callable | None = None, **continue_kw):
    """Continue the curve through each start not already on a branch (:func:`covered`).

    Each start (a vector in ``system.unknowns``) is continued both ways by
    :meth:`DefiningSystem.continue_curve` (keywords ``params``, ``events``, ``bounds``, ...);
    a start that is on a branch found before (crossing the start's line ``x[line]`` within
    ``tol``) is skipped.  A start whose continuation raises is reported and skipped; a branch
    that ends ``failed`` is kept (what it has) and reported.

    Returns
    -------
    (list of Branch, list of str)
        The branches in the order found and the messages (``"start <describe(x)>: ..."``,
        ``"branch from <describe(x)>: ..."``).
    """
    if describe is None:
        def describe(x):
            return ", ".join(f"{u}={c:.6g}" for u, c in zip(system.unknowns, x))
    branches, messages = [], []
    for s in starts:
        x = np.array(s, dtype=float)
        if covered(x, branches, line, tol):
            continue
        label = describe(x)
        if progress:
            progress(f"continuing from {label}")
        try:
            br = system.continue_curve(x, both_ways=True, **continue_kw)
        except ContinuationError as exc:
            messages.append(f"start {label}: {exc}")
            continue
        if br.status == "failed":
            messages.append(f"branch from {label}: {br.message}")
        branches.append(br)
    return branches, messages
