"""One continuation run's stepping: predict, correct, accept or reject, locate events.

:class:`ContinuationRun` holds the state of a run of
:func:`~ddecont.continuation.driver.continue_curve` (current point and tangent, step
size, event values, arclength); :func:`record_hits` appends an accepted step's event
points to the branch being recorded.  Every tolerance comes from the run's
:class:`~ddecont.continuation.parameters.ContinuationParameters`.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from .special import SpecialKind, SpecialPoint
from .corrector import bordered_newton
from .events import Event, LocatedEvent, locate_on_step
from .linalg import SingularJacobian, tangent_vector
from .predictor import make_predictor
from .stepcontrol import StepController

__all__ = ["ContinuationRun", "EventHit", "record_hits", "coordinate_label"]


def coordinate_label(i, names=None) -> str:
    """How a message names coordinate ``i``: its name, or ``x[i]`` without names."""
    return f"x[{i}]" if names is None else str(names[i])


class EventHit(NamedTuple):
    """An event found on a step: where (:class:`~.events.LocatedEvent`) and which."""

    at: LocatedEvent
    event: Event


class ContinuationRun:
    """State of one continuation run: the current point, step size, events, arclength."""

    def __init__(self, F, jac, p, events, bound_events, names=None):
        self.F, self.jac, self.p, self.names = F, jac, p, names
        self.events, self.n_user = events + bound_events, len(events)
        self.predictor = make_predictor(p.predictor)
        self.control = StepController(p)
        self.h, self.x_prev, self.s_total, self.accepted = p.h_initial, None, 0.0, 0

    def begin(self, x, t):
        self.x, self.t = x, t
        self.x_start, self.t_start = x.copy(), t.copy()
        self.g = [e(x, t) for e in self.events]
        self.g_start = list(self.g)

    def try_step(self):
        """Predict and correct; ``(result, new tangent, direction, reason)`` with
        ``reason`` the cause of a rejection (``None``: accept)."""
        p, h = self.p, self.h
        x_pred, d = self.predictor.predict(self.x, self.t, h, self.x_prev)
        res = bordered_newton(self.F, self.jac, x_pred, d, p, h=h)
        if not res.converged:
            return res, None, d, res.message
        try:
            t_new = tangent_vector(self.jac(res.x), reference=self.t)
        except SingularJacobian as exc:
            return res, None, d, f"singular Jacobian: {exc}"
        cosang = float(np.clip(np.dot(self.t, t_new), -1, 1))
        corr = float(np.linalg.norm(res.x - x_pred))
        if math.acos(cosang) > p.max_angle:
            return res, t_new, d, f"tangent turned by {math.acos(cosang):.3g} rad"
        if corr > p.max_correction * h:
            return res, t_new, d, f"correction {corr:.3g} larger than {p.max_correction} * h"
        return res, t_new, d, None

    def reject(self) -> bool:
        """Shrink the step; ``False`` when it is already at ``h_min``."""
        h_new = self.control.after_reject(self.h)
        if h_new is None:
            return False
        self.h = h_new
        return True

    def _closes(self, x_new, t_new) -> bool:
        """Whether the step from ``x`` to ``x_new`` passes the start point (a closed loop)."""
        p, x = self.p, self.x
        if self.accepted + 1 < p.closed_loop_min_steps:
            return False
        seg = x_new - x
        u = float(np.dot(self.x_start - x, seg) / max(np.dot(seg, seg), np.finfo(float).tiny))
        dist = float(np.linalg.norm(x + min(max(u, 0.0), 1.0) * seg - self.x_start))
        return (-p.closed_loop_slack <= u <= 1 + p.closed_loop_slack
                and dist <= p.closed_loop_tol * self.h and np.dot(t_new, self.t_start) > 0)

    def _hits(self, res, x_new, t_new, g_new, d, s_end, closing, last_residual) -> list:
        """Events whose test function changes sign on the step, located, in arclength order."""
        found = []
        for k, e in enumerate(self.events):
            g0, g1 = self.g[k], g_new[k]
            is_bound = k >= self.n_user
            if is_bound:
                crossed = g1 > 0
            else:  # a zero at the previous point was recorded there already
                crossed = g0 != 0 and (g0 * g1 < 0 or g1 == 0)
                if closing and g1 == 0:
                    crossed = False  # a zero at the start point is the start itself
            if not crossed:
                continue
            if g1 == 0:
                at = LocatedEvent(s_end, x_new, t_new, 0.0, res.residual, res.iterations, True,
                                  "zero at step end")
            elif is_bound and g0 >= 0:
                at = LocatedEvent(0.0, self.x, self.t, g0, last_residual, 0, True,
                                  "start on boundary")
            else:
                at = locate_on_step(self.F, self.jac, lambda xx, tt, e=e: e(xx, tt), self.x,
                                    self.t, g0, x_new, t_new, g1, d, s_end, self.p)
            found.append(EventHit(at, e))
        found.sort(key=lambda f: f.at.s)
        return found

    def accept(self, res, t_new, d, rec):
        """Record the accepted step and its events; ``(status, message)`` when the run ends."""
        x_new, s_end = res.x, self.h
        g_new = [e(x_new, t_new) for e in self.events]
        closing = self._closes(x_new, t_new)
        if closing:
            x_new, t_new = self.x_start.copy(), self.t_start.copy()
            s_end = float(np.dot(d, self.x_start - self.x))
            g_new = list(self.g_start)
        hits = self._hits(res, x_new, t_new, g_new, d, s_end, closing, rec.residuals[-1])
        stop = record_hits(rec, hits, s_end, self.s_total, x_new, t_new, res)
        self.accepted += 1
        if stop is not None:
            self.s_total += stop.at.s
            ev = stop.event
            if ev.kind == SpecialKind.BOUNDS:
                i = ev.data["coordinate"]
                x_stop = rec.to_x(stop.at.x)[0]
                return "bounds", (f"left the parameter box at "
                                  f"{coordinate_label(i, self.names)} = {x_stop[i]:.12g}")
            return "completed", f"terminal event {str(ev.kind)!r}"
        self.s_total += s_end
        if closing:
            return "closed_loop", (f"returned to the start point after {self.accepted} steps "
                                   f"(arclength {self.s_total:.6g})")
        self.x_prev, self.x, self.t, self.g = self.x, x_new, t_new, g_new
        self.h = self.control.after_accept(self.h, res.iterations)
        return None


def record_hits(rec, hits, s_end, s_total, x_new, t_new, res):
    """Append the step's event points and its end point to ``rec``; the terminal hit, if any."""
    def record(idx, hit):
        at, e = hit
        data = {"located": at.located, "message": at.message, **e.data}
        if e.classify is not None:
            data.update(e.classify(at.x, at.t))
        x, t = rec.to_x(at.x, at.t)
        rec.events.append(SpecialPoint(e.kind, idx, x, at.value, t, s_total + at.s, data))

    stop, s_prev, at_end = None, 0.0, []
    for hit in hits:
        at = hit.at
        if at.s >= s_end:
            at_end.append(hit)
        else:
            if at.s <= 0:
                idx = len(rec.points) - 1
            else:
                idx = rec.add(at.x, at.t, at.s - s_prev, at.residual, at.iterations,
                              s_total + at.s)
                s_prev = at.s
            record(idx, hit)
        if hit.event.terminal:
            stop = hit
            break
    if stop is None or stop.at.s >= s_end:
        idx = rec.add(x_new, t_new, s_end - s_prev, res.residual, res.iterations, s_total + s_end)
        for hit in at_end:
            record(idx, hit)
    return stop
