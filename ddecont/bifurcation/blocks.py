"""Residual blocks: groups of real equations in named variables.

A defining system (:mod:`ddecont.bifurcation.systems`) is a list of blocks.
Each block sees a mapping ``v`` from variable names to floats (the unknowns
and the fixed parameters together) and returns its residual and its partial
derivatives, so that a model can add an unknown (a rotating-wave frequency
``Omega``, say) simply by appending a block with the equation for it.

Blocks provided here, for a characteristic function ``f(lam; p)``
(:class:`~ddecont.characteristic.CharacteristicFunction`):

* :func:`hopf_block` -- ``Re f(i omega; p) = 0``, ``Im f(i omega; p) = 0``
  with ``lam = i omega``, ``omega`` real of either sign (``omega`` and
  ``-omega`` are different points when ``f`` has complex coefficients).  For
  real coefficients the second equation is divided by ``omega`` (see
  :func:`hopf_block`).
* :func:`fold_block` -- ``g(0; p) = 0`` for real ``f`` (a real root through 0), ``g``
  the deflated function ``f / lam^k`` where ``lam = 0`` is a neutral root of multiplicity
  ``k`` (:func:`zero_root_multiplicity`; ``g = f`` when there is none), its Taylor
  coefficients at 0 from :func:`deflated_zero_coefficient`.
* :class:`EquationBlock` -- any user equations with gradients.
"""

from __future__ import annotations

import math
from typing import Callable, Mapping, Sequence

import numpy as np

__all__ = ["EquationBlock", "hopf_block", "fold_block", "cf_values", "zero_root_multiplicity",
           "deflated_zero_coefficient", "ZERO_ROOT_TOL"]

#: Below this |omega| the regularised Hopf equation uses its omega -> 0 limit.
OMEGA_LIMIT = 1e-12
#: Below this |omega| d/domega of Im f(i omega)/omega is a central difference.
OMEGA_FD = 1e-3
#: A neutral root with ``|lam_n| <`` this (at the parameter values) is the root ``lam = 0``.
ZERO_ROOT_TOL = 1e-12
#: Relative step of the central differences of ``dg(0)/dp`` for ``k >= 2``.
DEFLATED_FD = 6e-6


def cf_values(cf, v: Mapping[str, float]) -> dict:
    """The subset of ``v`` that are parameters of ``cf``."""
    return {p: v[p] for p in cf.parameters if p in v}


class EquationBlock:
    """``size`` real equations ``r(v) = 0`` in named variables.

    Parameters
    ----------
    name : str
        Label (``"hopf"``, ``"fold"``, ``"Omega equation"``, ...).
    size : int
        Number of real equations.
    residual : callable
        ``residual(v) -> array (size,)`` with ``v`` a mapping name -> float.
    gradient : callable, optional
        ``gradient(v) -> {name: array (size,)}``: partial derivatives with
        respect to any variables (missing names have zero partials).  When
        ``None`` the system differentiates the residual by central finite
        differences in its unknowns.
    variables : sequence of str, optional
        Names the block depends on (documentation and checks only).
    kind : str
        ``"hopf"``, ``"fold"`` or ``"equation"``; defining systems use it to
        find the frequency equations of a Hopf system.
    frequency : str or None
        For a Hopf block, the name of its frequency variable.
    info : dict, optional
        Facts about the equations (a Hopf block records ``"real_coefficients"``:
        whether ``omega -> -omega`` maps solutions to solutions).
    """

    def __init__(self, name: str, size: int, residual: Callable, gradient: Callable | None = None,
                 variables: Sequence[str] = (), kind: str = "equation",
                 frequency: str | None = None, info: dict | None = None):
        if not isinstance(size, (int, np.integer)) or size < 1:
            raise ValueError(f"block {name!r}: size must be a positive integer, got {size!r}")
        if not callable(residual) or (gradient is not None and not callable(gradient)):
            raise ValueError(f"block {name!r}: residual and gradient must be callable")
        self.name = str(name)
        self.size = int(size)
        self._residual = residual
        self._gradient = gradient
        self.variables = tuple(variables)
        self.kind = kind
        self.frequency = frequency
        self.info = dict(info or {})

    @property
    def has_gradient(self) -> bool:
        return self._gradient is not None

    def residual(self, v: Mapping[str, float]) -> np.ndarray:
        r = np.atleast_1d(np.asarray(self._residual(v), dtype=float)).ravel()
        if r.size != self.size:
            raise ValueError(f"block {self.name!r} returned {r.size} residuals, expected {self.size}")
        return r

    def gradient(self, v: Mapping[str, float]) -> dict:
        if self._gradient is None:
            raise ValueError(f"block {self.name!r} has no gradient")
        return {k: np.atleast_1d(np.asarray(g, dtype=float)).ravel()
                for k, g in self._gradient(v).items()}

    def renamed(self, mapping: Mapping[str, str]) -> "EquationBlock":
        """The same equations with variables renamed ``old -> new``."""
        back = {new: old for old, new in mapping.items()}

        def translate(v):
            out = dict(v)
            for new, old in back.items():
                if new in v:
                    out[old] = v[new]
            return out

        res = lambda v: self._residual(translate(v))  # noqa: E731
        grad = None
        if self._gradient is not None:
            def grad(v):
                g = self._gradient(translate(v))
                return {mapping.get(k, k): d for k, d in g.items()}
        return EquationBlock(self.name, self.size, res, grad,
                             [mapping.get(n, n) for n in self.variables], self.kind,
                             mapping.get(self.frequency, self.frequency), self.info)

    def __repr__(self):
        return f"EquationBlock({self.name!r}, size={self.size}, variables={list(self.variables)})"


def hopf_block(cf, omega: str = "omega", *, regularise: bool | None = None) -> EquationBlock:
    """Hopf condition ``f(i omega; p) = 0`` as two real equations.

    Equations (``lam = i omega``, ``omega`` real of either sign)::

        E1 = Re f(i omega; p) = 0
        E2 = Im f(i omega; p) = 0                (complex coefficients)
        E2 = Im f(i omega; p) / omega = 0        (real coefficients, regularised)

    Gradients by the chain rule with ``d f(i omega)/d omega = i f_lam(i omega)``:
    ``dE1/domega = -Im f_lam``, ``dE1/dp = Re f_p``, and for the unregularised
    ``E2``: ``dE2/domega = Re f_lam``, ``dE2/dp = Im f_p``.

    Why regularise: for real coefficients ``Im f(i omega)`` is odd in ``omega``
    and vanishes identically at ``omega = 0``, so the unregularised system
    also holds on the whole fold family ``{omega = 0, f(0; p) = 0}``, which
    meets the Hopf curve at a Bogdanov-Takens point in a branch point.
    Dividing by ``omega`` removes that family; the limit
    ``E2(0) = Re f_lam(0)`` (``= d/domega Im f(i omega)`` at 0) is used for
    ``|omega| < 1e-12``, ``dE2/dp`` likewise tends to ``Re f_lam,p(0)``, and
    ``dE2/domega = (omega Re f_lam - Im f) / omega^2`` is replaced by a central
    difference of ``E2`` for ``|omega| < 1e-3`` to avoid cancellation.  The
    Hopf curve then passes smoothly through ``omega = 0`` (the BT point) into
    its mirror image ``omega < 0``.

    Parameters
    ----------
    cf : CharacteristicFunction
    omega : str
        Name of the frequency variable.
    regularise : bool, optional
        Default: ``cf.real_coefficients``.
    """
    if regularise is None:
        regularise = bool(cf.real_coefficients)
    if omega in cf.parameters:
        raise ValueError(f"frequency name {omega!r} clashes with a parameter of {cf!r}")

    def f_at(w, v):
        return complex(cf(1j * w, cf_values(cf, v)))

    def e2(w, v):
        if abs(w) < OMEGA_LIMIT:
            return complex(cf.dlam(1j * w, cf_values(cf, v))).real
        return f_at(w, v).imag / w

    def residual(v):
        w = float(v[omega])
        val = f_at(w, v)
        if not regularise:
            return [val.real, val.imag]
        return [val.real, e2(w, v)]

    def gradient(v):
        w = float(v[omega])
        pv = cf_values(cf, v)
        lam = 1j * w
        fl = complex(cf.dlam(lam, pv))
        out = {}
        if not regularise:
            out[omega] = [-fl.imag, fl.real]
        elif abs(w) < OMEGA_FD:
            dw = 1e-4 * max(1.0, abs(w))
            out[omega] = [-fl.imag, (e2(w + dw, v) - e2(w - dw, v)) / (2 * dw)]
        else:
            out[omega] = [-fl.imag, (w * fl.real - f_at(w, v).imag) / w**2]
        for p in pv:
            fp = complex(cf.dparam(p, lam, pv))
            if not regularise:
                out[p] = [fp.real, fp.imag]
            elif abs(w) < OMEGA_LIMIT:
                out[p] = [fp.real, complex(cf.dlam_dparam(p, lam, pv)).real]
            else:
                out[p] = [fp.real, fp.imag / w]
        return out

    return EquationBlock("hopf", 2, residual, gradient, (omega,) + tuple(cf.parameters),
                         kind="hopf", frequency=omega,
                         info={"real_coefficients": bool(cf.real_coefficients),
                               "regularised": bool(regularise)})


def zero_root_multiplicity(cf, vals: Mapping[str, float]) -> int:
    """Total multiplicity ``k`` of the neutral roots of ``cf`` at ``lam = 0`` at ``vals``.

    The neutral roots are those ``cf`` carries (proved roots for every parameter value,
    e.g. the ``lam = 0`` of a family of equilibria); one counts when its value at ``vals``
    is within ``ZERO_ROOT_TOL`` of 0.  Then ``f(0; p) = 0`` says nothing, and the real
    root through 0 that a fold is, is a root of ``g = f / lam^k``.
    """
    return int(sum(m for z, m in cf.neutral(vals) if abs(z) < ZERO_ROOT_TOL))


def deflated_zero_coefficient(cf, vals: Mapping[str, float], order: int = 0,
                              k: int | None = None) -> float:
    """``g^(order)(0) / order! = f^(k + order)(0) / (k + order)!`` (real part), with
    ``g = f / lam^k`` and ``k`` the multiplicity of the neutral root 0
    (:func:`zero_root_multiplicity` at ``vals`` unless given).

    ``f``, ``f'`` and ``f''`` are the function's own (analytic) derivatives; higher
    orders are mpmath's numerical derivatives at 15 digits.
    """
    k = zero_root_multiplicity(cf, vals) if k is None else int(k)
    j = k + int(order)
    if j == 0:
        return float(complex(cf(0.0, vals)).real)
    if j == 1:
        return float(complex(cf.dlam(0.0, vals)).real)
    if j == 2:
        return float(complex(cf.d2lam(0.0, vals)).real) / 2
    import mpmath
    return float(mpmath.re(mpmath.diff(lambda z: cf.mp(z, vals), 0, j))) / math.factorial(j)


def fold_block(cf) -> EquationBlock:
    """Fold (saddle-node) condition ``g(0; p) = 0`` for real ``f``: one real equation.

    ``g = f / lam^k`` with ``k`` the multiplicity of a neutral root ``lam = 0``
    (:func:`zero_root_multiplicity`, at each evaluation): ``g(0) = f^(k)(0) / k!``, so
    that on a family of equilibria (``f(0; p) = 0`` for every ``p``) the fold is where
    the neutral root becomes ``k + 1``-fold; ``g = f`` without such a root.

    Gradient ``dg(0; p)/dp``: ``f_p(0; p)`` (``k = 0``), ``f_{lam p}(0; p)`` (``k = 1``),
    central differences of ``g(0; p)`` (``k >= 2``).

    Raises
    ------
    ValueError
        If ``cf`` has complex coefficients (then a root at ``lam = 0`` is a
        Hopf point with ``omega = 0``; use :func:`hopf_block`).
    """
    if not cf.real_coefficients:
        raise ValueError(f"fold condition needs a real characteristic function; {cf!r} has "
                         "complex coefficients (use the Hopf system with omega = 0)")

    def residual(v):
        return [deflated_zero_coefficient(cf, cf_values(cf, v))]

    def gradient(v):
        pv = cf_values(cf, v)
        k = zero_root_multiplicity(cf, pv)
        if k == 0:
            return {p: [complex(cf.dparam(p, 0.0, pv)).real] for p in pv}
        if k == 1:
            return {p: [complex(cf.dlam_dparam(p, 0.0, pv)).real] for p in pv}
        out = {}
        for p, x in pv.items():
            h = DEFLATED_FD * (1.0 + abs(x))
            up, dn = ({**pv, p: x + s} for s in (h, -h))
            out[p] = [(deflated_zero_coefficient(cf, up, 0, k)
                       - deflated_zero_coefficient(cf, dn, 0, k)) / (2 * h)]
        return out

    return EquationBlock("fold", 1, residual, gradient, tuple(cf.parameters), kind="fold")
