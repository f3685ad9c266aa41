"""Codimension-two points and turning points in mpmath: the defining systems (model-free).

Model-free: a system sees named unknowns and callables, or a characteristic
function ``f(lam; p)`` (anything with ``mp``, ``mp_dlam``, ``mp_dparam``,
as :class:`~ddecont.characteristic.CharacteristicFunction`).  Every Newton
goes through :func:`ddecont.verify.mp_newton`.

:class:`MpSystem` is ``F(x, params) = 0`` in named unknowns with a Jacobian
``J`` (central differences when none is given).  With one equation fewer
than unknowns it is a curve; :meth:`MpSystem.tangent` is its tangent and
:func:`turning_point_system` makes the square system of a turning point.

Systems of a characteristic function (``lam = i w``, ``w`` real; with real
coefficients ``Im f(i w)`` is odd in ``w`` and is divided by ``w`` so that
``w = 0`` is not a solution):

* :func:`hopf_curve`: ``Re f(i w) = 0``, ``Im f(i w) [/w] = 0`` in ``(w, p...)``, a curve;
* :func:`fold_curve`: ``g(0) = 0`` in ``(p...)``, a curve;
* :func:`turning_point_system` of a curve: its tangent's ``p1`` component
  vanishes, ``det d(F)/d(unknowns without p1) = 0``;
* :func:`double_hopf_system`: ``f(i w1) = f(i w2) = 0`` (4 real equations),
  a solution with ``w1 = w2`` is not one;
* :func:`zero_hopf_system`: ``Re f(i w) = 0``, ``Im f(i w)/w = 0``, ``g(0) = 0``;
* :func:`bogdanov_takens_system`: ``g(0) = 0``, ``g'(0) = 0``;
* :func:`generalized_hopf_system`: the Hopf curve and ``l1(w, p) = 0`` (Bautin), ``l1``
  a callable evaluated at the working precision;

with ``g = f / lam^k`` (``k`` the multiplicity of a neutral root at 0,
``g^(j)(0) = f^(k + j)(0) / (k + j)!`` by :func:`mpmath.diff`).  ``extra``
(:class:`MpEquations`) appends equations of the same values, e.g. the
equilibrium ``F(x_eq; p) = 0`` of a model whose equilibrium is not in closed
form, with the equilibrium coordinates among the unknowns.

:mod:`.mp_refine` solves such a system to ``digits`` significant digits and
drops refined points that coincide.
"""

from __future__ import annotations

import math
from typing import Callable, Sequence

import mpmath

from ..verify import mp_fd_jacobian, mp_newton

__all__ = ["MpSystem", "MpEquations", "hopf_curve", "fold_curve", "turning_point_system",
           "double_hopf_system", "zero_hopf_system", "bogdanov_takens_system",
           "generalized_hopf_system", "deflated_taylor"]


class MpSystem:
    """Real equations ``F(x, params) = 0`` in named unknowns, evaluated in mpmath.

    Parameters
    ----------
    unknowns : sequence of str
    equations : sequence of str
        What each component of ``F`` is (for reports).
    F : callable
        ``F(x, params) -> list`` (``x`` mpmath numbers in the order of ``unknowns``).
    J : callable, optional
        ``J(x, params) -> list of rows``; default central differences
        (:func:`ddecont.verify.mp_fd_jacobian`, step ``10**(-dps/3)``).
    """

    def __init__(self, unknowns, equations, F, J=None):
        self.unknowns = tuple(unknowns)
        self.equations = tuple(equations)
        self.F = F
        self._J = J

    @property
    def square(self) -> bool:
        return len(self.unknowns) == len(self.equations)

    def J(self, x, params):
        """The Jacobian ``dF/dx`` at ``x`` (rows: equations)."""
        if self._J is not None:
            return self._J(x, params)
        return mp_fd_jacobian(lambda y: self.F(y, params))(list(x))

    def solve(self, x0, params=None, dps: int = 30, **kw):
        """Newton from ``x0`` (:func:`ddecont.verify.mp_newton`, keywords passed on)."""
        if not self.square:
            raise ValueError(f"{len(self.equations)} equations in {len(self.unknowns)} "
                             f"unknowns: not a square system")
        return mp_newton(lambda x: self.F(x, params), lambda x: self.J(x, params), x0, dps, **kw)

    def tangent(self, x, params) -> list:
        """Tangent of the curve ``F = 0`` (``n - 1`` equations): ``t_k = (-1)^k det J_k``,
        ``J_k`` the Jacobian without column ``k`` (the cross product for ``n = 3``)."""
        rows = [list(r) for r in self.J(x, params)]
        n = len(self.unknowns)
        if len(rows) != n - 1:
            raise ValueError("tangent: the system must have one equation fewer than unknowns")
        return [(-1) ** k * _det([r[:k] + r[k + 1:] for r in rows]) for k in range(n)]

    def __repr__(self):
        return f"MpSystem(unknowns={self.unknowns}, equations={self.equations})"


def _det(rows):
    if len(rows) == 1:
        return rows[0][0]
    if len(rows) == 2:
        return rows[0][0] * rows[1][1] - rows[0][1] * rows[1][0]
    try:
        return mpmath.det(mpmath.matrix(rows))
    except TypeError:  # mpmath's LU pivot search meets an all-zero column: exactly singular
        return mpmath.mpf(0)


def turning_point_system(curve: MpSystem, along: str, det: Callable | None = None,
                         label: str | None = None) -> MpSystem:
    """Turning point in ``along`` of the curve ``curve.F = 0``: ``{F = 0, t_along = 0}``.

    ``t_along = +-det dF/d(unknowns without along)`` (:meth:`MpSystem.tangent`).
    ``det(x, params) -> (value, gradient)`` may give it in closed form; otherwise
    its gradient is by central differences at twice the working precision
    (step ``10**(-dps/2)``; Newton needs only an approximate Jacobian, the
    residual is exact).
    """
    k = curve.unknowns.index(along)
    others = [u for u in curve.unknowns if u != along]

    def value(x, p):
        rows = [list(r) for r in curve.J(x, p)]
        return _det([r[:k] + r[k + 1:] for r in rows])

    def F(x, p):
        return list(curve.F(x, p)) + [det(x, p)[0] if det else value(x, p)]

    def J(x, p):
        rows = [list(r) for r in curve.J(x, p)]
        if det is not None:
            return rows + [list(det(x, p)[1])]
        row = []
        with mpmath.extradps(mpmath.mp.dps):
            h = mpmath.mpf(10) ** (-(mpmath.mp.dps // 2))
            for j in range(len(x)):
                xp, xm = list(x), list(x)
                xp[j] += h
                xm[j] -= h
                row.append((value(xp, p) - value(xm, p)) / (2 * h))
        return rows + [row]

    text = label or f"det d({', '.join(curve.equations)})/d({', '.join(others)}) = 0"
    return MpSystem(curve.unknowns, curve.equations + (text,), F, J)


class MpEquations:
    """Extra real equations ``g(values) = 0`` of named values (parameters, equilibrium).

    Parameters
    ----------
    labels : sequence of str
    residual : callable
        ``residual(values: dict) -> list`` of mpmath numbers.
    gradient : callable, optional
        ``gradient(values) -> {name: list}``: ``dg/dname`` for the names it
        depends on; default central differences over the unknowns.
    """

    def __init__(self, labels, residual, gradient=None):
        self.labels = tuple(labels)
        self.residual = residual
        self.gradient = gradient


def _values(fixed, names, x):
    v = dict(fixed or {})
    v.update(zip(names, x))
    return v


class _FSystem:
    """Shared bookkeeping: unknowns ``order``, frequencies ``freqs``, values ``names``."""

    def __init__(self, cf, freqs, names, order, extra):
        self.cf, self.freqs, self.names = cf, tuple(freqs), tuple(names)
        self.order = tuple(order) if order is not None else self.freqs + self.names
        if sorted(self.order) != sorted(self.freqs + self.names):
            raise ValueError(f"order {self.order} must list {self.freqs + self.names}")
        self.extra = extra
        self.pos = {u: i for i, u in enumerate(self.order)}

    def split(self, x, fixed):
        ws = [x[self.pos[w]] for w in self.freqs]
        return ws, _values(fixed, self.names, [x[self.pos[n]] for n in self.names])

    def hopf_rows(self, w, vals, real, which):
        """``(F rows, J rows)`` of ``Re f(i w), Im f(i w) [/w]``; ``which`` the index of ``w``."""
        cf = self.cf
        lam = mpmath.mpc(0, w)
        f = cf.mp(lam, vals)
        fw = 1j * cf.mp_dlam(lam, vals)
        dp = {n: cf.mp_dparam(n, lam, vals) for n in self.names}
        n = len(self.order)
        re_row, im_row = [0] * n, [0] * n
        re_row[self.pos[self.freqs[which]]] = mpmath.re(fw)
        if real:
            im_row[self.pos[self.freqs[which]]] = mpmath.im(fw) / w - mpmath.im(f) / w ** 2
        else:
            im_row[self.pos[self.freqs[which]]] = mpmath.im(fw)
        for name, d in dp.items():
            re_row[self.pos[name]] = mpmath.re(d)
            im_row[self.pos[name]] = mpmath.im(d) / w if real else mpmath.im(d)
        F = [mpmath.re(f), mpmath.im(f) / w if real else mpmath.im(f)]
        return F, [re_row, im_row]

    def extra_rows(self, x, fixed):
        if self.extra is None:
            return [], []
        _, vals = self.split(x, fixed)
        F = list(self.extra.residual(vals))
        if self.extra.gradient is not None:
            g = self.extra.gradient(vals)
            rows = [[0] * len(self.order) for _ in F]
            for name, col in g.items():
                if name in self.pos:
                    for i, c in enumerate(col):
                        rows[i][self.pos[name]] = c
            return F, rows
        fd = mp_fd_jacobian(lambda y: list(self.extra.residual(self.split(y, fixed)[1])))
        return F, fd(list(x))

    def labels(self):
        return self.extra.labels if self.extra is not None else ()


def _im_label(w, real):
    return f"Im f(i {w})/{w} = 0" if real else f"Im f(i {w}) = 0"


def hopf_curve(cf, names: Sequence[str], *, freq: str = "omega", real: bool = True,
               extra: MpEquations | None = None, order=None, labels=None) -> MpSystem:
    """The Hopf curve ``Re f(i w) = 0``, ``Im f(i w) [/w] = 0`` (plus ``extra``) in the
    unknowns ``(freq, *names)`` (or ``order``); ``params`` of its callables: the fixed
    values (a mapping).  Analytic Jacobian (``df/dlam``, ``df/dp``)."""
    s = _FSystem(cf, (freq,), names, order, extra)
    w = "w"

    def F(x, fixed):
        (wv,), vals = s.split(x, fixed)
        return s.hopf_rows(wv, vals, real, 0)[0] + s.extra_rows(x, fixed)[0]

    def J(x, fixed):
        (wv,), vals = s.split(x, fixed)
        return s.hopf_rows(wv, vals, real, 0)[1] + s.extra_rows(x, fixed)[1]

    eqs = labels or (f"Re f(i {w}) = 0", _im_label(w, real)) + s.labels()
    return MpSystem(s.order, eqs, F, J)


def double_hopf_system(cf, names: Sequence[str], *, real: bool = True,
                       extra: MpEquations | None = None, order=None) -> MpSystem:
    """Double-Hopf: ``f(i w1) = f(i w2) = 0`` at the same values (``w1 != w2``: check
    the solution), unknowns ``(omega1, omega2, *names)`` (or ``order``)."""
    s = _FSystem(cf, ("omega1", "omega2"), names, order, extra)

    def F(x, fixed):
        ws, vals = s.split(x, fixed)
        return (s.hopf_rows(ws[0], vals, real, 0)[0] + s.hopf_rows(ws[1], vals, real, 1)[0]
                + s.extra_rows(x, fixed)[0])

    def J(x, fixed):
        ws, vals = s.split(x, fixed)
        return (s.hopf_rows(ws[0], vals, real, 0)[1] + s.hopf_rows(ws[1], vals, real, 1)[1]
                + s.extra_rows(x, fixed)[1])

    eqs = ("Re f(i w1) = 0", _im_label("w1", real), "Re f(i w2) = 0",
           _im_label("w2", real)) + s.labels()
    return MpSystem(s.order, eqs, F, J)


def generalized_hopf_system(cf, names: Sequence[str], l1: Callable, *, real: bool = True,
                            extra: MpEquations | None = None, order=None) -> MpSystem:
    """Generalized-Hopf (Bautin): ``Re f(i w) = 0``, ``Im f(i w) [/w] = 0``, ``l1(w, v) = 0``.

    Unknowns ``(omega, *names)`` (or ``order``), then ``extra``'s equations.  ``l1(w, values)``
    is the first Lyapunov coefficient at the Hopf point ``lam = i w`` with the values
    ``{name: value}`` (fixed ones included), an mpmath number at the working precision
    (e.g. :func:`ddecont.models.normal_form.first_lyapunov` in mpmath).  The Hopf rows of
    the Jacobian are analytic; the ``l1`` row is by central differences
    (:func:`ddecont.verify.mp_fd_jacobian`, step ``10**(-dps/3)``).
    """
    s = _FSystem(cf, ("omega",), names, order, extra)

    def l1_at(x, fixed):
        (w,), vals = s.split(x, fixed)
        return l1(w, vals)

    def F(x, fixed):
        (w,), vals = s.split(x, fixed)
        return (s.hopf_rows(w, vals, real, 0)[0] + [l1(w, vals)]
                + s.extra_rows(x, fixed)[0])

    def J(x, fixed):
        (w,), vals = s.split(x, fixed)
        row = mp_fd_jacobian(lambda y: [l1_at(y, fixed)])(list(x))
        return s.hopf_rows(w, vals, real, 0)[1] + row + s.extra_rows(x, fixed)[1]

    eqs = ("Re f(i w) = 0", _im_label("w", real), "l1(w) = 0") + s.labels()
    return MpSystem(s.order, eqs, F, J)


def deflated_taylor(cf, vals, k: int, j: int):
    """``g^(j)(0) / j! = f^(k + j)(0) / (k + j)!`` with ``g = f / lam^k`` (real part)."""
    n = k + j
    if n == 0:
        return mpmath.re(cf.mp(0, vals))
    return mpmath.re(mpmath.diff(lambda z: cf.mp(z, vals), 0, n)) / math.factorial(n)


def zero_hopf_system(cf, names: Sequence[str], *, k0: int = 0,
                     extra: MpEquations | None = None, order=None) -> MpSystem:
    """Zero-Hopf (real ``f``): ``Re f(i w) = 0``, ``Im f(i w)/w = 0``, ``g(0) = 0`` in
    ``(omega, *names)`` (or ``order``); central-difference Jacobian."""
    s = _FSystem(cf, ("omega",), names, order, extra)

    def F(x, fixed):
        (w,), vals = s.split(x, fixed)
        return (s.hopf_rows(w, vals, True, 0)[0] + [deflated_taylor(cf, vals, k0, 0)]
                + s.extra_rows(x, fixed)[0])

    return MpSystem(s.order, ("Re f(i w) = 0", "Im f(i w)/w = 0", "g(0) = 0") + s.labels(), F)


def bogdanov_takens_system(cf, names: Sequence[str], *, k0: int = 0,
                           extra: MpEquations | None = None, order=None) -> MpSystem:
    """Bogdanov-Takens (real ``f``): ``g(0) = 0``, ``g'(0) = 0`` in ``names``; central
    differences."""
    s = _FSystem(cf, (), names, order, extra)

    def F(x, fixed):
        _, vals = s.split(x, fixed)
        return ([deflated_taylor(cf, vals, k0, 0), deflated_taylor(cf, vals, k0, 1)]
                + s.extra_rows(x, fixed)[0])

    return MpSystem(s.order, ("g(0) = 0", "g'(0) = 0") + s.labels(), F)


def fold_curve(cf, names: Sequence[str], *, k0: int = 0,
               extra: MpEquations | None = None, order=None) -> MpSystem:
    """The fold curve ``g(0) = 0`` (real ``f``, plus ``extra``) in the unknowns ``names``
    (or ``order``); analytic Jacobian ``dg(0)/dp`` from ``df/dp`` (so that the
    determinant of a turning point is exact to the working precision)."""
    s = _FSystem(cf, (), names, order, extra)

    def F(x, fixed):
        _, vals = s.split(x, fixed)
        return [deflated_taylor(cf, vals, k0, 0)] + s.extra_rows(x, fixed)[0]

    def J(x, fixed):
        _, vals = s.split(x, fixed)
        row = [0] * len(s.order)
        for n in s.names:
            if k0 == 0:
                row[s.pos[n]] = mpmath.re(cf.mp_dparam(n, 0, vals))
            else:
                row[s.pos[n]] = mpmath.re(mpmath.diff(lambda z: cf.mp_dparam(n, z, vals), 0, k0)
                                          ) / math.factorial(k0)
        return [row] + s.extra_rows(x, fixed)[1]

    return MpSystem(s.order, ("g(0) = 0",) + s.labels(), F, J)
