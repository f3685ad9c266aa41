"""The points of an equilibrium branch where a real root passes through ``lam = 0``.

Found as zeros of ``det dF/dx`` by the continuation's event machinery
(:mod:`ddecont.bifurcation.equilibria`), each becomes one record of JSON
``type`` ``"fold"`` (the contract: a real root through 0), told apart by
:func:`~ddecont.bifurcation.branch_point.zero_eigenvalue_kind` and its
``bifurcation`` key:

* ``"fold"``: a turning point in ``P``, refined by Newton on the fold system
  ``F = 0, f(0) = 0`` (regular there);
* ``"transcritical"`` / ``"pitchfork"`` / ``"branch-point"``: another branch
  crosses (``rank [F_x F_P] = n - 1``), where the fold system is singular;
  located on Moore's extended system
  (:func:`~ddecont.bifurcation.branch_point.locate_branch_point`), with the
  crossing branch's unit tangent under ``other_tangent``.

Every record has ``branch_point`` (bool), ``bifurcation`` and ``accuracy``, the
estimated max error of its coordinates (``|D^-1| (|G| + eps |D| (1 + |y|))`` of the
system it was solved on, at most the width of the branch step it lies in;
``null`` when unknown).  ``residual`` is ``max |G|`` of that system (Moore's for a
branch point, whose unfolding unknown is reported as ``mu``, ``~0``).  A branch
point that the regular system did not settle on keeps the fold system's point
with status ``not_converged``, ``accuracy`` null and a ``message``.
"""

from __future__ import annotations

import numpy as np

from ..continuation.branch import SpecialKind, SpecialPoint, Status
from ..errors import ContinuationError
from .blocks import fold_block
from .branch_point import EPS, crossing_branches, locate_branch_point, zero_eigenvalue_kind
from .systems import DefiningSystem

__all__ = ["fold_point", "error_estimate"]

#: Fallback classification: ``sigma_min([F_x F_P]) / |J|`` below this is a branch point.
RANK_TOL = 1e-5


def error_estimate(D, residual, y) -> float:
    """``|D^-1| (|G| + eps |D| (1 + |y|))``: the error bound of Newton's last iterate of a
    square system with matrix ``D`` and residual ``max|G|``; ``nan`` when ``D`` is singular."""
    try:
        s = np.linalg.svd(np.atleast_2d(D), compute_uv=False)
    except np.linalg.LinAlgError:
        return float("nan")
    if not (np.all(np.isfinite(s)) and s[-1] > 0):
        return float("nan")
    size = 1.0 + float(np.max(np.abs(y)))
    return float((residual + EPS * s[0] * size) / s[-1])


def _rank_deficient(prob, y) -> bool:
    s = np.linalg.svd(np.atleast_2d(prob.jacobian(y)), compute_uv=False)
    return bool(s[-1] <= RANK_TOL * max(s[0], 1e-300))


def fold_point(cf, prob, b, ev):
    """The ``fold``-type record of the ``det dF/dx`` event ``ev`` on branch ``b``.

    Counts equal on both sides (a turning point in ``P`` where no root
    crosses, e.g. a branch turning vertical next to a singularity) make it a
    ``turning-point``.
    """
    i = ev.index
    before = b.unstable[i - 1] if i > 0 else None
    after = b.unstable[i + 1] if i + 1 < len(b.unstable) else None
    pts = b.branch.points
    near = pts[max(i - 1, 0):i + 2]  # the point lies between its neighbours on the branch
    lo_b, hi_b = near.min(axis=0), near.max(axis=0)
    pad = 1e-9 * (1 + np.abs(near).max(axis=0))
    kind = zero_eigenvalue_kind(prob.jacobian, pts, b.branch.tangents, i)
    if kind is None:
        try:
            kind = "branch-point" if _rank_deficient(prob, ev.point) else "fold"
        except (ArithmeticError, ValueError, np.linalg.LinAlgError):
            kind = "fold"
    if kind == "branch-point":
        y, status, data = _branch_point(prob, ev, lo_b - pad, hi_b + pad)
        res = data.pop("residual")
        if y is None:   # the regular system failed: the fold system's answer, not trusted
            y, _, res, _ = _fold(cf, prob, ev, lo_b - pad, hi_b + pad)
    else:
        y, status, res, data = _fold(cf, prob, ev, lo_b - pad, hi_b + pad)
    turning = ev.tangent is not None and abs(ev.tangent[-1]) < 1e-3
    sk = SpecialKind.FOLD
    if before is not None and before == after:
        sk = SpecialKind.TURNING_POINT
    return SpecialPoint(sk, i, y, ev.value, ev.tangent, ev.arclength,
                        {"branch": b.name, "turning_point": bool(turning), **data},
                        params={prob.free: y[-1]}, state=dict(zip(prob.state, y[:-1])),
                        unstable_before=before, unstable_after=after, residual=res,
                        status=status)


def _fold(cf, prob, ev, lo, hi):
    """A genuine fold: Newton on ``F = 0, f(0) = 0`` from the event's point."""
    square = DefiningSystem(prob.names, [prob.block, fold_block(cf)], prob.fixed, "fold")
    status = Status.LOCATED
    try:
        y = square.solve(ev.point)
        if np.any(y < lo) or np.any(y > hi):
            raise ContinuationError("Newton left the step")
    except (ContinuationError, ValueError, ArithmeticError):
        y = _fold_in_p(square, ev.point, lo[-1], hi[-1])
        if y is None:
            y = ev.point
            status = Status.LOCATED if ev.data.get("located", True) else Status.NOT_CONVERGED
    res = float(np.max(np.abs(square.residual(y))))
    try:
        acc = error_estimate(square.jacobian(y), res, y)
    except (ArithmeticError, ValueError):
        acc = float("nan")
    # the point lies between its neighbours on the branch, and so does the fold
    acc = min(acc, float(np.max(hi - lo))) if np.isfinite(acc) else float(np.max(hi - lo))
    return y, status, res, {"bifurcation": "fold", "branch_point": False,
                            "accuracy": acc if np.isfinite(acc) else None}


def _fold_in_p(square, y0, lo, hi):
    """Fallback where Newton on ``F = 0, f(0) = 0`` meets a singular Jacobian: solve
    ``f(0) = 0`` for ``P`` alone at the event's state; kept only if the whole residual
    is then below 1e-10."""
    from scipy.optimize import brentq

    def g(P):
        y = np.array(y0, dtype=float)
        y[-1] = P
        return float(square.residual(y)[-1])

    try:
        if not np.sign(g(lo)) != np.sign(g(hi)):
            return None
        P = brentq(g, lo, hi, xtol=1e-14 * (1 + abs(lo) + abs(hi)))
    except (ValueError, ArithmeticError):
        return None
    y = np.array(y0, dtype=float)
    y[-1] = P
    return y if np.max(np.abs(square.residual(y))) < 1e-10 else None


def _branch_point(prob, ev, lo, hi):
    """A branch point: Moore's extended system from the event's point, kept when it
    settles inside the step; otherwise the event's point, ``not_converged``."""
    data = {"branch_point": True}
    try:
        fit = locate_branch_point(prob.residual, prob.jacobian, ev.point)
        ok = fit.converged and not (np.any(fit.point < lo) or np.any(fit.point > hi))
        if fit.converged and not ok:
            fit.message = "Newton on the extended system left the step"
    except (ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
        fit, ok = None, False
        msg = f"the extended system failed: {exc}"
    if not ok:
        data.update(bifurcation="branch-point", accuracy=None, residual=None,
                    message=(fit.message if fit is not None else msg)
                    + "; the point is the fold system's (F = 0, f(0) = 0), which is "
                      "singular at a branch point: its accuracy is about sqrt(eps) only")
        return None, Status.NOT_CONVERGED, data
    t = ev.tangent if ev.tangent is not None else np.eye(len(fit.point))[-1]
    try:
        crossing, other = crossing_branches(prob.residual, prob.jacobian, fit, t)
    except (ArithmeticError, ValueError, np.linalg.LinAlgError):
        crossing, other = "branch-point", None
    data.update(bifurcation=crossing, accuracy=fit.accuracy, mu=fit.mu,
                residual=fit.residual)
    if other is not None:
        data["other_tangent"] = dict(zip(prob.names, (float(c) for c in other)))
    return fit.point, Status.LOCATED, data
