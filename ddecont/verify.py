"""High-precision verification with mpmath.

* :func:`mp_polish_root` -- Newton's method ``lam <- lam - m f(lam)/f'(lam)`` on
  a :class:`~ddecont.characteristic.CharacteristicFunction` at ``dps`` digits,
  with a certificate: the residual ``|f|``, ``|f'|`` and the last Newton
  correction ``|f/f'|`` (an estimate of the distance to the root for a simple
  root).
* :func:`root_multiplicity` -- Taylor coefficients ``f^(j)(lam)/j!`` at a
  root, at high precision: the multiplicity is the index of the first one
  that is not zero to the working accuracy.
* :func:`mp_newton` -- Newton's method for a small nonlinear system
  ``F(x) = 0`` with Jacobian ``J``, in mpmath: the one mpmath Newton of the
  package (codimension-two points, :mod:`ddecont.bifurcation.codim2`, Taylor
  coefficients, normal forms); converged when ``||F|| < 10**(5 - dps)`` (max
  norm), and, with ``xtol``, when the next Newton correction (the error
  estimate) is below ``xtol`` relative to each coordinate.

Parameters may be given as strings (``"3.243"``) to keep full precision.
"""

from __future__ import annotations

from typing import Callable, Sequence

import mpmath

from .characteristic import derived_function, merge_params

__all__ = ["MpRoot", "mp_polish_root", "Multiplicity", "root_multiplicity", "NewtonResult",
           "mp_newton", "mp_fd_jacobian"]


def check_dps(dps) -> int:
    """``dps`` as an int, refused (``ValueError``) unless an integer in [15, 10000]."""
    if int(dps) != dps or dps < 15 or dps > 10_000:
        raise ValueError(f"dps must be an integer in [15, 10000], got {dps!r}")
    return int(dps)


class MpRoot:
    """A root polished in mpmath.

    Attributes
    ----------
    root : mpmath.mpc
    residual : mpmath.mpf
        ``|f(root)|``.
    derivative : mpmath.mpf
        ``|f'(root)|``.
    error_estimate : mpmath.mpf
        ``multiplicity * |f/f'|`` at the root (the size of the next Newton step).
    multiplicity : int
    iterations : int
    converged : bool
        ``error_estimate <= 10**(-dps) * max(1, |root|)``.
    dps : int
    """

    def __init__(self, root, residual, derivative, error_estimate, multiplicity, iterations,
                 converged, dps):
        self.root = root
        self.residual = residual
        self.derivative = derivative
        self.error_estimate = error_estimate
        self.multiplicity = multiplicity
        self.iterations = iterations
        self.converged = converged
        self.dps = dps

    def __repr__(self):
        with mpmath.workdps(self.dps):
            r = mpmath.nstr(self.root, self.dps)
        return (f"MpRoot(root={r}, residual={mpmath.nstr(self.residual, 3)}, "
                f"error_estimate={mpmath.nstr(self.error_estimate, 3)}, "
                f"multiplicity={self.multiplicity}, converged={self.converged})")


def mp_polish_root(cf, lam0, dps: int = 30, *, multiplicity: int = 1, maxiter: int = 100,
                   params=None, **kw) -> MpRoot:
    """Polish a root of ``cf`` to ``dps`` significant digits.

    Newton (``multiplicity = 1``) or its modified form ``lam -= m f / f'`` for
    a root of known multiplicity ``m`` (:func:`mp_newton` with the Jacobian
    ``f'/m``), run at ``dps + 10`` digits until the correction is below
    ``10**-(dps + 5) * max(1, |lam|)``.

    Returns
    -------
    MpRoot
        ``converged`` is False (never raised) when the iteration stalls; check it.
    """
    dps = check_dps(dps)
    if int(multiplicity) != multiplicity or multiplicity < 1:
        raise ValueError(f"multiplicity must be a positive integer, got {multiplicity!r}")
    params = merge_params(params, kw)
    with mpmath.workdps(dps + 10):
        m = int(multiplicity)
        # modified Newton lam -= m f/f' is Newton with the Jacobian f'/m; stop on the step
        nr = mp_newton(lambda z: [cf.mp(z[0], params)], lambda z: [[cf.mp_dlam(z[0], params) / m]],
                       [mpmath.mpc(lam0)], dps, maxiter=maxiter, tol=mpmath.inf,
                       xtol=mpmath.mpf(10) ** (-(dps + 5)))
        lam = mpmath.mpc(nr.x[0])
        f = cf.mp(lam, params)
        d = cf.mp_dlam(lam, params)
        est = (mpmath.mpf(0) if f == 0 else
               m * abs(f / d) if d != 0 else mpmath.inf)
        converged = bool(est <= mpmath.mpf(10) ** (-dps) * max(1, abs(lam)))
        steps = nr.iterations + (1 if nr.converged else 0)
        return MpRoot(+lam, abs(f), abs(d), est, m, steps, converged, dps)


class Multiplicity:
    """Taylor coefficients at a point and the multiplicity they imply.

    Attributes
    ----------
    multiplicity : int
        Index of the first coefficient ``|f^(j)/j!|`` above ``threshold``.
    coefficients : list of mpmath.mpf
        ``|f^(j)(lam) / j!|`` for ``j = 0 .. max_order``.
    threshold : mpmath.mpf
    """

    def __init__(self, multiplicity, coefficients, threshold):
        self.multiplicity = multiplicity
        self.coefficients = coefficients
        self.threshold = threshold

    def __repr__(self):
        cs = ", ".join(mpmath.nstr(c, 3) for c in self.coefficients)
        return f"Multiplicity({self.multiplicity}, coefficients=[{cs}])"


def _mp_derivative(cf, j):
    """``d^j f / dlam^j`` lambdified to mpmath, built once per ``cf`` and ``j``
    (:func:`ddecont.characteristic.derived_function`, the one derived-function cache); a
    cached function's comes from its cache entry (``cf.mp_lam_derivative``: no sympy warm)."""
    def build():
        cached = getattr(cf, "mp_lam_derivative", None)
        if cached is not None:
            return cached(j)
        import sympy as sp  # only here: a warm float-only caller of this module needs none

        by_name = {s.name: s for s in cf.expr.free_symbols}
        syms = [by_name.get(p, sp.Symbol(p)) for p in cf.parameters]
        return sp.lambdify((cf.lam, *syms), sp.diff(cf.expr, cf.lam, j), modules="mpmath")

    return derived_function(cf, f"mp-derivative/{j}", build)


def root_multiplicity(cf, lam, dps: int = 30, *, max_order: int = 6, threshold=None,
                      params=None, **kw) -> Multiplicity:
    """Multiplicity of the root ``lam`` from high-precision Taylor coefficients.

    The derivatives ``f^(j)`` are sympy derivatives of ``cf.expr`` evaluated
    in mpmath at ``dps`` digits.  ``lam`` should be accurate to about
    ``dps / m`` digits for an ``m``-fold root (as :func:`mp_polish_root`
    gives); the default ``threshold`` is ``10**(-dps/(2 max_order))`` times
    the largest coefficient.
    """
    dps = check_dps(dps)
    with mpmath.workdps(dps):
        vals = [mpmath.mpmathify(v) for v in cf.param_values(merge_params(params, kw),
                                                             check=False)]
        lam = mpmath.mpc(lam)
        coeffs = []
        for j in range(max_order + 1):
            coeffs.append(abs(_mp_derivative(cf, j)(lam, *vals)) / mpmath.factorial(j))
        scale = max(coeffs)
        thr = (mpmath.mpf(threshold) if threshold is not None
               else scale * mpmath.mpf(10) ** (-dps / (2 * max_order)))
        m = next((j for j, c in enumerate(coeffs) if c > thr), max_order + 1)
        return Multiplicity(m, coeffs, thr)


class NewtonResult:
    """Outcome of :func:`mp_newton`.

    Attributes
    ----------
    x : list of mpmath numbers
    residual : mpmath.mpf
        Max-norm of ``F(x)``.
    iterations : int
    converged : bool
        ``residual < 10**(5 - dps)`` (and, with ``xtol``, every ``errors[j]``
        below ``xtol * max(|x_j|, floor)``).
    message : str
    errors : list of mpmath.mpf or None
        ``|dx_j|`` of the Newton correction ``dx = J(x)^{-1} F(x)`` at the final
        ``x``: the distance to the root, to first order, for a simple root
        (only when asked for, ``xtol`` given).
    """

    def __init__(self, x, residual, iterations, converged, message, dps, errors=None):
        self.x = x
        self.residual = residual
        self.iterations = iterations
        self.converged = converged
        self.message = message
        self.dps = dps
        self.errors = errors

    @property
    def error_estimate(self):
        """``max_j errors[j]`` (``None`` when not estimated)."""
        return None if self.errors is None else max(self.errors)

    def __repr__(self):
        xs = ", ".join(mpmath.nstr(v, min(self.dps, 20)) for v in self.x)
        return (f"NewtonResult(x=[{xs}], residual={mpmath.nstr(self.residual, 3)}, "
                f"iterations={self.iterations}, converged={self.converged})")


def mp_newton(F: Callable, J: Callable, x0: Sequence, dps: int = 30, *, maxiter: int = 50,
              tol=None, xtol=None, xfloor=None) -> NewtonResult:
    """Newton's method ``x <- x - J(x)^{-1} F(x)`` in mpmath at ``dps`` digits.

    Parameters
    ----------
    F : callable
        ``F(x) -> sequence`` of mpmath numbers (``len(F(x)) == len(x)``).
    J : callable
        ``J(x) -> matrix`` (nested lists or ``mpmath.matrix``).
    x0 : sequence
        Starting point (floats, strings or mpmath numbers).
    tol : optional
        Residual target; default ``10**(5 - dps)``.
    xtol : optional
        Accuracy target of the coordinates: once the residual is below ``tol``,
        one more correction ``dx = J^{-1} F`` is computed (and applied) and the
        point is converged only if ``|dx_j| <= xtol * max(|x_j|, xfloor)`` for
        every ``j`` (``errors`` records ``|dx_j|``); otherwise the iteration goes
        on.  Use it to claim ``D`` significant digits with ``xtol = 10**-D``.
    xfloor : optional
        Scale below which a coordinate's accuracy is absolute (default ``1``).

    Returns
    -------
    NewtonResult
        Not converged (``converged=False`` with a message) when the Jacobian is
        singular or the iteration limit is reached; nothing is raised.
    """
    dps = check_dps(dps)
    with mpmath.workdps(dps + 10):
        x = mpmath.matrix([mpmath.mpmathify(v) for v in x0])
        n = x.rows
        target = mpmath.mpf(10) ** (5 - dps) if tol is None else mpmath.mpf(tol)
        xt = None if xtol is None else mpmath.mpf(xtol)
        floor = mpmath.mpf(1) if xfloor is None else mpmath.mpf(xfloor)
        msg = "iteration limit reached"
        res = mpmath.inf
        it = 0
        errors = None
        for it in range(maxiter + 1):
            Fx = mpmath.matrix(list(F(list(x))))
            if Fx.rows != n:
                raise ValueError(f"F returned {Fx.rows} values for {n} unknowns")
            res = mpmath.mnorm(Fx, "inf")
            if res < target and xt is None:
                msg = ""
                break
            if it == maxiter:
                break
            Jx = mpmath.matrix(J(list(x)))
            try:
                dx = mpmath.lu_solve(Jx, Fx)
            except ZeroDivisionError:
                msg = "singular Jacobian"
                break
            if res < target:  # xtol: the correction estimates the distance to the root
                errors = [abs(v) for v in dx]
                if all(e <= xt * max(abs(v), floor) for e, v in zip(errors, x)):
                    x = x - dx
                    res = mpmath.mnorm(mpmath.matrix(list(F(list(x)))), "inf")
                    msg = ""
                    break
            x = x - dx
        conv = bool(res < target) and (xt is None or msg == "")
        if xt is not None and not conv and msg == "iteration limit reached" and res < target:
            msg = "residual below tol but the Newton correction is above xtol"
        return NewtonResult([+v for v in x], +res, it, conv, msg, dps, errors)


def mp_fd_jacobian(F: Callable, exponent: int | None = None) -> Callable:
    """Central-difference Jacobian of ``F`` (lists of mpmath numbers) for :func:`mp_newton`.

    The step of coordinate ``j`` is ``10**exponent * max(1, |x_j|)``; by default
    ``exponent = -(mp.dps // 3)`` at call time, which balances the ``O(h^2)``
    truncation error against the ``O(eps/h)`` rounding error well enough for
    Newton's quadratic convergence to the working precision.
    """
    def J(x):
        e = -(mpmath.mp.dps // 3) if exponent is None else exponent
        h = mpmath.mpf(10) ** e
        cols = []
        for j in range(len(x)):
            xp, xm = list(x), list(x)
            step = h * max(1, abs(x[j]))
            xp[j] += step
            xm[j] -= step
            fp, fm = F(xp), F(xm)
            cols.append([(a - b) / (2 * step) for a, b in zip(fp, fm)])
        return [[cols[j][i] for j in range(len(x))] for i in range(len(fp))]
    return J
