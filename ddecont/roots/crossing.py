"""Imaginary-axis crossings of one-delay quasi-polynomials (the crossing polynomial).

For polynomials ``P, Q`` (coefficients highest degree first, complex allowed),
a real shift ``sigma`` and a delay ``tau > 0``::

    f(lam) = P(lam) + Q(lam) exp(-(lam + i sigma) tau).                 (1)

``sigma = 0`` is the ordinary one-delay equation; a first harmonic written in a
rotating frame has ``sigma != 0`` (the swarm's ring: ``sigma = sqrt(a/m)``).

Sign convention: ``omega`` is the imaginary part of the root itself,
``lam = i omega``, and may have either sign.  ``f`` has the root ``i omega`` for
some ``tau`` only if ``|exp(-i (omega + sigma) tau)| = 1 = |P/Q|``, i.e. ``omega``
is a real root of the *crossing polynomial*::

    W(omega) = |P(i omega)|^2 - |Q(i omega)|^2,                          (2)

a real polynomial independent of ``tau``; and then exactly on the delays::

    tau_k = (arg(-Q(i omega) / P(i omega)) + 2 pi k) / (omega + sigma),  (3)

the integers ``k`` with ``tau_k > 0`` (from ``exp(i (omega + sigma) tau) =
-Q/P``).  With real coefficients and ``sigma = 0``, ``W`` is even and ``-omega``
gives the conjugate root at the same delays: only ``omega > 0`` is returned.
With complex coefficients (or ``sigma != 0``) both signs are returned.  A root of
``W`` with ``omega + sigma = 0`` or ``Q(i omega) = 0`` does not depend on ``tau``
(a root for every delay or for none, e.g. a symmetry's neutral root) and is not
a crossing: it is left out.

Crossing direction: along the root ``lam(tau)`` through ``i omega`` at ``tau_k``,
implicit differentiation of (1) and ``Q E = -P`` (``E`` the exponential) give::

    dlam/dtau = -i (omega + sigma) / (P'/P - Q'/Q + tau),                (4)

and, because ``|P| = |Q|``, ``Re (dlam/dtau)^-1 = W'(omega) / (2 |P|^2 (omega +
sigma))``: ``sign Re dlam/dtau = sign(W'(omega) (omega + sigma))`` (Cooke and
van den Driessche's criterion, here with complex coefficients and a shift).
``direction = +1``: the root moves into ``Re lam > 0`` as ``tau`` increases.

Everything here works in floating point (``dps=None``) or in mpmath at ``dps``
digits; :func:`crossing_polynomial` also accepts sympy coefficients (for code
generation).  :func:`characteristic_hopf_points` builds ``P, Q, sigma`` from a
:class:`~ddecont.characteristic.CharacteristicFunction` with one delay.
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass

import numpy as np

__all__ = ["HopfCrossing", "crossing_polynomial", "crossing_frequencies", "real_roots_mp",
           "crossing_delays", "crossing_direction", "hopf_crossings", "stability_switches",
           "characteristic_hopf_points", "IMAG_TOL", "SHIFT_TOL"]

#: A root of ``W`` with ``|imag| <= IMAG_TOL * max(1, |root|)`` is real (float path).
IMAG_TOL = 1e-7
#: ``|omega + sigma| <= SHIFT_TOL * max(1, |sigma|)``: the root does not depend on ``tau``.
SHIFT_TOL = 1e-7


@dataclass(frozen=True)
class HopfCrossing:
    """A root ``lam = i omega`` of (1) at the delay ``tau`` (``tau_k`` of Eq. 3).

    Attributes
    ----------
    omega, tau : float or mpmath.mpf
    k : int
        The branch index of Eq. (3).
    dlam_dtau : complex or mpmath.mpc
        Eq. (4).
    direction : int
        ``sign Re dlam/dtau``: ``+1`` crossing into ``Re lam > 0`` as ``tau``
        grows, ``-1`` out of it, ``0`` not decided (``|Re| <= rtol |dlam/dtau|``).
    """

    omega: object
    tau: object
    k: int
    dlam_dtau: object
    direction: int


# ------------------------------------------------------------------ number kinds
def _kind(values) -> str:
    sp = sys.modules.get("sympy")
    if sp is not None and any(isinstance(v, sp.Basic) for v in values):
        return "sympy"
    mp = sys.modules.get("mpmath")
    if mp is not None and any(isinstance(v, (mp.mpf, mp.mpc)) for v in values):
        return "mp"
    return "float"


def _unit(kind):
    if kind == "sympy":
        import sympy as sp
        return sp.I
    return 1j


def _convert(v, kind):
    if kind == "float":
        return complex(v)
    if kind == "mp":
        import mpmath
        return mpmath.mpmathify(v)
    return v


def _conj(v, kind):
    if kind == "sympy":
        import sympy as sp
        return sp.conjugate(v)
    return v.conjugate()


def _real(v, kind):
    if kind == "sympy":
        import sympy as sp
        return sp.re(sp.expand(v))
    return v.real


def _on_axis(c, kind) -> list:
    """Coefficients, lowest power first, of ``P(i w)`` in ``w`` (``c`` highest first)."""
    i = _unit(kind)
    powers = (lambda x: x, lambda x: x * i, lambda x: -x, lambda x: -(x * i))
    return [powers[j % 4](x) for j, x in enumerate(reversed(c))]


def _modsq(A, n, kind):
    """Coefficients (lowest first, ``n`` of them) of ``|sum_j A_j w^j|^2`` for real ``w``, and a
    bound on their rounding errors' scale (``sum |A_j| |A_l|``; 0 for sympy)."""
    out, size = [0] * n, [0.0] * n
    for j, x in enumerate(A):
        for k, y in enumerate(A):
            out[j + k] = out[j + k] + x * _conj(y, kind)
            if kind != "sympy":
                size[j + k] += abs(x) * abs(y)
    return out, size


def crossing_polynomial(p, q) -> list:
    """Real coefficients, highest power first, of ``W(w) = |P(i w)|^2 - |Q(i w)|^2`` (Eq. 2).

    Parameters
    ----------
    p, q : sequence
        Coefficients of ``P`` and ``Q``, highest degree first: Python/numpy
        numbers (result: floats), mpmath numbers (result: ``mpf``) or sympy
        expressions (result: expressions; conjugation follows the symbols'
        assumptions, so declare real parameters as such).

    Leading coefficients that vanish -- exactly, or below their own rounding
    error ``8 eps sum |A_j| |A_l|`` in floating point / mpmath -- are dropped.
    Raises ``ValueError`` when ``W`` vanishes identically (``|P| = |Q|`` on the
    whole axis).
    """
    kind = _kind(list(p) + list(q))
    A = _on_axis([_convert(v, kind) for v in p], kind)
    B = _on_axis([_convert(v, kind) for v in q], kind)
    n = 2 * max(len(A), len(B)) - 1
    pa, sa = _modsq(A, n, kind)
    qb, sb = _modsq(B, n, kind)
    W = [_real(x - y, kind) for x, y in zip(pa, qb)]
    if kind == "mp":
        import mpmath
        eps = mpmath.mp.eps
    else:
        eps = np.finfo(float).eps
    while W and (W[-1] == 0 or (kind != "sympy" and abs(W[-1]) <= 8 * eps * (sa[len(W) - 1]
                                                                              + sb[len(W) - 1]))):
        W.pop()
    if not W:
        raise ValueError("the crossing polynomial |P(i w)|^2 - |Q(i w)|^2 vanishes identically")
    return W[::-1]


def _polyval(c, x):
    out = 0
    for v in c:
        out = out * x + v
    return out


def _polyder(c):
    d = len(c) - 1
    return [v * (d - j) for j, v in enumerate(c[:-1])]


def crossing_frequencies(w_coeffs, *, dps: int | None = None) -> list:
    """Real roots ``omega`` of the crossing polynomial (highest power first), ascending.

    Float (``dps=None``): ``numpy.roots``, a root counts as real when ``|Im| <=
    IMAG_TOL max(1, |root|)``.  mpmath (``dps`` digits):
    :func:`~ddecont.roots.polynomial.polyroots_mp`, real when ``|Im| < 10**(-dps/4)``,
    a cluster of roots closer than that (a split multiple root) given once,
    by its mean.
    """
    if dps is None:
        roots = np.roots(np.array([float(c) for c in w_coeffs]))
        return sorted(float(r.real) for r in roots
                      if abs(r.imag) <= IMAG_TOL * max(1.0, abs(r)))
    return [w for w, _ in real_roots_mp(w_coeffs, dps)]


def real_roots_mp(w_coeffs, dps: int, tol=None) -> list:
    """Real roots of a real polynomial in mpmath: ``[(omega, multiplicity)]``, ascending.

    ``tol`` (default ``10**(-dps/4)``) is both the bound on ``|Im|`` of a real
    root and the cluster radius (:func:`~ddecont.roots.polynomial.cluster_roots`).
    """
    import mpmath

    from .polynomial import cluster_roots, polyroots_mp

    tol = mpmath.mpf(10) ** (-mpmath.mpf(dps) / 4) if tol is None else tol
    roots = polyroots_mp(w_coeffs, dps)
    real = [mpmath.re(w) for w in roots if abs(mpmath.im(w)) < tol]
    return sorted(cluster_roots(real, tol), key=lambda e: e[0])


def crossing_delays(omega, p_val, q_val, tau_max, *, sigma=0.0, tau_min=1e-9) -> list:
    """Delays ``tau_k`` of Eq. (3) in ``(tau_min, tau_max]``: list of ``(k, tau)``, ascending.

    ``p_val = P(i omega)``, ``q_val = Q(i omega)`` (complex or mpmath; ``|P| = |Q|``
    assumed, i.e. ``omega`` a root of ``W``).  Empty when ``omega + sigma = 0``.
    """
    mp = _kind([p_val, q_val, omega]) == "mp"
    if mp:
        import mpmath
        z = -mpmath.mpmathify(p_val) / q_val
        phi, two_pi = mpmath.arg(z), 2 * mpmath.pi
    else:
        z = -complex(p_val) / complex(q_val)
        phi, two_pi = math.atan2(z.imag, z.real), 2 * math.pi
    nu = omega + sigma
    if nu == 0:
        return []
    # exp(-i nu tau) = z  =>  nu tau = -phi + 2 pi k
    base = -phi / nu
    step = two_pi / abs(nu)
    t = base % step
    out = []
    while t <= tau_max:
        if t > tau_min:
            out.append((int(round((nu * t + phi) / two_pi)), t))
        t += step
    return out


def crossing_direction(omega, tau, p, q, *, sigma=0.0, rtol=1e-10):
    """``(dlam/dtau, direction)`` at the root ``i omega`` of (1) at ``tau`` (Eq. 4).

    ``p, q`` coefficient sequences (highest first), float or mpmath;
    ``direction = sign Re dlam/dtau``, 0 when ``|Re| <= rtol |dlam/dtau|``.
    """
    kind = "mp" if _kind(list(p) + list(q) + [omega, tau]) == "mp" else "float"
    lam = _convert(omega, kind) * 1j
    P, Q = _polyval(p, lam), _polyval(q, lam)
    dP, dQ = _polyval(_polyder(list(p)), lam), _polyval(_polyder(list(q)), lam)
    d = -1j * (omega + sigma) / (dP / P - dQ / Q + tau)
    re = d.real
    return d, (0 if abs(re) <= rtol * abs(d) else (1 if re > 0 else -1))


def hopf_crossings(p, q, tau_max, *, sigma=0.0, tau_min=1e-9, dps: int | None = None) -> list:
    """Every root ``i omega`` of (1) with ``tau_min < tau <= tau_max``: :class:`HopfCrossing` list.

    Parameters
    ----------
    p, q : sequence of numbers
        Coefficients of ``P`` and ``Q``, highest degree first (complex allowed).
    tau_max : float
    sigma : float
        The shift of Eq. (1).
    dps : int or None
        ``None``: floating point; otherwise mpmath at ``dps`` digits (the
        coefficients are converted with ``mpmath.mpmathify``: pass strings or
        mpmath numbers to keep full precision).

    Returns
    -------
    list of HopfCrossing
        Sorted by ``tau`` (then ``omega``).  See the module docstring for the
        sign convention of ``omega`` and the frequencies left out.
    """
    ctx = _context(dps)
    with ctx:
        if dps is not None:
            import mpmath
            p = [mpmath.mpmathify(v) for v in p]
            q = [mpmath.mpmathify(v) for v in q]
            sigma, tau_max, tau_min = (mpmath.mpmathify(v) for v in (sigma, tau_max, tau_min))
            rtol = mpmath.mpf(10) ** (-mpmath.mpf(dps) / 2)
        else:
            p, q, rtol = [complex(v) for v in p], [complex(v) for v in q], 1e-10
        real = sigma == 0 and all(v.imag == 0 for v in list(p) + list(q))
        scale = max(abs(v) for v in q)
        out = []
        for w in crossing_frequencies(crossing_polynomial(p, q), dps=dps):
            if (real and w <= 0) or abs(w + sigma) <= SHIFT_TOL * max(1, abs(sigma)):
                continue
            Pv, Qv = _polyval(p, w * 1j), _polyval(q, w * 1j)
            if abs(Qv) <= 1e-12 * scale * max(1, abs(w)) ** (len(q) - 1):
                continue  # P = Q = 0 at i w: a root for every tau
            for k, t in crossing_delays(w, Pv, Qv, tau_max, sigma=sigma, tau_min=tau_min):
                d, s = crossing_direction(w, t, p, q, sigma=sigma, rtol=rtol)
                out.append(HopfCrossing(w, t, k, d, s))
    return sorted(out, key=lambda h: (h.tau, h.omega))


def _context(dps):
    if dps is None:
        import contextlib
        return contextlib.nullcontext()
    import mpmath
    return mpmath.workdps(int(dps) + 10)


def stability_switches(p, q, tau_max, *, sigma=0.0, dps: int | None = None) -> list:
    """Unstable-root count of (1) on the delay intervals of ``(0, tau_max]``.

    For a retarded equation (``deg Q < deg P``) the roots at ``tau -> 0+`` are
    those of the polynomial ``P + Q`` (certified count,
    :func:`~ddecont.roots.polynomial.count_polynomial_unstable`) plus roots coming
    from ``Re lam = -inf``; the count changes only at the crossings, by
    ``direction`` -- times 2 for real coefficients and ``sigma = 0`` (a
    conjugate pair) -- (Cooke and van den Driessche's stability switches).

    Returns
    -------
    list of (tau_lo, tau_hi, count)
        Consecutive intervals covering ``(0, tau_max]``; ``count`` holds on the
        open interval ``(tau_lo, tau_hi)``, a crossing sits at each inner end.

    Raises
    ------
    RootCountError
        When ``P + Q`` has a root on the axis or its count is not certified, or
        a crossing's direction is not decided (a tangency).
    ValueError
        When ``deg Q >= deg P`` (a neutral equation: roots near the axis come
        from infinity as ``tau`` leaves 0).
    """
    from ..errors import RootCountError
    from .polynomial import count_polynomial_unstable

    pc, qc = [complex(v) for v in p], [complex(v) for v in q]
    while pc and pc[0] == 0:
        pc.pop(0)
    while qc and qc[0] == 0:
        qc.pop(0)
    if len(qc) >= len(pc):
        raise ValueError("stability_switches needs deg Q < deg P (a retarded equation)")
    pq = list(pc)
    for j, v in enumerate(qc):
        pq[len(pc) - len(qc) + j] += v
    base = count_polynomial_unstable(np.array(pq), allow_on_axis=False).count
    pair = 2 if float(sigma) == 0 and all(v.imag == 0 for v in pc + qc) else 1
    out, lo, count = [], 0.0, base
    for h in hopf_crossings(p, q, tau_max, sigma=sigma, dps=dps):
        if h.direction == 0:
            raise RootCountError(f"crossing at omega={float(h.omega):.6g}, "
                                 f"tau={float(h.tau):.6g} has an undecided direction")
        t = float(h.tau)
        if t > lo:
            out.append((lo, t, count))
            lo = t
        count += pair * h.direction
    out.append((lo, float(tau_max), count))
    return out


from .one_delay import characteristic_hopf_points  # noqa: E402  (the model-free entry point)
