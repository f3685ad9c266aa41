"""Unstable counts on each side of a curve, or in the sectors around a codimension-two point.

In a parameter plane ``(p1, p2)`` a curve through the point ``x0`` has the
unit normal ``n`` (:func:`curve_normal`: the tangent ``(t1, t2)`` turned by
90 degrees, oriented towards larger ``p2``, or towards larger ``p1`` where the
curve is parallel to the ``p2`` axis).  :func:`side_counts` evaluates a count
at the offsets ``v`` with ``n_k . v = +-r`` for every curve ``k`` through the
point: ``x0 +- r n`` for one curve; for two crossing curves the four sectors,
each offset at distance ``r`` from both tangent lines.
"""

from __future__ import annotations

import math
from typing import Callable, Mapping, Sequence

import numpy as np

__all__ = ["unit", "orient_normal", "curve_normal", "side_offsets", "side_counts"]


def unit(v) -> tuple:
    """``v / |v|`` (``(0, 0)`` for the zero vector)."""
    n = math.hypot(*v)
    return (v[0] / n, v[1] / n) if n > 0 else (0.0, 0.0)


def orient_normal(n, tol: float = 1e-8) -> tuple:
    """The normal ``n`` oriented towards larger ``p2`` (towards larger ``p1`` where
    ``|n_2| <= tol``)."""
    if abs(n[1]) > tol and n[1] < 0 or abs(n[1]) <= tol and n[0] < 0:
        return (-n[0], -n[1])
    return n


def curve_normal(t1: float, t2: float) -> tuple:
    """Oriented unit normal of a curve with tangent ``(t1, t2)`` in ``(p1, p2)``."""
    return orient_normal(unit((-t2, t1)))


def side_offsets(normals: Mapping[str, Sequence[float]], r: float) -> list:
    """``[(signs, v)]``: ``signs`` one ``+-1`` per curve, ``v`` with ``n_k . v = s_k r``."""
    names = list(normals)
    if len(names) == 1:
        n = normals[names[0]]
        return [((s,), (s * r * n[0], s * r * n[1])) for s in (1, -1)]
    if len(names) != 2:
        raise ValueError(f"side counts: one or two curves through the point, got {len(names)}")
    A = np.array([normals[nm] for nm in names], float)
    return [(sg, tuple(np.linalg.solve(A, r * np.array(sg, float))))
            for sg in ((1, 1), (1, -1), (-1, 1), (-1, -1))]


def side_counts(normals: Mapping[str, Sequence[float]], r: float, count: Callable,
                keys: Sequence[str] = ("d1", "d2")) -> list:
    """Counts on every side: ``count(dp1, dp2) -> {"unstable": int} or None`` at each
    offset of :func:`side_offsets`.

    Returns a list of ``{"side": {curve: "+" or "-"}, keys[0]: dp1, keys[1]: dp2,
    "unstable": int or None}``.
    """
    names = list(normals)
    out = []
    for sg, v in side_offsets(normals, r):
        res = count(float(v[0]), float(v[1]))
        out.append({"side": {nm: ("+" if s > 0 else "-") for s, nm in zip(sg, names)},
                    keys[0]: float(v[0]), keys[1]: float(v[1]),
                    "unstable": None if res is None else res["unstable"]})
    return out
