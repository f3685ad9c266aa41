"""Refinement of square mpmath systems to a number of significant digits, and dedupe.

:func:`refine` solves an :class:`~ddecont.bifurcation.codim2.MpSystem` from a
float estimate by :func:`ddecont.verify.mp_newton` at ``digits + 10`` digits
(converged, with ``check_digits``, when the next Newton correction is below
``10**-digits`` relative to each coordinate, or absolute for a coordinate
below ``xfloor``) and rounds it; :func:`decimal_values` brings fixed
parameters in at the working precision as decimals; :func:`dedupe` drops
refined points that coincide.
"""

from __future__ import annotations

from typing import Callable, Mapping, Sequence

import mpmath

__all__ = ["Refined", "refine", "dedupe", "decimal_values", "mp_str"]


def mp_str(x, digits: int) -> str:
    """``x`` as a decimal string of ``digits`` significant digits (trailing zeros kept)."""
    return mpmath.nstr(x, int(digits), strip_zeros=False)


class Refined:
    """A square system solved and rounded (:func:`refine`).

    Attributes
    ----------
    x : list of mpmath.mpf
        The Newton solution at ``digits + 10`` digits.
    rounded : list of mpmath.mpf
        ``x`` rounded to ``digits`` significant digits.
    residual : mpmath.mpf
        ``max|F(rounded)|`` at ``digits + 20`` digits.
    newton : NewtonResult
    converged : bool
        Newton converged and (with ``check_digits``) its error estimate is
        below ``10**-digits`` relative to each coordinate.
    """

    def __init__(self, x, rounded, residual, newton, converged):
        self.x, self.rounded, self.residual = x, rounded, residual
        self.newton, self.converged = newton, converged

    def __repr__(self):
        return (f"Refined(converged={self.converged}, residual={mpmath.nstr(self.residual, 3)}, "
                f"iterations={self.newton.iterations})")


def refine(system, x0, params=None, digits: int = 30, *, check_digits: bool = False,
           xfloor=None, maxiter: int = 50) -> Refined:
    """Solve ``system`` from ``x0`` and round to ``digits`` significant digits.

    Newton (:func:`~ddecont.verify.mp_newton`) runs at ``digits + 10`` digits
    (residual target ``10**-(digits + 5)``) inside ``workdps(digits + 20)``.
    With ``check_digits`` the point is converged only when the next Newton
    correction is at most ``10**-digits * max(|x_j|, xfloor)`` for every
    coordinate (``xfloor`` default ``10**-5``: below it a coordinate is
    accurate to ``10**-(digits + 5)`` absolutely): the digits claimed.

    ``params`` must already be mpmath numbers (or strings) at full precision.
    """
    digits = int(digits)
    with mpmath.workdps(digits + 20):
        kw = {"maxiter": maxiter}
        if check_digits:
            kw["xtol"] = mpmath.mpf(10) ** (-digits)
            kw["xfloor"] = mpmath.mpf(10) ** -5 if xfloor is None else mpmath.mpf(xfloor)
        nr = system.solve(x0, params, digits + 10, **kw)
        xr = [mpmath.mpf(mpmath.nstr(v, digits)) for v in nr.x]
        res = max(abs(v) for v in system.F(xr, params))
    return Refined(nr.x, xr, res, nr, bool(nr.converged))


def dedupe(points: list, digits: int, keys: Sequence[str], same: Callable | None = None,
           merge: Callable | None = None) -> list:
    """Drop refined points that coincide: ``same(o, q)`` (default: equal ``type``) and
    every ``keys`` value (decimal strings) equal to ``10**(5 - digits)`` relative.
    ``merge(kept, dropped)`` updates the kept point (e.g. joins where it was seen)."""
    out = []
    with mpmath.workdps(int(digits) + 10):
        tol = mpmath.mpf(10) ** (5 - int(digits))
        for q in points:
            dup = next((o for o in out if (same(o, q) if same else o["type"] == q["type"])
                        and all(abs(mpmath.mpf(o[k]) - mpmath.mpf(q[k]))
                                < tol * max(1, abs(mpmath.mpf(q[k]))) for k in keys)), None)
            if dup is None:
                out.append(q)
            elif merge is not None:
                merge(dup, q)
    return out


def decimal_values(values: Mapping, exact: Mapping | None = None) -> dict:
    """Parameter values as mpmath numbers at the current precision.

    A float ``v`` enters as the decimal ``repr(v)`` (the shortest decimal that
    rounds to it: ``0.1`` is the decimal 0.1, not the double nearest 0.1; exact
    for every decimal of up to 15 significant digits); ``exact[name]`` (a decimal
    string, e.g. as typed on the command line) takes precedence.
    """
    out = {}
    for k, v in values.items():
        text = (exact or {}).get(k)
        out[k] = mpmath.mpf(text) if text is not None else (
            mpmath.mpf(repr(float(v))) if isinstance(v, (int, float)) else mpmath.mpmathify(v))
    return out
