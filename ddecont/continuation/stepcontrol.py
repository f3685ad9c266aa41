"""Adaptive step control for pseudo-arclength continuation.

The rule (all factors in :class:`~ddecont.continuation.parameters.ContinuationParameters`):

* accepted in ``<= easy_iterations`` Newton iterations: ``h <- min(grow h, h_max)``;
* accepted in ``> hard_iterations``: ``h <- max(sqrt(shrink) h, h_min)``;
* otherwise accepted: ``h`` unchanged;
* rejected (corrector failed, tangent turned too far, correction too large):
  ``h <- shrink h``; when ``h`` was already ``h_min`` the continuation fails.
"""

from __future__ import annotations

import math

__all__ = ["StepController"]


class StepController:
    """Grow-on-easy / shrink-on-failure step controller with bounds."""

    def __init__(self, params):
        self.p = params

    def after_accept(self, h: float, iterations: int) -> float:
        p = self.p
        if iterations <= p.easy_iterations:
            h = h * p.grow
        elif iterations > p.hard_iterations:
            h = h * math.sqrt(p.shrink)
        return min(max(h, p.h_min), p.h_max)

    def after_reject(self, h: float) -> float | None:
        """The step to retry with, or ``None`` when ``h`` was already minimal."""
        p = self.p
        if h <= p.h_min * (1 + 1e-12):
            return None
        return max(h * p.shrink, p.h_min)
