"""Number of unstable characteristic roots of a retarded DDE.

For a :class:`~ddecont.characteristic.CharacteristicFunction` ``f`` every root
with ``Re lam >= 0`` satisfies ``|lam| <= rho`` (``cf.modulus_bound``), so the
number of roots with ``Re lam > 0`` is the argument-principle count on the
boundary of the right half disc ``{Re lam >= 0, |lam| <= R}``, ``R = SAFETY *
rho`` (:class:`~ddecont.roots.contours.RightHalfDisc`), applied to the
*deflated* function

    g(lam) = f(lam) / prod_n (lam - lam_n)^{k_n}                         (1)

with the neutral roots ``lam_n`` (forced by symmetries, typically on the
imaginary axis) divided out.  Near a simple neutral root ``g`` is evaluated by
its Taylor polynomial ``g = f'(lam_n) + f''(lam_n) (lam - lam_n) / 2`` so the
division never loses accuracy.

Any other root found on the imaginary axis (a Hopf point, ``lam = i omega``)
is located by Newton's method on ``g``, its multiplicity counted in a small
circle, and the contour indented around it: it is reported in ``on_axis`` and
counted neither as stable nor as unstable.

:func:`count_unstable_grid` does the same for a whole grid of parameter values
at once: all contour samples of all grid points are evaluated together
(numpy broadcasting), intervals are refined only where a point needs it, and
the rare point with a root on the axis is handed to :func:`count_unstable`.
"""

from __future__ import annotations

from typing import Mapping

import numpy as np

from .._result import JsonResult, float_or_nan
from ..characteristic import merge_params
from ..errors import RootCountError
from .contours import Circle, RightHalfDisc
from .counting import MIN_DISTANCE, N_INITIAL, count_zeros, winding_numbers
from .deflated import TAYLOR_RADIUS, DeflatedFunction
from .newton import newton_ratio

__all__ = ["UnstableCount", "UnstableGrid", "count_unstable", "count_unstable_grid",
           "SAFETY", "AXIS_TOL", "TAYLOR_RADIUS"]

#: Contour radius = SAFETY * modulus bound.
SAFETY = 1.05
#: A located root with ``|Re lam| <= AXIS_TOL * R`` counts as lying on the axis.
AXIS_TOL = 1e-8
_MAX_INDENT = 8
#: Newton onto an on-axis root: relative step tolerance and iteration limit.
NEWTON_TOL = 1e-15
NEWTON_MAXIT = 50


class UnstableCount(JsonResult):
    """Number of roots with ``Re lam > 0`` of a characteristic function.

    Attributes
    ----------
    count : int
        Roots with ``Re lam > 0`` (multiplicity), neutral and on-axis roots excluded.
    on_axis : list of (complex, int)
        Other roots located on the imaginary axis, with multiplicity.
    rho : float
        The modulus bound; the contour radius is ``radius = SAFETY * rho``.
    radius : float
    evaluations : int
    min_abs_f : float
        Smallest ``|g|`` of the deflated function on the (final) contour.
    status : str
        ``"ok"`` or ``"on-axis"`` (roots on the axis were stepped around).
    message : str
    neutral_roots_divided : list of (complex, int)
    params : dict
    """

    def __init__(self, count, on_axis, rho, radius, evaluations, min_abs_f, status, message,
                 neutral_roots_divided, params=None):
        self.count = int(count)
        self.on_axis = [(complex(z), int(k)) for z, k in on_axis]
        self.rho = float(rho)
        self.radius = float(radius)
        self.evaluations = int(evaluations)
        self.min_abs_f = float(min_abs_f)
        self.status = str(status)
        self.message = str(message)
        self.neutral_roots_divided = [(complex(z), int(k)) for z, k in neutral_roots_divided]
        self.params = dict(params or {})

    @property
    def stable(self) -> bool:
        """True when no root has ``Re lam >= 0`` besides the neutral ones."""
        return self.count == 0 and not self.on_axis

    def __repr__(self):
        ax = ", ".join(f"{z:.6g}" + (f" (x{k})" if k > 1 else "") for z, k in self.on_axis)
        return (f"UnstableCount(count={self.count}, on_axis=[{ax}], rho={self.rho:.4g}, "
                f"status={self.status!r}, evaluations={self.evaluations})")

    def to_dict(self) -> dict:
        """Plain dict: each root as ``[[re, im], multiplicity]``."""
        c = lambda z: [z.real, z.imag]  # noqa: E731
        return {
            "count": self.count, "on_axis": [[c(z), k] for z, k in self.on_axis],
            "rho": self.rho, "radius": self.radius, "evaluations": self.evaluations,
            "min_abs_f": self.min_abs_f, "status": self.status, "message": self.message,
            "neutral_roots_divided": [[c(z), k] for z, k in self.neutral_roots_divided],
            "params": self.params}

    @classmethod
    def from_dict(cls, d: dict) -> "UnstableCount":
        """Inverse of :meth:`to_dict` (a ``null`` float is ``nan``)."""
        d = dict(d)
        d["on_axis"] = [(complex(*z), k) for z, k in d["on_axis"]]
        d["neutral_roots_divided"] = [(complex(*z), k) for z, k in d["neutral_roots_divided"]]
        for k in ("rho", "radius", "min_abs_f"):
            d[k] = float_or_nan(d[k])
        return cls(**d)


def _axis_newton(ev, z0):
    """Newton (:func:`~ddecont.roots.newton.newton_ratio`, step ``g / g' = 1 / (g'/g)``) on the
    deflated function from a point where a root came near the contour.

    Only a locator: the caller accepts the iterate only on the imaginary axis (within
    ``axis_tol``), and its multiplicity is then certified by counts in two discs
    (:func:`_indent_radius`); an iterate that did not converge and is off the axis makes the
    count raise.
    """
    b = np.zeros(1, dtype=int)

    def ratio(z):
        v, g = ev(np.array([z]), b)
        return (0.0, 1.0) if v[0] == 0 else (1.0, complex(g[0]))

    return newton_ratio(ratio, z0, tol=NEWTON_TOL, maxit=NEWTON_MAXIT)


def count_unstable(cf, *, params: Mapping | None = None, safety: float = SAFETY,
                   axis_tol: float = AXIS_TOL, n_initial: int = N_INITIAL,
                   min_distance: float = MIN_DISTANCE, **kw) -> UnstableCount:
    """Count roots with ``Re lam > 0`` of ``cf`` at scalar parameters.

    Parameters
    ----------
    cf : CharacteristicFunction
        A retarded characteristic function (``cf.modulus_bound`` must exist).
    safety : float
        Contour radius factor over the modulus bound (> 1).
    axis_tol : float
        Roots located with ``|Re lam| <= axis_tol * R`` are reported in
        ``on_axis`` and not counted.
    params : mapping, optional
        Scalar parameter values ``{name: value}`` (any names: model code
        passes them this way).
    **kw
        Scalar parameter values as keywords (fixed-name callers); they
        override ``params``.

    Returns
    -------
    UnstableCount

    Raises
    ------
    RootCountError
        If the count cannot be certified (e.g. a root near the axis that
        Newton's method cannot place on it, or too many on-axis roots).
    ValueError
        For bad parameters or ``safety <= 1``.
    """
    if not (np.isfinite(safety) and safety > 1):
        raise ValueError(f"safety must be a finite number > 1, got {safety!r}")
    vals = dict(zip(cf.parameters, cf.param_values(merge_params(params, kw))))
    rho = cf.modulus_bound(vals)
    radius = safety * rho + 1e-12
    neutral = cf.neutral(vals)
    ev = DeflatedFunction(cf, vals, [(np.asarray(ln), k) for ln, k in neutral])
    return count_in_half_disc(ev, rho, radius, neutral, vals, axis_tol, n_initial, min_distance)


def count_in_half_disc(ev, rho, radius, neutral, vals, axis_tol, n_initial, min_distance,
                       evaluations=0):
    """Certified count of the zeros of the deflated function ``ev`` in the right half-disc
    of ``radius``, stepping around roots on the imaginary axis (at most ``_MAX_INDENT``
    indentations); raises :class:`RootCountError` when it cannot certify."""
    indentations: list[tuple[float, float]] = []
    on_axis: list[tuple[complex, int]] = []
    for _ in range(_MAX_INDENT + 1):
        contour = RightHalfDisc(1.0, [(y / radius, r / radius) for y, r in indentations])
        wb = winding_numbers(ev, contour, 1, scale=radius, n_initial=n_initial,
                             min_distance=min_distance)
        evaluations += int(wb.evaluations[0])
        if wb.status[0] == "ok":
            status = "on-axis" if on_axis else "ok"
            msg = (f"{len(on_axis)} root(s) on the imaginary axis stepped around"
                   if on_axis else "")
            return UnstableCount(wb.count[0], on_axis, rho, radius, evaluations,
                                 wb.min_abs_f[0], status, msg, neutral, vals)
        zs = complex(wb.suspect[0])
        if wb.status[0] != "root-near-contour" or not np.isfinite(zs):
            raise RootCountError(f"unstable count not certified at {vals}: status "
                                 f"{wb.status[0]} near {zs:.6g}")
        newton = _axis_newton(ev, zs)
        root = newton.root
        if abs(root.real) > axis_tol * radius or abs(root) >= radius:
            raise RootCountError(
                f"unstable count not certified at {vals}: a root near the contour at "
                f"{zs:.6g} led Newton to {root:.6g} ({newton.message}), which is neither "
                f"on the imaginary axis (|Re| > {axis_tol * radius:.2g}) nor clear of it")
        root = complex(0.0, root.imag) if root.real == 0 else root
        r, k = _indent_radius(ev, root, radius, indentations)
        on_axis.append((root, k))
        indentations.append((root.imag, r))
    raise RootCountError(f"unstable count not certified at {vals}: more than {_MAX_INDENT} "
                         "roots on the imaginary axis")


def _indent_radius(ev, root, radius, indentations):
    """Radius ``r`` of a disc about ``root`` holding only it (and its multiplicity)."""
    b0 = np.zeros(1, dtype=int)

    def f(z):
        return ev(np.asarray(z), np.zeros(np.shape(z), dtype=int))[0]

    def df(z):
        fz, g = ev(np.asarray(z), np.zeros(np.shape(z), dtype=int))
        return fz * g

    del b0
    r = 1e-3 * radius
    gap = min([abs(root.imag - y) - ry for y, ry in indentations] + [radius - abs(root)])
    r = min(r, 0.5 * gap)
    last = None
    for _ in range(12):
        try:
            k_big = count_zeros(f, Circle(root, r), df).count
            k_small = count_zeros(f, Circle(root, r / 4), df).count
        except RootCountError:
            r /= 3
            continue
        if k_big == k_small and k_big >= 1:
            return r, k_big
        last = (k_big, k_small)
        r /= 4
    raise RootCountError(f"could not isolate the on-axis root {root:.6g} (counts {last})")


def __getattr__(name):
    # the grid counts live in .unstable_grid (which imports this module); kept importable here
    if name in ("UnstableGrid", "count_unstable_grid"):
        from . import unstable_grid

        return getattr(unstable_grid, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
