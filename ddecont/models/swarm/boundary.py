"""The rotating state's composite stability line (Fig. 1a red) and its "apparent discontinuity".

Definition (paper, after Eq. 12): for fixed ``a`` the largest ``tau`` at which
the quartic of Eq. (11) has a root with ``Re lam > 0``.  Computed by
combining the loci with root counts: on each line ``a = const`` every
crossing of the saddle-node, double-Hopf and Hopf loci (:mod:`.rotating_curves`)
is solved by Newton on ``{Eq. 8, h = 0}`` with ``a`` fixed, the quartic's
unstable roots are counted just below and just above each crossing, and the
boundary is the highest crossing with unstable roots below it.  Where the
locus that gives the maximum changes, the change is located by bisection in
``a``: a *junction* (both loci at the same ``tau``: a codimension-two point)
or a *jump* (the upper locus ends at a turning point in ``a``).

The Appendix (``m = alpha = beta = 1``): the saddle-node locus ``c0 = 0`` is
a fold-shaped curve that turns back at ``a_t``; between its two branches lies
a thin tongue with one real unstable root.  The maximum-``tau`` line follows
the upper saddle-node branch up to the turning point and then drops to the
double-Hopf locus -- a jump of the max-``tau`` function, i.e. the small
"apparent discontinuity".  The true stability region is bounded continuously:
upper saddle-node branch, the turning point, the lower branch down to the
zero-Hopf point where the double-Hopf locus meets it (``c0 = c3 = 0``,
``lam = 0`` double), then the double-Hopf locus.  Below that point the
double-Hopf locus has ``c0 < 0`` and only one imaginary pair: a single Hopf
line (the Appendix's magenta curve) inside the unstable region.

Each point also reports ``homogeneous_unstable_above``: the unstable count of
the homogeneous (centre-of-mass) family just above the line
(:func:`ddecont.roots.count_unstable` on
:func:`~.characteristic.rotating_homogeneous`, neutral roots deflated).
"""

from __future__ import annotations

import time

import numpy as np

from ...bifurcation.envelope import deciding_crossing, refined_crossings, view_switches
from ...errors import DdecontError
from ...roots import count_unstable
from . import rotating_curves as rot
from .characteristic import rotating_homogeneous
from .locus_result import locus_point

__all__ = ["rotating_boundary_curve", "locus_crossings", "boundary_at"]


def locus_crossings(system, br, A):
    """Points ``(a, tau, Omega)`` of ``br`` on the line ``a = A`` (Newton with ``a`` fixed)."""
    return refined_crossings(system, br.points, "a", A, ordinate="tau", max_shift=0.05)


def boundary_at(loci, A, m, alpha, branch, delta=1e-6):
    """Largest-tau crossing on ``a = A`` with unstable roots below it, or None.

    ``loci`` is a list of ``(kind, system, branch_index, Branch)``; the engine's
    :func:`~ddecont.bifurcation.envelope.deciding_crossing` (``how="max"``) over them, a
    crossing counting when the quartic has unstable roots at ``tau - delta``.
    """
    def count(x, dt):
        return rot.side_count(A, x[1] + dt, m, alpha, branch, near=x[2])

    best = deciding_crossing(loci, lambda L: locus_crossings(L[1], L[3], A), 1, how="max",
                             accept=lambda i, x: bool(count(x, -delta)))
    if best is None:
        return None
    i, x = best
    kind, _, k, _ = loci[i]
    return {"x": x, "kind": kind, "k": k, "below": count(x, -delta), "above": count(x, delta)}


def _homogeneous(x, m, alpha, beta, delta, branch=0):
    Om = rot.omega_for(x[0], x[1] + delta, m, branch, near=x[2])
    try:
        return int(count_unstable(rotating_homogeneous(), a=x[0], tau=x[1] + delta, m=m,
                                  alpha=alpha, beta=beta, Omega=Om).count)
    except (DdecontError, ValueError):
        return None


def _point(best, m, alpha, beta, delta, branch=0):
    p = locus_point(best["kind"], best["x"], m, alpha)
    p.update(locus=best["kind"], locus_branch=best["k"], unstable_below=best["below"],
             unstable_above=best["above"],
             homogeneous_unstable_above=_homogeneous(best["x"], m, alpha, beta, delta, branch))
    return p


def _key(b):
    return None if b is None else (b["kind"], b["k"])


def _loci(params, progress):
    """Every locus branch ``(kind, system, k, Branch)``, the messages, turning and zero-Hopf points."""
    m, alpha, branch = params["m"], params["alpha"], params["branch"]
    loci, msgs, turning, zero_hopf = [], [], [], []
    for kind in rot.ROTATING_LOCI:
        system, brs, ms = rot.locus_branches(kind, params["a_min"], params["a_max"],
                                             params["tau_max"], m, alpha, branch,
                                             progress=progress)
        msgs += ms
        for k, br in enumerate(brs):
            loci.append((kind, system, k, br))
            for e in br.events:
                if e.kind == "turning-point":
                    turning.append((kind, k, e.point))
                if e.kind == "zero-hopf" and kind == "rotating-saddle-node":
                    zero_hopf.append({"type": "zero-hopf", "a": float(e.point[0]),
                                      "tau": float(e.point[1]), "Omega": float(e.point[2]),
                                      "with": e.data.get("with"), "on_max_tau_line": False})
    return loci, msgs, turning, zero_hopf


def _switch(at, lo, hi, b0, b1, turning, tau_max):
    """Locate by bisection in ``a`` where the locus giving the maximum changes, and classify it.

    Returns ``(kind, value, ends)``: ``kind`` ``"special"`` (a junction: zero-Hopf or type
    change; or a turning point with its jump), ``"jump"`` (the upper locus leaves the box or
    the existence region) or ``None``; ``ends`` the two bracketing ``(a, boundary)`` pairs.
    """
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        bm = at(mid)
        if _key(bm) == _key(b0):
            lo, b0 = mid, bm
        else:
            hi, b1 = mid, bm
        if hi - lo < 1e-11 * (1 + abs(lo)):
            break
    if b0 is None or b1 is None:
        return None, None, []
    ends = [(lo, b0), (hi, b1)]
    if abs(b0["x"][1] - b1["x"][1]) < 1e-5:
        kinds = {b0["kind"], b1["kind"]}
        typ = "zero-hopf" if "rotating-saddle-node" in kinds else "type-change"
        return "special", {"type": typ, "a": 0.5 * (lo + hi), "tau": float(b0["x"][1]),
                           "between": [b0["kind"], b1["kind"]], "on_max_tau_line": True}, ends
    upper = b0 if b0["x"][1] > b1["x"][1] else b1
    tp = [t for t in turning if (t[0], t[1]) == _key(upper)]
    tp = min(tp, key=lambda t: abs(t[2][0] - lo), default=None)
    jump = {"a": float(lo), "tau_from": float(b0["x"][1]), "tau_to": float(b1["x"][1]),
            "from": b0["kind"], "to": b1["kind"]}
    if tp is None or abs(tp[2][0] - lo) > 1e-6 * (1 + abs(lo)):
        # the upper locus ends otherwise: it leaves the box (tau_max) or the existence region
        jump["reason"] = ("leaves the box at tau_max" if upper["x"][1] >= tau_max
                          * (1 - 1e-6) else "locus ends (existence boundary of the state)")
        return "jump", jump, ends
    return "special", {"type": "turning-point", "a": float(tp[2][0]), "tau": float(tp[2][1]),
                       "locus": upper["kind"], "jump": jump, "on_max_tau_line": True,
                       "parameter": "a"}, ends


def _segments(points):
    """Runs of points on one locus branch, with the counts at each run's middle point."""
    segments, i0 = [], 0
    for i in range(1, len(points) + 1):
        if i == len(points) or (points[i]["locus"], points[i]["locus_branch"]) != \
                (points[i0]["locus"], points[i0]["locus_branch"]):
            mid = points[(i0 + i - 1) // 2]
            segments.append({"branch": 0, "start": i0, "stop": i - 1, "locus": mid["locus"],
                             "unstable_below": mid["unstable_below"],
                             "unstable_above": mid["unstable_above"],
                             "homogeneous_unstable_above": mid["homogeneous_unstable_above"],
                             "stability_boundary": mid["unstable_above"] == 0})
            i0 = i
    return segments


def rotating_boundary_curve(params, n_envelope=101, progress=None):
    """``(branches, special_points, segments, status, message, info)`` for ``rotating-boundary``.

    The boundary on ``n_envelope`` lines ``a = const`` (:func:`boundary_at`), the changes of
    the deciding locus between neighbouring lines located by bisection (:func:`_switch`).
    """
    t0 = time.perf_counter()
    m, alpha, beta, branch = params["m"], params["alpha"], params["beta"], params["branch"]
    a_min, a_max = params["a_min"], params["a_max"]
    loci, msgs, turning, zero_hopf = _loci(params, progress)
    delta = 1e-6 * params["tau_max"]
    if progress:
        progress(f"rotating-boundary: {len(loci)} locus branch(es), {n_envelope} lines a = const")

    def at(A):
        return boundary_at(loci, A, m, alpha, branch, delta)

    found = [(A, at(A)) for A in np.linspace(a_min, a_max, n_envelope)]
    specials, extra, box_jumps = [], [], []
    for i in view_switches([_key(b) for _, b in found]):
        (A0, b0), (A1, b1) = found[i], found[i + 1]
        what, value, ends = _switch(at, A0, A1, b0, b1, turning, params["tau_max"])
        extra += ends
        if what == "special":
            specials.append(value)
        elif what == "jump":
            box_jumps.append(value)
    allpts = sorted([f for f in found if f[1] is not None] + extra, key=lambda f: f[0])
    points = [_point(b, m, alpha, beta, delta, branch) for _, b in allpts]
    specials += [z for z in zero_hopf if a_min <= z["a"] <= a_max]
    missing = [float(A) for A, b in found if b is None]
    if missing:
        msgs.append(f"{len(missing)} line(s) a = const without an unstable region below tau_max "
                    f"(first a = {missing[0]:.6g})")
    info = {"seconds": time.perf_counter() - t0, "lines_without_boundary": missing,
            "other_jumps": box_jumps,
            "explanation": _explain(specials)}
    status = "ok" if points else "empty"
    return [points], specials, _segments(points), status, "; ".join(msgs), info


def _explain(specials) -> str:
    jumps = [s for s in specials if "jump" in s]
    zh = [s for s in specials if s["type"] == "zero-hopf" and not s.get("on_max_tau_line")]
    if not jumps:
        return "the maximum-tau line is continuous in the box"
    j = jumps[0]
    txt = (f"apparent discontinuity at a = {j['a']:.6g}: the {j['jump']['from']} locus, which "
           f"gives the largest unstable tau for smaller a, turns back there (turning point "
           f"tau = {j['tau']:.6g}); beyond it the largest unstable tau is on the {j['jump']['to']} "
           f"locus at tau = {j['jump']['tau_to']:.6g}, so the max-tau line jumps by "
           f"{j['jump']['tau_from'] - j['jump']['tau_to']:.3g}.")
    if zh:
        z = zh[0]
        txt += (f" The stability region's boundary itself is continuous: it follows the lower "
                f"branch of the turned-back locus to the zero-Hopf point a = {z['a']:.6g}, "
                f"tau = {z['tau']:.6g} where it meets the {z['with']} locus.")
    return txt
