"""The ring's stability boundary (Fig. 1a blue) as :class:`~.curves.SwarmCurve` data.

See :mod:`.ring_curves` for the Hopf branches and the envelope.  Each envelope
point is a solution of the Hopf system (``f(i omega; a, tau) = 0``, Newton
with ``a`` fixed); ``omega`` is ``omega_c`` in the co-rotating frame and
``omega_lab = omega_c + sqrt(a/m)`` the centre-of-mass frequency (Fig. 2a).
Segments (between family switches) carry the unstable counts of the
first-harmonic function just below and above the curve
(:func:`ddecont.roots.count_unstable`).
"""

from __future__ import annotations

import math
import time

import numpy as np

from ...errors import DdecontError
from ...roots import count_unstable
from . import ring_curves as rc
from .characteristic import ring_first_harmonic

__all__ = ["ring_hopf_curve", "ring_count"]


def ring_count(a, tau, m=1.0, alpha=1.0, beta=1.0):
    """Unstable roots of the ring's first-harmonic function (None when the count fails)."""
    try:
        return int(count_unstable(ring_first_harmonic(), a=a, tau=tau, m=m, alpha=alpha,
                                  beta=beta).count)
    except DdecontError:
        return None


def ring_hopf_curve(params, n_envelope=101, progress=None):
    """``(branches, special_points, segments, status, message, info)`` for ``ring-hopf``."""
    t0 = time.perf_counter()
    m, alpha, beta = params["m"], params["alpha"], params["beta"]
    a_min, a_max, tau_max = params["a_min"], params["a_max"], params["tau_max"]
    system, brs, msgs = rc.ring_hopf_branches(a_min, a_max, tau_max, m, alpha, beta,
                                              progress=progress)
    grid = np.linspace(a_min, a_max, n_envelope)
    if progress:
        progress(f"ring-hopf: lower envelope of {len(brs)} Hopf branch(es) on {n_envelope} lines")
    pts, switches = rc.ring_envelope(system, brs, grid)
    if switches:  # add the switch points (both families meet there) and re-sort
        extra, _ = rc.ring_envelope(system, brs, [s["a"] for s in switches])
        pts = sorted(pts + extra, key=lambda p: p["a"])
    s = lambda a: math.sqrt(a / m)  # noqa: E731
    points = [{"a": float(p["a"]), "tau": float(p["tau"]), "omega": float(p["omega"]),
               "omega_lab": float(p["omega"] + s(p["a"])), "family": int(p["family"])}
              for p in pts]
    specials = [{"type": "double-hopf", "a": sw["a"], "tau": sw["tau"], "omegas": sw["omegas"],
                 "families": sw["families"], "residual": sw["residual"]} for sw in switches]
    # segments between switches, counts either side
    cuts = [0] + [i for i in range(1, len(points)) if points[i]["family"] != points[i - 1]["family"]]
    cuts.append(len(points) - 1)
    segments = []
    for i0, i1 in zip(cuts[:-1], cuts[1:]):
        if i1 <= i0:
            continue
        p = points[(i0 + i1) // 2]
        d = 1e-4 * max(1.0, p["tau"])
        below = ring_count(p["a"], p["tau"] - d, m, alpha, beta)
        above = ring_count(p["a"], p["tau"] + d, m, alpha, beta)
        segments.append({"branch": 0, "start": i0, "stop": i1, "family": p["family"],
                         "unstable_below": below, "unstable_above": above,
                         "stability_boundary": bool(below == 0 and (above or 0) > 0)})
    families = [[{"a": float(x[1]), "tau": float(x[2]), "omega": float(x[0])} for x in br.points]
                for br in brs]
    status = "ok" if points and all(br.status != "failed" for br in brs) else "failed"
    if not points:
        msgs.append("ring-hopf: no Hopf point found in the box")
    gaps = np.diff([p["a"] for p in points]) if len(points) > 1 else np.array([])
    missing = n_envelope + len(switches) - len(points)
    if missing > 0:
        msgs.append(f"ring-hopf: {missing} line(s) a = const without a Hopf point below tau_max")
    info = {"seconds": time.perf_counter() - t0, "hopf_families": families,
            "continuation_status": [br.status for br in brs],
            "max_gap_a": float(np.max(gaps)) if gaps.size else None}
    return [points], specials, segments, status, "; ".join(msgs), info
