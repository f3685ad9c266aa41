"""Double-Hopf points: crossings of Hopf branches in the parameter plane.

Two Hopf curves (or two passes of one curve) crossing in the plane
``(p1, p2)`` give a point with two pairs ``+-i omega1``, ``+-i omega2`` on
the imaginary axis.  They are found in two stages:

1. the branch polylines, projected to ``(p1, p2)``, are intersected segment
   by segment (:func:`intersect_polylines`, exact segment-segment test);
2. from each crossing the square double-Hopf system (:func:`~ddecont.bifurcation.systems.double_hopf_system`,
   unknowns ``omega1, omega2, p1, p2, ...``) is solved by Newton, started
   from the interpolated branch points.

Solutions with ``omega1 = omega2`` (the same Hopf pair twice), or, for real
``f``, ``omega1 = -omega2`` (a mirror image), are not double-Hopf points and
are dropped.
"""

from __future__ import annotations

import numpy as np

from .._result import JsonResult, float_or_nan
from ..continuation.special import SpecialKind
from ..errors import ContinuationError
from .systems import DefiningSystem, double_hopf_system

__all__ = ["intersect_polylines", "DoubleHopfPoint", "locate_double_hopf"]


def intersect_polylines(P, Q=None, *, skip_adjacent: int = 2):
    """Crossings of the polylines ``P`` and ``Q`` (arrays ``(N, 2)``).

    Returns a list of ``(i, j, u, v, point)``: segment ``P[i] -> P[i+1]`` at
    fraction ``u`` meets segment ``Q[j] -> Q[j+1]`` at fraction ``v`` in
    ``point``.  With ``Q=None`` the self-crossings of ``P`` (segments at
    least ``skip_adjacent`` apart, each pair once).  Parallel segments are
    not reported.
    """
    P = np.asarray(P, dtype=float)
    self_mode = Q is None
    Q = P if self_mode else np.asarray(Q, dtype=float)
    if P.ndim != 2 or P.shape[1] != 2 or Q.ndim != 2 or Q.shape[1] != 2:
        raise ValueError("polylines must be arrays of shape (N, 2)")
    out = []
    if len(P) < 2 or len(Q) < 2:
        return out
    a0, a1 = P[:-1], P[1:]
    b0, b1 = Q[:-1], Q[1:]
    # bounding-box prefilter, vectorised over all pairs
    lo_a, hi_a = np.minimum(a0, a1), np.maximum(a0, a1)
    lo_b, hi_b = np.minimum(b0, b1), np.maximum(b0, b1)
    overlap = ((lo_a[:, None, 0] <= hi_b[None, :, 0]) & (lo_b[None, :, 0] <= hi_a[:, None, 0])
               & (lo_a[:, None, 1] <= hi_b[None, :, 1]) & (lo_b[None, :, 1] <= hi_a[:, None, 1]))
    for i, j in zip(*np.nonzero(overlap)):
        if self_mode and j < i + skip_adjacent:
            continue
        r = a1[i] - a0[i]
        s = b1[j] - b0[j]
        den = r[0] * s[1] - r[1] * s[0]
        scale = np.linalg.norm(r) * np.linalg.norm(s)
        if scale == 0 or abs(den) <= 1e-14 * scale:
            continue
        w = b0[j] - a0[i]
        u = (w[0] * s[1] - w[1] * s[0]) / den
        v = (w[0] * r[1] - w[1] * r[0]) / den
        if 0 <= u <= 1 and 0 <= v <= 1:
            out.append((int(i), int(j), float(u), float(v), a0[i] + u * r))
    return out


class DoubleHopfPoint(JsonResult):
    """A double-Hopf point: values of every unknown and the two frequencies.

    Attributes
    ----------
    values : dict
        ``omega1``, ``omega2`` and the other unknowns of the double-Hopf system.
    omegas : tuple of float
    residual : float
        ``max|F|`` of the double-Hopf system at the point.
    segments : tuple of int
        Segment indices on the first and second branch where the crossing was seen.
    x : numpy.ndarray or None
        The solution vector in the order of the double-Hopf system's unknowns.
    """

    def __init__(self, values, omegas, residual, segments, x=None):
        self.values = dict(values)
        self.omegas = tuple(float(w) for w in omegas)
        self.residual = float(residual)
        self.segments = tuple(int(s) for s in segments)
        self.x = None if x is None else np.asarray(x, dtype=float)

    def __repr__(self):
        vals = ", ".join(f"{k}={v:.10g}" for k, v in self.values.items())
        return f"DoubleHopfPoint({vals}, residual={self.residual:.2g})"

    def to_dict(self) -> dict:
        return {"kind": str(SpecialKind.DOUBLE_HOPF), "values": self.values,
                "omegas": list(self.omegas), "residual": self.residual,
                "segments": list(self.segments),
                "x": None if self.x is None else [float(v) for v in self.x]}

    @classmethod
    def from_dict(cls, d: dict) -> "DoubleHopfPoint":
        return cls(d["values"], d["omegas"], float_or_nan(d["residual"]), d["segments"],
                   d.get("x"))


def _interp(points, i, u):
    return (1 - u) * points[i] + u * points[i + 1]


def _points(branch):
    return np.asarray(getattr(branch, "points", branch), dtype=float)


def _in_box(vals, p1, p2, box):
    return box is None or (box[0][0] <= vals[p1] <= box[0][1]
                           and box[1][0] <= vals[p2] <= box[1][1])


def locate_double_hopf(first: DefiningSystem, branch1, p1: str, p2: str,
                       second: DefiningSystem | None = None, branch2=None, *,
                       tol: float = 1e-8, params=None, box=None,
                       same_pair_rtol: float | None = None, errors=()) -> list:
    """Double-Hopf points where ``branch1`` and ``branch2`` cross in ``(p1, p2)``.

    Parameters
    ----------
    first, branch1 : DefiningSystem, Branch
        A Hopf system and a branch continued with it (or the branch's points,
        an array in the order of ``first.unknowns``).
    p1, p2 : str
        The parameter plane.
    second, branch2 : optional
        Another Hopf system and branch (default: self-crossings of ``branch1``).
    tol : float
        Frequencies closer than ``tol`` (or, for real ``f``, opposite within
        ``tol``) mark a spurious solution, which is dropped; crossings within
        ``tol`` of an already found point are merged.
    box : ((lo1, hi1), (lo2, hi2)), optional
        Keep only solutions with ``p1``, ``p2`` in the box.
    same_pair_rtol : float, optional
        Skip, before solving, a crossing whose interpolated frequencies agree
        in modulus to ``same_pair_rtol (1 + |w|)`` (a curve retraced, not two
        Hopf pairs).
    errors : tuple of exception types
        Failures of Newton to skip besides :class:`ContinuationError`.
    """
    second_sys = first if second is None else second
    self_mode = branch2 is None
    branch2 = branch1 if self_mode else branch2
    A, B = _points(branch1), _points(branch2)
    w1 = first.hopf_frequencies()[0]
    w2 = second_sys.hopf_frequencies()[0]
    i1 = [first.index(p1), first.index(p2)]
    i2 = [second_sys.index(p1), second_sys.index(p2)]
    system = double_hopf_system(first, second_sys)
    mirror = any(b.kind == "hopf" and b.info.get("real_coefficients") for b in system.blocks)
    found = []
    for i, j, u, v, _pt in intersect_polylines(A[:, i1], None if self_mode else B[:, i2]):
        g1 = dict(zip(first.unknowns, _interp(A, i, u)))
        g2 = dict(zip(second_sys.unknowns, _interp(B, j, v)))
        if same_pair_rtol is not None and abs(abs(g1[w1]) - abs(g2[w2])) < same_pair_rtol * (
                1 + abs(g1[w1])):
            continue
        guess = {k: 0.5 * (g1[k] + g2[k]) for k in g1 if k != w1 and k in g2}
        guess["omega1"], guess["omega2"] = g1[w1], g2[w2]
        try:
            x = system.solve(guess, params=params)
        except (ContinuationError,) + tuple(errors):
            continue
        vals = dict(zip(system.unknowns, x))
        o1, o2 = vals["omega1"], vals["omega2"]
        if abs(o1 - o2) <= tol or (mirror and abs(o1 + o2) <= tol):
            continue
        if not _in_box(vals, p1, p2, box):
            continue
        if any(np.linalg.norm([vals[p1] - d.values[p1], vals[p2] - d.values[p2]]) <= tol
               for d in found):
            continue
        res = float(np.max(np.abs(system.residual(x))))
        found.append(DoubleHopfPoint(vals, (o1, o2), res, (i, j), x))
    return found
