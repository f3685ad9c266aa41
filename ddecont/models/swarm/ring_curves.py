"""Hopf curves of the ring state (Eq. 6, first harmonic) in the ``(a, tau)`` plane.

The first-harmonic function (Eq. 6 times its denominators, generated in
:mod:`.characteristic`) has the form::

    f(lam) = P(lam) + Q(lam) exp(-lam tau) exp(-i s tau),   s = sqrt(a/m),

with polynomials ``P, Q`` of complex coefficients (split off the generated
expression, not retyped).  A Hopf point ``f(i omega) = 0`` (``omega`` in the
co-rotating frame, either sign; the lab-frame centre-of-mass frequency is
``omega + s``) needs ``|P(i omega)| = |Q(i omega)|`` -- a real polynomial
in ``omega`` independent of ``tau`` -- and then::

    tau_k = (-arg(-P/Q) + 2 pi k) / (omega + s),   k integer, tau_k > 0.

This gives *all* Hopf points on a line ``a = const`` (the neutral root
``omega = -s`` excluded), used as starts for the continuation of the Hopf
system ``(omega, a, tau)`` (:func:`ddecont.bifurcation.hopf_system`).  Every
branch entering the box is continued; the stability boundary (Fig. 1a blue)
is the lower envelope, evaluated on lines ``a = const`` by Newton on the
system with ``a`` fixed, and where the lowest branch changes the two
branches' crossing is solved as a double-Hopf point (4 x 4 system).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import sympy as sp

from ...bifurcation import double_hopf_system, hopf_system, intersect_polylines
from ...bifurcation.envelope import deciding_view, refined_crossings, view_switches
from ...bifurcation.start import box_lines, continue_from_starts
from ...continuation import ContinuationParameters, Event
from ...errors import ContinuationError
from .characteristic import ring_first_harmonic

__all__ = ["ring_pq", "ring_hopf_points_at", "ring_hopf_branches", "ring_envelope"]


@lru_cache(maxsize=None)
def ring_pq():
    """``(P, Q, W)``: lambdified ``P(lam), Q(lam)`` and the coefficients of ``|P(i w)|^2 - |Q(i w)|^2``.

    ``P(lam, a, m, alpha)``, ``Q(lam, a, m, alpha)``;
    ``W(a, m, alpha)`` -> coefficient list (highest power first) in ``omega``.
    The generated code goes through the derivation cache (no symbolic work when warm).
    """
    from .characteristic import cached_functions

    n = _ring_pq_count()
    expected = {"P": 4, "Q": 4, **{f"W_{i}": 3 for i in range(n)}}
    fns = cached_functions("ring/first-harmonic/pq", expected, lambda: _ring_pq_source(n))
    W = [fns[f"W_{i}"] for i in range(n)]
    return fns["P"], fns["Q"], lambda *x: [w(*x) for w in W]


@lru_cache(maxsize=None)
def _ring_pq_count() -> int:
    """Number of coefficients of ``|P(i w)|^2 - |Q(i w)|^2`` in ``w`` (cached with the code)."""
    from .characteristic import load_cached, store_cached

    rec = load_cached("ring/first-harmonic/pq-count")
    if rec is not None and type(rec.get("n")) is int and 1 <= rec["n"] <= 100:
        return rec["n"]
    n = len(_ring_pq_exprs()[4])
    store_cached("ring/first-harmonic/pq-count", {"n": n, "symbols": []})
    return n


def _ring_pq_source(n: int) -> str:
    from ...symbolic.codegen import numpy_source

    pq_args, w_args, P, Q, coeffs = _ring_pq_exprs()
    if len(coeffs) != n:
        raise RuntimeError("ring P/Q coefficient count changed")
    table = {"P": (pq_args, P, False), "Q": (pq_args, Q, False)}
    table.update({f"W_{i}": (w_args, c, False) for i, c in enumerate(coeffs)})
    return numpy_source(table)


@lru_cache(maxsize=None)
def _ring_pq_exprs():
    """``(P/Q arguments, W arguments, P, Q, W coefficients)`` in sympy (see :func:`ring_pq`).

    ``P, Q`` and the shift ``sqrt(a/m)`` from the engine's split of the generated
    function (:func:`ddecont.roots.one_delay.split_symbolic`), ``W`` from
    :func:`ddecont.roots.crossing.crossing_polynomial` with positive parameters.
    """
    from ...roots.crossing import crossing_polynomial
    from ...roots.one_delay import split_symbolic

    cf = ring_first_harmonic()
    split = split_symbolic(cf, "tau")
    lam = cf.lam
    a, m, alpha = (next((x for x in cf.expr.free_symbols if x.name == n), sp.Symbol(n))
                   for n in ("a", "m", "alpha"))
    ap, mp_, alp = sp.symbols("a m alpha", positive=True)
    pos = {a: ap, m: mp_, alpha: alp}
    if set(split.names) - {"a", "m", "alpha", "beta"} or \
            sp.simplify((split.sigma - sp.sqrt(a / m)).subs(pos)) != 0:  # pragma: no cover
        raise RuntimeError("ring first-harmonic function is not P + Q exp(-(lam + i sqrt(a/m)) tau)")
    P, Q = (sp.expand(sp.Poly(c, lam).as_expr()) for c in (split.p, split.q))
    coeffs = [sp.expand(sp.simplify(c)) for c in
              crossing_polynomial([c.subs(pos) for c in split.p], [c.subs(pos) for c in split.q])]
    return (lam, a, m, alpha), (ap, mp_, alp), P, Q, coeffs


def ring_hopf_points_at(a, tau_max, m=1.0, alpha=1.0) -> list:
    """All Hopf points ``(omega, tau)`` with ``0 < tau <= tau_max`` on the line ``a``, tau ascending.

    The real roots of ``W`` (:func:`ddecont.roots.crossing.crossing_frequencies`)
    but the neutral ``omega = -sqrt(a/m)``, each on its delays ``tau_k``
    (:func:`ddecont.roots.crossing.crossing_delays`, shift ``sqrt(a/m)``).
    """
    from ...roots.crossing import SHIFT_TOL, crossing_delays, crossing_frequencies

    Pf, Qf, Wf = ring_pq()
    s = math.sqrt(a / m)
    out = []
    for w in crossing_frequencies([complex(c).real for c in Wf(a, m, alpha)]):
        if abs(w + s) < SHIFT_TOL * max(1.0, s):
            continue  # the neutral root -i sqrt(a/m)
        pv, qv = complex(Pf(1j * w, a, m, alpha)), complex(Qf(1j * w, a, m, alpha))
        out += [(w, t) for _, t in crossing_delays(w, pv, qv, tau_max, sigma=s)]
    return sorted(out, key=lambda p: p[1])


def ring_hopf_branches(a_min, a_max, tau_max, m=1.0, alpha=1.0, beta=1.0, n_lines=13,
                       progress=None):
    """Continue every ring Hopf branch met on ``n_lines`` lines ``a = const``.

    The starts are all Hopf points on each line (:func:`ring_hopf_points_at`); the engine's
    :func:`~ddecont.bifurcation.start.continue_from_starts` continues each one that is not on a
    branch found before (``|d tau| < 2e-3``, ``|d omega| < 2e-2`` on the start's line).

    Returns ``(system, branches, messages)``; branches in ``(omega, a, tau)``.
    """
    cf = ring_first_harmonic()
    system = hopf_system(cf, "a", "tau", {"m": m, "alpha": alpha, "beta": beta})
    span = a_max - a_min
    params = ContinuationParameters(h_initial=span / 400, h_max=span / 80, h_min=1e-9,
                                    max_steps=4000, tol_residual=1e-9, tol_step=1e-12,
                                    max_angle=0.2)
    bounds = {"a": (a_min, a_max), "tau": (0.0, tau_max)}
    events = [Event("turning-point", lambda x, t: t[1], uses_tangent=True)]
    starts = [(w, A, t) for A in box_lines(a_min, a_max, n_lines)
              for w, t in ring_hopf_points_at(A, tau_max * (1 - 1e-9), m, alpha)]
    say = (lambda s: progress(f"ring-hopf: {s}")) if progress else None
    branches, messages = continue_from_starts(
        system, starts, line=1, tol=(10 * _COVER_TOL, 0.0, _COVER_TOL),
        describe=lambda x: f"a={x[1]:.6g}, tau={x[2]:.6g}", progress=say, params=params,
        events=events, bounds=bounds)
    return system, branches, messages


#: A start within this ``tau`` of a continued branch on its line is that branch.
_COVER_TOL = 2e-3


def ring_envelope(system, branches, a_grid):
    """Lower envelope: per ``a`` the lowest-tau Hopf point over all branches.

    The engine's stability-deciding view (:func:`~ddecont.bifurcation.envelope.deciding_view`)
    of the branches, each crossing of a line ``a = A`` refined by Newton with ``a`` fixed.
    Returns ``(points, double_hopf)``: ``points`` a list of dicts ``{omega, a, tau, family}``
    (``family`` = branch index), and the double-Hopf points where the lowest family switches
    (the two families' polylines crossed in ``(a, tau)``, solved on the 4 x 4 system).
    """
    def crossings(br, A):
        return refined_crossings(system, br.points, "a", A, ordinate="tau", max_shift=0.05)

    view = deciding_view(branches, a_grid, crossings, system.index("tau"), how="min")
    pts = [dict(zip(system.unknowns, x), family=k) for _, k, x in view if k is not None]
    switches = []
    dh = double_hopf_system(system)
    for n in view_switches([p["family"] for p in pts]):
        p, q = pts[n], pts[n + 1]
        b1, b2 = branches[p["family"]], branches[q["family"]]
        for i, j, u, v, _ in intersect_polylines(b1.points[:, 1:3], b2.points[:, 1:3]):
            x1 = (1 - u) * b1.points[i] + u * b1.points[i + 1]
            x2 = (1 - v) * b2.points[j] + v * b2.points[j + 1]
            if not min(p["a"], q["a"]) - 1e-12 <= x1[1] <= max(p["a"], q["a"]) + 1e-12:
                continue
            guess = {"omega1": x1[0], "omega2": x2[0], "a": 0.5 * (x1[1] + x2[1]),
                     "tau": 0.5 * (x1[2] + x2[2])}
            try:
                x = dh.solve(guess)
            except ContinuationError:
                continue
            vals = dict(zip(dh.unknowns, x))
            switches.append({"a": vals["a"], "tau": vals["tau"],
                             "omegas": [vals["omega1"], vals["omega2"]],
                             "families": [p["family"], q["family"]],
                             "residual": float(np.max(np.abs(dh.residual(x))))})
    return pts, switches
