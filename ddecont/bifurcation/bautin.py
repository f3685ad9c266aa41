"""Generalized-Hopf (Bautin) points: ``l1 = 0`` on a Hopf curve (model-free).

Unknowns ``x = (omega, p1, p2)``; square system::

    Re h(x) = 0,   Im h(x) = 0,   l1(x) = 0,

with ``h = det Delta(i omega; p1, p2)`` (or any function vanishing on the
Hopf curve) and ``l1`` the first Lyapunov coefficient.

1. Bracket (float): between two Hopf points ``a`` and ``b`` with ``l1`` of
   opposite signs, the point at ``s`` in ``[0, 1]`` is the solution of
   ``h = 0`` on the plane ``(x - x_s) . (x_b - x_a) = 0`` through
   ``x_s = x_a + s (x_b - x_a)`` (Newton, finite differences), and ``brentq``
   finds the ``s`` where ``l1`` changes sign.
2. Refine (mpmath): Newton (:func:`ddecont.verify.mp_newton`) on the square
   system at ``dps`` digits, Jacobian by central differences at ``dps + 10``
   digits with step ``10**(-(dps + 10) / 3)``; converged when
   ``max|F| < 10**(5 - dps)`` (relative to the size of ``h``'s terms is left to
   the caller's scaling of ``h``).
"""

from __future__ import annotations

from typing import Callable, Sequence

import mpmath
import numpy as np

from .._result import JsonResult
from ..verify import mp_fd_jacobian, mp_newton
from .normal_form import NormalFormError

__all__ = ["GeneralizedHopfPoint", "locate_generalized_hopf"]


class GeneralizedHopfPoint(JsonResult):
    """A Bautin point: ``x = (omega, p1, p2)`` (floats and ``mp`` strings at ``dps`` digits),
    ``residual`` (``max|F|`` in mpmath), ``converged``, ``message``, ``names``."""

    def __init__(self, names, x, residual, converged, message, dps, bracket_s):
        self.names = tuple(names)
        self.dps = dps
        self.mp = [mpmath.nstr(v, dps) for v in x]
        self.x = [float(v) for v in x]
        self.residual = float(residual)
        self.converged = bool(converged)
        self.message = message
        self.bracket_s = float(bracket_s)

    def __getitem__(self, name):
        return self.x[self.names.index(name)]

    def __repr__(self):
        vals = ", ".join(f"{n}={v:.12g}" for n, v in zip(self.names, self.x))
        return f"GeneralizedHopfPoint({vals}, converged={self.converged})"

    def to_dict(self) -> dict:
        return {"type": "generalized-hopf", **dict(zip(self.names, self.x)),
                "mp": dict(zip(self.names, self.mp)), "residual": self.residual,
                "converged": self.converged, "message": self.message, "dps": self.dps,
                "digits": self.dps}


def _project(h, x_s, d, tol=1e-13, maxiter=30):
    """Newton for ``h(x) = 0``, ``(x - x_s) . d = 0`` (float, central differences)."""
    x = np.array(x_s, float)

    def G(x):
        v = h(x)
        return np.array([v.real, v.imag, float(np.dot(x - x_s, d))])

    for _ in range(maxiter):
        g = G(x)
        J = np.empty((3, 3))
        for j in range(3):
            e = np.zeros(3)
            e[j] = 1e-6 * max(1.0, abs(x[j]))
            J[:, j] = (G(x + e) - G(x - e)) / (2 * e[j])
        dx = np.linalg.solve(J, -g)
        x = x + dx
        if np.max(np.abs(dx)) <= tol * (1 + np.max(np.abs(x))):
            return x
    raise NormalFormError(f"cannot follow the Hopf curve near {x_s.tolist()}")


def locate_generalized_hopf(h: Callable, l1: Callable, x_a: Sequence[float],
                            x_b: Sequence[float], *, dps: int = 30,
                            names=("omega", "p1", "p2")) -> GeneralizedHopfPoint:
    """Bautin point between two Hopf points ``x_a``, ``x_b`` (``(omega, p1, p2)``).

    Parameters
    ----------
    h : callable
        ``h(x, mp=False) -> complex`` (``mpc`` with ``mp=True``, at the current
        mpmath precision), zero on the Hopf curve.
    l1 : callable
        ``l1(x, mp=False) -> float`` (``mpf`` with ``mp=True``).
    x_a, x_b : sequence of float
        Hopf points with ``l1`` of opposite signs.
    dps : int

    Raises
    ------
    NormalFormError
        ``l1`` has the same sign at both ends, or the curve cannot be followed.
    """
    xa, xb = np.asarray(x_a, float), np.asarray(x_b, float)
    d = xb - xa

    def hf(x):
        return complex(h(x, False))

    def l1_at(s):
        return float(l1(_project(hf, xa + s * d, d), False))

    la, lb = l1_at(0.0), l1_at(1.0)
    if not la * lb < 0:
        raise NormalFormError(f"l1 does not change sign between the points ({la:.6g}, {lb:.6g})")
    from scipy.optimize import brentq

    s = brentq(l1_at, 0.0, 1.0, xtol=1e-13, rtol=1e-13)
    x0 = _project(hf, xa + s * d, d)

    def F(x):
        v = h(x, True)
        return [mpmath.re(v), mpmath.im(v), l1(x, True)]

    J = mp_fd_jacobian(F, -(dps + 10) // 3)

    with mpmath.workdps(dps + 10):
        res = mp_newton(F, J, [mpmath.mpf(float(v)) for v in x0], dps, maxiter=30)
        x = list(res.x)
        return GeneralizedHopfPoint(names, x, res.residual, res.converged, res.message, dps, s)
