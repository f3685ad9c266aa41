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
3. Where those steps only drive ``Re lam`` to zero as ``p`` runs off (``|p - p0| >
   FAR * max(1, |p0|)``: no crossing on that side), the root is followed from ``p0`` the
   other way (steps growing by 1.5, halved where not accepted as in 2) to the first step
   across which ``Re lam`` changes sign, and Newton resumes there.
4. The Hopf point is ``(|Im lam|, p)`` where ``Re lam`` vanishes.

So a start lands where *its* root (the one near ``i omega``) crosses the imaginary axis:
on the side of ``p0`` towards which ``Re lam`` heads, else the nearest crossing on the
other side.  That is usually the crossing of that root nearest ``p0``, not necessarily the
nearest Hopf point of all roots (``info["side"]`` says which side: ``"Newton"`` or
``"other"``).  Where none is reached -- ``Re lam`` does not change with ``p``, it crosses
on neither side (within ``FAR`` or the domain), the root cannot be followed further, or it
crosses at ``lam = 0`` (a steady-state bifurcation) -- a
:class:`~ddecont.bifurcation.normal_form.NormalFormError` says so, naming the start, the
root followed and the last iterate.  A domain error at an iterate is never raised as if
it were the caller's input.
"""

from __future__ import annotations

import math

import numpy as np

import mpmath

from ..verify import mp_fd_jacobian, mp_newton
from ._nf_arith import characteristic_matrix
from .normal_form import NormalFormError

__all__ = ["follow_to_hopf", "polish_hopf", "MAX_STEPS"]

#: Most Newton steps on ``Re lam(p) = 0`` before giving up.
MAX_STEPS = 60
#: ``Re lam`` counts as zero below ``ZERO_RTOL * max(1, |lam|)`` (the mpmath polish follows).
ZERO_RTOL = 1e-12
#: Newton on ``Re lam(p)`` gives up once ``|p - p_start| > FAR * max(1, |p_start|)``.
FAR = 100.0
_DOMAIN = (ValueError, ArithmeticError, np.linalg.LinAlgError)


class _Lost(Exception):
    """No root or no valid parameters at a trial point (the step is halved)."""


class _Domain(_Lost):
    """The trial parameter is outside the domain (``matrices`` raised)."""


def _root(matrices, p, lam0):
    """The characteristic root Newton reaches from ``lam0`` at ``p``; :class:`_Lost` outside
    the domain or without convergence."""
    try:
        A, taus = matrices(p)
    except _DOMAIN as exc:
        raise _Domain(str(exc)) from None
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
        ``(p, omega, info)``: ``info`` has ``root_at_start`` (``[re, im]`` of ``lam_0``),
        ``steps`` (Newton steps of the last stage) and ``side`` (rule 3).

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
        lam0 = _root(matrices, p0, 1j * float(omega))
    except _Lost as exc:
        raise NormalFormError(f"{where}: {exc}{hint}") from None
    far = FAR * max(1.0, abs(p0))
    side = "Newton"
    try:
        p, lam, steps = _to_axis(matrices, parameter, p0, lam0, p0, far)
    except _Far as exc:      # no crossing on Newton's side: march the other way (rule 3)
        side = "other"
        try:
            pb, lb = _march(matrices, parameter, p0, lam0, -exc.direction, far)
            p, lam, steps = _to_axis(matrices, parameter, pb, lb, p0, far)
        except _Stop as exc2:
            raise NormalFormError(f"{where}: {exc} ({_last(parameter, exc)}); on the other "
                                  f"side {exc2} ({_last(parameter, exc2)}); the root followed "
                                  f"from lam = {_c(lam0)}{hint}") from None
    except _Stop as exc:
        raise NormalFormError(f"{where}: {exc}; the root followed from lam = {_c(lam0)}, "
                              f"{_last(parameter, exc)}{hint}") from None
    if abs(lam.imag) <= 1e-8 * max(1.0, abs(lam)):
        raise NormalFormError(f"{where}: the root followed from lam = {_c(lam0)} crosses the "
                              f"imaginary axis at lam = 0 ({parameter} = {p:.10g}): a "
                              f"steady-state bifurcation, not a Hopf point{hint}")
    return p, abs(lam.imag), {"root_at_start": [lam0.real, lam0.imag], "steps": steps,
                              "side": side}


class _Stop(Exception):
    """The root followed reached no crossing; ``p``, ``lam``: the last iterate."""

    def __init__(self, why, p, lam):
        super().__init__(why)
        self.p, self.lam = p, lam


class _Far(_Stop):
    """Newton on ``Re lam(p)`` heads away without a crossing (``direction`` of its steps)."""

    def __init__(self, why, p, lam, direction):
        super().__init__(why, p, lam)
        self.direction = direction


def _last(parameter, exc):
    return f"last iterate {parameter} = {_fmt(exc.p, exc.lam)}"


def _to_axis(matrices, parameter, p, lam, p0, far):
    """Newton on ``Re lam(p) = 0`` from ``(p, lam)`` (rule 2): ``(p, lam, steps)``."""
    for it in range(MAX_STEPS + 1):
        if abs(lam.real) <= ZERO_RTOL * max(1.0, abs(lam)):
            return p, lam, it
        if it == MAX_STEPS:
            raise _Stop(f"Re lam did not reach 0 in {MAX_STEPS} steps", p, lam)
        if abs(p - p0) > far:
            raise _Far(f"Re lam goes to 0 only as {parameter} moves far from the start",
                       p, lam, math.copysign(1.0, p - p0))
        try:
            p, lam = _step(matrices, parameter, p, lam)
        except _Lost as exc:
            raise _Stop(str(exc), p, lam) from None


def _march(matrices, parameter, p, lam, direction, far):
    """Follow the root from ``p`` in ``direction`` (steps growing by 1.5, halved where not
    accepted) to the first step across which ``Re lam`` changes sign (rule 3)."""
    p0, h = p, 0.05 * max(1.0, abs(p))
    for _ in range(4 * MAX_STEPS):
        dl = _slope(matrices, p, lam)
        while True:
            pn = p + direction * h
            try:
                new = _track(matrices, p, lam, dl, pn)
                break
            except _Lost as exc:
                h /= 2
                if h < 1e-12 * max(1.0, abs(p)):
                    why = (f"the domain ends at {parameter} = {p:.6g}, with no crossing"
                           if isinstance(exc, _Domain) else
                           f"the root cannot be followed further ({exc})")
                    raise _Stop(why, p, lam) from None
        if (new.real > 0) != (lam.real > 0):
            return pn, new
        p, lam, h = pn, new, 1.5 * h
        if abs(p - p0) > far:
            raise _Stop(f"no crossing up to {parameter} = {p:.6g}", p, lam)
    raise _Stop(f"no crossing in {4 * MAX_STEPS} steps", p, lam)


def _slope(matrices, p, lam):
    """``lam'(p)`` by a forward (backward at the domain's edge) difference."""
    h = 1e-7 * max(1.0, abs(p))
    try:
        return (_root(matrices, p + h, lam) - lam) / h
    except _Lost:
        return (lam - _root(matrices, p - h, lam)) / h


def _track(matrices, p, lam, dl, pn):
    """The followed root at ``pn``: found from the tangent prediction and within a quarter
    of the predicted move of it; :class:`_Lost` otherwise."""
    pred = lam + (pn - p) * dl
    new = _root(matrices, pn, pred)
    if abs(new - pred) <= 0.25 * abs(pred - lam) + 1e-10 * max(1.0, abs(lam)):
        return new
    raise _Lost(f"the root at {pn:.6g} is not the one followed")


def _step(matrices, parameter, p, lam):
    """One damped Newton step on ``Re lam(p) = 0`` (module docstring, rule 2)."""
    dl = _slope(matrices, p, lam)
    if not (math.isfinite(dl.real) and dl.real != 0):
        raise _Lost(f"Re lam does not change with {parameter} (d lam/d{parameter} = "
                    f"{dl:.3g})")
    dp = -lam.real / dl.real
    s = min(1.0, max(1.0, abs(p)) / abs(dp))
    last = "the step is not accepted"
    while s * abs(dp) > 1e-15 * max(1.0, abs(p)):
        try:
            return p + s * dp, _track(matrices, p, lam, dl, p + s * dp)
        except _Lost as exc:
            last = str(exc)
        s /= 2
    raise _Lost(f"the root cannot be followed further ({last})")


def polish_hopf(F, x0, dps: int, what: str) -> list:
    """``x`` with ``F(x) = 0`` (``F``: ``[Re, Im]`` of ``det Delta(i x_0)`` at ``p = x_1``, in
    mpmath) by Newton at ``dps`` digits from the float Hopf point ``x0``.

    First to the residual ``10**(5 - dps)`` (:func:`ddecont.verify.mp_newton`), then at
    most three more steps until the last correction is below ``10**-dps`` relative: at a
    simple root every one of the ``dps`` digits is then right.  At a multiple root (an
    equivariant Hopf point, where Newton is only linear) those steps cannot meet that and
    the residual-converged point is returned: only its residual is claimed.  A step that
    leaves the domain (``F`` raises ``ValueError``) or no convergence raises
    :class:`~ddecont.bifurcation.normal_form.NormalFormError` starting with ``what``.
    """
    J = mp_fd_jacobian(F, -(dps + 10) // 3)
    try:
        res = mp_newton(F, J, [mpmath.mpf(v) for v in x0], dps)
        if res.converged:
            fine = mp_newton(F, J, res.x, dps, maxiter=3, xtol=mpmath.mpf(10) ** -dps)
            res = fine if fine.converged else res
    except ValueError as exc:
        raise NormalFormError(f"{what} failed: a Newton step left the parameters where the "
                              f"problem is defined ({exc})") from None
    if not res.converged:
        raise NormalFormError(f"{what} failed: {res.message}")
    return [+v for v in res.x]
