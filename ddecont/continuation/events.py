"""Events along a branch: test functions whose sign change marks a special point.

An :class:`Event` wraps a scalar test function ``g(x)`` (or ``g(x, t)`` with
the oriented unit tangent ``t``, for turning points).  After every accepted
step ``x_k -> x_{k+1}`` of pseudo-arclength ``h`` along the predictor
direction ``d``, a sign change ``g(x_k) g(x_{k+1}) < 0`` is located on the
curve: with ``c(s)`` the point of the curve on the hyperplane
``d . (x - x_k - s d) = 0`` (found by the bordered Newton corrector started
from the chord ``x_k + (s/h)(x_{k+1} - x_k)``, which lies on that hyperplane),
``phi(s) = g(c(s), t(c(s)))`` is solved for ``s`` in ``[0, h]`` by Brent's
method (secant / inverse-quadratic steps safeguarded by bisection) to
``event_tol`` in ``s``.  The located point is therefore on the curve to the
corrector's tolerance, not merely interpolated.
"""

from __future__ import annotations

from typing import Callable, NamedTuple

import numpy as np

from .corrector import bordered_newton
from .linalg import SingularJacobian, tangent_vector
from .special import SpecialKind, parse_kind

__all__ = ["Event", "LocatedEvent", "turning_point_event", "locate_on_step"]


class Event:
    """A test function whose sign change along the branch is a special point.

    Parameters
    ----------
    kind : SpecialKind or str
        Kind recorded in the :class:`~ddecont.continuation.special.SpecialPoint`
        (a :class:`~ddecont.continuation.special.SpecialKind` when it is one, old
        spellings such as ``"zero_hopf"`` included; otherwise the user's label).
    function : callable
        ``g(x) -> float``, or ``g(x, t) -> float`` when ``uses_tangent``.
    uses_tangent : bool
        Pass the oriented unit tangent as the second argument.
    terminal : bool
        Stop the continuation at the first located zero (status
        ``"completed"``).
    classify : callable, optional
        ``classify(x, t) -> dict`` of extra data recorded with the point.
    data : dict, optional
        Fixed data recorded with every point of this event (e.g. a turning
        point's ``{"parameter": name, "coordinate": index}``).
    """

    def __init__(self, kind, function: Callable, *, uses_tangent: bool = False,
                 terminal: bool = False, classify: Callable | None = None,
                 data: dict | None = None):
        if not callable(function):
            raise ValueError(f"event {kind!r}: function must be callable")
        self.kind, par = parse_kind(kind)   # an old "turning_point[a]": kind and parameter
        self.function = function
        self.uses_tangent = bool(uses_tangent)
        self.terminal = bool(terminal)
        self.classify = classify
        self.data = dict(data or {})
        if par is not None:
            self.data.setdefault("parameter", par)

    def __call__(self, x, t) -> float:
        v = self.function(x, t) if self.uses_tangent else self.function(x)
        return float(np.real(v))

    def __repr__(self):
        flags = ", terminal" if self.terminal else ""
        par = self.data.get("parameter")
        label = str(self.kind) if par is None else f"{self.kind}[{par}]"
        return f"Event({label!r}{flags})"


def turning_point_event(index: int, name: str | None = None) -> Event:
    """Turning point (fold of the curve) in coordinate ``index``: ``g = t[index]``.

    At a turning point with respect to ``x[index]`` the tangent is orthogonal
    to that axis, so the tangent component changes sign there.  The points are of
    kind ``turning-point`` with ``data["parameter"]`` = ``name`` (default
    ``str(index)``) and ``data["coordinate"]`` = ``index``.
    """
    index = int(index)
    label = name if name is not None else str(index)
    return Event(SpecialKind.TURNING_POINT, lambda x, t: t[index], uses_tangent=True,
                 data={"parameter": str(label), "coordinate": index})


class LocatedEvent(NamedTuple):
    """A zero of an event's test function on one continuation step.

    ``s``: arclength from the step's start; ``x``, ``t``: the point and its unit
    tangent; ``value``: the test function there; ``residual``, ``iterations``: of the
    corrector; ``located``: whether the zero was bracketed and converged
    (otherwise the nearer end point, and ``message`` says why).
    """

    s: float
    x: np.ndarray
    t: np.ndarray
    value: float
    residual: float
    iterations: int
    located: bool
    message: str


def locate_on_step(F, jac, fn: Callable[[np.ndarray, np.ndarray], float], x0, t0, g0, x1, t1,
                   g1, d, h, params):
    """Locate the zero of ``fn(c(s), t(c(s)))`` for ``s`` in ``(0, h)`` (see module docstring).

    Returns a :class:`LocatedEvent`.  When the corrector fails inside the
    bracket the nearer end point is returned with ``located=False`` and the
    reason in ``message``.
    """
    x0 = np.asarray(x0, dtype=float)
    cache = {}

    def point(s):
        if s in cache:
            return cache[s]
        if s <= 0:
            out = (x0, t0, g0, 0.0, 0)
        elif s >= h:
            out = (x1, t1, g1, 0.0, 0)
        else:
            x_pred = x0 + s * d
            x_start = x0 + (s / h) * (x1 - x0)
            res = bordered_newton(F, jac, x_pred, d, params, h=h, x_start=x_start)
            if not res.converged:
                raise _LocateFailure(f"corrector failed at s={s:.6g}: {res.message}")
            try:
                t = tangent_vector(res.jacobian if res.jacobian is not None else jac(res.x),
                                   reference=d)
            except SingularJacobian as exc:
                raise _LocateFailure(f"singular Jacobian at s={s:.6g}: {exc}") from None
            out = (res.x, t, fn(res.x, t), res.residual, res.iterations)
        cache[s] = out
        return out

    from scipy.optimize import brentq  # here: importing the engine costs no scipy.optimize

    try:
        s = brentq(lambda s: point(s)[2], 0.0, h, xtol=params.event_tol, rtol=4 * np.finfo(float).eps,
                   maxiter=params.event_max_iterations)
        x, t, v, r, it = point(s)
        # Newton's Jacobian is from the last-but-one iterate; recompute the tangent there
        t = tangent_vector(jac(x), reference=d)
        return LocatedEvent(s, x, t, fn(x, t), r, it, True, "located")
    except (_LocateFailure, RuntimeError, ValueError, SingularJacobian) as exc:
        near0 = abs(g0) <= abs(g1)
        x, t, v = (x0, t0, g0) if near0 else (x1, t1, g1)
        return LocatedEvent(0.0 if near0 else h, x, t, v, np.nan, 0, False,
                            f"not located: {exc}")


class _LocateFailure(Exception):
    pass
