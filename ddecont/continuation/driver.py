"""The continuation driver: :func:`continue_curve` and :func:`continue_both_ways`.

Pseudo-arclength continuation of the solution curve of ``F(x) = 0``,
``F: R^(n+1) -> R^n``, from a point ``x0`` near the curve:

1. ``x0`` is pulled onto the curve by minimum-norm Newton (failure raises
   :class:`~ddecont.errors.ContinuationError`, the only error raised after
   input checking);
2. repeat: predict ``x_p = x_k + h d`` (tangent or secant
   :mod:`~ddecont.continuation.predictor`), correct by Newton on the bordered
   system ``[F(x); d.(x - x_p)] = 0`` (:mod:`~ddecont.continuation.corrector`),
   accept or reject, adapt ``h`` (:mod:`~ddecont.continuation.stepcontrol`),
   locate events and boundary crossings on the accepted step
   (:mod:`~ddecont.continuation.events`);
3. stop on leaving the parameter box (``"bounds"``), on the step budget
   (``"max_steps"``), on returning to ``x0`` (``"closed_loop"``), on a terminal
   event or a callback request (``"completed"``), or when the corrector fails
   at the minimum step (``"failed"``).  Whatever the end, the branch computed
   so far is returned with its ``status`` and a ``message``.
"""

from __future__ import annotations

import math
from typing import Callable, Mapping, Sequence

import numpy as np

from ..errors import ContinuationError
from .branch import Branch, join
from .special import SpecialKind
from .corrector import gauss_newton
from .events import Event
from .linalg import SingularJacobian, as_residual, finite_difference_jacobian, tangent_vector
from .run import ContinuationRun, coordinate_label
from .parameters import DEFAULT_PARAMETERS, ContinuationParameters
from .scaling import Scaling, check_scale

__all__ = ["continue_curve", "continue_both_ways", "normalise_bounds", "coordinate_label"]


def normalise_bounds(bounds, size: int, names=None) -> list:
    """``[(index, lo, hi), ...]`` from a mapping ``{index or name: (lo, hi)}`` or a sequence.

    A sequence has one entry per coordinate, each ``None`` or ``(lo, hi)``;
    ``lo``/``hi`` may be ``None`` or infinite for a one-sided bound.
    """
    if bounds is None:
        return []
    if isinstance(bounds, Mapping):
        items = list(bounds.items())
    else:
        items = list(enumerate(bounds))
        if len(items) != size:
            raise ValueError(f"bounds: got {len(items)} entries for {size} coordinates")
    out = []
    for key, b in items:
        if isinstance(key, str):
            if names is None or key not in names:
                raise ValueError(f"bounds: unknown coordinate {key!r} (names {names})")
            key = list(names).index(key)
        if not isinstance(key, (int, np.integer)) or not 0 <= key < size:
            raise ValueError(f"bounds: coordinate index {key!r} out of range 0..{size - 1}")
        if b is None:
            continue
        try:
            lo, hi = b
        except (TypeError, ValueError):
            raise ValueError(f"bounds for coordinate {key}: expected (lo, hi), got {b!r}") from None
        lo = -math.inf if lo is None else float(lo)
        hi = math.inf if hi is None else float(hi)
        if math.isnan(lo) or math.isnan(hi) or not lo < hi:
            raise ValueError(f"bounds for coordinate {key}: need lo < hi, got ({lo}, {hi})")
        out.append((int(key), lo, hi))
    return out


def _bound_events(bounds, names=None) -> list:
    """Terminal events ``g = x_i - hi`` and ``g = lo - x_i`` (positive outside), of kind
    ``bounds`` with ``data`` ``parameter`` (the name, or ``str(i)``), ``coordinate`` ``i``
    and ``side`` (``"lo"``/``"hi"``)."""
    evs = []
    for i, lo, hi in bounds:
        par = str(i) if names is None else str(names[i])
        for side, end, g in (("hi", hi, lambda x, i=i, hi=hi: x[i] - hi),
                             ("lo", lo, lambda x, i=i, lo=lo: lo - x[i])):
            if math.isfinite(end):
                evs.append(Event(SpecialKind.BOUNDS, g, terminal=True,
                                 data={"parameter": par, "coordinate": i, "side": side}))
    return evs


class _Recorder:
    """Accumulates the branch while the continuation runs.

    With a :class:`~.scaling.Scaling` the run's points and tangents (scaled unknowns) are
    stored in the original unknowns (:meth:`to_x`)."""

    def __init__(self, names, meta, scaling=None):
        self.points, self.tangents, self.steps = [], [], []
        self.residuals, self.iterations, self.events = [], [], []
        self.arclength = [0.0]
        self.names, self.meta, self.scaling = names, meta, scaling

    def to_x(self, x, t=None):
        """``(x, t)`` in the original unknowns."""
        if self.scaling is None:
            return x, t
        return self.scaling.to_x(x, t)

    def add(self, x, t, step, residual, iterations, s_total):
        x, t = self.to_x(x, t)
        self.points.append(np.array(x, dtype=float))
        self.tangents.append(np.array(t, dtype=float))
        self.steps.append(float(step))
        self.residuals.append(float(residual))
        self.iterations.append(int(iterations))
        self.arclength.append(s_total)
        return len(self.points) - 1

    def branch(self, status="running", message="") -> Branch:
        m = len(self.points[0]) if self.points else 0
        pts = np.array(self.points) if self.points else np.zeros((0, m))
        tans = np.array(self.tangents) if self.tangents else np.zeros((0, m))
        return Branch(pts, tans, self.steps, self.residuals, self.iterations, list(self.events),
                      status, message, self.names, self.meta)


def _orient(J, direction):
    J = np.atleast_2d(np.asarray(J, dtype=float))
    if direction is None:
        return tangent_vector(J)
    if np.ndim(direction) == 0:
        sgn = float(direction)
        if sgn not in (1.0, -1.0):
            raise ValueError(f"direction must be +1, -1, a vector or None, got {direction!r}")
        return sgn * tangent_vector(J)
    ref = np.asarray(direction, dtype=float).ravel()
    if ref.size != J.shape[1] or not np.all(np.isfinite(ref)) or not np.any(ref):
        raise ValueError(f"direction vector must be finite, non-zero, of length {J.shape[1]}")
    t = tangent_vector(J, reference=ref)
    if abs(np.dot(t, ref)) < 1e-12 * np.linalg.norm(ref):
        raise ValueError("direction vector is orthogonal to the tangent; it fixes no orientation")
    return t


def continue_curve(F: Callable, x0, *, jac: Callable | None = None, direction=None,
                   params: ContinuationParameters | None = None,
                   events: Sequence[Event] = (), bounds=None, names=None,
                   callback: Callable | None = None, checkpoint=None,
                   meta: dict | None = None, scale=None) -> Branch:
    """Continue the curve ``F(x) = 0`` from ``x0`` by pseudo-arclength.

    Parameters
    ----------
    F : callable
        ``F(x) -> array (n,)`` for ``x`` in R^(n+1).
    x0 : array_like (n+1,)
        Start guess; corrected onto the curve first.
    jac : callable, optional
        Analytic Jacobian ``jac(x) -> (n, n+1)``.  Default: central finite
        differences (:func:`~ddecont.continuation.linalg.finite_difference_jacobian`
        with ``params.fd_step``).
    direction : None, +1, -1 or array_like (n+1,)
        Initial orientation: ``None`` or ``+1`` the tangent with
        ``det([J; t]) > 0``, ``-1`` the opposite one, a vector ``r`` the
        tangent with ``t . r > 0``.
    params : ContinuationParameters, optional
    events : sequence of Event
        Test functions located along the branch (special points in ``branch.events``).
    bounds : mapping or sequence, optional
        Parameter box (:func:`normalise_bounds`); the crossing of its boundary is
        located, appended as the last point (kind ``"bounds"``, ``data["coordinate"]``
        ``i``) and ends the run with status ``"bounds"``.  The start must lie inside
        the box.
    names : sequence of str, optional
        Coordinate names; ``bounds`` may then use names.
    callback : callable, optional
        ``callback(branch, step) -> bool``, called after every accepted step with
        the branch so far; returning ``True`` stops (status ``"completed"``).
    checkpoint : path, optional
        Save the branch (JSON, atomic replace) every ``params.checkpoint_every``
        steps, at the end, and on ``KeyboardInterrupt`` (then re-raised).
    meta : dict, optional
        Stored in ``branch.meta``.
    scale : array_like (n+1,), optional
        Positive typical sizes ``s`` of the unknowns: the curve is continued in
        ``y = x / s``, so steps (``params.h_*``), tangent angles, corrections and the
        closed-loop test are measured in the norm ``sqrt(sum_j (dx_j / s_j)^2)``
        (:mod:`~ddecont.continuation.scaling`; e.g. box widths for parameters and
        ``1 + |x_j|`` for states).  Points, tangents, events and callbacks stay in ``x``;
        ``branch.steps`` and event arclengths are in the scaled norm and
        ``branch.meta["scale"]`` records ``s``.  Default: no scaling (``s = 1``).

    Returns
    -------
    Branch

    Raises
    ------
    ValueError
        Malformed input (non-finite ``x0``, wrong residual size, bad bounds,
        start outside the box).
    ContinuationError
        ``x0`` cannot be corrected onto the curve, or the curve has no unique
        tangent there.
    """
    p = DEFAULT_PARAMETERS if params is None else params
    x0, jac, jac_kind = _check_inputs(F, x0, jac, p, names, events)
    box = normalise_bounds(bounds, x0.size, names)
    names = None if names is None else tuple(names)
    events, bound_events = list(events), _bound_events(box, names)
    s = check_scale(scale, x0.size)
    meta = dict(meta or {})
    scaling = None
    if s is not None:
        scaling = Scaling(s)
        F, jac, x0 = scaling.residual(F), scaling.jacobian(jac), scaling.to_y(x0)
        direction = scaling.direction(direction)
        events = [scaling.event(e) for e in events]
        bound_events = [scaling.event(e) for e in bound_events]
        meta["scale"] = [float(v) for v in s]
    run = ContinuationRun(F, jac, p, events, bound_events, names)
    rec = _Recorder(names, meta, scaling)
    x, t, start = _start(F, jac, x0, p, box, direction, rec)
    meta.setdefault("jacobian", jac_kind)
    meta.setdefault("predictor", p.predictor)
    rec.add(x, t, 0.0, start.residual, start.iterations, 0.0)
    run.begin(x, t)
    save = _saver(rec, run, checkpoint)
    try:
        status, message = _steps(run, rec, p, callback, checkpoint, save)
    except KeyboardInterrupt:
        save()
        raise
    branch = rec.branch(status, message)
    if checkpoint is not None:
        branch.save(checkpoint)
    return branch


def _saver(rec, run, checkpoint):
    def save():
        if checkpoint is not None:
            rec.branch("running", f"checkpoint after {run.accepted} steps").save(checkpoint)
    return save


def _steps(run, rec, p, callback, checkpoint, save):
    """Step until the run ends; ``(status, message)``."""
    while run.accepted < p.max_steps:
        res, t_new, d, reason = run.try_step()
        if reason is not None:
            if not run.reject():
                return "failed", (f"corrector failed at the minimum step h_min={p.h_min:g} "
                                  f"near x={rec.to_x(run.x)[0].tolist()} after "
                                  f"{run.accepted} steps: "
                                  f"{reason}")
            continue
        end = run.accept(res, t_new, d, rec)
        if end is not None:
            return end
        if callback is not None and callback(rec.branch("running"), run.accepted):
            return "completed", f"stopped by callback after {run.accepted} steps"
        if checkpoint is not None and run.accepted % p.checkpoint_every == 0:
            save()
    return "max_steps", f"step budget of {p.max_steps} steps used"


def _check_inputs(F, x0, jac, p, names, events):
    """Checked ``x0`` (float vector), the Jacobian to use and its kind."""
    if not isinstance(p, ContinuationParameters):
        raise ValueError(f"params must be a ContinuationParameters, got {type(p).__name__}")
    x0 = np.asarray(x0, dtype=float).ravel()
    if x0.size < 1 or not np.all(np.isfinite(x0)):
        raise ValueError(f"x0 must be a non-empty finite vector, got {x0.tolist()}")
    r0 = as_residual(F, x0)
    if r0.size != x0.size - 1:
        raise ValueError(f"F must map R^{x0.size} to R^{x0.size - 1}, got {r0.size} components")
    if names is not None and len(names) != x0.size:
        raise ValueError(f"names: {len(names)} names for {x0.size} coordinates")
    if jac is None:
        def jac(x, _F=F, _h=p.fd_step):
            return finite_difference_jacobian(_F, x, _h)
        jac_kind = "finite differences"
    else:
        jac_kind = "analytic"
        J0 = np.atleast_2d(np.asarray(jac(x0), dtype=float))
        if J0.shape != (x0.size - 1, x0.size):
            raise ValueError(f"jac must return shape {(x0.size - 1, x0.size)}, got {J0.shape}")
    for e in events:
        if not isinstance(e, Event):
            raise ValueError(f"events must be Event objects, got {e!r}")
    return x0, jac, jac_kind


def _start(F, jac, x0, p, box, direction, rec):
    """The start point corrected onto the curve, its oriented tangent, the corrector result
    (in the run's unknowns; ``rec`` converts to the original ones for the box check)."""
    start = gauss_newton(F, jac, x0, p)
    if not start.converged:
        raise ContinuationError(f"start point could not be corrected onto the curve: "
                                f"{start.message}")
    x = start.x
    xo = rec.to_x(x)[0]
    for i, lo, hi in box:
        if not lo <= xo[i] <= hi:
            raise ValueError(f"start point has {coordinate_label(i, rec.names)} = "
                             f"{xo[i]:.6g} outside the bounds [{lo:.6g}, {hi:.6g}]")
    try:
        t = _orient(jac(x), direction)
    except SingularJacobian as exc:
        raise ContinuationError(f"no unique tangent at the start point: {exc}") from None
    return x, t, start


def continue_both_ways(F: Callable, x0, *, direction=None, **kw) -> Branch:
    """Continue from ``x0`` in both directions and join the halves into one branch.

    The backward half (``-direction``) is reversed and the forward half
    appended (:func:`~ddecont.continuation.branch.join`); ``branch.meta``
    records ``start_index`` (where ``x0``'s corrected point sits) and both
    halves' statuses.  A closed loop found by the forward half is returned as
    it is (the backward half would retrace it).  Keywords as :func:`continue_curve`
    (a ``checkpoint`` path is used for the forward half, with ``.backward``
    appended for the other).
    """
    ckpt = kw.pop("checkpoint", None)
    fwd = continue_curve(F, x0, direction=direction, checkpoint=ckpt, **kw)
    if fwd.status == "closed_loop":
        return fwd
    back_dir = -fwd.tangents[0]
    bwd = continue_curve(F, fwd.points[0], direction=back_dir,
                         checkpoint=None if ckpt is None else f"{ckpt}.backward", **kw)
    return join(bwd, fwd)
