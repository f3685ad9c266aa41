"""Every Hopf or fold curve of a model file in a box, and the stability-deciding view.

Glue between a :class:`~ddecont.models.file.DDEModel` and
:func:`ddecont.bifurcation.curve_search.search_curves`:

* the defining systems are the model's (``ModelSystems`` of
  :mod:`ddecont.models.analysis`): unknowns ``(omega, p1, p2)`` for a
  closed-form equilibrium, with the numeric equilibrium ``<x>_eq`` appended
  (and ``F(x; p) = 0``) otherwise, so that each curve keeps its own
  equilibrium;
* start points are the Hopf/fold points detected along lines of the box: the
  four edges and ``n_lines`` interior lines in each parameter.  With a
  closed-form equilibrium the unstable count is sampled along the line and
  each change is solved by Newton (:func:`ddecont.bifurcation.start.find_starts`),
  except on a line of the delay of a one-delay characteristic function, where
  every Hopf point is exact (the crossing polynomial,
  :func:`ddecont.roots.one_delay.characteristic_hopf_points`); with a numeric
  equilibrium the branches of equilibria along the line are continued
  (:func:`ddecont.bifurcation.equilibria.continue_equilibria`) and their
  special points taken;
* :func:`envelope` is the old *stability-deciding* view: for each ``p1`` on a
  grid the lowest ``p2`` at which one of the continued curves (of the
  model's own equilibrium) crosses, refined by Newton at fixed ``p1``.
"""

from __future__ import annotations

import numpy as np

from ..bifurcation.blocks import cf_values, deflated_zero_coefficient
from ..bifurcation.curve_result import BifurcationCurve, CurveSet
from ..bifurcation.curve_search import batch_counts, search_curves
from ..bifurcation.envelope import deciding_view, refined_crossings
from ..bifurcation.equilibria import (continue_equilibria, find_equilibria,
                                      hopf_frequency_guesses)
from ..bifurcation.isolas import grid_lines, unexplained_segments
from ..bifurcation.start import box_lines, find_starts
from ..errors import ContinuationError
from .parse import ModelError

__all__ = ["model_curves", "envelope", "LINE_SAMPLES"]

#: Points sampled along each line in the closed-form case.
LINE_SAMPLES = 41


def _line_closed(S, kind, free, other, value, lo, hi):
    """Crossings along the line ``other = value``, ``free in [lo, hi]`` (closed form).

    Hopf points on a line of the delay of a one-delay model are exact
    (:func:`_exact_hopf_line`); otherwise the unstable count is sampled at
    ``LINE_SAMPLES`` points and each change is solved by Newton
    (:func:`ddecont.bifurcation.start.find_starts` with the counts computed at once).
    """
    exact = _exact_hopf_line(S, kind, free, other, value, lo, hi)
    if exact is not None:
        return exact
    eps = 1e-9 * (hi - lo)
    grid = np.linspace(lo + eps, hi - eps, LINE_SAMPLES)

    def at(c):
        return (c, value) if free == S.p1 else (value, c)

    vals = []
    for c in grid:
        try:
            vals.append(S.point(*at(c)))
        except (ModelError, ValueError):
            vals.append(None)
    counts = batch_counts(S.cf, vals)

    def guesses(a, b, i):
        if kind == "fold":
            g0 = deflated_zero_coefficient(S.cf, vals[i])
            g1 = deflated_zero_coefficient(S.cf, vals[i + 1])
            if np.sign(g0) == np.sign(g1):
                return []
            out = [{free: grid[i] + g0 / (g0 - g1) * (grid[i + 1] - grid[i])}]
        else:
            j = i + 1 if counts[i + 1] > counts[i] else i  # the more unstable end
            out = [{"omega": w, free: 0.5 * (grid[i] + grid[i + 1])}
                   for w in hopf_frequency_guesses(S.cf, vals[j])]
        for g in out:
            g.update(S.eq_guess(*at(g[free])))
        return out

    base = S.hopf() if kind == "hopf" else S.fold()
    found = find_starts(base, free, (lo + eps, hi - eps), {other: value}, None, None,
                        n=LINE_SAMPLES, refine=False, count=True, values=counts,
                        bracket_guess=guesses, within=1e-9, accept=lambda x: kind_ok(kind, x))
    return [dict(s.values) for s in found if s.converged]


def _exact_hopf_line(S, kind, free, other, value, lo, hi):
    """Every Hopf point on the line ``other = value`` when ``free`` is the one delay of the
    curve characteristic function (:func:`ddecont.roots.one_delay.characteristic_hopf_points`:
    the real roots of the crossing polynomial ``|P(i w)|^2 - |Q(i w)|^2`` and their delays
    ``tau_k``; no scan can miss one), each put on the defining system by Newton.

    ``None`` (scan the line instead) for fold curves, a function not of the one-delay form,
    a delay that is not ``free``, or a point Newton does not keep (it should not happen).
    """
    if kind != "hopf" or S.eq_block is not None:
        return None
    labels = getattr(S.cf, "delay_labels", None)  # a cached function's record: no sympy
    if labels is not None and tuple(labels) != (free,):
        return None  # what the split would end in: not one delay, or not the parameter free
    from ..roots.one_delay import characteristic_hopf_points, split_delay_name
    try:
        if split_delay_name(S.cf) != free:
            return None
        eps = 1e-9 * (hi - lo)
        at = (lambda c: (c, value) if free == S.p1 else (value, c))
        vals = S.point(*at(0.5 * (lo + hi)))
        found = characteristic_hopf_points(S.cf, {k: vals[k] for k in S.cf.parameters if k != free},
                                           tau_max=hi - eps)
    except (ModelError, ValueError, ArithmeticError):
        return None
    square = S.hopf().fix({other: value})
    starts = []
    for h in found:
        if not lo + eps <= h.tau <= hi - eps:
            continue
        g = {"omega": h.omega, free: h.tau, **S.eq_guess(*at(h.tau))}
        try:
            x = dict(zip(square.unknowns, square.solve(g)))
        except (ContinuationError, ValueError, ArithmeticError):
            return None
        if abs(x[free] - h.tau) > 1e-8 * (1 + abs(h.tau)) or not kind_ok(kind, x):
            return None
        x[other] = value
        starts.append(x)
    return starts


def _line_numeric(S, kind, free, other, value, lo, hi):
    """Hopf/fold points on the equilibrium branches along a line (numeric equilibrium)."""
    d = S.d
    block = S.eq_block
    names = S.eq_names
    fixed = {**S.fixed, other: value}
    eps = 1e-9 * (hi - lo)
    at = {**fixed, free: lo + eps}
    guesses = [np.full(len(names), s) for s in (-10.0, -3.0, -1.0, -0.3, 0.0, 0.3, 1.0, 3.0,
                                                 10.0)]
    try:
        guesses.insert(0, np.array([S.eq_guess(*((lo + eps, value) if free == S.p1 else
                                                 (value, lo + eps)))[n] for n in names]))
    except (ModelError, ValueError, ArithmeticError):
        pass  # no equilibrium from the model's own guess there: the spread remains
    try:
        found = find_equilibria(block, names, at, guesses)
        found_hi = find_equilibria(block, names, {**fixed, free: hi - eps}, guesses)
        res = continue_equilibria(d.cf, block, names, free, (lo + eps, hi - eps), found,
                                  fixed=fixed, starts_hi=found_hi)
    except (ModelError, ValueError, ContinuationError):
        return []
    out = []
    for s in res.special_points:
        if str(s.kind) != kind or str(s.status) == "not_converged":
            continue
        x = {free: s.params[free], other: value, **s.state}
        if kind == "hopf":
            x["omega"] = s.omega
        out.append(x)
    return out


def _lines(lo, hi, n):
    """The two edges ``lo``, ``hi`` and ``n`` equally spaced lines between them
    (:func:`~ddecont.bifurcation.start.box_lines`, edges first)."""
    v = box_lines(lo, hi, n + 2, inset=0.0)
    return [v[0], v[-1]] + list(v[1:-1])


def _scan_starts(S, kind, p1, p2, box, n_lines, progress):
    """Start points: the ``kind`` points on the box's edges and ``n_lines`` interior lines
    in each parameter."""
    (lo1, hi1), (lo2, hi2) = box
    line = _line_closed if S.eq_block is None else _line_numeric
    starts = []
    for free, other, (lo, hi), (olo, ohi) in ((p1, p2, (lo1, hi1), (lo2, hi2)),
                                              (p2, p1, (lo2, hi2), (lo1, hi1))):
        e = 1e-9 * (ohi - olo)
        for value in _lines(olo + e, ohi - e, n_lines):
            found = line(S, kind, free, other, float(value), lo, hi)
            starts += found
            if progress and found:
                progress(f"{len(found)} {kind} point(s) on the line {other} = {value:.6g}")
    return starts


def _isola_starts(S, kind, p1, p2, box, n_grid, curves, progress):
    """Starts on the curves the scan lines missed: grid segments whose counts (or signs of
    ``g(0)``) change with no continued curve crossing them
    (:func:`ddecont.bifurcation.isolas.unexplained_segments`), each searched as a short
    scan line.  Only the model's own equilibrium is sampled on the grid; a grid point with
    a root on the imaginary axis has no count here (it lies on a curve)."""
    g1, g2 = (grid_lines(lo, hi, n_grid) for lo, hi in box)
    vals = []
    for a in g1:
        for b in g2:
            try:
                vals.append(S.point(float(a), float(b)))
            except (ModelError, ValueError, ArithmeticError):
                vals.append(None)
    # a grid point with a root on the axis lies on a curve (e.g. exactly on a fold line):
    # its count is no side's, and a change next to it is not evidence of a missed curve
    counts = None if kind == "fold" else batch_counts(S.cf, vals, on_axis=False)
    signs = []
    for v in vals:
        try:
            signs.append(None if v is None else float(np.sign(deflated_zero_coefficient(S.cf, v))))
        except (ValueError, ArithmeticError):
            signs.append(None)
    system = S.hopf() if kind == "hopf" else S.fold()
    i1, i2 = system.index(p1), system.index(p2)
    segs = unexplained_segments(kind, [c.branch.points[:, [i1, i2]] for c in curves], g1, g2,
                                counts, signs)
    line = _line_closed if S.eq_block is None else _line_numeric
    starts = []
    for axis, value, lo, hi in segs:
        free, other = (p1, p2) if axis == 0 else (p2, p1)
        starts += line(S, kind, free, other, value, lo, hi)
    if progress and segs:
        progress(f"{len(segs)} grid segment(s) with a change no curve explains: "
                 f"{len(starts)} start(s)")
    return starts


def model_curves(model, kind, p1, p2, p1_range, p2_range, *, params=None, n_lines: int = 3,
                 progress=None, resume=None, model_hash=None, isolas: bool = True,
                 n_grid: int | None = None):
    """Every ``kind`` (``"hopf"``/``"fold"``) curve of ``model`` in the box (a CurveSet).

    The result does not depend on the order of ``p1`` and ``p2`` (the same lines
    are scanned in both parameters).  With ``isolas`` the box is then sampled on an
    ``n_grid`` x ``n_grid`` grid (default ``4 (n_lines + 1) + 1``: four cells between
    neighbouring scan lines) for closed curves that no scan line meets
    (:mod:`ddecont.bifurcation.isolas`; a loop containing no grid point can still be
    missed).  With ``resume`` (a path), the start points and
    each finished curve are appended to that JSON-lines file as they are found
    (:mod:`ddecont.models.resume_log`; ``model_hash``, e.g. the SHA-256 of the model
    file, joins the request), and a rerun of the same request reuses them (and the
    grid check's starts) and gives the same result.
    """
    from .analysis import ModelSystems, degenerate_fold
    if kind not in ("hopf", "fold"):
        raise ModelError(f"curve kind must be 'hopf' or 'fold', got {kind!r}")
    (lo1, hi1), (lo2, hi2) = (tuple(float(v) for v in r) for r in (p1_range, p2_range))
    if not (lo1 < hi1 and lo2 < hi2) or not np.all(np.isfinite([lo1, hi1, lo2, hi2])):
        raise ModelError(f"ranges must be finite and increasing: {p1} {list(p1_range)}, "
                         f"{p2} {list(p2_range)}")
    S = ModelSystems(model, p1, p2, dict(params or {}))
    box = ((lo1, hi1), (lo2, hi2))
    why = degenerate_fold(S, box) if kind == "fold" else None
    if why is not None:  # every point would be a fold point: say so, find nothing
        res = CurveSet(kind, p1, p2, box, S.fixed, [], [], "failed", why)
        res.model_systems = S
        return res
    n_grid = 4 * (n_lines + 1) + 1 if n_grid is None else int(n_grid)
    if isolas and n_grid < 2:
        raise ModelError(f"n_grid must be at least 2, got {n_grid}")
    log = _curve_log(resume, model, model_hash, kind, p1, p2, box, S.fixed, n_lines, progress,
                     isolas, n_grid)
    done = _resumed(log)
    starts = _logged(log, "starts", lambda: _scan_starts(S, kind, p1, p2, box, n_lines,
                                                         progress))
    system = S.hopf() if kind == "hopf" else S.fold()
    cf = S.cf

    def g_test(v, order):
        return deflated_zero_coefficient(cf, cf_values(cf, v), order)

    def side_values(v, a, b):
        try:
            if S.eq_block is None:
                return S.point(a, b)
            at = {**S.fixed, p1: a, p2: b}
            x0 = np.array([v[n] for n in S.eq_names])
            sol = find_equilibria(S.eq_block, S.eq_names, at, [x0])
            if not sol or np.max(np.abs(sol[0] - x0)) > 1e-2 * (1 + np.max(np.abs(x0))):
                return None
            return {**at, **dict(zip(S.eq_names, sol[0]))}
        except (ModelError, ValueError, ArithmeticError):
            return None

    on_curve = None if log is None else (lambda c: log.append("curve", curve=c.to_resume()))
    more = None if not isolas else (
        lambda curves: _logged(log, "isola_starts", lambda: _isola_starts(
            S, kind, p1, p2, box, n_grid, curves, progress)))
    res = search_curves(system, kind, starts, ((p1, lo1, hi1), (p2, lo2, hi2)), cf=S.d.cf,
                        side_values=side_values, g_test=g_test, progress=progress,
                        done=done, on_curve=on_curve, more_starts=more)
    res.model_systems = S
    return res


def _curve_log(resume, model, model_hash, kind, p1, p2, box, fixed, n_lines, progress, isolas,
               n_grid):
    """The resume log of a ``model_curves`` request (None without ``resume``)."""
    if resume is None:
        return None
    from .resume_log import check_starts, open_log, request

    def validate(rec):
        if rec["record"] in ("starts", "isola_starts"):
            check_starts(rec["starts"])
        elif rec["record"] == "curve":
            if BifurcationCurve.from_resume(rec["curve"]).kind != kind:
                raise ValueError("a curve of another kind")
        else:
            raise ValueError(f"unknown record {rec['record']!r}")

    req = request("curve", model, model_hash, kind=kind, free=[p1, p2],
                  box={p1: list(box[0]), p2: list(box[1])}, fixed=fixed, n_lines=n_lines,
                  isolas=isolas, n_grid=n_grid)
    return open_log(resume, req, validate, progress)


def _logged(log, record, compute) -> list:
    """The start points of ``record`` (``"starts"``: the scan lines', ``"isola_starts"``:
    the grid check's) from the resume log, else ``compute()``, appended to the log.  The
    computation is deterministic, so reusing its result gives the run's own sequence."""
    from .resume_log import check_starts

    saved = [] if log is None else log.of(record)
    if saved:
        return check_starts(saved[0]["starts"])
    starts = compute()
    if log is not None:
        log.append(record, starts=starts)
    return starts


def _resumed(log) -> list:
    """The finished curves of a resume log: those numbered ``0, 1, ...`` without a gap,
    the first record of each (the curves after a dropped one are recomputed)."""
    from .resume_log import leading_pieces

    return leading_pieces(log, "curve", BifurcationCurve.from_resume, lambda c: c.index,
                          lambda i: i)


def envelope(curves, n: int = 25):
    """The stability-deciding view: for ``n`` values of ``p1``, the lowest crossing ``p2``.

    Returns ``(points, gaps)``: ``points`` dicts ``{p1, p2, "omega"}`` (Hopf) or
    ``{p1, p2, "omega": 0}`` (fold), ``gaps`` the ``p1`` values with no crossing.
    Only curves of the model's own equilibrium count (numeric case: the state
    at the crossing must be the one the model's equilibrium solver finds).
    Computed by the engine (:func:`ddecont.bifurcation.envelope.deciding_view`) from the
    continued curves, each crossing refined by Newton with ``p1`` fixed.
    """
    S = curves.model_systems
    p1, p2 = curves.p1, curves.p2
    (lo1, hi1), (lo2, hi2) = curves.box
    system = S.hopf() if curves.kind == "hopf" else S.fold()

    def crossings(c, v):
        return refined_crossings(system, c.branch.points, p1, float(v), scale=hi1 - lo1,
                                 errors=(ContinuationError, ValueError, ArithmeticError))

    def accept(k, x, v):
        x = dict(zip(system.unknowns, x))
        return lo2 - 1e-9 <= x[p2] <= hi2 + 1e-9 and _own(S, float(v), x) and \
            kind_ok(curves.kind, x)

    points, gaps = [], []
    view = deciding_view(curves.curves, np.linspace(lo1, hi1, n), crossings, system.index(p2),
                         how="min", accept=accept)
    for v, k, x in view:
        if k is None:
            gaps.append(float(v))
            continue
        best = dict(zip(system.unknowns, x))
        points.append({p1: float(v), p2: float(best[p2]),
                       "omega": abs(float(best.get("omega", 0.0)))})
    return points, gaps


def kind_ok(kind, x):
    return kind == "fold" or abs(x["omega"]) > 1e-8


def _own(S, v1, x):
    if S.eq_block is None:
        return True
    try:
        eq = S.eq_guess(v1, x[S.p2])
    except (ModelError, ValueError):
        return False
    return all(abs(eq[n] - x[n]) <= 1e-6 * (1 + abs(eq[n])) for n in S.eq_names)
