"""Continuation in scaled unknowns: the weighted norm of :func:`continue_curve`'s ``scale``.

With a scale vector ``s > 0`` (one entry per unknown) the curve ``F(x) = 0`` is continued
in the unknowns ``y = x / s`` (componentwise): the engine steps on
``G(y) = F(s * y)`` with Jacobian ``J_G(y) = J_F(s * y) diag(s)``.  Steps, tangents,
angles, corrections and closed-loop distances are therefore measured in the weighted
norm ``|dx|_s = sqrt(sum_j (dx_j / s_j)^2)``: a step ``h`` moves the unknown ``x_j`` by at
most ``h s_j``.  Choosing ``s_j`` as the width of a parameter's box, or a typical size
``1 + |x_j|`` of a state or frequency, makes one step a fixed fraction of every
coordinate's natural range, whatever the units.

Everything the caller sees is in the original unknowns: the branch's points and tangents
(``t_x = s * t_y / |s * t_y|``, a unit vector in the Euclidean norm), the special points,
the test functions and classifiers of the events (called with ``x`` and ``t_x``), the
callback's branch and the checkpoints.  The branch's ``steps`` and the events'
``arclength`` are pseudo-arclengths in the scaled norm.  The residual ``F`` is the same
function, so every point solves ``F = 0`` to the same ``tol_residual``; the Newton step
test ``|dy| <= tol_step (1 + |y|)`` is in the scaled unknowns.  Orientation: ``+1``/``None``
keeps ``det([J_F; t_x]) > 0`` (positive scales do not change that sign) and a reference
vector ``r`` keeps ``t_x . r > 0``.
"""

from __future__ import annotations

import numpy as np

from .events import Event

__all__ = ["Scaling", "check_scale"]


def check_scale(scale, size: int):
    """``scale`` as a float vector of length ``size`` with finite positive entries, or None."""
    if scale is None:
        return None
    s = np.asarray(scale, dtype=float).ravel()
    if s.size != size or not np.all(np.isfinite(s)) or not np.all(s > 0):
        raise ValueError(f"scale must be {size} finite positive numbers, got "
                         f"{np.asarray(scale).tolist()}")
    return s


def _unit(v):
    n = np.linalg.norm(v)
    return v / n if n > 0 else v


class Scaling:
    """The change of unknowns ``x = s * y`` and the wrappers that hide it from the caller."""

    def __init__(self, s):
        self.s = np.asarray(s, dtype=float)

    def to_y(self, x):
        return np.asarray(x, dtype=float) / self.s

    def to_x(self, y, t=None):
        """``(x, t_x)``: a point and its unit tangent in the original unknowns."""
        x = self.s * np.asarray(y, dtype=float)
        return x, (None if t is None else _unit(self.s * np.asarray(t, dtype=float)))

    def residual(self, F):
        s = self.s
        return lambda y: F(s * y)

    def jacobian(self, jac):
        s = self.s
        return lambda y: np.atleast_2d(np.asarray(jac(s * y), dtype=float)) * s

    def direction(self, direction):
        """The orientation in ``y``: ``t_x . r > 0`` is ``t_y . (s r) > 0``."""
        if direction is None or np.ndim(direction) == 0:
            return direction
        return self.s * np.asarray(direction, dtype=float).ravel()

    def event(self, e: Event) -> Event:
        """``e`` evaluated on the original unknowns (test function and classifier)."""
        to_x = self.to_x

        def g(y, t):
            return e(*to_x(y, t))

        classify = None
        if e.classify is not None:
            def classify(y, t, _c=e.classify):
                return _c(*to_x(y, t))
        return Event(e.kind, g, uses_tangent=True, terminal=e.terminal, classify=classify,
                     data=e.data)
