"""Codimension-two points of a model's loci refined in mpmath (the engine's systems).

The square systems are those of :mod:`ddecont.bifurcation.codim2`, for the
characteristic function of the loci (``cf_curves``: the repeated factor ``h``
of ``det = c h^k`` where there is one), ``lam = i omega``, real coefficients,
``g`` = ``f`` with the neutral roots at 0 divided out:

* ``bogdanov-takens``: unknowns ``(p1, p2)``: ``g(0) = 0``, ``g'(0) = 0``;
* ``zero-hopf``: ``(omega, p1, p2)``: ``Re f(i w) = 0``, ``Im f(i w)/w = 0``, ``g(0) = 0``;
* ``double-hopf``: ``(omega1, omega2, p1, p2)``: the Hopf pair for both frequencies;
* ``turning-point`` (in ``p1``) of a Hopf curve: ``(omega, p1, p2)``: the Hopf
  curve and ``det d(Re f, Im f/w)/d(omega, p2) = 0`` (in ``p2``, a point whose
  ``parameter`` is ``p2``: the determinant with respect to ``(omega, p1)``);
  of a fold curve: ``(p1, p2)``: ``g(0) = 0`` and ``dg(0)/dp2 = 0``;
* ``generalized-hopf`` (Bautin) of a Hopf curve: ``(omega, p1, p2)``: the Hopf curve and
  ``l1 = 0``, the first Lyapunov coefficient
  (:func:`ddecont.models.normal_form.first_lyapunov`) evaluated in mpmath at the working
  precision, at the equilibrium refined there (a point where ``l1`` is undefined, e.g.
  a resonance met by a Newton step, is reported with ``converged: false`` and why).

A model whose equilibrium is not in closed form has its equilibrium
coordinates (``x_eq``, ...) as unknowns too, with the equations
``F(x_eq; p) = 0`` (the right-hand side at the equilibrium) appended, so that
the equilibrium is refined at the same precision as the point.

Precision: the fixed parameters enter at the working precision as decimals
(``--set k=0.1`` is the decimal 0.1, not the double nearest to it;
:func:`ddecont.bifurcation.codim2.decimal_values`), Newton runs at
``digits + 10`` digits, and a point is ``converged`` only when the residual is
below ``10**-(digits + 5)`` and the next Newton correction is below
``10**-digits`` relative to every coordinate (absolute ``10**-(digits + 5)``
for a coordinate below ``1e-5``): the digits claimed.
"""

from __future__ import annotations

import re

import mpmath

from ..bifurcation.codim2 import (MpEquations, bogdanov_takens_system, double_hopf_system,
                                  fold_curve, generalized_hopf_system, hopf_curve,
                                  turning_point_system, zero_hopf_system)
from ..bifurcation.blocks import zero_root_multiplicity
from ..bifurcation.mp_refine import decimal_values, mp_str, refine
from .parse import ModelError

__all__ = ["refine_points", "equilibrium_equations", "lyapunov_function"]

#: Types with an mpmath defining system.
_REFINED = ("bogdanov-takens", "zero-hopf", "double-hopf", "turning-point", "generalized-hopf")
_DECIMAL = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?$")


def equilibrium_equations(model) -> MpEquations | None:
    """``F(x_eq; p) = 0`` (the right-hand sides at a constant state) in mpmath, with its
    sympy gradient, for a model whose equilibrium is solved numerically (else ``None``).

    The functions are the model file's cache entry ``model/equilibrium-mp``
    (:func:`~ddecont.models.function_cache.cached_functions`: printed as
    ``lambdify(..., "mpmath")`` prints them, so warm and cold evaluate alike, and no
    sympy is imported when warm)."""
    d = model.derive()
    if d.equilibrium_kind == "symbolic":
        return None
    names = list(d.equilibrium_names) + list(model.parameters)

    def build():
        import sympy as sp  # only on a cold path

        cur, delayed, rhs = model.state_symbols()
        xs = [sp.Symbol(n) for n in d.equilibrium_names]
        sub = {s: c for syms in delayed.values() for s, c in zip(syms, cur)}
        eqs = [r.xreplace(sub).xreplace(dict(zip(cur, xs))) for r in rhs]
        syms = xs + [sp.Symbol(p) for p in model.parameters]
        table = {"F": (syms, eqs)}
        table.update({f"dF_{i}": (syms, [sp.diff(e, s) for e in eqs])
                      for i, s in enumerate(syms)})
        return {"names": names}, table

    def expected(meta):
        from .function_cache import need

        need(meta == {"names": names}, "names")
        return {"F": len(names), **{f"dF_{i}": len(names) for i in range(len(names))}}

    def cached():
        from .function_cache import cached_functions

        fns = cached_functions(model, "model/equilibrium-mp", __file__, build, expected,
                               lists=True, modules="mpmath")[1]
        return fns["F"], {n: fns[f"dF_{i}"] for i, n in enumerate(names)}

    fn, grads = model.memo("mp_equilibrium_equations", cached)

    def args(v):
        return [v[n] for n in names]

    return MpEquations([f"F_{k}(x_eq) = 0" for k in range(len(d.equilibrium_names))],
                       lambda v: list(fn(*args(v))),
                       lambda v: {n: list(g(*args(v))) for n, g in grads.items()})


def lyapunov_function(model, eq_names=()):
    """``l1(w, values)``: the first Lyapunov coefficient of ``model`` at ``lam = i w`` in
    mpmath at the working precision (``values``: parameters, and the equilibrium
    coordinates ``eq_names`` of a model solved numerically; otherwise the closed-form
    equilibrium, refined at the working precision)."""
    from .normal_form import first_lyapunov
    variables = list(model.variables)

    def l1(w, vals):
        params = {k: v for k, v in vals.items() if k in model.parameters}
        eq = {v: vals[n] for n, v in zip(eq_names, variables)} if eq_names else None
        return first_lyapunov(model, params, w, eq, dps=mpmath.mp.dps - 10).mp["l1"]

    return l1


def _system(cf, typ, p1, p2, k0, extra, eq_names, turning_in=None, kind="hopf", model=None):
    """``(engine system, unknown names)`` of one special-point type on a ``kind`` curve."""
    names = [p1, p2] + list(eq_names)
    if typ == "generalized-hopf":
        s = generalized_hopf_system(cf, names, lyapunov_function(model, eq_names), extra=extra)
    elif typ == "bogdanov-takens":
        s = bogdanov_takens_system(cf, names, k0=k0, extra=extra)
    elif typ == "zero-hopf":
        s = zero_hopf_system(cf, names, k0=k0, extra=extra)
    elif typ == "double-hopf":
        s = double_hopf_system(cf, names, extra=extra)
    elif typ == "turning-point":
        curve = (fold_curve(cf, names, k0=k0, extra=extra) if kind == "fold"
                 else hopf_curve(cf, names, extra=extra))
        s = turning_point_system(curve, p2 if turning_in == p2 else p1)
    else:
        raise ModelError(f"unknown special point type {typ!r}")
    return s, list(s.unknowns)


def _exact_strings(exact) -> dict:
    """Decimal strings of parameters as typed (``--set``): only plain decimal literals."""
    out = {}
    for k, v in dict(exact or {}).items():
        text = str(v).strip()
        if not _DECIMAL.match(text):
            raise ModelError(f"parameter {k!r}: {v!r} is not a decimal number")
        out[k] = text
    return out


def _point_values(sp_, d, curve, eq_names) -> dict:
    """Float values of the characteristic function's parameters at the located point; the
    equilibrium coordinates from the point's record (its own branch), else solved there."""
    vals = {**curve.fixed, curve.p1: sp_[curve.p1], curve.p2: sp_[curve.p2]}
    if all(n in sp_ for n in eq_names):
        return {**d.parameter_values(vals), **{n: sp_[n] for n in eq_names}}
    return d.point(vals)


def refine_points(model, curve, digits: int = 30, exact=None) -> list:
    """Refine ``curve.special_points`` (a :class:`ModelCurve`) to ``digits`` digits.

    Parameters
    ----------
    model : DDEModel
    curve : ModelCurve
        ``p1``, ``p2``, ``fixed`` (the other parameters) and ``special_points``.
    digits : int
        Significant digits claimed (15 to 1000).
    exact : mapping, optional
        ``{parameter: decimal string}`` of fixed parameters as typed; they
        override ``curve.fixed`` at full precision.

    Returns
    -------
    list of dict
        ``type``, the unknowns as decimal strings (equilibrium coordinates
        included for a model solved numerically), ``residual`` (string),
        ``converged`` (bool), ``digits``, ``error_estimate`` (string) and a
        ``message`` when not converged.
    """
    if int(digits) != digits or not 15 <= digits <= 1000:
        raise ModelError(f"--digits must be an integer in [15, 1000], got {digits!r}")
    digits = int(digits)
    d = model.derive()
    cf = d.cf_curves
    extra = equilibrium_equations(model)
    eq_names = list(d.equilibrium_names) if extra is not None else []
    texts = _exact_strings(exact)
    out = []
    for sp_ in curve.special_points:
        if sp_["type"] not in _REFINED:  # e.g. a cusp of a fold curve: reported as located
            out.append(_failed(sp_, curve, digits,
                               "no mpmath system for this type; double precision"))
            continue
        out.append(_refine_one(model, d, cf, curve, sp_, digits, extra, eq_names, texts))
    return out


def _on_hopf_curve(cf, names, x0, decimals, fixed, extra, digits):
    """A generalized-Hopf start moved onto the Hopf curve (``l1`` is defined only there, to
    ``first_lyapunov``'s tolerance): from ``decimals`` where the curve refined it, then
    Newton on the Hopf curve with ``p1`` held (or, failing that, ``p2``)."""
    x = [mpmath.mpf(decimals[n]) if decimals and n in decimals else mpmath.mpf(v)
         for n, v in zip(names, x0)]
    for keep in names[1:3]:
        free = [n for n in names[1:] if n != keep]
        system = hopf_curve(cf, free, extra=extra)
        pos = [names.index(n) for n in system.unknowns]
        nr = system.solve([x[i] for i in pos], {**fixed, keep: x[names.index(keep)]},
                          digits + 10, maxiter=30)
        if nr.converged:
            for i, v in zip(pos, nr.x):
                x[i] = v
            return x
    return x


def _failed(sp_, curve, digits, message):
    """The located (double-precision) point with ``converged: false`` and ``message``."""
    return {"type": sp_["type"], "converged": False, "digits": digits,
            "residual": repr(float(sp_.get("residual", float("nan")))), "message": message,
            curve.p1: repr(float(sp_[curve.p1])), curve.p2: repr(float(sp_[curve.p2]))}


def _refine_one(model, d, cf, curve, sp_, digits, extra, eq_names, texts):
    point = _point_values(sp_, d, curve, eq_names)
    k0 = zero_root_multiplicity(cf, point)
    system, names = _system(cf, sp_["type"], curve.p1, curve.p2, k0, extra, eq_names,
                            sp_.get("parameter"), getattr(curve, "kind", "hopf"), model)
    x0 = [sp_[n] if n in sp_ else point[n] for n in names]
    with mpmath.workdps(digits + 20):
        fixed = decimal_values({k: v for k, v in curve.fixed.items() if k not in names},
                               {k: v for k, v in texts.items() if k not in names})
        if sp_["type"] == "generalized-hopf":
            x0 = _on_hopf_curve(cf, names, x0, sp_.get("decimals"), fixed, extra, digits)
        try:
            r = refine(system, x0, fixed, digits, check_digits=True, maxiter=30)
        except (ValueError, ArithmeticError) as exc:  # e.g. l1 undefined at a Newton step
            return _failed(sp_, curve, digits, f"refinement failed: {exc}")
        rec = {"type": sp_["type"], "converged": r.converged, "digits": digits,
               "residual": mpmath.nstr(r.newton.residual, 5)}
        for n, v in zip(names, r.x):
            rec[n] = mp_str(abs(v) if n.startswith("omega") else v, digits)
        est = r.newton.error_estimate
        rec["error_estimate"] = "nan" if est is None else mpmath.nstr(est, 5)
        if not r.converged:
            rec["message"] = r.newton.message or "not converged to the digits claimed"
    return rec
