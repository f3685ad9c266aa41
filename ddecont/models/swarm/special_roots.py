"""Roots on the imaginary axis and unstable counts near a special point (used by :mod:`.special_points`).

Rotating state (quartic, Eq. 11): all four roots by ``mpmath.polyroots``
(:func:`ddecont.roots.polynomial.polyroots_mp`) of the coefficients ``c4 .. c0``
(from :mod:`.conditions`) at ``dps`` digits with ``4 dps`` extra bits of
precision; roots closer than ``10**(-dps/4)`` are one cluster
(:func:`ddecont.roots.polynomial.cluster_roots`; a ``k``-fold root splits by
about ``10**(-dps/k)`` when the point is known to ``dps`` digits), the
cluster's mean is its value (the mean of a split root is as accurate as the
point), and its size is confirmed by :func:`ddecont.verify.root_multiplicity`
on the generated characteristic function.  A root is on the axis when
``|Re lam| < 10**(-dps/4)``.

Ring state (first harmonic ``f = P(lam) + Q(lam) exp(-lam tau) ...``): every
root ``i w`` on the axis solves ``|P(i w)|^2 = |Q(i w)|^2``, a real polynomial
in ``w`` (:func:`ddecont.roots.crossing.crossing_polynomial`); its real roots
(:func:`ddecont.roots.crossing.real_roots_mp`) are the complete list of
candidates, kept where ``|f(i w)|`` vanishes to the working accuracy.  The
neutral root ``-i sqrt(a/m)`` is reported with ``neutral: true`` (it is
divided out of every count).

Counts away from the point: the quartic's roots with ``Re lam > 0`` at
``(a, tau)`` with ``Omega`` re-solved from Eq. (8) (``mpmath.findroot`` from
the point's ``Omega``); the ring's with :func:`ddecont.roots.count_unstable`.
"""

from __future__ import annotations

import mpmath

from ...errors import DdecontError
from ...roots.crossing import crossing_polynomial, real_roots_mp
from ...roots.one_delay import split_one_delay
from ...roots.polynomial import cluster_roots, polyroots_mp
from ...verify import root_multiplicity
from .characteristic import ring_first_harmonic, rotating_nonhomogeneous
from .special_systems import rotating_eval

__all__ = ["quartic_roots_mp", "cluster_roots", "rotating_axis_roots", "ring_axis_roots",
           "rotating_count", "ring_count", "mp_str"]


def mp_str(x, digits):
    """Decimal string of the real ``x`` with ``digits`` significant digits (trailing zeros kept)."""
    with mpmath.workdps(int(digits) + 10):  # never round x to the ambient precision first
        return mpmath.nstr(mpmath.mpmathify(x), int(digits), strip_zeros=False)


def quartic_roots_mp(x, params, dps):
    """The four roots of Eq. (11) at ``x = (a, tau, Omega)`` (``params = (m, alpha)``), ``dps`` digits.

    :func:`ddecont.roots.polynomial.polyroots_mp` (its step limit grows with
    ``dps``: Durand-Kerner is linear on the double root of a zero-Hopf point).
    """
    return polyroots_mp(rotating_eval(("c4", "c3", "c2", "c1", "c0"), x, params), dps)


def _entry(z, k, taylor, digits, family, neutral=False):
    return {"re": mp_str(mpmath.re(z), digits), "im": mp_str(mpmath.im(z), digits),
            "multiplicity": int(k), "taylor_multiplicity": int(taylor.multiplicity),
            "family": family, "neutral": bool(neutral)}


def rotating_axis_roots(x, params, dps, digits):
    """Roots of the quartic on the imaginary axis at the point, with multiplicities.

    Returns ``(axis, others, ok)``: ``axis`` a list of entries ``{"re", "im",
    "multiplicity", "taylor_multiplicity", ...}``, ``others`` the off-axis roots
    (complex), ``ok`` whether every cluster's size equals its Taylor multiplicity.
    """
    a, tau, Om = x
    m, alpha = params
    tol = mpmath.mpf(10) ** (-dps / 4)
    cf = rotating_nonhomogeneous()
    kw = {"a": a, "tau": tau, "Omega": Om, "m": m, "alpha": alpha, "beta": 1}
    axis, others, ok = [], [], True
    for z, k in cluster_roots(quartic_roots_mp(x, params, dps), tol):
        if abs(mpmath.re(z)) < tol:
            mult = root_multiplicity(cf, z, dps, **kw)
            ok &= mult.multiplicity == k
            axis.append(_entry(z, k, mult, digits, "rotating/nonhomogeneous"))
        else:
            others += [z] * k
    axis.sort(key=lambda e: float(e["im"]))
    return axis, others, ok


def _ring_poly_coeffs(cf, a, tau, p):
    """Coefficients (highest first, real) of ``|P(i w)|^2 - |Q(i w)|^2`` in ``w``, mpmath.

    ``P, Q`` split off the generated function by the engine
    (:func:`ddecont.roots.one_delay.split_one_delay`, 10 digits above the working
    precision),
    ``W`` by :func:`ddecont.roots.crossing.crossing_polynomial`.
    """
    P, Q, _ = split_one_delay(cf, {"a": a, "m": p[0], "alpha": p[1], "beta": p[2]}, "tau",
                              dps=mpmath.mp.dps)
    return crossing_polynomial(P, Q)


def ring_axis_roots(a, tau, p, dps, digits):
    """Every root of the ring's first harmonic on the imaginary axis, with multiplicities.

    Returns ``(axis, ok)``; the neutral root is included with ``neutral: true``.
    """
    cf = ring_first_harmonic()
    kw = {"a": a, "tau": tau, "m": p[0], "alpha": p[1], "beta": p[2]}
    tol = mpmath.mpf(10) ** (-dps / 4)
    coeffs = _ring_poly_coeffs(cf, a, tau, p)
    s = mpmath.sqrt(a / p[0])
    axis, ok = [], True
    for w, k in real_roots_mp(coeffs, dps, tol):
        lam = mpmath.mpc(0, w)
        fval = abs(cf.mp(lam, **kw))
        fscale = max(1, abs(w)) ** 4 * max(1, a) ** 2
        if fval > mpmath.mpf(10) ** (-dps / 2) * fscale:
            continue  # |P| = |Q| but the phase does not match: not a root
        mult = root_multiplicity(cf, lam, dps, **kw)
        ok &= mult.multiplicity >= 1
        axis.append(_entry(lam, mult.multiplicity, mult, digits, "ring/first-harmonic",
                           neutral=abs(w + s) < tol * max(1, s)))
    axis.sort(key=lambda e: float(e["im"]))
    return axis, ok


def rotating_count(a, tau, Om_near, params, dps, branch=0):
    """``{"unstable", "Omega", "min_abs_re"}`` of the quartic at ``(a, tau)``; None if no state there."""
    m, alpha = params
    a, tau = mpmath.mpf(a), mpmath.mpf(tau)
    try:
        Om = mpmath.findroot(lambda o: rotating_eval(("eq8",), (a, tau, o), params)[0],
                             mpmath.mpf(Om_near))
    except (ValueError, ZeroDivisionError):
        return None
    x = (a, tau, Om)
    R2, = rotating_eval(("R2",), x, params)
    if R2 <= 0 or not 2 * mpmath.pi * branch < Om * tau < 2 * mpmath.pi * (branch + 1) \
            or abs(Om - Om_near) > 1e-3 * max(1, abs(Om_near)):
        return None
    roots = quartic_roots_mp(x, params, dps)
    tol = mpmath.mpf(10) ** (-dps / 4)
    res = [mpmath.re(r) for r in roots]
    return {"unstable": sum(1 for r in res if r > tol), "Omega": Om,
            "min_abs_re": min(abs(r) for r in res)}


def ring_count(a, tau, p):
    """Unstable roots of the ring's first harmonic (:func:`count_unstable`), None when it fails."""
    from ...roots import count_unstable
    try:
        r = count_unstable(ring_first_harmonic(), a=float(a), tau=float(tau), m=float(p[0]),
                           alpha=float(p[1]), beta=float(p[2]))
    except DdecontError:
        return None
    return {"unstable": int(r.count), "on_axis": len(r.on_axis)}
