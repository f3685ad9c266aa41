"""A Hopf point from a rough start ``(omega, p)`` of ``det Delta(lam; p) = 0``, in float (the
first stage of :func:`ddecont.models.normal_form.refine_hopf`, before its mpmath polish).

``Delta(lam; p) = lam I - A_0(p) - sum_k A_k(p) exp(-lam tau_k(p))`` is given by a callable
``matrices(p) -> (A, taus)`` that raises ``ValueError`` (or ``ArithmeticError``) where
``p`` is outside the problem's domain.

Which Hopf point a start lands on (the rule, stated once):

1. At ``p0``, Newton's method in ``lam`` on ``det Delta(lam) = 0`` from ``lam = i omega``
   (damped: the step is halved until ``|det Delta|`` decreases) gives a characteristic
   root ``lam_0``, in practice the root near ``i omega``.
2. That root is followed as a continuous function ``lam(p)`` of the free parameter and
   Newton's method solves ``Re lam(p) = 0`` (``Re lam'(p)`` by a finite difference of the
   followed root).  A step ``dp = -Re lam / Re lam'(p)`` is at most ``max(1, |p|)`` and is
   halved while ``p + dp`` is outside the domain (``matrices`` raises: for a model, a
   delay not positive, an equilibrium that cannot be found or where the right-hand side
   is not defined) or while the root found there is not the one followed (farther than a
   quarter of the predicted move from the tangent prediction ``lam + lam'(p) dp``).
3. The Hopf point is ``(|Im lam|, p)`` where ``Re lam`` vanishes.

So a start lands where *its* root (the one near ``i omega``) crosses the imaginary axis,
on the side of ``p0`` towards which ``Re lam`` goes to zero: usually the crossing of that
root nearest ``p0``, not necessarily the nearest Hopf point of all roots.  Where none is
reached -- ``Re lam`` does not change with ``p``, tends to zero only as ``p`` moves more
than ``FAR * max(1, |p0|)`` away (no crossing on that side), the root cannot be followed
further, or it crosses at ``lam = 0`` (a steady-state bifurcation) -- a
:class:`~ddecont.bifurcation.normal_form.NormalFormError` says so, naming the start, the
root followed and the last iterate.  A domain error at an iterate is never raised as if
it were the caller's input.
"""

from __future__ import annotations

import math

import numpy as np

from ._nf_arith import characteristic_matrix
from .normal_form import NormalFormError

__all__ = ["follow_to_hopf", "MAX_STEPS"]

#: Most Newton steps on ``Re lam(p) = 0`` before giving up.
MAX_STEPS = 60
#: ``Re lam`` counts as zero below ``ZERO_RTOL * max(1, |lam|)`` (the mpmath polish follows).
ZERO_RTOL = 1e-12
#: Newton on ``Re lam(p)`` gives up once ``|p - p_start| > FAR * max(1, |p_start|)``.
FAR = 100.0
_DOMAIN = (ValueError, ArithmeticError, np.linalg.LinAlgError)


class _Lost(Exception):
    """No root or no valid parameters at a trial point (the step is halved)."""


def _root(matrices, p, lam0):
    """The characteristic root Newton reaches from ``lam0`` at ``p``; :class:`_Lost` outside
    the domain or without convergence."""
    try:
        A, taus = matrices(p)
    except _DOMAIN as exc:
        raise _Lost(str(exc)) from None
    A = [np.asarray(a, dtype=complex) for a in A]
    taus = [float(t) for t in taus]
    with np.errstate(all="ignore"):
        lam = _damped_newton(A, taus, complex(lam0))
    if lam is None:
        raise _Lost(f"Newton's method in lam from {_c(complex(lam0))} finds no "
                    f"characteristic root")
    return lam


def _damped_newton(A, taus, lam, maxit=60):
    """A root of ``f = det Delta`` from ``lam``: the Newton step ``-f/f'`` (``f'/f =
    tr(Delta^-1 Delta')``, Jacobi's formula), halved until ``|f|`` decreases by the
    factor ``1 - s/4``; ``None`` without convergence."""
    def f_and_step(z):
        M = characteristic_matrix(A, taus, z, 0)
        try:
            t = complex(np.trace(np.linalg.solve(M, characteristic_matrix(A, taus, z, 1))))
        except np.linalg.LinAlgError:      # Delta(z) exactly singular: a root
            return 0.0, 0j
        return abs(complex(np.linalg.det(M))), (-1 / t if t != 0 else complex("nan"))

    fz, d = f_and_step(lam)
    for _ in range(maxit):
        if fz == 0 or abs(d) <= 1e-13 * max(1.0, abs(lam)):
            return lam + d
        if not (math.isfinite(fz) and math.isfinite(abs(d))):
            return None
        s = 1.0
        while True:
            fn, dn = f_and_step(lam + s * d)
            if math.isfinite(fn) and fn <= (1 - s / 4) * fz:
                break
            s /= 2
            if s < 1e-6:
                return None
        lam, fz, d = lam + s * d, fn, dn
    return None


def _c(z):
    return f"{z.real:.6g}{z.imag:+.6g}i"


def _fmt(p, lam):
    return f"{p:.10g}, lam = {_c(lam)}"


def follow_to_hopf(matrices, p0: float, omega: float, parameter: str = "p"):
    """``(p, omega, info)`` of the Hopf point the start ``(omega, p0)`` lands on (module
    docstring), in float.

    Parameters
    ----------
    matrices : callable
        ``matrices(p) -> (A, taus)``: ``A = [A_0, ..., A_m]`` (``n x n``) and the delays
        ``taus = [tau_1, ..., tau_m]`` at the free parameter ``p``; raises ``ValueError``
        or ``ArithmeticError`` outside the domain.
    p0 : float
        The start's parameter value (in the domain).
    omega : float
        Frequency guess, ``> 0``.
    parameter : str
        Name of ``p`` in messages.

    Returns
    -------
    tuple
        ``(p, omega, info)``: ``info`` has ``root_at_start`` (``[re, im]`` of ``lam_0``)
        and ``steps``.

    Raises
    ------
    NormalFormError
        No Hopf point reached: the message names the start, the root followed and the
        last iterate.
    """
    p0 = float(p0)
    where = f"no Hopf point found near omega = {omega:g}, {parameter} = {p0:g}"
    hint = f"; try another omega guess or another start {parameter}"
    try:
        lam = _root(matrices, p0, 1j * float(omega))
    except _Lost as exc:
        raise NormalFormError(f"{where}: {exc}{hint}") from None
    lam0, p = lam, p0

    def fail(why):
        return NormalFormError(f"{where}: {why}; the root followed from lam = {_c(lam0)}, "
                               f"last iterate {parameter} = {_fmt(p, lam)}{hint}")
    for it in range(MAX_STEPS + 1):
        if abs(lam.real) <= ZERO_RTOL * max(1.0, abs(lam)):
            break
        if it == MAX_STEPS:
            raise fail(f"Re lam did not reach 0 in {MAX_STEPS} steps")
        if abs(p - p0) > FAR * max(1.0, abs(p0)):
            raise fail(f"Re lam goes to 0 only as {parameter} moves far from the start "
                       f"(no crossing on this side)")
        try:
            p, lam = _step(matrices, parameter, p, lam)
        except _Lost as exc:
            raise fail(str(exc)) from None
    if abs(lam.imag) <= 1e-8 * max(1.0, abs(lam)):
        raise fail(f"the root crosses the imaginary axis at lam = 0 ({parameter} = {p:.10g}): "
                   f"a steady-state bifurcation, not a Hopf point")
    return p, abs(lam.imag), {"root_at_start": [lam0.real, lam0.imag], "steps": it}


def _step(matrices, parameter, p, lam):
    """One damped Newton step on ``Re lam(p) = 0`` (module docstring, rule 2)."""
    h = 1e-7 * max(1.0, abs(p))
    try:
        dl = (_root(matrices, p + h, lam) - lam) / h
    except _Lost:
        dl = (lam - _root(matrices, p - h, lam)) / h
    if not (math.isfinite(dl.real) and dl.real != 0):
        raise _Lost(f"Re lam does not change with {parameter} (d lam/d{parameter} = "
                    f"{dl:.3g})")
    dp = -lam.real / dl.real
    cap = max(1.0, abs(p))
    s = min(1.0, cap / abs(dp))
    last = "the step is not accepted"
    while s * abs(dp) > 1e-15 * max(1.0, abs(p)):
        pn, pred = p + s * dp, lam + s * dp * dl
        try:
            new = _root(matrices, pn, pred)
            if abs(new - pred) <= 0.25 * abs(pred - lam) + 1e-10 * max(1.0, abs(lam)):
                return pn, new
            last = f"the root at {parameter} = {pn:.6g} is not the one followed"
        except _Lost as exc:
            last = str(exc)
        s /= 2
    raise _Lost(f"the root cannot be followed further ({last})")
