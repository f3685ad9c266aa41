"""Defining systems of bifurcation curves for characteristic functions ``f(lam; p)``.

A :class:`DefiningSystem` is an ordered list of unknown names, a list of
:class:`~ddecont.bifurcation.blocks.EquationBlock` and the fixed parameter
values.  With one more unknown than equations it defines a curve, continued by
:func:`ddecont.continuation.continue_curve`; with as many it defines isolated
points, solved by Newton (:meth:`DefiningSystem.solve`).

Factories (``lam = i omega``, ``omega`` real of either sign):

* :func:`hopf_system` -- unknowns ``(omega, p1, p2)``: ``f(i omega; p) = 0``;
* :func:`fold_system` -- unknowns ``(p1, p2)``: ``g(0; p) = 0`` (real ``f``; ``g = f / lam^k``
  where ``lam = 0`` is a neutral root of multiplicity ``k``, else ``g = f``);
* :func:`locus_system` -- any real equations ``h(p, extra) = 0`` with gradients
  (e.g. a locus that the symbolic layer reduced to one equation);
* :func:`double_hopf_system` -- unknowns ``(omega1, omega2, p1, p2)``: two
  Hopf conditions at once (square);

and :meth:`DefiningSystem.extend` appends unknowns with their equations (a
rotating-wave frequency ``Omega`` with ``g(Omega, p) = 0``, say).
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from .._validation import check_finite
from ..continuation import (ContinuationParameters, continue_both_ways, continue_curve,
                            gauss_newton)
from ..continuation.linalg import finite_difference_jacobian
from ..errors import ContinuationError
from .blocks import EquationBlock, fold_block, hopf_block

__all__ = ["DefiningSystem", "hopf_system", "fold_system", "locus_system",
           "double_hopf_system"]


class DefiningSystem:
    """Real equations ``F(x) = 0`` in named unknowns, built from residual blocks.

    Parameters
    ----------
    unknowns : sequence of str
        Names of the coordinates of ``x``, in order.
    blocks : sequence of EquationBlock
    fixed : mapping, optional
        Values of the other variables the blocks read (finite reals).
    kind : str
        Label (``"hopf"``, ``"fold"``, ``"locus"``, ``"double_hopf"``).
    fd_step : float
        Relative step for blocks without gradients (central differences).
    """

    def __init__(self, unknowns: Sequence[str], blocks: Sequence[EquationBlock],
                 fixed: Mapping[str, float] | None = None, kind: str = "locus",
                 fd_step: float = 6e-6):
        self.unknowns = tuple(str(u) for u in unknowns)
        if len(set(self.unknowns)) != len(self.unknowns):
            raise ValueError(f"unknown names repeat: {self.unknowns}")
        if not self.unknowns:
            raise ValueError("a defining system needs at least one unknown")
        self.blocks = tuple(blocks)
        for b in self.blocks:
            if not isinstance(b, EquationBlock):
                raise ValueError(f"blocks must be EquationBlock objects, got {b!r}")
        self.fixed = {k: check_finite(k, v) for k, v in dict(fixed or {}).items()}
        clash = set(self.fixed) & set(self.unknowns)
        if clash:
            raise ValueError(f"{sorted(clash)} are both unknown and fixed")
        self.kind = kind
        self.fd_step = fd_step

    # ------------------------------------------------------------ sizes/names
    @property
    def n_equations(self) -> int:
        return sum(b.size for b in self.blocks)

    @property
    def n_unknowns(self) -> int:
        return len(self.unknowns)

    def index(self, name: str) -> int:
        if name not in self.unknowns:
            raise ValueError(f"{name!r} is not an unknown of this system {self.unknowns}")
        return self.unknowns.index(name)

    def values(self, x) -> dict:
        """Fixed parameters and unknowns ``x`` as one mapping name -> float."""
        x = np.asarray(x, dtype=float).ravel()
        if x.size != self.n_unknowns:
            raise ValueError(f"expected {self.n_unknowns} unknowns {self.unknowns}, got {x.size}")
        v = dict(self.fixed)
        v.update(zip(self.unknowns, (float(c) for c in x)))
        return v

    def vector(self, point: Mapping[str, float]) -> np.ndarray:
        """``x`` from a mapping with (at least) every unknown."""
        missing = [u for u in self.unknowns if u not in point]
        if missing:
            raise ValueError(f"no value for unknown(s) {missing}")
        return np.array([check_finite(u, point[u]) for u in self.unknowns])

    # ------------------------------------------------------------ F and J
    def residual(self, x) -> np.ndarray:
        """``F(x)``: the blocks' residuals stacked in order."""
        v = self.values(x)
        return np.concatenate([b.residual(v) for b in self.blocks])

    __call__ = residual

    def jacobian(self, x) -> np.ndarray:
        """``dF/dx`` (analytic where blocks give gradients, central differences otherwise)."""
        x = np.asarray(x, dtype=float).ravel()
        v = self.values(x)
        rows = []
        for b in self.blocks:
            if b.has_gradient:
                g = b.gradient(v)
                block = np.zeros((b.size, self.n_unknowns))
                for j, u in enumerate(self.unknowns):
                    if u in g:
                        block[:, j] = g[u]
            else:
                def rb(y, b=b):
                    return b.residual(self.values(y))
                block = finite_difference_jacobian(rb, x, self.fd_step)
            rows.append(block)
        return np.vstack(rows)

    def fd_jacobian(self, x) -> np.ndarray:
        """Central finite-difference Jacobian of the whole system (for checks)."""
        return finite_difference_jacobian(self.residual, x, self.fd_step)

    # ------------------------------------------------------------ building
    def extend(self, block: EquationBlock, unknowns: Sequence[str] = ()) -> "DefiningSystem":
        """A new system with ``block`` appended and ``unknowns`` added (after the others)."""
        fixed = {k: v for k, v in self.fixed.items() if k not in unknowns}
        return DefiningSystem(self.unknowns + tuple(unknowns), self.blocks + (block,), fixed,
                              self.kind, self.fd_step)

    def fix(self, values: Mapping[str, float] | None = None, /, **kw) -> "DefiningSystem":
        """A new system with the named unknowns moved to fixed values (a mapping and/or
        keywords)."""
        values = {**dict(values or {}), **kw}
        for k in values:
            self.index(k)
        fixed = dict(self.fixed)
        fixed.update(values)
        return DefiningSystem([u for u in self.unknowns if u not in values], self.blocks, fixed,
                              self.kind, self.fd_step)

    def renamed(self, mapping: Mapping[str, str]) -> "DefiningSystem":
        """Unknowns and block variables renamed ``old -> new``."""
        return DefiningSystem([mapping.get(u, u) for u in self.unknowns],
                              [b.renamed(mapping) for b in self.blocks], self.fixed, self.kind,
                              self.fd_step)

    # ------------------------------------------------------------ solving
    def solve(self, guess, *, params: ContinuationParameters | None = None) -> np.ndarray:
        """Newton (minimum-norm) from ``guess`` (vector or mapping) to a solution.

        For a square system this is Newton's method; for a curve it returns a
        nearby point of the curve.

        Raises
        ------
        ContinuationError
            If Newton does not converge.
        """
        x0 = self.vector(guess) if isinstance(guess, Mapping) else np.asarray(guess, float)
        p = params or ContinuationParameters()
        res = gauss_newton(self.residual, self.jacobian, x0, p)
        if not res.converged:
            raise ContinuationError(f"{self.kind} system: Newton from {x0.tolist()} failed: "
                                    f"{res.message}")
        return res.x

    def continue_curve(self, start, *, both_ways: bool = False, **kw):
        """Continue the curve from ``start`` (vector or mapping).

        Keywords of :func:`ddecont.continuation.continue_curve` (``bounds`` may
        use names); ``both_ways=True`` continues in both directions and joins
        the halves (:func:`ddecont.continuation.continue_both_ways`).
        """
        if self.n_equations != self.n_unknowns - 1:
            raise ValueError(f"{self.kind} system has {self.n_equations} equations in "
                             f"{self.n_unknowns} unknowns; a curve needs one more unknown")
        x0 = self.vector(start) if isinstance(start, Mapping) else np.asarray(start, float)
        meta = {"system": self.kind, "fixed": dict(self.fixed),
                "blocks": [b.name for b in self.blocks]}
        meta.update(kw.pop("meta", {}) or {})
        driver = continue_both_ways if both_ways else continue_curve
        return driver(self.residual, x0, jac=self.jacobian, names=self.unknowns, meta=meta, **kw)

    def hopf_frequencies(self) -> list:
        """Names of the frequency unknowns of the Hopf blocks."""
        return [b.frequency for b in self.blocks if b.kind == "hopf"]

    def __repr__(self):
        fixed = ", ".join(f"{k}={v:g}" for k, v in self.fixed.items())
        return (f"DefiningSystem({self.kind!r}, unknowns={list(self.unknowns)}, "
                f"equations={self.n_equations} in blocks {[b.name for b in self.blocks]}, "
                f"fixed: {fixed or 'none'})")


def _check_names(cf, p1, p2, fixed):
    for p in (p1, p2):
        if p not in cf.parameters:
            raise ValueError(f"{p!r} is not a parameter of {cf!r}")
    if p1 == p2:
        raise ValueError("the two free parameters must differ")
    fixed = dict(fixed or {})
    for k in (p1, p2):
        fixed.pop(k, None)
    return fixed


def hopf_system(cf, p1: str, p2: str, fixed: Mapping[str, float] | None = None, *,
                omega: str = "omega", regularise: bool | None = None) -> DefiningSystem:
    """Hopf curve of ``f(lam; p)`` in the plane ``(p1, p2)``: unknowns ``(omega, p1, p2)``.

    Equations ``Re f(i omega) = 0``, ``Im f(i omega) = 0`` (divided by
    ``omega`` for real coefficients; see :func:`~ddecont.bifurcation.blocks.hopf_block`),
    analytic Jacobian from ``cf.dlam`` and ``cf.dparam``.  Other parameters
    come from ``fixed`` or ``cf.defaults``.
    """
    fixed = _check_names(cf, p1, p2, fixed)
    return DefiningSystem((omega, p1, p2), [hopf_block(cf, omega, regularise=regularise)],
                          fixed, "hopf")


def fold_system(cf, p1: str, p2: str, fixed: Mapping[str, float] | None = None
                ) -> DefiningSystem:
    """Fold (saddle-node) line ``g(0; p1, p2) = 0`` of a real ``f``: unknowns ``(p1, p2)``.

    ``g = f / lam^k`` where ``lam = 0`` is a neutral root of ``cf`` of multiplicity ``k``
    (a family of equilibria: ``f(0; p) = 0`` for every ``p``), else ``g = f``
    (:func:`~ddecont.bifurcation.blocks.fold_block`)."""
    fixed = _check_names(cf, p1, p2, fixed)
    return DefiningSystem((p1, p2), [fold_block(cf)], fixed, "fold")


def locus_system(unknowns: Sequence[str], equations: Sequence, fixed=None,
                 kind: str = "locus") -> DefiningSystem:
    """A locus defined by user equations ``h_k(v) = 0``.

    Parameters
    ----------
    unknowns : sequence of str
    equations : sequence of EquationBlock or of pairs ``(h, grad_h)``
        ``h(v) -> float`` and ``grad_h(v) -> {name: float}`` (or ``None`` for
        finite differences), ``v`` a mapping of all variables.
    """
    blocks = []
    for k, eq in enumerate(equations):
        if isinstance(eq, EquationBlock):
            blocks.append(eq)
            continue
        try:
            h, grad = eq
        except (TypeError, ValueError):
            raise ValueError(f"equation {k}: expected an EquationBlock or (h, grad_h)") from None
        blocks.append(EquationBlock(f"{kind}[{k}]", 1, h, grad))
    return DefiningSystem(unknowns, blocks, fixed, kind)


def double_hopf_system(first: DefiningSystem, second: DefiningSystem | None = None, *,
                       omegas: tuple = ("omega1", "omega2")) -> DefiningSystem:
    """Two Hopf conditions at once, from two Hopf curve systems in the same plane.

    Unknowns ``(omega1, omega2, <the other unknowns of first>)``; equations:
    all blocks of ``first`` with its frequency renamed ``omega1`` and the Hopf
    blocks of ``second`` (default: ``first``) with its frequency renamed
    ``omega2``.  Non-Hopf blocks of ``second`` (extra unknowns such as a
    rotating-wave frequency) are assumed shared with ``first``.  The result
    is square: a double-Hopf point is an isolated solution.
    """
    second = first if second is None else second
    f1, f2 = first.hopf_frequencies(), second.hopf_frequencies()
    if len(f1) != 1 or len(f2) != 1:
        raise ValueError("each system must have exactly one Hopf block")
    rest1 = [u for u in first.unknowns if u != f1[0]]
    rest2 = [u for u in second.unknowns if u != f2[0]]
    if set(rest1) != set(rest2):
        raise ValueError(f"the systems have different unknowns {rest1} and {rest2}")
    a = first.renamed({f1[0]: omegas[0]})
    b = second.renamed({f2[0]: omegas[1]})
    blocks = list(a.blocks) + [blk for blk in b.blocks if blk.kind == "hopf"]
    fixed = dict(second.fixed)
    fixed.update(first.fixed)
    return DefiningSystem((omegas[0], omegas[1], *rest1), blocks, fixed, "double_hopf")
