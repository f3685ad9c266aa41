"""Views of the swarm's curves for the diagram: pieces, envelopes, the bistable band, the zoom.

A curve is the ``to_dict()`` of a :class:`~.curves.SwarmCurve` (or a dict read back from
``diagram.json``): its points are dicts with ``a``, ``tau`` and ``omega``/``omegas``.  The
geometry is the engine's (:mod:`ddecont.bifurcation.envelope`): :func:`curve_segments` are
the connected pieces of the polyline (:func:`~ddecont.bifurcation.envelope.polyline_pieces`),
:func:`curve_envelope` the lower or upper envelope of the pieces on a grid of ``a``
(:func:`~ddecont.bifurcation.envelope.polyline_envelope`).
"""

from __future__ import annotations

import math

import numpy as np

from ...bifurcation.envelope import polyline_envelope, polyline_pieces

__all__ = ["CODIM2", "N_GRID", "curve_segments", "curve_pieces", "curve_envelope",
           "bistable_region", "zoom_window"]

#: Codimension-2 point types marked in the appendix zoom.
CODIM2 = ("zero-hopf", "double-hopf", "bogdanov-takens")
N_GRID = 400  # a-grid of the region envelopes


def curve_segments(curve: dict) -> list[dict]:
    """Split a curve dict into connected pieces ``{"a", "tau", "omega"}`` (float arrays).

    A curve's ``points`` are one polyline unless a point carries ``"branch"`` (pieces by
    branch label) or ``curve["branches"]`` is a list of point lists; a point with a missing
    or non-finite ``a``/``tau`` also breaks the line.  Double-Hopf points carry ``omegas``;
    their ``omega`` column is the smaller frequency ``omega_1`` (Fig. 2b), ``nan`` where one
    of the two pairs is not on the imaginary axis.
    """
    if isinstance(curve.get("branches"), list) and curve["branches"] \
            and all(isinstance(b, list) for b in curve["branches"]) \
            and all(isinstance(p, dict) for b in curve["branches"] for p in b):
        pts = [p for b in curve["branches"] for p in b]
        labels = [k for k, b in enumerate(curve["branches"]) for _ in b]
    else:
        pts = list(curve.get("points", []))
        labels = [p.get("branch") for p in pts]
    a, tau = (np.array([_number(p.get(k)) for p in pts], float) for k in ("a", "tau"))
    return [{"a": a[s], "tau": tau[s], "omega": np.array([_omega1(q) for q in pts[s]], float)}
            for s in polyline_pieces(a, tau, labels)]


def _number(v) -> float:
    """A JSON number as a float; ``nan`` for anything else (a missing value, a string, ...)."""
    if not isinstance(v, (int, float)):
        return math.nan
    try:
        return float(v)
    except OverflowError:  # an integer too large for a float
        return math.nan


def curve_pieces(curve: dict) -> list[dict]:
    """Pieces of a curve between its special points with their stability information.

    Uses ``curve["segments"]`` (``{"branch", "start", "stop", "stability_boundary", "type"}``,
    indices into ``curve["branches"]``, both ends included) when present; otherwise the
    :func:`curve_segments`.  Each piece: ``{"a", "tau", "omega", "type", "boundary"}`` with
    ``type`` (double-Hopf locus: ``"double-hopf"``, ``"hopf"`` or ``"neutral-saddle"``) and
    ``boundary`` (the piece separates stable from unstable) ``None`` when unknown.
    """
    segs, branches = curve.get("segments"), curve.get("branches")
    if not segs or not isinstance(branches, list):
        return [dict(s, type=None, boundary=None) for s in curve_segments(curve)]
    out = []
    for g in segs:
        pts = branches[g["branch"]][g["start"]:g["stop"] + 1]
        for piece in curve_segments({"points": pts}):
            out.append(dict(piece, type=g.get("type"), boundary=g.get("stability_boundary")))
    return out


def _omega1(p: dict) -> float:
    if p.get("omegas"):
        if any(x is None for x in p["omegas"]):  # one pair off the axis: no omega_1 here
            return math.nan
        return min(abs(x) for x in p["omegas"])
    w = p.get("omega")
    return float(w) if isinstance(w, (int, float)) else math.nan


def curve_envelope(curve: dict, a_grid, how: str = "min") -> np.ndarray:
    """Lowest (``how="min"``) or highest (``"max"``) ``tau`` of a curve over each ``a`` of a grid.

    Each piece is split where ``a`` turns, each monotone run is interpolated linearly, and the
    runs are combined; ``nan`` where no piece covers ``a``.
    """
    return polyline_envelope([(seg["a"], seg["tau"]) for seg in curve_segments(curve)], a_grid,
                             how)


def bistable_region(curves: dict, a_min: float, a_max: float, n: int = N_GRID) -> dict:
    """Where ring and rotating state are both stable: ``boundary(a) < tau < ring_hopf(a)``.

    The rotating state is stable above the highest point of ``rotating-boundary`` (the paper:
    "the maximum tau, for fixed a, where Re lam > 0"), the ring below the lowest ``ring-hopf``
    point.  Returns ``{"a", "tau_low", "tau_high"}`` lists, ``None`` outside the region.
    """
    a = np.linspace(a_min, a_max, n)
    if "ring-hopf" not in curves or "rotating-boundary" not in curves:
        return {"a": [], "tau_low": [], "tau_high": []}
    hi = curve_envelope(curves["ring-hopf"], a, "min")
    lo = curve_envelope(curves["rotating-boundary"], a, "max")
    ok = np.isfinite(hi) & np.isfinite(lo) & (lo < hi)
    return {"a": a[ok].tolist(), "tau_low": lo[ok].tolist(), "tau_high": hi[ok].tolist()}


def zoom_window(curves: dict, pad: float = 0.6) -> dict | None:
    """Window ``{"a": [lo, hi], "tau": [lo, hi]}`` around the rotating curves' codim-2 points.

    The bounding box of the ``zero-hopf``, ``double-hopf`` and ``bogdanov-takens`` points (and
    of the turning points of the rotating curves) is widened by ``pad`` times its size on each
    side, at least 10 % of ``a`` and 5 % of ``tau``; ``None`` when there is no codim-2 point.
    """
    pts = [(s["a"], s["tau"]) for k, c in curves.items() if k.startswith("rotating")
           for s in c.get("special_points", []) if s.get("type") in CODIM2]
    if not pts:
        return None
    pts += [(s["a"], s["tau"]) for k, c in curves.items() if k.startswith("rotating")
            for s in c.get("special_points", []) if s.get("type") == "turning-point"]
    a, t = np.array(pts, float).T
    da = max(np.ptp(a) * pad, 0.1 * a.mean())
    dt = max(np.ptp(t) * pad, 0.05 * t.mean())
    return {"a": [float(a.min() - da), float(a.max() + da)],
            "tau": [float(max(t.min() - dt, 0.0)), float(t.max() + dt)]}


