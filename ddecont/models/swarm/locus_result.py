"""From continued rotating-state loci to :class:`~.curves.SwarmCurve` data (points, specials, segments).

Segments: every branch is cut at its special points; on each piece the
quartic (Eq. 11) is solved just below and just above the curve (``tau -+
delta`` at the piece's middle point, ``Omega`` re-solved from Eq. 8) and the
unstable roots counted.  A piece is a stability boundary when one side has
none.  On the double-Hopf locus the piece is also classified by the roots
``W`` of ``m^2 W^2 - c2 W + c0``: ``double-hopf`` (``0 < W1 < W2``), ``hopf``
(``W1 < 0 < W2``, i.e. ``c0 < 0``: one imaginary pair, one real pair -- the
Appendix's magenta curve), ``neutral-saddle`` (both ``W`` negative or complex:
no root on the axis, the curve is no bifurcation).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ...roots.polynomial import companion_roots
from . import rotating_curves as rot

__all__ = ["rotating_locus_curve", "locus_point", "double_hopf_omegas", "branch_segments",
           "pair_type"]

_SPECIAL = {"turning-point", "zero-hopf", "type-change", "double-hopf", "bogdanov-takens"}


def double_hopf_omegas(v) -> tuple:
    """``([w1, w2], W)`` on the double-Hopf locus: ``w = sqrt(W)`` or None where ``W`` is not >= 0.

    ``W = omega^2`` are the roots of ``c4 W^2 - c2 W + c0`` (the even part of the quartic
    at ``lam = i omega``), by the engine's :func:`~ddecont.roots.polynomial.companion_roots`.
    """
    c4, c2, c0 = (rot.condition_value(k, v) for k in ("c4", "c2", "c0"))
    W = companion_roots([c4, -c2, c0])[0]
    W = sorted(W, key=lambda z: (z.real, z.imag))
    ws = []
    for z in W:
        if abs(z.imag) <= 1e-12 * max(1.0, abs(z)) and z.real >= 0:
            ws.append(math.sqrt(z.real))
        else:
            ws.append(None)
    return ws, W


def pair_type(v) -> str:
    """Classification of a double-Hopf-locus point (see module docstring)."""
    _, W = double_hopf_omegas(v)
    real = [abs(z.imag) <= 1e-12 * max(1.0, abs(z)) for z in W]
    if all(real):
        pos = sum(z.real > 0 for z in W)
        return {2: "double-hopf", 1: "hopf", 0: "neutral-saddle"}[pos]
    return "neutral-saddle"


def locus_point(kind, x, m, alpha) -> dict:
    """Point dict of a rotating locus from ``x = (a, tau, Omega)``."""
    a, tau, Om = (float(c) for c in x)
    v = {"a": a, "tau": tau, "Omega": Om, "m": m, "alpha": alpha}
    p = {"a": a, "tau": tau, "Omega": Om}
    if kind == "rotating-saddle-node":
        p["omega"] = 0.0
    elif kind == "rotating-hopf":
        p["omega"] = math.sqrt(rot.condition_value("kappa", v))
    else:
        p["omegas"] = double_hopf_omegas(v)[0]
    return p


def branch_segments(kind, k, br, m, alpha, branch, cut, delta=None):
    """Segments of branch ``k`` between the indices ``cut`` with the counts on either side."""
    segs = []
    P = br.points
    span = float(np.ptp(P[:, 1])) if len(P) > 1 else 1.0
    delta = delta or 1e-5 * max(span, 1e-3)
    for i0, i1 in zip(cut[:-1], cut[1:]):
        if i1 <= i0:
            continue
        j = (i0 + i1) // 2
        if j in (i0, i1) and i1 - i0 == 1:
            x = 0.5 * (P[i0] + P[i1])
        else:
            x = P[j]
        a, tau, Om = x
        below = rot.side_count(a, tau - delta, m, alpha, branch, near=Om)
        above = rot.side_count(a, tau + delta, m, alpha, branch, near=Om)
        seg = {"branch": k, "start": int(i0), "stop": int(i1), "unstable_below": below,
               "unstable_above": above,
               "stability_boundary": bool(below is not None and above is not None
                                          and (below == 0) != (above == 0))}
        if kind == "rotating-double-hopf":
            seg["type"] = pair_type({"a": a, "tau": tau, "Omega": Om, "m": m, "alpha": alpha})
        segs.append(seg)
    return segs


def _special(e, kind, m, alpha, k):
    x = e.point
    v = {"a": x[0], "tau": x[1], "Omega": x[2], "m": m, "alpha": alpha}
    sp = {"type": e.kind, "a": float(x[0]), "tau": float(x[1]), "Omega": float(x[2]),
          "branch": k, "index": int(e.index)}
    sp.update({kk: vv for kk, vv in e.data.items() if kk not in ("located", "message")})
    if not e.data.get("located", True):
        sp["located"] = False
    if e.kind == "zero-hopf":
        roots = rot.quartic_roots(x[0], x[1], x[2], m, alpha)
        w = sorted(abs(r.imag) for r in roots if abs(r.real) < 1e-6)
        sp["omega"] = max(w) if w else None
    elif kind == "rotating-double-hopf":
        sp["omegas"] = double_hopf_omegas(v)[0]
    elif kind == "rotating-hopf":
        sp["omega"] = math.sqrt(rot.condition_value("kappa", v))
    return sp


def rotating_locus_curve(kind, params, progress=None):
    """``(branches, special_points, segments, status, message, info)`` for a rotating locus."""
    t0 = time.perf_counter()
    m, alpha, branch = params["m"], params["alpha"], params["branch"]
    system, brs, msgs = rot.locus_branches(kind, params["a_min"], params["a_max"],
                                           params["tau_max"], m, alpha, branch,
                                           progress=progress)
    branches, specials, segments = [], [], []
    for k, br in enumerate(brs):
        branches.append([locus_point(kind, x, m, alpha) for x in br.points])
        cut = [0]
        for e in br.events:
            if e.kind in _SPECIAL:
                specials.append(_special(e, kind, m, alpha, k))
                cut.append(e.index)
        cut.append(len(br) - 1)
        segments += branch_segments(kind, k, br, m, alpha, branch, sorted(set(cut)))
    failed = [br for br in brs if br.status == "failed"]
    status = "failed" if failed else "ok"
    if not brs:
        status, msgs = "empty", msgs + [f"{kind}: no point of the locus found in the box"]
    info = {"seconds": time.perf_counter() - t0,
            "continuation_status": [br.status for br in brs],
            "continuation_messages": [br.message for br in brs],
            "residual_max": float(max((np.max(br.residuals) for br in brs), default=0.0))}
    return branches, specials, segments, status, "; ".join(msgs), info
