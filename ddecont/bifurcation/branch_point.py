"""Branch points of a curve of equilibria: told apart from folds, and located on a regular system.

A curve ``F(y) = 0``, ``F : R^(n+1) -> R^n`` with ``y = (x, P)`` and Jacobian
``J = [F_x  F_P]``, has a real root of the linearisation through ``lam = 0``
wherever ``det F_x = 0``.  Two different things happen there:

* a **fold** (saddle-node, turning point in ``P``): ``J`` keeps full rank ``n``
  (``F_P`` is not in the range of ``F_x``), the curve turns back in ``P``.
  Along the curve ``det F_x`` changes sign and so does the ``P`` component of
  the oriented tangent ``t``, while the *augmented* determinant
  ``det [J; t^T]`` keeps its sign;
* a **branch point** (two branches cross: transcritical, or a pitchfork seen
  from its trivial branch): ``rank J = n - 1`` (``F_P`` lies in the range of
  ``F_x``), the curve goes on in ``P``.  ``det [J; t^T]`` changes sign (the
  classic branch-point test function), ``t_P`` does not.

At a branch point the fold system ``F = 0, det F_x = 0`` is singular (its
Newton iterates converge to ``~ sqrt(eps)`` only), so a branch point is
located on the extended system of Moore (1980; Allgower & Georg, *Numerical
Continuation Methods*, ch. 8), regular at a simple branch point, in
``z = (y, mu, psi)`` (``2n + 2`` unknowns and equations)::

    F(y) + mu psi = 0,     J(y)^T psi = 0,     psi . psi - 1 = 0,

whose solutions near a simple branch point have ``mu = 0`` and ``psi`` the left
null vector of ``J``.  Its Newton matrix needs ``d(J^T psi)/dy``, the Hessian of
``psi . F``: central differences of the analytic ``J`` (this changes Newton's
matrix only, not the residual, so the point is found to rounding).

The branches through a simple branch point have the tangents ``t = N a`` with
``N`` an orthonormal basis of the null space of ``J`` and ``a`` the two real
roots of the algebraic branching equation ``a^T (N^T H N) a = 0``
(``H = psi . F''``).  A crossing branch with a tangent in ``P`` equal to zero
turns there in ``P``: a **pitchfork**; otherwise the crossing is
**transcritical**.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from ..continuation.corrector import bordered_newton
from ..continuation.parameters import ContinuationParameters

__all__ = ["zero_eigenvalue_kind", "locate_branch_point", "crossing_branches",
           "BranchPointFit"]

EPS = np.finfo(float).eps
#: A crossing branch whose unit tangent has ``|t_P|`` below this is vertical (pitchfork).
VERTICAL = 1e-6


def _augmented_det(J, t) -> float:
    return float(np.linalg.det(np.vstack([J, np.asarray(t, dtype=float)[None, :]])))


def zero_eigenvalue_kind(jacobian: Callable, points, tangents, i: int) -> str | None:
    """``"fold"``, ``"branch-point"`` or ``None`` (undecided) for a zero of ``det F_x``
    at ``points[i]``, from the sign pattern along the branch on both sides of it.

    ``points[i - 1]`` and ``points[i + 1]`` (with their oriented unit tangents):
    a fold flips the sign of ``t_P`` and keeps that of ``det [J; t^T]``; a branch
    point does the opposite.  Any other pattern (a step that jumps over several
    special points, an end of the branch) gives ``None``.
    """
    if i < 1 or i + 1 >= len(points):
        return None
    a, b = i - 1, i + 1
    ta, tb = np.asarray(tangents[a], dtype=float), np.asarray(tangents[b], dtype=float)
    try:
        da = _augmented_det(jacobian(points[a]), ta)
        db = _augmented_det(jacobian(points[b]), tb)
    except (ArithmeticError, ValueError, np.linalg.LinAlgError):
        return None
    p_flip = ta[-1] * tb[-1] < 0
    d_flip = da * db < 0
    if d_flip and not p_flip:
        return "branch-point"
    if p_flip and not d_flip:
        return "fold"
    return None


class BranchPointFit:
    """The outcome of :func:`locate_branch_point`.

    Attributes
    ----------
    point : ndarray (n+1,)
        ``y = (x, P)`` at the branch point.
    psi : ndarray (n,)
        Unit left null vector of ``J`` there.
    mu : float
        The unfolding unknown (``~0`` at a branch point).
    residual : float
        ``max |G|`` of the extended system at ``point``.
    accuracy : float
        Estimated max error of the coordinates of ``point``:
        ``max(|last Newton step|, eps cond(G') (1 + |y|))``.
    converged : bool
    iterations : int
    hessian : ndarray (n+1, n+1)
        ``psi . F''`` (central differences of ``J``), symmetrised.
    message : str
    """

    def __init__(self, point, psi, mu, residual, accuracy, converged, iterations, hessian,
                 message):
        self.point, self.psi = np.asarray(point, dtype=float), np.asarray(psi, dtype=float)
        self.mu, self.residual, self.accuracy = float(mu), float(residual), float(accuracy)
        self.converged, self.iterations = bool(converged), int(iterations)
        self.hessian, self.message = np.asarray(hessian, dtype=float), str(message)


def _hessian(jacobian, y, psi):
    """``d(J(y)^T psi)/dy`` by central differences of ``J``, one-sided where ``J`` is not
    finite on one side (``y`` on the edge of the model's domain, e.g. ``x^n`` at
    ``x = 0`` with a real ``n``)."""
    m = len(y)
    H = np.empty((m, m))
    J0 = None
    for k in range(m):
        h = 1e-5 * (1.0 + abs(y[k]))
        e = np.zeros(m)
        e[k] = h
        with np.errstate(all="ignore"):
            Jp, Jm = _try(jacobian, y + e), _try(jacobian, y - e)
            if Jp is not None and Jm is not None:
                H[:, k] = (Jp - Jm).T @ psi / (2 * h)
                continue
            J0 = jacobian(y) if J0 is None else J0
            if Jp is not None:
                H[:, k] = (Jp - J0).T @ psi / h
            elif Jm is not None:
                H[:, k] = (J0 - Jm).T @ psi / h
            else:
                H[:, k] = np.nan
    return H


def _try(jacobian, y):
    """``J(y)``, or None where it is not finite (or the model raises)."""
    try:
        J = np.asarray(jacobian(y), dtype=float)
    except (ArithmeticError, ValueError):
        return None
    return J if np.all(np.isfinite(J)) else None


def _moore(residual, jacobian, z, n):
    """The extended system ``G(z)`` and its Newton matrix."""
    y, mu, psi = z[:n + 1], z[n + 1], z[n + 2:]
    J = jacobian(y)
    G = np.concatenate([residual(y) + mu * psi, J.T @ psi, [psi @ psi - 1.0]])
    H = _hessian(jacobian, y, psi)
    D = np.zeros((2 * n + 2, 2 * n + 2))
    D[:n, :n + 1] = J
    D[:n, n + 1] = psi
    D[:n, n + 2:] = mu * np.eye(n)
    D[n:2 * n + 1, :n + 1] = H
    D[n:2 * n + 1, n + 2:] = J.T
    D[2 * n + 1, n + 2:] = 2 * psi
    return G, D, 0.5 * (H + H.T)


def locate_branch_point(residual: Callable, jacobian: Callable, y0, *,
                        max_iter: int = 30) -> BranchPointFit:
    """Newton on Moore's extended system (module doc) from ``y0`` near a branch point.

    Parameters
    ----------
    residual : callable
        ``F(y) -> (n,)``.
    jacobian : callable
        ``J(y) -> (n, n+1)``, analytic.
    y0 : array (n+1,)
        A point of the curve near the branch point (e.g. the zero of ``det F_x``
        located along it).

    Returns
    -------
    BranchPointFit
        ``converged`` when the Newton steps fell to rounding with ``max |G|`` below
        ``1e-10 (1 + |y|)``; otherwise the last iterate, with a message.
    """
    y0 = np.asarray(y0, dtype=float)
    n = len(y0) - 1
    U = np.linalg.svd(np.atleast_2d(jacobian(y0)))[0]
    z = np.concatenate([y0, [0.0], U[:, -1]])
    step, k, msg = np.inf, 0, ""
    steps = []
    for k in range(1, max_iter + 1):
        G, D, H = _moore(residual, jacobian, z, n)
        if not (np.all(np.isfinite(G)) and np.all(np.isfinite(D))):
            msg = "the extended system is not finite at an iterate"
            break
        try:
            dz = np.linalg.solve(D, -G)
        except np.linalg.LinAlgError:
            msg = "the extended system is singular (not a simple branch point)"
            break
        z = z + dz
        step = float(np.max(np.abs(dz[:n + 1])))
        steps.append(step)
        size = 1.0 + float(np.max(np.abs(z[:n + 1])))
        if step <= 4 * EPS * size or (len(steps) > 2 and step >= steps[-2] and step < 1e-8):
            break
    G, D, H = _moore(residual, jacobian, z, n)
    y = z[:n + 1]
    size = 1.0 + float(np.max(np.abs(y)))
    res = float(np.max(np.abs(G)))
    try:
        cond = float(np.linalg.cond(D))
    except np.linalg.LinAlgError:
        cond = np.inf
    accuracy = max(step, EPS * cond * size)
    converged = (not msg and np.isfinite(res) and res <= 1e-10 * size and step <= 1e-8 * size
                 and abs(z[n + 1]) <= 1e-8 * size)
    if not converged and not msg:
        msg = (f"Newton on the extended system did not settle (max|G| = {res:.2g}, last step "
               f"{step:.2g}, mu = {z[n + 1]:.2g})")
    return BranchPointFit(y, z[n + 2:], z[n + 1], res, accuracy, converged, k, H, msg)


def crossing_branches(residual: Callable, jacobian: Callable, fit: BranchPointFit, t_branch):
    """``(kind, other_tangent)`` of the branch crossing the continued one at ``fit.point``.

    The two roots of the branching equation (module doc) are the tangents; the one
    least along ``t_branch`` (the continued branch's tangent) is the other branch's,
    returned as a unit vector with ``t_P >= 0``.  ``kind``:

    * ``"transcritical"``: the other branch crosses ``P = P*`` (``|t_P| >= VERTICAL``);
    * ``"pitchfork"``: it is vertical there and turns in ``P`` (corrected points at
      ``+-h`` along it lie on the same side of ``P*``, by ``~h^2``);
    * ``"branch-point"``: anything else -- a vertical branch that does not turn (a
      line of equilibria at fixed ``P``), no two real roots (not a simple crossing;
      ``other_tangent`` is then ``None``), or points along it that did not converge.
    """
    J = np.atleast_2d(jacobian(fit.point))
    N = np.linalg.svd(J)[2][-2:].T                    # (n+1, 2) null basis (rank n - 1)
    Q = N.T @ fit.hessian @ N
    lam, R = np.linalg.eigh(0.5 * (Q + Q.T))          # lam[0] <= lam[1]
    if not (np.all(np.isfinite(lam)) and lam[0] < -1e-8 * np.max(np.abs(lam))
            and lam[1] > 1e-8 * np.max(np.abs(lam))):
        return "branch-point", None
    tans = [N @ (R @ np.array([np.sqrt(lam[1]), s * np.sqrt(-lam[0])])) for s in (1, -1)]
    tans = [t / np.linalg.norm(t) for t in tans]
    tb = np.asarray(t_branch, dtype=float)
    tb = tb / np.linalg.norm(tb)
    other = min(tans, key=lambda t: abs(t @ tb))      # the one least along our branch
    other = other if other[-1] >= 0 else -other
    if abs(other[-1]) >= VERTICAL:
        return "transcritical", other
    dP = [_along(residual, jacobian, fit.point, other, s) for s in (1, -1)]
    h = 1e-3 * (1.0 + float(np.max(np.abs(fit.point))))
    if all(d is not None for d in dP) and dP[0] * dP[1] > 0 \
            and min(abs(dP[0]), abs(dP[1])) > 1e-6 * h * h:
        return "pitchfork", other
    return "branch-point", other


def _along(residual, jacobian, y, t, sign):
    """``P - P*`` of the point of the curve at ``t . (y' - y) = sign h`` or None: the
    continuation's corrector (:func:`~ddecont.continuation.corrector.bordered_newton`) from
    ``y + sign h t`` in the hyperplane normal to the unit vector ``t``."""
    size = 1.0 + float(np.max(np.abs(y)))
    h = 1e-3 * size
    params = ContinuationParameters(tol_residual=1e-12 * size, tol_step=1e-15, max_iterations=30)
    res = bordered_newton(residual, jacobian, y + sign * h * t, t, params, h=h)
    return float(res.x[-1] - y[-1]) if res.converged else None
