"""Predictors: where the next point on the curve is guessed to be.

Both return the predicted point ``x_pred = x_k + h * d`` and the unit
direction ``d``; the corrector then solves on the hyperplane
``d . (x - x_pred) = 0`` through ``x_pred`` orthogonal to ``d``.

* :class:`TangentPredictor` -- Euler step along the oriented tangent
  ``t_k`` (null vector of ``J(x_k)``).
* :class:`SecantPredictor` -- step along the secant
  ``(x_k - x_{k-1}) / |x_k - x_{k-1}|``; falls back to the tangent on the
  first step (no previous point).
"""

from __future__ import annotations

import numpy as np

__all__ = ["TangentPredictor", "SecantPredictor", "make_predictor"]


class TangentPredictor:
    """Euler predictor along the tangent: ``x_pred = x_k + h t_k``."""

    name = "tangent"

    def predict(self, x, t, h, x_previous=None):
        d = np.asarray(t, dtype=float)
        return x + h * d, d


class SecantPredictor:
    """Secant predictor: ``x_pred = x_k + h (x_k - x_{k-1}) / |x_k - x_{k-1}|``."""

    name = "secant"

    def predict(self, x, t, h, x_previous=None):
        if x_previous is None:
            return TangentPredictor().predict(x, t, h)
        s = x - x_previous
        ns = np.linalg.norm(s)
        if ns == 0 or not np.isfinite(ns):
            return TangentPredictor().predict(x, t, h)
        d = s / ns
        if np.dot(d, t) < 0:  # keep moving the way the tangent says
            d = -d
        return x + h * d, d


def make_predictor(name: str):
    """The predictor called ``name`` (``"tangent"`` or ``"secant"``)."""
    if name == "tangent":
        return TangentPredictor()
    if name == "secant":
        return SecantPredictor()
    raise ValueError(f"unknown predictor {name!r}; expected 'tangent' or 'secant'")
