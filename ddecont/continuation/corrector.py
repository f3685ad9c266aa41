"""Correctors: Newton's method back onto the curve ``F(x) = 0``.

* :func:`bordered_newton` -- Newton on the augmented (bordered) system

  .. math::

      G(x) = \\begin{pmatrix} F(x) \\\\ d \\cdot (x - x_p) \\end{pmatrix} = 0,
      \\qquad
      \\begin{pmatrix} J(x) \\\\ d^T \\end{pmatrix} \\delta = -G(x),

  i.e. the point of the curve on the hyperplane through the predicted point
  ``x_p`` orthogonal to the predictor direction ``d`` (pseudo-arclength).
  The bordered matrix is regular at turning points, so they are passed
  naturally.
* :func:`gauss_newton` -- minimum-norm Newton ``x <- x - J^+ F(x)`` that pulls
  a rough starting guess onto the curve (no hyperplane needed).

Neither raises on failure: they return a :class:`CorrectorResult` whose
``converged`` is ``False`` and whose ``message`` says why.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from .linalg import as_residual

__all__ = ["CorrectorResult", "bordered_newton", "gauss_newton"]


class CorrectorResult:
    """Outcome of one corrector call.

    Attributes
    ----------
    x : ndarray
        Last iterate.
    converged : bool
    iterations : int
    residual : float
        ``max|F(x)|`` at ``x``.
    jacobian : ndarray or None
        ``J(x)`` at the last iterate where it was evaluated.
    message : str
    """

    __slots__ = ("x", "converged", "iterations", "residual", "jacobian", "message")

    def __init__(self, x, converged, iterations, residual, jacobian, message):
        self.x = x
        self.converged = converged
        self.iterations = iterations
        self.residual = residual
        self.jacobian = jacobian
        self.message = message

    def __repr__(self):
        return (f"CorrectorResult(converged={self.converged}, iterations={self.iterations}, "
                f"residual={self.residual:.3g}, message={self.message!r})")


def _newton(F, jac, x, solve, params, max_update):
    """Shared Newton loop; ``solve(J, r, x)`` returns the update."""
    J = None
    residual = np.inf
    for it in range(1, params.max_iterations + 1):
        try:
            r = as_residual(F, x)
            J = np.atleast_2d(np.asarray(jac(x), dtype=float))
        except (ArithmeticError, ValueError) as exc:
            return CorrectorResult(x, False, it, np.inf, None,
                                   f"evaluation failed at x={x.tolist()}: {exc}")
        residual = float(np.max(np.abs(r))) if r.size else 0.0
        if not (np.all(np.isfinite(r)) and np.all(np.isfinite(J))):
            return CorrectorResult(x, False, it, np.inf, None,
                                   f"non-finite residual or Jacobian at x={x.tolist()}")
        try:
            dx = solve(J, r, x)
        except np.linalg.LinAlgError as exc:
            return CorrectorResult(x, False, it, residual, J, f"singular Jacobian: {exc}")
        if not np.all(np.isfinite(dx)):
            return CorrectorResult(x, False, it, residual, J, "singular Jacobian (non-finite "
                                   "Newton update)")
        step = float(np.linalg.norm(dx))
        if step > max_update:
            return CorrectorResult(x, False, it, residual, J,
                                   f"Newton diverging (update {step:.3g} > {max_update:.3g})")
        x = x + dx
        if step <= params.tol_step * (1 + np.linalg.norm(x)):
            r = as_residual(F, x)
            residual = float(np.max(np.abs(r))) if r.size else 0.0
            if np.all(np.isfinite(r)) and residual <= params.tol_residual:
                return CorrectorResult(x, True, it, residual, J, "converged")
            if not np.all(np.isfinite(r)):
                return CorrectorResult(x, False, it, np.inf, J, "non-finite residual")
    try:
        r = as_residual(F, x)
        residual = float(np.max(np.abs(r)))
    except (ArithmeticError, ValueError):
        residual = np.inf
    ok = np.isfinite(residual) and residual <= params.tol_residual
    if ok and J is not None:
        return CorrectorResult(x, True, params.max_iterations, residual, J,
                               "converged (residual test; update did not settle)")
    return CorrectorResult(x, False, params.max_iterations, residual, J,
                           f"no convergence in {params.max_iterations} Newton iterations "
                           f"(residual {residual:.3g})")


def bordered_newton(F: Callable, jac: Callable, x_pred, direction, params, *,
                    h: float | None = None, x_start=None) -> CorrectorResult:
    """Correct ``x_pred`` onto ``F = 0`` within the hyperplane ``direction . (x - x_pred) = 0``.

    Parameters
    ----------
    F, jac : callable
        ``F(x) -> (n,)`` and ``jac(x) -> (n, n+1)``.
    x_pred : ndarray (n+1,)
        Predicted point.
    direction : ndarray (n+1,)
        Unit predictor direction (the hyperplane normal).
    params : ContinuationParameters
    h : float, optional
        Current step; a Newton update longer than ``divergence_factor * h``
        counts as divergence.
    x_start : ndarray (n+1,), optional
        First Newton iterate (default ``x_pred``); any point, not necessarily
        on the hyperplane.
    """
    x_pred = np.asarray(x_pred, dtype=float)
    d = np.asarray(direction, dtype=float)
    scale = max(h if h is not None else params.h_max, params.h_min)

    def solve(J, r, x):
        A = np.vstack([J, d])
        b = np.concatenate([r, [np.dot(d, x - x_pred)]])
        cond = np.linalg.cond(A)
        if not np.isfinite(cond) or cond > 1e14:
            raise np.linalg.LinAlgError(f"bordered matrix condition number {cond:.3g}")
        return -np.linalg.solve(A, b)

    x = x_pred.copy() if x_start is None else np.array(x_start, dtype=float)
    return _newton(F, jac, x, solve, params, params.divergence_factor * scale)


def gauss_newton(F: Callable, jac: Callable, x0, params, *, max_update: float = np.inf
                 ) -> CorrectorResult:
    """Pull ``x0`` onto ``F = 0`` with minimum-norm Newton steps ``dx = -J^+ F``.

    Works for square and underdetermined ``J`` (shape ``(n, n+k)``, ``k >= 0``).
    """
    x0 = np.asarray(x0, dtype=float)

    def solve(J, r, x):
        s = np.linalg.svd(J, compute_uv=False)
        if s.size and (s[0] == 0 or s[-1] <= 1e-13 * s[0]):
            raise np.linalg.LinAlgError(f"rank deficient (singular values {s})")
        return -np.linalg.lstsq(J, r, rcond=None)[0]

    return _newton(F, jac, x0.copy(), solve, params, max_update)
