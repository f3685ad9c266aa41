"""Newton's method on one complex unknown (and its two-real-unknown form), in double precision.

The engine's one Newton iteration for an equation ``f(z) = 0`` in one complex
unknown ``z``:

    z_{k+1} = z_k - m f(z_k) / f'(z_k),                                   (1)

with ``m`` the multiplicity of the root sought (``m = 1``: Newton's method,
quadratic for a simple root; ``m > 1``: the modified iteration, quadratic again
for a root of multiplicity ``m``, where plain Newton is only linear with rate
``1 - 1/m``).  The correction ``f / f'`` is given by a callable returning the
pair ``(num, den)`` whose quotient it is (:func:`newton_ratio`), so that callers
holding ``f'/f`` (a logarithmic derivative) or ``tr(Delta^-1 Delta')`` (the
determinant of a characteristic matrix) use the same iteration; :func:`newton`
is the front end for plain ``f`` and ``f'``.

Stopping rules, in this order, at each iterate ``z_k``:

* ``num == 0``: ``z_k`` is a root to working precision (converged);
* ``num`` or ``den`` not finite, or ``den == 0``: stop, not converged
  (status ``"not-finite"`` or ``"zero-derivative"``);
* the step ``s = m num / den`` is longer than ``max_step``: stop before taking
  it, not converged (``"step-limit"``);
* take the step; if ``z_{k+1}`` leaves the disc ``|z - center| <= radius``:
  stop, not converged (``"left-region"``);
* ``|s| <= tol max(1, |z_{k+1}|)``: converged.

After ``maxit`` steps without meeting the test the last iterate is returned
with ``converged = False`` (``"max-iterations"``).  Nothing is raised and
nothing is substituted: the caller reads ``converged``/``status`` and decides.

:func:`newton_real` is the same iteration for one complex equation in two
real unknowns ``x = (x_0, x_1)`` (``Re F = Im F = 0``, e.g. a Hopf point
``f(i omega; p) = 0`` in ``(omega, p)``), with the Jacobian step of the real
2 x 2 system, damped by halving so that chosen components change by at most
a given fraction of their value.

The mpmath Newton for high precision is :func:`ddecont.verify.mp_polish_root`
/ :func:`ddecont.verify.mp_newton`; the continuation corrector
(:mod:`ddecont.continuation.corrector`) solves bordered systems of any size.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

__all__ = ["NewtonRoot", "newton", "newton_ratio", "newton_real", "polish_zero", "STATUSES"]

#: The statuses a :class:`NewtonRoot` can carry (module docstring).
STATUSES = ("converged", "not-finite", "zero-derivative", "step-limit", "left-region",
            "max-iterations")
_MESSAGES = {
    "converged": "converged",
    "not-finite": "f or f' is not finite at the iterate",
    "zero-derivative": "f' vanishes at the iterate",
    "step-limit": "the Newton step exceeds the step limit",
    "left-region": "the iterate left the region",
    "max-iterations": "the iteration limit was reached before the step met the tolerance",
}


@dataclass(frozen=True)
class NewtonRoot:
    """Outcome of :func:`newton`, :func:`newton_ratio` or :func:`newton_real`.

    Attributes
    ----------
    root : complex or ndarray
        The last iterate (the root when ``converged``); a float array for
        :func:`newton_real`.
    converged : bool
        True when the step test was met (or ``f`` vanished exactly).
    iterations : int
        Newton steps taken.
    step : float
        Size of the last step taken (``0`` when ``f`` vanished exactly; ``nan``
        when no step was taken).
    status : str
        One of :data:`STATUSES`.
    message : str
    """

    root: complex
    converged: bool
    iterations: int
    step: float
    status: str
    message: str

    def __bool__(self):  # a result is not a truth value: read .converged
        raise TypeError("NewtonRoot has no truth value; use .converged")


def _result(z, status, iterations, step, detail=""):
    z = complex(z) if np.ndim(z) == 0 else z
    msg = _MESSAGES[status] + (f" ({detail})" if detail else "")
    return NewtonRoot(z, status == "converged", iterations, float(step), status, msg)


def _check(multiplicity, tol, maxit):
    if isinstance(multiplicity, bool) or int(multiplicity) != multiplicity or multiplicity < 1:
        raise ValueError(f"multiplicity must be a positive integer, got {multiplicity!r}")
    if not (tol > 0 and math.isfinite(tol)):
        raise ValueError(f"tol must be positive and finite, got {tol!r}")
    if isinstance(maxit, bool) or int(maxit) != maxit or maxit < 1:
        raise ValueError(f"maxit must be a positive integer, got {maxit!r}")


def newton_ratio(ratio: Callable, z0, *, multiplicity: int = 1, tol: float = 1e-15,
                 maxit: int = 50, max_step: float = math.inf, center=None,
                 radius: float = math.inf) -> NewtonRoot:
    """Iteration (1) with the correction ``f/f'`` given as a quotient ``num / den``.

    Parameters
    ----------
    ratio : callable
        ``ratio(z) -> (num, den)`` (complex, or real, scalars) with
        ``num / den = f(z) / f'(z)``; ``num == 0`` means ``z`` is a root to
        working precision.  The step is computed as ``m * num / den``.
    z0 : complex
        Starting point.
    multiplicity : int
        ``m`` in (1): the step is ``m * num / den``.
    tol : float
        Converged when the step ``s`` satisfies ``|s| <= tol * max(1, |z|)``.
    maxit : int
        Most steps taken.
    max_step : float
        A step longer than this is not taken (status ``"step-limit"``).
    center, radius : complex, float
        The iteration stops (``"left-region"``) when an iterate leaves the disc
        ``|z - center| <= radius``; ``center`` defaults to ``z0``.

    Returns
    -------
    NewtonRoot
        ``root`` is a Python complex.
    """
    _check(multiplicity, tol, maxit)
    z = complex(z0)
    c = z if center is None else complex(center)
    m = int(multiplicity)
    last = math.nan
    for it in range(maxit):
        num, den = ratio(z)  # kept in the caller's types: the step is rounded as it computes it
        if num == 0:
            return _result(z, "converged", it, 0.0)
        if not (_finite(num) and _finite(den)):
            return _result(z, "not-finite", it, last, f"at z = {z:.6g}")
        if den == 0:
            return _result(z, "zero-derivative", it, last, f"at z = {z:.6g}")
        step = m * num / den
        if abs(step) > max_step:
            return _result(z, "step-limit", it, last, f"|step| = {abs(step):.3g} > {max_step:.3g}")
        z -= step
        last = abs(step)
        if abs(z - c) > radius:
            return _result(z, "left-region", it + 1, last, f"|z - {c:.6g}| > {radius:.3g}")
        if last <= tol * max(1.0, abs(z)):
            return _result(z, "converged", it + 1, last)
    return _result(z, "max-iterations", maxit, last, f"{maxit} steps, last |step| = {last:.3g}")


def _finite(z: complex) -> bool:
    return math.isfinite(z.real) and math.isfinite(z.imag)


def newton(f: Callable, df: Callable, z0, *, multiplicity: int = 1, tol: float = 1e-15,
           maxit: int = 50, max_step: float = math.inf, center=None,
           radius: float = math.inf) -> NewtonRoot:
    """Newton's method (1) for ``f(z) = 0`` from ``z0`` (see :func:`newton_ratio`).

    Parameters
    ----------
    f, df : callable
        ``f(z)`` and ``f'(z)`` for a Python complex ``z``, returning a complex
        scalar (wrap a vectorised callable as ``lambda z: f(np.array([z]))[0]``).

    Other parameters and the result are those of :func:`newton_ratio`.

    Examples
    --------
    >>> r = newton(lambda z: z * z + 1, lambda z: 2 * z, 0.5 + 0.5j)
    >>> r.converged, abs(r.root - 1j) < 1e-15
    (True, True)
    """
    def ratio(z):
        with np.errstate(all="ignore"):
            return f(z), df(z)

    return newton_ratio(ratio, z0, multiplicity=multiplicity, tol=tol, maxit=maxit,
                        max_step=max_step, center=center, radius=radius)


def newton_real(F: Callable, J: Callable, x0: Sequence[float], *, tol: float = 1e-13,
                maxit: int = 60, max_relative_step: Sequence[float] | None = None,
                min_damping: float = 1e-6) -> NewtonRoot:
    """Newton for one complex equation ``F(x_0, x_1) = 0`` in two real unknowns.

    The real system ``Re F = Im F = 0`` is solved with the step ``d`` of

        [[Re F_0, Re F_1], [Im F_0, Im F_1]] d = -[Re F, Im F],

    ``F_j = dF/dx_j``.  The step is damped, ``x <- x + s d`` with ``s`` halved
    from 1 until ``|s d_j| <= r_j |x_j|`` for each ``r_j`` of
    ``max_relative_step`` (``inf``: no limit; a component with a finite limit
    and positive value stays positive).  Converged when
    ``|s d_j| <= tol * max(1, |x_j|)`` for both components.

    Parameters
    ----------
    F : callable
        ``F(x0, x1) -> complex``.
    J : callable
        ``J(x0, x1) -> (dF/dx0, dF/dx1)`` (complex).
    max_relative_step : pair of float, optional
        Default ``(inf, inf)``.
    min_damping : float
        Smallest ``s`` tried before giving up (status ``"step-limit"``).

    Returns
    -------
    NewtonRoot
        ``root`` is a float array ``[x0, x1]``; ``zero-derivative`` stands for
        a singular 2 x 2 Jacobian.
    """
    _check(1, tol, maxit)
    limit = np.array([math.inf, math.inf] if max_relative_step is None else max_relative_step,
                     dtype=float)
    x = np.array(x0, dtype=float)
    last = math.nan
    for it in range(maxit):
        v = complex(F(*x))
        d0, d1 = (complex(d) for d in J(*x))
        M = np.array([[d0.real, d1.real], [d0.imag, d1.imag]])
        if not (_finite(v) and np.all(np.isfinite(M))):
            return _result(x, "not-finite", it, last, f"at x = {x.tolist()}")
        try:
            step = np.linalg.solve(M, [-v.real, -v.imag])
        except np.linalg.LinAlgError:
            return _result(x, "zero-derivative", it, last, f"singular Jacobian at x = {x.tolist()}")
        s = 1.0
        while np.any(np.abs(s * step) > limit * np.abs(x)):
            s *= 0.5
            if s < min_damping:
                return _result(x, "step-limit", it, last, f"damping below {min_damping:g}")
        x = x + s * step
        last = float(np.max(np.abs(s * step)))
        if np.all(np.abs(s * step) <= tol * np.maximum(1.0, np.abs(x))):
            return _result(x, "converged", it + 1, last)
    return _result(x, "max-iterations", maxit, last, f"{maxit} steps, last |step| = {last:.3g}")


#: Newton steps of :func:`polish_zero` (after a solver that stops on a relative step such as
#: scipy's ``root``/``hybr`` at ``xtol`` 1.5e-8, which can leave 1e-12 in the state; one or
#: two steps reach rounding).
POLISH_STEPS = 4


def polish_zero(F, J, x, steps: int = POLISH_STEPS):
    """Newton steps ``x <- x - J(x)^-1 F(x)`` on a real system ``F(x) = 0`` from ``x``.

    Each step is kept only if it lowers ``max|F|``, so a point already at rounding is not
    made worse; the steps stop where ``J`` is singular or a value is not finite.

    Parameters
    ----------
    F, J : callable
        ``F(x)`` (length ``n``) and its ``n x n`` Jacobian.
    x : array_like
        Start, e.g. a solver's answer at its default tolerance.
    steps : int
        Most steps taken.

    Returns
    -------
    numpy.ndarray
        The last accepted point (``x`` itself if no step lowered the residual).
    """
    x = np.asarray(x, dtype=float)
    with np.errstate(all="ignore"):
        r = np.max(np.abs(F(x))) if np.all(np.isfinite(x)) else np.inf
        for _ in range(steps):
            if not np.isfinite(r) or r == 0:
                break
            try:
                y = x - np.linalg.solve(J(x), F(x))
            except (np.linalg.LinAlgError, ValueError, ZeroDivisionError, OverflowError):
                break
            ry = np.max(np.abs(F(y))) if np.all(np.isfinite(y)) else np.inf
            if not ry < r:
                break
            x, r = y, ry
    return x
