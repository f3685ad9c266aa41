"""Codimension-two points and turning points of the swarm's curves, refined and verified in mpmath.

:func:`special_points` takes every special point that the continued curves
(:func:`~ddecont.models.swarm.curves.swarm_curve`: ``rotating-saddle-node``,
``rotating-double-hopf``, ``rotating-hopf``, ``ring-hopf``) report in the
region, plus the crossings and turning points of every ring Hopf family there,
and for each one

1. solves its defining system (:mod:`.special_systems`, the engine's
   :mod:`ddecont.bifurcation.codim2`) by Newton in mpmath at ``digits + 10``
   digits, rounds to ``digits`` significant digits and evaluates the residual
   there (at ``digits + 20`` digits): it must be below ``10**(5 - digits)``;
2. lists the roots on the imaginary axis (:mod:`.special_roots`) with
   multiplicities from high-precision Taylor coefficients and checks them
   against what the defining conditions imply (e.g. a zero-Hopf point
   ``c0 = c3 = 0``: ``lam = 0`` double, since ``c1 = kappa c3 = 0`` too, and
   ``+-i sqrt(c2)/m``, nothing else; :mod:`ddecont.bifurcation.axis_check`),
   with double precision argument-principle counts as a second opinion (for
   the rotating state the homogeneous family too);
3. counts unstable roots on each side (:mod:`ddecont.bifurcation.sides`): at
   offsets ``r`` along the normal of every curve through the point
   (``r = 1e-5 max(1, a)``; four sectors at a crossing of two curves).

A point failing any check is kept with ``verified: false`` and its reasons.
Rotating points: the non-homogeneous family (Eq. 11) of the primary branch (``Omega tau`` in
``(2 pi n, 2 pi (n + 1))``, ``n = branch``); ring points: the first harmonic (Eq. 6),
``omega`` in the co-rotating frame.
"""

from __future__ import annotations

import time

import mpmath
import numpy as np

from ..._validation import check_params
from ...bifurcation.axis_check import compare_axis_roots, count_second_opinion
from ...bifurcation.mp_refine import dedupe, refine
from ...bifurcation.sides import curve_normal, side_counts
from ...roots.polynomial import cluster_roots
from . import special_roots as sr
from . import special_systems as ss
from .characteristic import ring_first_harmonic, rotating_homogeneous, rotating_nonhomogeneous
from .diagram import DEFAULT_RANGE
from .special_result import SpecialPoints

__all__ = ["SpecialPoints", "special_points", "LOCUS_CONDITION"]

#: The condition ``h`` of each rotating locus ``{Eq. 8, h = 0}``.
LOCUS_CONDITION = {"rotating-saddle-node": "c0", "rotating-double-hopf": "c3",
                   "rotating-hopf": "hopf"}
_CURVE_OF = {v: k for k, v in LOCUS_CONDITION.items()}
_ORDER = ("c0", "c3", "hopf", "disc", "c2")
OFFSET = 1e-5


def _vanishing_condition(h, s, p):
    """The condition other than ``h`` that vanishes at the reported point ``s``: the
    smallest distance estimate ``|c| / |grad c|`` among :data:`_ORDER`, if below
    ``1e-6 max(1, a)`` (else None).  Evaluated, not read from the point's text."""
    x = [mpmath.mpf(s[k]) for k in ("a", "tau", "Omega")]
    par = (mpmath.mpf(p["m"]), mpmath.mpf(p["alpha"]))
    best, dist = None, mpmath.inf
    for c in _ORDER:
        if c == h:
            continue
        g = mpmath.norm(ss.rotating_grad(c, x, par))
        v, = ss.rotating_eval((c,), x, par)
        e = abs(v) / g if g else mpmath.inf
        if e < dist:
            best, dist = c, e
    return best if dist < 1e-6 * max(1.0, abs(s["a"])) else None


def _rotating_spec(kind, s, p):
    """``(spec, type)`` of a special point reported on a rotating locus, or None.

    The second condition of a zero-Hopf or type-change point is the locus it
    meets (``with``, a curve kind), else the condition that vanishes there."""
    h = LOCUS_CONDITION[kind]
    if s["type"] == "turning-point":
        return ("turning", h), "turning-point"
    if s["type"] not in ("zero-hopf", "type-change"):
        return None
    other = LOCUS_CONDITION.get(s.get("with"))
    if other is None and s["type"] == "type-change":
        other = _vanishing_condition(h, s, p)
    if other is None or other == h:
        return None
    pair = tuple(sorted((h, other), key=_ORDER.index))
    return ("crossing",) + pair, s["type"]


def _rotating_candidates(p, progress):
    from .curves import swarm_curve
    out, msgs = [], []
    for kind in LOCUS_CONDITION:
        c = swarm_curve(kind, p["a_min"], p["a_max"], m=p["m"], alpha=p["alpha"], beta=p["beta"],
                        tau_max=p["tau_max"], branch=p["branch"], progress=progress)
        if c.message:
            msgs.append(c.message)
        for s in c.special_points:
            got = _rotating_spec(kind, s, p)
            if got is None:
                msgs.append(f"{kind}: special point {s['type']} at a={s['a']:.6g} has no "
                            f"defining system here; skipped")
                continue
            spec, typ = got
            curves = [_CURVE_OF[h] for h in spec[1:] if h in _CURVE_OF]
            out.append({"state": "rotating", "spec": spec, "type": typ, "curves": curves,
                        "guess": [s["a"], s["tau"], s["Omega"]], "reported_on": [kind]})
    return out, msgs


def _ring_candidates(p, progress):
    from ...bifurcation import intersect_polylines
    from .curves import swarm_curve
    c = swarm_curve("ring-hopf", p["a_min"], p["a_max"], m=p["m"], alpha=p["alpha"],
                    beta=p["beta"], tau_max=p["tau_max"], progress=progress)
    out = []
    for s in c.special_points:
        if s["type"] == "double-hopf":
            out.append({"state": "ring", "spec": ("ring-double-hopf",), "type": "double-hopf",
                        "curves": ["ring-hopf"], "on_envelope": True,
                        "families": list(s.get("families", [])),
                        "guess": [s["a"], s["tau"]] + list(s["omegas"]), "reported_on": ["ring-hopf"]})
    fams = c.info.get("hopf_families", [])
    arrs = [np.array([[q["a"], q["tau"], q["omega"]] for q in f]) for f in fams]
    for i, A in enumerate(arrs):
        if len(A) > 2:  # turning points in a: sign changes of the a-increments
            da = np.diff(A[:, 0])
            for j in np.nonzero(np.sign(da[:-1]) * np.sign(da[1:]) < 0)[0]:
                q = A[j + 1]
                out.append({"state": "ring", "spec": ("ring-turning",), "type": "turning-point",
                            "curves": ["ring-hopf"], "families": [i], "on_envelope": False,
                            "guess": [q[0], q[1], q[2]], "reported_on": ["ring-hopf families"]})
        for k in range(i + 1, len(arrs)):
            B = arrs[k]
            for i0, j0, u, v, _ in intersect_polylines(A[:, :2], B[:, :2]):
                x1 = (1 - u) * A[i0] + u * A[i0 + 1]
                x2 = (1 - v) * B[j0] + v * B[j0 + 1]
                out.append({"state": "ring", "spec": ("ring-double-hopf",), "type": "double-hopf",
                            "curves": ["ring-hopf"], "families": [i, k], "on_envelope": False,
                            "guess": [0.5 * (x1[0] + x2[0]), 0.5 * (x1[1] + x2[1]), x1[2], x2[2]],
                            "reported_on": ["ring-hopf families"]})
    return out, [c.message] if c.message else []


def _system(spec):
    if spec[0] == "turning":
        return ss.rotating_turning_system(spec[1])
    if spec[0] == "crossing":
        return ss.rotating_crossing_system(spec[1], spec[2])
    if spec[0] == "ring-double-hopf":
        return ss.ring_double_hopf_system(ring_first_harmonic())
    return ss.ring_turning_system(ring_first_harmonic())


def _mp_params(cand, p):
    m, al, be = (mpmath.mpf(str(p[k])) for k in ("m", "alpha", "beta"))
    return (m, al) if cand["state"] == "rotating" else (m, al, be)


def _solve(cand, p, digits):
    """The engine's :func:`~ddecont.bifurcation.codim2.refine` (Newton at ``digits + 10``,
    rounded to ``digits``); returns ``(system, newton, x_rounded, residual)``."""
    system = _system(cand["spec"])
    with mpmath.workdps(digits + 20):
        par = _mp_params(cand, p)
        r = refine(system, cand["guess"], par if cand["state"] == "rotating"
                   else ss.ring_params(par), digits)
    return system, r.newton, r.rounded, r.residual


def _expected_rotating(spec, x, par, tol):
    """Axis roots the defining conditions imply: list of ``(lam, multiplicity)``."""
    conds = set(spec[1:])
    c4, c2, c1, c0, kap = ss.rotating_eval(("c4", "c2", "c1", "c0", "kappa"), x, par)
    roots = []
    if "c3" in conds:  # c3 = c1 = 0: m^2 lam^4 + c2 lam^2 + c0, lam = i w, W = w^2
        sq = mpmath.sqrt(mpmath.mpc(c2 ** 2 - 4 * c4 * c0))  # closed form: a double root
        Ws = cluster_roots([(c2 + sq) / (2 * c4), (c2 - sq) / (2 * c4)], tol)  # at 1:1 too
        for W, k in Ws:
            if abs(mpmath.im(W)) < tol and mpmath.re(W) > -tol:
                if abs(W) < tol:
                    roots.append((mpmath.mpc(0), 2 * k))
                else:
                    w = mpmath.sqrt(mpmath.re(W))
                    roots += [(mpmath.mpc(0, w), k), (mpmath.mpc(0, -w), k)]
        return roots
    if "c0" in conds:
        roots.append((mpmath.mpc(0), 2 if abs(c1) < tol else 1))
    if "hopf" in conds:
        w = mpmath.sqrt(kap)
        roots += [(mpmath.mpc(0, w), 1), (mpmath.mpc(0, -w), 1)]
    return roots


def _rotating_sides(cand, x, par, digits, branch):
    normals = {}
    for h in cand["spec"][1:]:
        if h in _CURVE_OF:
            normals[_CURVE_OF[h]] = curve_normal(*(float(t) for t in ss.rotating_tangent(h, x, par)))

    def count(da, dt):
        return sr.rotating_count(x[0] + da, x[1] + dt, x[2], par, digits, branch)
    return normals, side_counts(normals, OFFSET * max(1.0, abs(float(x[0]))), count,
                                ("da", "dtau"))


def _ring_sides(cand, x, par):
    a, tau = x[0], x[1]
    normals = {}
    fam = cand.get("families", [])
    for j, w in enumerate(x[2:]):
        t = ss.ring_tangent(ring_first_harmonic(), w, a, tau, par)
        normals[f"ring-hopf family {fam[j] if j < len(fam) else j}"] = curve_normal(
            *(float(v) for v in t))

    def count(da, dt):
        return sr.ring_count(float(a) + da, float(tau) + dt, par)
    return normals, side_counts(normals, OFFSET * max(1.0, abs(float(a))), count,
                                ("da", "dtau"))


def _refine(cand, p, digits):
    with mpmath.workdps(digits + 10):
        return _refine_at(cand, p, digits)


def _rotating_checks(cand, x, p, par, digits, tol, pt, reasons):
    """Rotating point: ``Omega``, ``R2``, branch, axis roots, second opinions, sides."""
    pt["Omega"] = sr.mp_str(x[2], digits)
    R2, = ss.rotating_eval(("R2",), x, par)
    pt["R2"] = sr.mp_str(R2 / mpmath.mpf(str(p["beta"])), digits)
    if not R2 > 0:
        reasons.append("no rotating state here (R^2 <= 0)")
    if not 2 * mpmath.pi * p["branch"] < x[2] * x[1] < 2 * mpmath.pi * (p["branch"] + 1):
        reasons.append("Omega tau outside the branch")
    axis, others, ok = sr.rotating_axis_roots(x, par, digits, digits)
    expected = _expected_rotating(cand["spec"], x, par, tol)
    kw = {"a": float(x[0]), "tau": float(x[1]), "Omega": float(x[2]), "m": p["m"],
          "alpha": p["alpha"], "beta": p["beta"]}
    checks = [count_second_opinion(rotating_nonhomogeneous(), kw, axis),
              count_second_opinion(rotating_homogeneous(), kw, [])]
    normals, sides = _rotating_sides(cand, x, par, digits, p["branch"])
    pt["zero_root_multiplicity"] = sum(
        e["multiplicity"] for e in axis
        if abs(mpmath.mpc(mpmath.mpf(e["re"]), mpmath.mpf(e["im"]))) < tol)
    return axis, ok, expected, checks, normals, sides


def _ring_checks(cand, x, p, par, digits, tol, pt, reasons):
    """Ring point: frequencies (co-rotating and lab frame), axis roots, second opinion, sides."""
    a, tau = x[0], x[1]
    if cand["spec"][0] == "ring-double-hopf":
        pt["omegas"] = [sr.mp_str(w, digits) for w in x[2:]]
        pt["omegas_lab"] = [sr.mp_str(w + mpmath.sqrt(a / par[0]), digits) for w in x[2:]]
        if abs(x[2] - x[3]) < tol:
            reasons.append("omega1 = omega2: the same Hopf pair twice")
    else:
        pt["omega"] = sr.mp_str(x[2], digits)
    pt["families"] = cand.get("families", [])
    pt["on_envelope"] = bool(cand.get("on_envelope", False))
    axis, ok = sr.ring_axis_roots(a, tau, par, digits, digits)
    expected = [(mpmath.mpc(0, w), 1) for w in x[2:]]
    kw = {"a": float(a), "tau": float(tau), "m": p["m"], "alpha": p["alpha"], "beta": p["beta"]}
    checks = [count_second_opinion(ring_first_harmonic(), kw, axis)]
    normals, sides = _ring_sides(cand, x, par)
    return axis, ok, expected, checks, normals, sides


def _refine_at(cand, p, digits):
    t0 = time.perf_counter()
    system, nr, xr, res = _solve(cand, p, digits)
    reasons = []
    if not nr.converged:
        reasons.append(f"Newton did not converge: {nr.message} (residual {mpmath.nstr(nr.residual, 3)})")
    target = mpmath.mpf(10) ** (5 - digits)
    if not res < target:
        reasons.append(f"residual {mpmath.nstr(res, 3)} not below 1e{5 - digits}")
    moved = max(abs(float(v) - g) for v, g in zip(nr.x, cand["guess"]))
    if moved > 1e-3 * max(1.0, max(abs(g) for g in cand["guess"])):
        reasons.append(f"refined point moved {moved:.3g} from the curve's estimate")
    a, tau = nr.x[0], nr.x[1]
    outside = not (p["a_min"] <= a <= p["a_max"] and 0 < tau <= p["tau_max"])
    if outside:
        reasons.append("refined point lies outside the region")
    pt = {"type": cand["type"], "curve": cand["curves"][0], "curves": cand["curves"],
          "state": cand["state"], "conditions": list(system.equations),
          "a": sr.mp_str(a, digits), "tau": sr.mp_str(tau, digits)}
    tol = mpmath.mpf(10) ** (-digits / 4)
    if not nr.converged or outside:
        pt.update({"residual": float(res), "newton_iterations": nr.iterations, "verified": False,
                   "reasons": reasons + ["axis roots and side counts not computed"],
                   "axis_roots": [], "axis_check": [], "normals": {}, "unstable_sides": [],
                   "reported_on": cand["reported_on"], "seconds": time.perf_counter() - t0})
        return pt
    with mpmath.workdps(digits + 10):
        par = _mp_params(cand, p)
        checks_of = _rotating_checks if cand["state"] == "rotating" else _ring_checks
        axis, ok, expected, checks, normals, sides = checks_of(cand, nr.x, p, par, digits, tol,
                                                              pt, reasons)
    if not ok:
        reasons.append("cluster sizes and Taylor multiplicities of the axis roots disagree")
    reasons += compare_axis_roots(axis, expected, tol)
    for c in checks:
        if c.get("agrees") is False:
            reasons.append(f"count_unstable ({c['family']}) sees other roots on the axis")
    pt.update({"residual": float(res), "newton_iterations": nr.iterations,
               "verified": not reasons, "reasons": reasons, "axis_roots": axis,
               "axis_check": checks, "normals": {k: list(v) for k, v in normals.items()},
               "unstable_sides": sides, "reported_on": cand["reported_on"],
               "seconds": time.perf_counter() - t0})
    return pt


def _merge(cands, tol=1e-6):
    """Merge candidates with the same defining system and nearby guesses."""
    out = []
    for c in cands:
        for o in out:
            if o["spec"] == c["spec"] and max(abs(u - v) for u, v in zip(o["guess"][:2], c["guess"][:2])) < tol:
                o["reported_on"] = sorted(set(o["reported_on"] + c["reported_on"]))
                o["on_envelope"] = o.get("on_envelope", False) or c.get("on_envelope", False)
                break
        else:
            out.append(dict(c))
    return out


def _join(kept, q):
    kept["reported_on"] = sorted(set(kept["reported_on"] + q["reported_on"]))
    if q.get("on_envelope"):
        kept["on_envelope"] = True
        kept["families"] = q.get("families", kept.get("families"))


def _dedupe(points, digits):
    """Drop refined points that coincide (same type and state, a, tau to ``digits - 5`` digits)."""
    return dedupe(points, digits, ("a", "tau"), lambda o, q: o["type"] == q["type"]
                  and o["state"] == q["state"], _join)


def special_points(m=1.0, alpha=1.0, beta=1.0, a_min=DEFAULT_RANGE["a_min"],
                   a_max=DEFAULT_RANGE["a_max"], tau_max=DEFAULT_RANGE["tau_max"], *, digits=30,
                   branch=0, progress=None) -> SpecialPoints:
    """Every codimension-two point and curve turning point in the region, to ``digits`` digits.

    Parameters
    ----------
    m, alpha, beta : float
        Model parameters of Eq. (1).
    a_min, a_max, tau_max : float
        The region ``a_min <= a <= a_max``, ``0 < tau <= tau_max`` (default:
        the diagram's, :data:`~ddecont.models.swarm.diagram.DEFAULT_RANGE`).
    digits : int
        Significant digits of the results (15 to 500).
    branch : int
        Rotating-state branch.
    progress : callable, optional

    Returns
    -------
    SpecialPoints

    Raises
    ------
    ValueError
        Bad parameters (the message names the parameter).
    """
    p = check_params(m=m, alpha=alpha, beta=beta, a_min=a_min, a_max=a_max, tau_max=tau_max)
    if not p["a_min"] < p["a_max"]:
        raise ValueError(f"parameter 'a_min' must be smaller than a_max, got a_min={a_min!r}, "
                         f"a_max={a_max!r}")
    if isinstance(digits, bool) or not isinstance(digits, (int, np.integer)) \
            or not 15 <= digits <= 500:
        raise ValueError(f"parameter 'digits' must be an integer from 15 to 500, got {digits!r}")
    if isinstance(branch, bool) or int(branch) != branch or branch < 0:
        raise ValueError(f"parameter 'branch' must be a non-negative integer, got {branch!r}")
    p["branch"] = int(branch)
    digits = int(digits)
    t0 = time.perf_counter()
    rot, msgs1 = _rotating_candidates(p, progress)
    ring, msgs2 = _ring_candidates(p, progress)
    t1 = time.perf_counter()
    cands = _merge(rot) + _merge(ring)
    points = []
    for c in cands:
        if progress:
            progress(f"refining {c['type']} on {c['curves'][0]} near a={c['guess'][0]:.6g}")
        points.append(_refine(c, p, digits))
    points = _dedupe(points, digits)
    points.sort(key=lambda q: (q["state"] != "rotating", float(q["a"])))
    info = {"seconds_curves": t1 - t0, "seconds_refine": time.perf_counter() - t1,
            "messages": [s for s in msgs1 + msgs2 if s], "offset": OFFSET,
            "axis_tolerance": f"1e-{digits / 4:g}"}
    return SpecialPoints(points, p, digits, info)
