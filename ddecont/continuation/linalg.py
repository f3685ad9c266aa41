"""Jacobians and tangents of an underdetermined system ``F: R^(n+1) -> R^n``.

* :func:`finite_difference_jacobian` -- the documented fallback when no
  analytic Jacobian is given: central differences
  ``J[:, j] = (F(x + d_j e_j) - F(x - d_j e_j)) / (2 d_j)`` with
  ``d_j = fd_step * max(1, |x_j|)`` (error ``O(d_j^2)``).
* :func:`tangent_vector` -- the unit null vector ``t`` of the ``n x (n+1)``
  Jacobian (``J t = 0``, ``|t| = 1``), from the last right singular vector.
  Orientation: with no reference, the sign making ``det([J; t^T]) > 0`` (the
  orientation of Allgower & Georg, which is continuous along a regular curve,
  through turning points included); with a reference vector ``r``, the sign
  making ``t . r > 0``.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

__all__ = ["finite_difference_jacobian", "tangent_vector", "SingularJacobian", "as_residual"]


class SingularJacobian(ArithmeticError):
    """The Jacobian has rank < n (no unique tangent): a singular or branch point."""


def as_residual(F: Callable, x: np.ndarray) -> np.ndarray:
    """Evaluate ``F(x)`` as a 1-D float array."""
    return np.atleast_1d(np.asarray(F(x), dtype=float)).ravel()


def finite_difference_jacobian(F: Callable, x, fd_step: float = 6e-6) -> np.ndarray:
    """Central finite-difference Jacobian of ``F`` at ``x``, shape ``(n, n+1)``.

    Parameters
    ----------
    F : callable
        ``F(x) -> array (n,)``.
    x : array_like, shape (n+1,)
    fd_step : float
        Relative step: ``d_j = fd_step * max(1, |x_j|)``.  The default
        ``6e-6 ~ eps^(1/3)`` balances truncation (``d^2``) and rounding
        (``eps/d``) errors of central differences.
    """
    x = np.asarray(x, dtype=float)
    cols = []
    for j in range(x.size):
        d = fd_step * max(1.0, abs(x[j]))
        xp = x.copy()
        xm = x.copy()
        xp[j] += d
        xm[j] -= d
        cols.append((as_residual(F, xp) - as_residual(F, xm)) / (xp[j] - xm[j]))
    return np.column_stack(cols)


def tangent_vector(J: np.ndarray, reference=None, *, rank_tol: float = 1e-12) -> np.ndarray:
    """Unit null vector of ``J`` (shape ``(n, n+1)``), oriented.

    Parameters
    ----------
    J : ndarray, shape (n, n+1)
    reference : array_like or None
        Orient so that ``t . reference > 0``; when ``None`` (or orthogonal to
        ``t``) orient so that ``det([J; t]) > 0``.
    rank_tol : float
        ``J`` is declared rank deficient when its smallest singular value is
        below ``rank_tol`` times its largest.

    Raises
    ------
    SingularJacobian
        If ``J`` has rank < n or is not finite.
    """
    J = np.atleast_2d(np.asarray(J, dtype=float))
    n, m = J.shape
    if m != n + 1:
        raise ValueError(f"Jacobian must have shape (n, n+1), got {J.shape}")
    if not np.all(np.isfinite(J)):
        raise SingularJacobian("Jacobian has non-finite entries")
    _, s, vt = np.linalg.svd(J)
    if n > 0 and (s[0] == 0 or s[-1] <= rank_tol * s[0]):
        raise SingularJacobian(f"Jacobian is rank deficient (singular values {s})")
    t = vt[-1]
    t = t / np.linalg.norm(t)
    if reference is not None:
        dot = float(np.dot(t, reference))
        if dot != 0.0:
            return t if dot > 0 else -t
    det = np.linalg.det(np.vstack([J, t]))
    return t if det > 0 else -t
