"""Certified counts of polynomial roots with ``Re lam > 0`` (companion matrix and Routh array).

A polynomial ``p(lam) = c_0 lam^d + c_1 lam^(d-1) + ... + c_d`` is given by its
coefficients, highest degree first (numpy's convention), real or complex.

Roots are the eigenvalues of the companion matrix (``numpy.linalg.eigvals``,
vectorised over a stack of polynomials).  A root with ::

    |Re lam| <= axis_tol * (1 + max_j |lam_j|)                           (1)

counts as lying *on* the imaginary axis: it is reported and counted neither as
stable nor as unstable (the default ``axis_tol`` is
:data:`ddecont.roots.unstable.AXIS_TOL`, as for the argument-principle counts).

Certification, two conditions:

* no root is *too near* the axis: at ``omega = Im z_j`` of every root not on the
  axis, ``|p(i omega)| > MARGIN_TOL * sum_i |c_i| |omega|^(d-i)``
  (:func:`axis_margin`).  Below that, a perturbation of the coefficients at
  their rounding level can put a root on the axis, so the sign of its real part
  is not determined by the data (typically a multiple root, which rounding
  splits by ``eps**(1/k)``);
* where no root is on the axis, the number of roots with ``Re lam > 0`` equals
  the number of sign changes in the first column of the Routh array (Routh's
  theorem) -- of ``p`` itself when its coefficients are real, of the real
  polynomial ``p(lam) conj(p)(lam)`` when they are complex (``conj(p)`` has the
  conjugate coefficients and roots, hence the same count: the product's count
  is twice ``p``'s).  A vanishing row is continued by the auxiliary
  polynomial's derivative (roots symmetric about the origin); a zero pivot in a
  non-zero row makes the count be retried on ``p(lam) (lam + s)`` (one more,
  stable, root) for two ``s > 0``.

A count that fails either is *not certified*: :func:`polynomial_unstable_counts`
flags it and :func:`count_polynomial_unstable` raises
:class:`~ddecont.errors.RootCountError`.

High precision: :func:`polyroots_mp` (``mpmath.polyroots``) and
:func:`cluster_roots` (group a split multiple root).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import RootCountError
from .unstable import AXIS_TOL

#: A count is certified only where :func:`axis_margin` exceeds this (a few hundred ``eps``).
MARGIN_TOL = 256 * np.finfo(float).eps

__all__ = ["PolynomialCount", "polynomial_unstable_counts", "count_polynomial_unstable",
           "routh_sign_changes", "companion_roots", "axis_margin", "pick_rightmost",
           "polyroots_mp", "cluster_roots", "AXIS_TOL", "MARGIN_TOL"]


def _coefficient_stack(coeffs) -> np.ndarray:
    c = np.atleast_2d(np.asarray(coeffs))
    if not np.iscomplexobj(c):
        c = c.astype(float)
    if c.ndim != 2 or c.shape[1] < 2 or not np.all(np.isfinite(c)) or np.any(c[:, 0] == 0):
        raise ValueError("coeffs must be finite with a non-zero leading coefficient")
    return c


def companion_roots(coeffs) -> np.ndarray:
    """Roots of each row of ``coeffs`` (shape ``(n, d + 1)``): eigenvalues of the companion matrices.

    Returns a complex array of shape ``(n, d)``.  Raises ``ValueError`` for a
    non-finite coefficient or a zero leading coefficient.
    """
    c = _coefficient_stack(coeffs)
    n, d1 = c.shape
    d = d1 - 1
    comp = np.zeros((n, d, d), dtype=c.dtype)
    comp[:, 0, :] = -c[:, 1:] / c[:, :1]
    comp[:, np.arange(1, d), np.arange(d - 1)] = 1.0
    return np.linalg.eigvals(comp).astype(complex)


def _auxiliary_row(above, row, n):
    """``row``, or where it is exactly zero, the derivative of the auxiliary polynomial ``above``.

    ``above`` holds the coefficients of ``A(s) = a_0 s^n + a_1 s^(n-2) + ...``; a
    zero row means ``p`` has roots symmetric about the origin (the roots of
    ``A``), and Routh's rule continues the array with ``A'(s)``.
    """
    zero = np.all(row == 0, axis=1) & np.any(above != 0, axis=1)
    if not zero.any():
        return row
    row = row.copy()
    j = np.arange(row.shape[1])
    row[zero] = above[zero] * np.clip(n - 2 * j, 0, None)
    return row


def routh_sign_changes(coeffs) -> np.ndarray:
    """Sign changes in the first column of the Routh array of real polynomials (float array).

    A row that vanishes entirely (roots symmetric about the origin, such as
    ``lam^2 - 1``) is replaced by the derivative of the auxiliary polynomial of
    the row above, as Routh's rule has it.  ``NaN`` where a pivot is still zero
    or not finite (a zero first entry in a non-zero row: the array is then
    degenerate and says nothing).  Otherwise, by Routh's theorem, the number of
    roots with ``Re lam > 0``.
    """
    c = np.atleast_2d(np.asarray(coeffs, dtype=float))
    n, d1 = c.shape
    width = (d1 + 1) // 2
    r0 = np.zeros((n, width + 1))
    r1 = np.zeros((n, width + 1))
    r0[:, :len(c[0, 0::2])] = c[:, 0::2]
    r1[:, :len(c[0, 1::2])] = c[:, 1::2]
    r1 = _auxiliary_row(r0, r1, d1 - 1)
    first = [r0[:, 0], r1[:, 0]]
    with np.errstate(divide="ignore", invalid="ignore"):
        for i in range(d1 - 2):
            piv = r1[:, :1]
            r2 = np.zeros_like(r0)
            r2[:, :-1] = (piv * r0[:, 1:] - r0[:, :1] * r1[:, 1:]) / piv
            r0, r1 = r1, _auxiliary_row(r1, r2, d1 - 2 - i)
            first.append(r1[:, 0])
    col = np.stack(first, axis=1)
    changes = np.sum(np.signbit(col[:, 1:]) != np.signbit(col[:, :-1]), axis=1).astype(float)
    bad = np.any(~np.isfinite(col) | (col == 0), axis=1)
    return np.where(bad, np.nan, changes)


def _routh_count(c: np.ndarray) -> np.ndarray:
    """Routh's count of roots with ``Re lam > 0`` of each row (real or complex coefficients).

    Complex rows: half the count of the real ``p conj(p)``.  Where the array is
    degenerate (a zero pivot in a non-zero row) the count is retried on
    ``p(lam) (lam + s)``, ``s > 0`` (one more root, in ``Re lam < 0``), for two
    values of ``s`` on the roots' scale; ``NaN`` if all stay degenerate.
    """
    if np.iscomplexobj(c):
        c = np.stack([np.convolve(row, row.conj()) for row in c]).real  # p * conj(p): real
        half = 2.0
    else:
        half = 1.0
    out = routh_sign_changes(c)
    bad = np.flatnonzero(np.isnan(out))
    if bad.size:
        d = c.shape[1] - 1
        scale = np.abs(c[bad, -1] / c[bad, 0]) ** (1.0 / d)  # geometric mean of |roots|
        scale = np.where(np.isfinite(scale) & (scale > 0), scale, 1.0)
        for factor in (0.7548776662466927, 1.324717957244746):  # arbitrary, irrational-ish
            todo = np.isnan(out[bad])
            if not todo.any():
                break
            rows = bad[todo]
            s = (factor * scale[todo])[:, None]
            shifted = np.zeros((rows.size, d + 2))
            shifted[:, :-1] += c[rows]
            shifted[:, 1:] += s * c[rows]
            out[rows] = routh_sign_changes(shifted)
    return out / half


def axis_margin(coeffs, roots, on_axis) -> np.ndarray:
    """Relative distance of each polynomial from one with a root on the imaginary axis.

    ``min_j |p(i Im z_j)| / sum_i |c_i| |Im z_j|^(d-i)`` over the roots ``z_j``
    not on the axis (``inf`` when there are none): below about ``eps`` a
    perturbation of the coefficients at their rounding level can move a root
    across the axis, so the count is not certified (a root too near the axis,
    such as a multiple root split by rounding).
    """
    c = np.atleast_2d(coeffs)
    w = 1j * roots.imag
    pv = np.broadcast_to(c[:, :1], w.shape).astype(complex)
    sv = np.broadcast_to(np.abs(c[:, :1]), w.shape).astype(float)
    for i in range(1, c.shape[1]):
        pv = pv * w + c[:, i:i + 1]
        sv = sv * np.abs(w) + np.abs(c[:, i:i + 1])
    ratio = np.where(on_axis, np.inf, np.abs(pv) / sv)
    return ratio.min(axis=1) if ratio.shape[1] else np.full(c.shape[0], np.inf)


def polynomial_unstable_counts(coeffs, *, axis_tol: float = AXIS_TOL):
    """Roots with ``Re lam > 0`` of polynomials, vectorised over rows of ``coeffs``.

    Parameters
    ----------
    coeffs : array_like, shape (n, d + 1) or (d + 1,)
        Coefficients, highest degree first, real or complex; the leading one non-zero.
    axis_tol : float
        Relative tolerance (1) of a root on the imaginary axis.

    Returns
    -------
    count : int ndarray (n,)
        Roots with ``Re lam > axis_tol * (1 + max |lam|)``.
    roots : complex ndarray (n, d)
        Companion-matrix eigenvalues.
    on_axis : bool ndarray (n, d)
        Which roots satisfy (1).
    certified : bool ndarray (n,)
        ``True`` where no root is too near the axis (:func:`axis_margin` above
        :data:`MARGIN_TOL`) and either some root is on the axis or the count
        equals the Routh array's (see the module docstring).
    """
    c = _coefficient_stack(coeffs)
    roots = companion_roots(c)
    scale = 1.0 + np.max(np.abs(roots), axis=1, keepdims=True)
    on_axis = np.abs(roots.real) <= axis_tol * scale
    count = np.sum(roots.real > axis_tol * scale, axis=1)
    margin = axis_margin(c, roots, on_axis)
    certified = (margin > MARGIN_TOL) & (np.any(on_axis, axis=1) | (_routh_count(c) == count))
    return count, roots, on_axis, certified


def pick_rightmost(roots):
    """The rightmost of ``roots``; of a (near) tie such as a conjugate pair, the one with larger ``Im``.

    ``None`` for an empty sequence.  A tie is ``|Re - max Re| <= 1e-12 (1 + |max Re|)``.
    """
    roots = np.asarray(roots, dtype=complex)
    if roots.size == 0:
        return None
    re = roots.real.max()
    tie = roots[np.abs(roots.real - re) <= 1e-12 * (1 + abs(re))]
    return complex(tie[np.argmax(tie.imag)])


@dataclass(frozen=True)
class PolynomialCount:
    """Certified count of one polynomial's roots with ``Re lam > 0``.

    Attributes
    ----------
    count : int
        Roots right of the axis band (1).
    roots : ndarray of complex
        All roots (companion-matrix eigenvalues).
    on_axis : list of complex
        Roots in the axis band (1), each once per multiplicity.
    rightmost : complex
        :func:`pick_rightmost` of ``roots``.
    status : str
        ``"ok"``, or ``"on-axis"`` when some root lies on the axis.
    method : str
    """

    count: int
    roots: np.ndarray
    on_axis: list
    rightmost: complex
    status: str
    method: str = "companion-matrix eigenvalues, cross-checked by the Routh array"


def count_polynomial_unstable(coeffs, *, axis_tol: float = AXIS_TOL,
                              allow_on_axis: bool = True) -> PolynomialCount:
    """Certified number of roots with ``Re lam > 0`` of one polynomial.

    Parameters
    ----------
    coeffs : array_like, shape (d + 1,)
        Coefficients, highest degree first (real or complex).
    axis_tol : float
        Relative tolerance (1) of a root on the axis.
    allow_on_axis : bool
        When ``False`` a root on the axis is an error instead of a reported
        ``"on-axis"`` status.

    Raises
    ------
    RootCountError
        When the companion count and the Routh array disagree (or the array is
        degenerate) with no root on the axis, or a root is on the axis and
        ``allow_on_axis`` is ``False``.
    ValueError
        For non-finite coefficients or a zero leading coefficient.
    """
    c = np.asarray(coeffs)
    if c.ndim != 1:
        raise ValueError("coeffs must be one polynomial (a 1-D sequence)")
    count, roots, on_axis, certified = polynomial_unstable_counts(c[None, :], axis_tol=axis_tol)
    axis = [complex(z) for z in roots[0][on_axis[0]]]
    if axis and not allow_on_axis:
        raise RootCountError(f"polynomial root(s) {axis} on the imaginary axis (|Re| <= "
                             f"{axis_tol:g} x scale): the count is not certified")
    if not certified[0]:
        margin = axis_margin(c[None, :], roots, on_axis)[0]
        if margin <= MARGIN_TOL:
            raise RootCountError(f"polynomial count not certified: a root is too near the "
                                 f"imaginary axis (relative margin {margin:.3g} <= "
                                 f"{MARGIN_TOL:.3g}; roots "
                                 f"{', '.join(f'{complex(z):.6g}' for z in roots[0])})")
        raise RootCountError(f"polynomial count not certified: {int(count[0])} companion "
                             f"eigenvalue(s) right of the axis, Routh array gives "
                             f"{_routh_count(_coefficient_stack(c))[0]:g} (nan: degenerate)")
    return PolynomialCount(int(count[0]), roots[0], axis, pick_rightmost(roots[0]),
                           "on-axis" if axis else "ok")


# ------------------------------------------------------------------ high precision
def polyroots_mp(coeffs, dps: int, *, maxsteps: int | None = None, extraprec: int | None = None):
    """All roots of a polynomial in mpmath (``mpmath.polyroots``, Durand-Kerner), ``dps`` digits.

    ``coeffs`` highest degree first (mpmath numbers or anything mpmath converts).
    Durand-Kerner converges only linearly on a multiple root, so the default
    step limit grows with the precision (``max(400, 20 dps)``; 400 were too
    few for a double root at ``dps = 400``); the default extra precision is
    ``4 dps`` bits.  Raises ``mpmath.libmp.NoConvergence`` when it does not converge.
    """
    import mpmath

    dps = int(dps)
    return mpmath.polyroots(coeffs, maxsteps=max(400, 20 * dps) if maxsteps is None else maxsteps,
                            extraprec=4 * dps if extraprec is None else extraprec)


def cluster_roots(roots, tol):
    """Group roots closer than ``tol`` to a group's first member: list of ``(mean, size)``.

    A ``k``-fold root computed from data good to ``D`` digits splits by about
    ``10**(-D/k)``; the mean of its cluster is as accurate as the data.
    """
    groups = []
    for r in roots:
        for g in groups:
            if abs(g[0] - r) < tol:
                g.append(r)
                break
        else:
            groups.append([r])
    return [(sum(g) / len(g), len(g)) for g in groups]
