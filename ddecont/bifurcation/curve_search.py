"""Every Hopf or fold curve in a box of two parameters, by continuation (model-free).

Input: a defining system in unknowns ``(omega, p1, p2, *state)`` (Hopf) or
``(p1, p2, *state)`` (fold) -- ``state`` empty when the equilibrium is in
closed form, else the equilibrium coordinates with ``F(x; p) = 0`` appended
-- and start points on the curves (from equilibrium branches along lines of
the box; the application finds them).  Each start not lying on a curve
already computed is continued both ways by pseudo-arclength
(:meth:`DefiningSystem.continue_curve`) until the curve leaves the box,
closes into a loop, or (Hopf) reaches ``omega = 0``: a Bogdanov-Takens
point, where the Hopf curve ends on a fold curve.

Special points along a curve, located by the continuation's events:

* Hopf curves: ``bogdanov-takens`` (``omega -> 0``), ``zero-hopf``
  (``g(0) = 0``, ``g`` = ``f`` with neutral roots divided out, at ``omega != 0``),
  ``turning-point`` in ``p1`` or ``p2``; ``double-hopf`` where two Hopf curves
  (or one with itself) cross at different frequencies, refined by Newton on
  the double-Hopf system;
* fold curves: ``bogdanov-takens`` (``g'(0) = 0``), ``turning-point``, and
  ``cusp`` where turning points in both parameters coincide (a cusp of the
  projection of a smooth fold curve in ``(x, p1, p2)``).

Each curve point carries the unstable counts on both sides of the curve
(``unstable_left``/``unstable_right``: at ``+-eps`` along the normal that
points left of the curve's direction in the ``(p1, p2)`` plane scaled by the
box, the offsets of :func:`ddecont.bifurcation.sides.side_offsets`; the normal
is not oriented as :func:`~ddecont.bifurcation.sides.curve_normal` does, since
"left" follows the curve's direction).
"""

from __future__ import annotations

from typing import Callable, Sequence

import numpy as np

from ..continuation import ContinuationParameters
from ..continuation.branch import SpecialKind, SpecialPoint, Status
from ..errors import ContinuationError, RootCountError
from ..roots import count_unstable
from ..roots.unstable import count_unstable_grid
from .curve_result import BifurcationCurve, CurveSet
from .detection import bogdanov_takens, turning_point, type_change, zero_hopf
from .double_hopf import locate_double_hopf
from .sides import side_offsets, unit

__all__ = ["BifurcationCurve", "CurveSet", "search_curves", "curve_set", "batch_counts",
           "SIDE_EPS"]

#: Offset (relative to the box size) of the side-count points.
SIDE_EPS = 1e-4
#: A turning point whose tangent has a (p1, p2) part below this (relative) is a cusp.
CUSP_TOL = 1e-4
#: A start closer than this (relative to the box) to a computed curve lies on it.
ON_CURVE_TOL = 2e-4
#: Largest continuation step, in unknowns scaled by the box widths (parameters) and by
#: ``1 + |x|`` at the start (frequency, states): :func:`unknown_scale`.
STEP = 0.01


def _scale(box):
    return np.array([box[0][1] - box[0][0], box[1][1] - box[1][0]], dtype=float)


def unknown_scale(unknowns, values, widths) -> np.ndarray:
    """Typical sizes of the unknowns for the continuation's ``scale``: the box width for a
    parameter in ``widths``, ``1 + |value|`` at the start for the others."""
    return np.array([float(widths[u]) if u in widths else 1.0 + abs(float(values[u]))
                     for u in unknowns])


def _nearest(curve_xy, xy, scale):
    """``(distance, k, u)``: the scaled distance from ``xy`` to the polyline ``curve_xy``
    and its nearest point, at fraction ``u`` of segment ``k``."""
    P = curve_xy / scale
    q = np.asarray(xy) / scale
    if len(P) == 1:
        return float(np.linalg.norm(P[0] - q)), 0, 0.0
    a, b = P[:-1], P[1:]
    ab = b - a
    L = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300)
    u = np.clip(np.einsum("ij,ij->i", q - a, ab) / L, 0, 1)
    d = np.linalg.norm(a + u[:, None] * ab - q, axis=1)
    k = int(np.argmin(d))
    return float(d[k]), k, float(u[k])


def search_curves(system, kind: str, starts: Sequence[dict], box, *, cf,
                  side_values: Callable | None = None,
                  params: ContinuationParameters | None = None,
                  g_test: Callable | None = None,
                  progress: Callable[[str], None] | None = None,
                  done: Sequence[BifurcationCurve] = (),
                  on_curve: Callable[[BifurcationCurve], None] | None = None,
                  more_starts: Callable[[list], Sequence[dict]] | None = None) -> CurveSet:
    """Continue every curve through ``starts`` inside ``box``.

    Parameters
    ----------
    system : DefiningSystem
        Hopf (``omega`` first) or fold system whose unknowns contain ``p1``, ``p2``
        (the names in ``box`` order) and possibly state unknowns.
    kind : {"hopf", "fold"}
    starts : sequence of dict
        Points on the curves (values for every unknown).
    box : ((p1, lo1, hi1), (p2, lo2, hi2))
        The two free parameters (unknowns of ``system``) and their ranges.
    cf : CharacteristicFunction
        For the side counts and ``g`` tests.
    side_values : callable, optional
        ``side_values(values, p1, p2) -> mapping`` of ``cf`` parameters at a nearby
        parameter point (re-solving the equilibrium from ``values``), or ``None``.
    params : ContinuationParameters, optional
        Steps are in the unknowns scaled by :func:`unknown_scale` (default
        ``h_max = STEP``, a hundredth of the box).
    g_test : callable, optional
        ``g_test(values, order) -> float``: ``g^(order)(0)`` of the deflated function
        (zero-Hopf: order 0; Bogdanov-Takens on a fold curve: order 1).
    done : sequence of BifurcationCurve
        Curves finished by an earlier run of the same request (a resume file):
        they come first, in their order, and the starts on them are skipped.
    on_curve : callable, optional
        ``on_curve(curve)`` once each new curve is finished (with its records),
        e.g. to append it to a resume file.
    more_starts : callable, optional
        ``more_starts(curves) -> starts``, called once after ``starts`` are done with
        the curves so far: further starts, continued in the same way (e.g. on the
        curves the scan lines missed, :mod:`ddecont.bifurcation.isolas`).
    """
    (p1, lo1, hi1), (p2, lo2, hi2) = box
    boxr = ((lo1, hi1), (lo2, hi2))
    scale = _scale(boxr)
    p = params or ContinuationParameters(h_initial=0.2 * STEP, h_min=1e-9 * STEP, h_max=STEP,
                                         max_steps=4000, closed_loop_tol=0.5)
    events = _events(system, kind, p1, p2, g_test)
    curves = list(done)
    for batch in (starts, None):
        if batch is None:
            if more_starts is None:
                break
            batch = more_starts(list(curves))
        for st in batch:
            c = _curve_from(system, kind, st, curves, events, p, (p1, lo1, hi1),
                            (p2, lo2, hi2), scale, progress)
            if c is None:
                continue
            c.records = _records(system, c, cf, side_values, p1, p2, scale)
            curves.append(c)
            if on_curve is not None:
                on_curve(c)
    return curve_set(system, kind, curves, box)


def curve_set(system, kind, curves, box) -> CurveSet:
    """The :class:`CurveSet` of finished ``curves``: their special points, double-Hopf
    crossings (Hopf), deduplicated, and the overall status."""
    (p1, lo1, hi1), (p2, lo2, hi2) = box
    boxr = ((lo1, hi1), (lo2, hi2))
    scale = _scale(boxr)
    special = []
    for c in curves:
        special += _curve_points(system, c, kind, p1, p2, scale)
    if kind == "hopf":
        special += _double_hopf(system, curves, p1, p2, boxr)
    special = _dedupe(special, p1, p2, scale)
    if not curves:
        status, msg = Status.COMPLETED, f"no {kind} curve found in the box"
    else:
        bad = [c for c in curves if c.status == Status.FAILED]
        status = Status.FAILED if bad else Status.COMPLETED
        msg = (f"{len(curves)} {kind} curve(s)" + (f"; {len(bad)} ended early: " +
               "; ".join(c.message for c in bad) if bad else ""))
    return CurveSet(kind, p1, p2, boxr, system.fixed, curves, special, status, msg)


def _curve_from(system, kind, st, curves, events, p, b1, b2, scale, progress):
    """The curve through the start ``st`` (both ways), or None when ``st`` lies on one of
    ``curves`` already or cannot be continued."""
    (p1, lo1, hi1), (p2, lo2, hi2) = b1, b2
    i1, i2 = system.index(p1), system.index(p2)
    xy = (st[p1], st[p2])
    if any(_on_curve(system, c, st, xy, i1, i2, scale) for c in curves):
        return None
    try:
        br = system.continue_curve(st, both_ways=True, events=events, params=p,
                                   bounds={p1: (lo1, hi1), p2: (lo2, hi2)},
                                   scale=unknown_scale(system.unknowns, st,
                                                       {p1: hi1 - lo1, p2: hi2 - lo2}))
    except (ContinuationError, ValueError, ArithmeticError) as exc:
        if progress:
            progress(f"start {p1} = {xy[0]:.6g}, {p2} = {xy[1]:.6g} not continued: {exc}")
        return None
    status = Status.COMPLETED if br.status in ("bounds", "completed") else Status(br.status)
    c = BifurcationCurve(len(curves), kind, br, [], status, br.message)
    if progress:
        progress(f"{kind} curve {c.index}: {len(br)} points ({br.status})")
    return c


def _on_curve(system, c, st, xy, i1, i2, scale):
    """Whether the start ``st`` lies on the computed curve ``c`` (same place, and for a
    Hopf curve the same frequency there: two curves may cross)."""
    P = c.branch.points
    d, k, u = _nearest(P[:, [i1, i2]], xy, scale)
    if d >= ON_CURVE_TOL:
        return False
    if "omega" not in system.unknowns:
        return True
    j = system.index("omega")
    w = abs((1 - u) * P[k, j] + u * P[min(k + 1, len(P) - 1), j])
    return bool(abs(w - abs(st["omega"])) < 1e-2 * (1 + abs(st["omega"])))


def _events(system, kind, p1, p2, g_test):
    ev = [turning_point(system, p1), turning_point(system, p2)]
    if kind == "hopf":
        ev.append(bogdanov_takens(system, "omega", terminal=True))
        if g_test is not None:
            ev.append(zero_hopf(system, None, "omega", test=lambda v: g_test(v, 0)))
    elif g_test is not None:
        ev.append(type_change(system, SpecialKind.BOGDANOV_TAKENS, lambda v: g_test(v, 1)))
    return ev


def _count(cf, vals, on_axis=True):
    if vals is None:
        return None
    try:
        res = count_unstable(cf, params=vals)
    except (RootCountError, ValueError, ArithmeticError):
        return None
    return res.count if on_axis or not res.on_axis else None


def _records(system, c, cf, side_values, p1, p2, scale):
    pts, tans = c.branch.points, c.branch.tangents
    i1, i2 = system.index(p1), system.index(p2)
    out, wanted = [], []
    for x, t in zip(pts, tans):
        v = system.values(x)
        rec = {p1: v[p1], p2: v[p2]}
        if "omega" in system.unknowns:
            rec["omega"] = abs(v["omega"])
        for u in system.unknowns:
            if u not in (p1, p2, "omega"):
                rec[u] = v[u]
        rec["unstable_left"] = rec["unstable_right"] = None
        n = unit((-t[i2] / scale[0], t[i1] / scale[1]))  # left of the direction, scaled
        if side_values is not None and n != (0.0, 0.0):
            for (sg,), d in side_offsets({"curve": n}, SIDE_EPS):
                side = "unstable_left" if sg > 0 else "unstable_right"
                wanted.append((len(out), side, side_values(v, v[p1] + d[0] * scale[0],
                                                           v[p2] + d[1] * scale[1])))
        out.append(rec)
    for (i, side, _), cnt in zip(wanted, batch_counts(cf, [w[2] for w in wanted])):
        out[i][side] = cnt
    return out


def batch_counts(cf, values, *, on_axis: bool = True):
    """Certified counts at many parameter points at once (``count_unstable_grid``);
    ``None`` where a point is missing or its count could not be certified, and, with
    ``on_axis=False``, where a root lies on the imaginary axis (the point is on a curve,
    so its count is no side's)."""
    idx = [i for i, v in enumerate(values) if v is not None]
    out = [None] * len(values)
    if not idx:
        return out
    grid = {p: np.array([float(values[i][p]) for i in idx]) for p in cf.parameters}
    try:
        g = count_unstable_grid(cf, grid, on_failure="mark")
    except (RootCountError, ValueError, ArithmeticError):
        return [_count(cf, v, on_axis) for v in values]
    for k, (i, c) in enumerate(zip(idx, g.count.ravel())):
        out[i] = int(c) if c >= 0 and (on_axis or k not in g.on_axis) else None
    return out


def _curve_points(system, c, kind, p1, p2, scale):
    out = []
    turns = []
    for e in c.branch.events:
        base = e.kind
        if base == SpecialKind.BOUNDS:
            continue
        v = system.values(e.point)
        if base == SpecialKind.ZERO_HOPF and abs(v.get("omega", 1.0)) < 1e-6:
            continue  # that zero is the Bogdanov-Takens point
        if base == SpecialKind.TURNING_POINT and kind == "hopf" and \
                abs(v.get("omega", 1.0)) < 1e-6:
            continue  # at omega = 0 the tangent is along omega: the Bogdanov-Takens end
        rec = c.records[e.index] if 0 <= e.index < len(c.records) else {}
        state = {u: v[u] for u in system.unknowns if u not in (p1, p2, "omega")}
        bt = base == SpecialKind.BOGDANOV_TAKENS
        om = [abs(v["omega"])] if "omega" in v and not bt else ([0.0] if bt and kind == "hopf"
                                                                  else [])
        data = {"curve": c.index, "located": bool(e.data.get("located", True))}
        if base == SpecialKind.TURNING_POINT:
            data["parameter"] = e.parameter
        sp_ = SpecialPoint(base, e.index, e.point, e.value, e.tangent, e.arclength,
                           data, params={p1: v[p1], p2: v[p2]}, state=state, omegas=om,
                           unstable_before=rec.get("unstable_left"),
                           unstable_after=rec.get("unstable_right"),
                           residual=float(np.max(np.abs(system.residual(e.point)))),
                           status=Status.LOCATED if data["located"] else Status.NOT_CONVERGED)
        if base == SpecialKind.TURNING_POINT:
            turns.append(sp_)
        out.append(sp_)
    if kind == "fold":  # the tangent has no (p1, p2) part: a cusp of the projection
        i1, i2 = system.index(p1), system.index(p2)
        for a in turns:
            t = a.tangent
            if t is not None and np.hypot(t[i1] / scale[0], t[i2] / scale[1]) < CUSP_TOL * \
                    np.linalg.norm(t):
                a.kind = SpecialKind.CUSP
        keep = []
        for a in out:  # one cusp, not one per parameter
            if a.kind == SpecialKind.CUSP and any(
                    b.kind == SpecialKind.CUSP and abs(b.index - a.index) <= 1 for b in keep):
                continue
            keep.append(a)
        out = keep
    return out


def _double_hopf(system, curves, p1, p2, box):
    """Crossings of Hopf curves at different frequencies, refined by Newton
    (:func:`ddecont.bifurcation.double_hopf.locate_double_hopf`, inside ``box``)."""
    out = []
    for a in range(len(curves)):
        for b in range(a, len(curves)):
            same = a == b
            for d in locate_double_hopf(system, curves[a].branch, p1, p2,
                                        None if same else system,
                                        None if same else curves[b].branch, box=box,
                                        same_pair_rtol=1e-6,
                                        errors=(ContinuationError, ValueError, ArithmeticError)):
                v = d.values
                w1, w2 = abs(v["omega1"]), abs(v["omega2"])
                state = {n: v[n] for n in v if n not in (p1, p2, "omega1", "omega2")}
                out.append(SpecialPoint(SpecialKind.DOUBLE_HOPF, -1, d.x, 0.0,
                                        data={"curves": [a, b], "omega1": w1, "omega2": w2},
                                        params={p1: v[p1], p2: v[p2]}, state=state,
                                        omegas=sorted([w1, w2]), residual=d.residual))
    return out


def _dedupe(points, p1, p2, scale):
    out = []
    for s in points:
        xy = np.array([s.params[p1], s.params[p2]])
        if any(str(u.kind) == str(s.kind) and np.max(np.abs(
                (np.array([u.params[p1], u.params[p2]]) - xy) / scale)) < 1e-6 for u in out):
            continue
        out.append(s)
    return out
