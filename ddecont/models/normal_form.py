"""Hopf normal forms of a :class:`~ddecont.models.file.DDEModel`: ``l1``, criticality, Bautin.

The formula and its conventions are those of
:mod:`ddecont.bifurcation.normal_form` (``|q| = 1``, ``p Delta'(i omega) q = 1``,
``l1 = Re(c1) / omega``, DDE-BIFTOOL's ``L1``); this module only feeds it the
model's derivatives (:mod:`ddecont.models.taylor`) at the equilibrium.

* :func:`first_lyapunov` -- one Hopf point (float, or mpmath at ``dps`` digits);
* :func:`lyapunov_along` -- ``l1`` and ``criticality`` along a list of Hopf points,
  with the sign changes of ``l1`` (generalized-Hopf brackets);
* :func:`generalized_hopf` -- a Bautin point ``l1 = 0`` on a Hopf curve, bracketed
  in float and refined by Newton in mpmath on ``(Re det Delta(i w), Im det Delta(i w), l1)``;
* :func:`refine_hopf` -- ``(omega, p)`` of a Hopf point to ``dps`` digits;
* :func:`orbit_estimate` -- the normal-form orbit at ``mu0 + dmu`` (``dmu`` checked).
"""

from __future__ import annotations

import contextlib
from typing import Mapping, Sequence

import mpmath
import numpy as np

from .._result import JsonResult
from ..bifurcation._nf_arith import Mp, determinant
from ..bifurcation.normal_form import (HopfNormalForm, NormalFormError, amplitude_estimate,
                                       hopf_normal_form)
from ..verify import check_dps
from .parse import ModelError
from .taylor import taylor

__all__ = ["first_lyapunov", "lyapunov_along", "refine_hopf", "amplitude_estimate",
           "orbit_estimate", "generalized_hopf", "decimal_strings",
           "hopf_curve_criticality",
           "LyapunovAlong"]


def _params(model, params, mp):
    """All parameters (defaults filled), validated in float (known names, finite values,
    positive delays); mpmath numbers if ``mp``.

    The one conversion of parameter values: a value may be a float or int (taken
    exactly, as mpmath does), a decimal string (``"0.1"`` is the decimal 0.1, made at
    the current mpmath precision: call inside the working precision) or an mpmath
    number (kept as it is)."""
    from .._validation import check_finite
    params = dict(params or {})
    extra = sorted(set(params) - set(model.parameters))
    if extra:
        raise ModelError(f"unknown parameter {extra[0]!r}; the model has {list(model.parameters)}")
    fl = dict(model.defaults)
    for k, v in params.items():
        fl[k] = check_finite(k, v)
    tay = taylor(model)
    for d, val in zip(model.delay_labels, tay.delay_values(fl)):  # labels: no parsing
        if not val > 0:
            raise ModelError(f"delay {d} must be positive, got {val}")
    if not mp:
        return fl
    out = {k: mpmath.mpf(v) for k, v in fl.items()}
    for k, v in params.items():
        out[k] = mpmath.mpmathify(v)
    return out


def decimal_strings(values: Mapping) -> dict:
    """Values as the decimals they were typed as: a float becomes ``repr(v)``, the shortest
    decimal that rounds to it (``0.1`` -> ``"0.1"``, not the double nearest 0.1); strings
    and mpmath numbers are kept.  For curve parameters that came in as floats."""
    return {k: repr(float(v)) if isinstance(v, (int, float)) and not isinstance(v, bool) else v
            for k, v in values.items()}


def _equilibrium(model, params_f, params, equilibrium, mp):
    """The equilibrium (given, or the model's at ``params_f``), refused where the right-hand
    side is not defined there (e.g. ``x / K`` at ``K = 0``), refined in mpmath if ``mp``."""
    tay = taylor(model)
    if equilibrium is not None:
        missing = [v for v in model.variables if v not in equilibrium]
        if missing:
            raise ModelError(f"equilibrium: no value for {missing}")
        x0 = [equilibrium[v] for v in model.variables]
    else:
        eq = model.derive().solve_equilibrium(**params_f)
        x0 = [eq[v] for v in model.variables]
        model.derive().check_defined(params_f, eq)
    if mp:
        x0 = tay.refine_equilibrium([mpmath.mpmathify(v) for v in x0], params)
    else:
        x0 = [float(v) for v in x0]
        res = np.max(np.abs(np.asarray(tay.residual(x0, params, False), float)))
        if not res <= 1e-8 * (1 + max(abs(v) for v in x0)):
            raise ModelError(f"equilibrium: {dict(zip(model.variables, x0))} is not an "
                             f"equilibrium (residual {res:.3g})")
    return dict(zip(model.variables, x0))


def first_lyapunov(model, params: Mapping[str, float] | None, omega: float,
                   equilibrium: Mapping[str, float] | None = None, *, dps: int | None = None,
                   parameter: str | None = None, eigenvector=None,
                   refine: str | None = None) -> HopfNormalForm:
    """First Lyapunov coefficient of the model's equilibrium at a Hopf point.

    Parameters
    ----------
    model : DDEModel
    params : mapping
        Parameter values at the Hopf point (defaults fill the rest): floats (taken
        exactly), decimal strings (``"0.1"`` is the decimal 0.1, made at ``dps + 10``
        digits with ``dps``) or mpmath numbers (kept).
    omega : float
        Hopf frequency, ``lam = i omega``; a negative value is replaced by ``|omega|``
        (the right-hand side is real, so ``-i omega`` is the conjugate root; a note says so).
    equilibrium : mapping, optional
        ``{variable: value}``; default: the model's equilibrium at ``params``.
    dps : int, optional
        Evaluate in mpmath at ``dps`` digits (derivatives lambdified to mpmath, the
        equilibrium refined by Newton).  The result is only as accurate as the Hopf
        point: pass it to ``dps`` digits, or name ``refine``.
    parameter : str, optional
        The bifurcation parameter ``mu`` (default of :func:`amplitude_estimate`).
    eigenvector : array, optional
        ``q`` for an equivariant Hopf point (kernel of dimension > 1).
    refine : str, optional
        With ``dps``: first solve ``det Delta(i omega) = 0`` for ``(omega, refine)`` at
        ``dps`` digits (:func:`refine_hopf`).

    Returns
    -------
    ddecont.bifurcation.normal_form.HopfNormalForm
        ``l1``, ``c1``, ``omega``, ``criticality``, ``eigenvector``, ``transversality``
        (``{p: lam'(p)}`` for every parameter) and ``to_dict()``.

    Raises
    ------
    NormalFormError
        Not a (simple) Hopf point, or a resonance (see the engine).
    ModelError
        Bad parameters or equilibrium.
    """
    tay = taylor(model)
    if parameter is not None and parameter not in model.parameters:
        raise ModelError(f"unknown parameter {parameter!r}; the model has "
                         f"{list(model.parameters)}")
    from .._validation import check_finite
    flipped = check_finite("omega", omega) < 0
    if flipped:      # real right-hand side: -i w is the conjugate of the root i w
        omega = omega.strip()[1:] if isinstance(omega, str) else -omega
    if dps is not None:
        dps = check_dps(dps)
    if refine is not None:
        if dps is None:
            raise ValueError("refine needs dps")
        params, omega = refine_hopf(model, params, omega, refine, dps=dps,
                                    equilibrium=equilibrium)
    mp = dps is not None
    with (mpmath.workdps(int(dps) + 10) if mp else contextlib.nullcontext()):
        pf = _params(model, params, False)
        pv = _params(model, params, True) if mp else pf
        eq = _equilibrium(model, pf, pv, equilibrium, mp)
        pt = tay.at(pv, eq, mp)
        nf = hopf_normal_form(pt.A, pt.taus, pt.B, pt.C, mpmath.mpmathify(omega) if mp
                              else float(omega), dps=dps, eigenvector=eigenvector,
                              dA=pt.dA, dtaus=pt.dtaus)
    nf.params = dict(pf)
    nf.equilibrium = {k: float(v) for k, v in eq.items()}
    nf.parameter = parameter
    nf.notes = pt.notes + nf.notes
    if flipped:
        nf.notes.insert(0, "omega < 0 given: computed at the conjugate root i |omega| "
                           "(real right-hand side)")
    if mp:
        nf.mp["params"] = {k: mpmath.nstr(v, int(dps) + 5) for k, v in pv.items()}
    return nf


def _det(model, pv, eq, omega, mp):
    """``det Delta(i omega)`` of the model at ``pv`` and equilibrium ``eq``."""
    pt = taylor(model).at(pv, eq, mp)
    if mp:
        return determinant(pt.A, pt.taus, mpmath.mpc(0, omega), Mp())
    return determinant([a.astype(complex) for a in pt.A], pt.taus, 1j * omega)


def refine_hopf(model, params, omega, parameter: str, *, dps: int = 30, equilibrium=None):
    """``(params, omega)`` with ``det Delta(i omega) = 0`` solved for ``(omega, parameter)``
    at ``dps`` digits; ``params[parameter]`` is an ``mpf``.

    Found first in float by :func:`ddecont.bifurcation.hopf_start.follow_to_hopf`, whose
    docstring states which point a rough start lands on (where the root near ``i omega``,
    followed in ``parameter`` by damped steps kept in the model's domain, crosses the
    imaginary axis), then polished by Newton in mpmath (:func:`~ddecont.bifurcation.
    hopf_start.polish_hopf`: every digit at a simple root, the residual ``10**(5 - dps)``
    at a multiple one).  Raises ``NormalFormError`` where no Hopf point is found
    (naming the start and the last iterate) or the polish fails; ``ModelError`` for bad
    parameters or equilibrium at the start itself.
    """
    from ..bifurcation.hopf_start import follow_to_hopf, polish_hopf
    if parameter not in model.parameters:
        raise ModelError(f"unknown parameter {parameter!r}; the model has "
                         f"{list(model.parameters)}")
    from .._validation import check_finite
    check_finite("omega", omega)
    dps, tay = check_dps(dps), taylor(model)

    def matrices(p):        # float Delta at parameter = p; ModelError outside the domain
        pf = _params(model, {**(params or {}), parameter: p}, False)
        pt = tay.at(pf, _equilibrium(model, pf, pf, equilibrium, False), False)
        return pt.A, pt.taus

    with mpmath.workdps(dps + 10):
        base = _params(model, params, True)
        pf = _params(model, params, False)
        eq0 = _equilibrium(model, pf, base, equilibrium, True)
        p_start, w_start = follow_to_hopf(matrices, pf[parameter], abs(float(omega)),
                                          parameter)[:2]

        def F(x):
            pv = {**base, parameter: x[1]}
            eq = eq0 if equilibrium is not None else _equilibrium(
                model, {k: float(v) for k, v in pv.items()}, pv, None, True)
            d = _det(model, pv, eq, x[0], True)
            return [mpmath.re(d), mpmath.im(d)]

        x = polish_hopf(F, [w_start, p_start], dps, f"Hopf point polish in (omega, "
                        f"{parameter}) from omega = {w_start:.15g}, {parameter} = {p_start:.15g}")
        return {**base, parameter: x[1]}, x[0]


def orbit_estimate(model, nf: HopfNormalForm, dmu):
    """:func:`amplitude_estimate` at ``mu = mu0 + dmu`` (``mu = nf.parameter``), with ``dmu``
    checked: finite, of supported magnitude, and ``mu0 + dmu`` a valid parameter value
    (e.g. a positive delay).  Only the leading order as ``dmu -> 0``."""
    from .._validation import check_magnitude
    dmu = check_magnitude("dmu", dmu)
    if nf.parameter is not None and nf.params:
        mu = nf.params[nf.parameter] + dmu
        try:
            _params(model, {**nf.params, nf.parameter: mu}, False)
        except (ModelError, ValueError) as exc:
            raise ModelError(f"dmu = {dmu:g}: {nf.parameter} = {mu:g} is not a valid value "
                             f"({exc})") from None
    return amplitude_estimate(nf, dmu)


class LyapunovAlong(JsonResult):
    """``l1`` along Hopf points: ``points`` (input dicts with ``l1``, ``criticality`` and,
    where undefined, ``normal_form_error``) and ``sign_changes`` (index pairs ``(i, i+1)``
    between which ``l1`` changes sign: generalized-Hopf brackets)."""

    def __init__(self, points, sign_changes):
        self.points, self.sign_changes = points, sign_changes

    def __repr__(self):
        return f"LyapunovAlong({len(self.points)} points, sign changes at {self.sign_changes})"

    def to_dict(self):
        return {"points": self.points, "sign_changes": [list(s) for s in self.sign_changes]}


def _split_point(model, point, fixed=None):
    if not isinstance(point, Mapping) or "omega" not in point:
        raise ValueError(f"a Hopf point needs 'omega', got {point!r}")
    params = dict(fixed or {})
    if "params" in point:
        params.update(point["params"])
    else:
        params.update({k: v for k, v in point.items() if k in model.parameters})
    return params, point["omega"]


def lyapunov_along(model, points: Sequence[Mapping], *, dps: int | None = None,
                   parameter: str | None = None, eigenvector=None,
                   fixed: Mapping[str, float] | None = None) -> LyapunovAlong:
    """:func:`first_lyapunov` at every Hopf point (``{"omega": w, <param>: v, ...}`` as
    ``ModelCurve.points``, or ``{"omega": w, "params": {...}}``).

    ``eigenvector``: ``None``, an array, or ``callable(point) -> array`` (equivariant
    Hopf points).  A point where ``l1`` is undefined keeps ``l1 = None`` and says why
    in ``normal_form_error``; sign changes are only formed between neighbouring points
    where ``l1`` is defined and not degenerate.  ``fixed``: the other parameters (as
    ``ModelCurve.fixed``)."""
    out, signs = [], []
    for pt in points:
        params, omega = _split_point(model, pt, fixed)
        rec = dict(pt)
        q = eigenvector(pt) if callable(eigenvector) else eigenvector
        try:
            nf = first_lyapunov(model, params, omega, dps=dps, parameter=parameter,
                                eigenvector=q)
            rec.update(l1=nf.l1, criticality=nf.criticality)
            signs.append(0 if nf.criticality == "degenerate" else int(np.sign(nf.l1)))
        except NormalFormError as exc:
            rec.update(l1=None, criticality=None, normal_form_error=str(exc))
            signs.append(None)
        out.append(rec)
    changes = [(i, i + 1) for i in range(len(signs) - 1)
               if signs[i] and signs[i + 1] and signs[i] != signs[i + 1]]
    return LyapunovAlong(out, changes)


def generalized_hopf(model, p1: str, p2: str, point_a: Mapping, point_b: Mapping, *,
                     dps: int = 30, fixed: Mapping[str, float] | None = None):
    """Generalized-Hopf (Bautin) point between two Hopf points of a curve in ``(p1, p2)``.

    Solves ``Re det Delta(i omega) = Im det Delta(i omega) = 0``, ``l1 = 0`` in
    ``(omega, p1, p2)``: bracketed in float along the curve, refined by Newton in
    mpmath at ``dps`` digits (:func:`ddecont.bifurcation.bautin.locate_generalized_hopf`).

    Parameters
    ----------
    point_a, point_b : mapping
        Hopf points (``{"omega": w, p1: v1, p2: v2}`` or with ``"params"``) whose ``l1``
        have opposite signs (e.g. a pair from :func:`lyapunov_along`'s ``sign_changes``).
    fixed : mapping, optional
        Values of the other parameters (default: those of ``point_a``, then the model's):
        floats (taken exactly), decimal strings (``"0.1"`` is the decimal 0.1) or mpmath
        numbers, converted once at the working precision ``dps + 10``.

    Returns
    -------
    GeneralizedHopfPoint
        ``x = (omega, p1, p2)``, ``mp`` strings, ``residual``, ``converged``.
    """
    from ..bifurcation.bautin import locate_generalized_hopf
    for p in (p1, p2):
        if p not in model.parameters:
            raise ModelError(f"unknown parameter {p!r}; the model has {list(model.parameters)}")
    dps = check_dps(dps)
    pa, wa = _split_point(model, point_a)
    pb, wb = _split_point(model, point_b)
    given = dict(pa)
    given.update({k: v for k, v in (fixed or {}).items() if k not in (p1, p2)})
    base_f = _params(model, given, False)
    with mpmath.workdps(dps + 10):        # mp_newton's working precision
        base_mp = _params(model, given, True)

    def params_of(x, mp):
        out = dict(base_mp if mp else base_f)
        out[p1], out[p2] = x[1], x[2]
        return out

    def h(x, mp):
        if mp:
            pv = params_of(x, True)
            eq = _equilibrium(model, {k: float(v) for k, v in pv.items()}, pv, None, True)
            return _det(model, pv, eq, x[0], True)
        pf = _params(model, params_of(x, False), False)
        return _det(model, pf, _equilibrium(model, pf, pf, None, False), float(x[0]), False)

    def l1(x, mp):
        if mp:
            nf = first_lyapunov(model, params_of(x, True), x[0], dps=mpmath.mp.dps - 10)
            return nf.mp["l1"]
        return first_lyapunov(model, params_of([float(v) for v in x], False), float(x[0])).l1

    xa = [float(wa), float(pa.get(p1, base_f[p1])), float(pa.get(p2, base_f[p2]))]
    xb = [float(wb), float(pb.get(p1, base_f[p1])), float(pb.get(p2, base_f[p2]))]
    return locate_generalized_hopf(h, l1, xa, xb, dps=dps, names=("omega", p1, p2))


def hopf_curve_criticality(model, curve, *, dps: int = 30, eigenvector=None) -> dict:
    """``l1`` and ``criticality`` on every point of a Hopf ``ModelCurve`` and its
    generalized-Hopf points (each sign change refined by :func:`generalized_hopf`, the
    curve's fixed parameters taken as the decimals typed, :func:`decimal_strings`).

    Returns
    -------
    dict
        ``points`` (the curve's points with ``l1``, ``criticality``) and
        ``special_points``: ``{"type": "generalized-hopf", p1, p2, "omega", "mp",
        "residual", "converged", "digits"}`` per sign change (a refinement that fails
        is reported with ``converged = False`` and its ``message``).
    """
    p1, p2 = curve.p1, curve.p2
    along = lyapunov_along(model, curve.points, fixed=curve.fixed, eigenvector=eigenvector)
    special = []
    for i, j in along.sign_changes:
        try:
            bp = generalized_hopf(model, p1, p2, along.points[i], along.points[j], dps=dps,
                                  fixed=decimal_strings(curve.fixed))
            rec = bp.to_dict()
        except (NormalFormError, ArithmeticError) as exc:
            a, b = along.points[i], along.points[j]
            rec = {"type": "generalized-hopf", p1: (a[p1] + b[p1]) / 2,
                   p2: (a[p2] + b[p2]) / 2, "omega": (a["omega"] + b["omega"]) / 2,
                   "converged": False, "message": str(exc)}
        rec["between"] = [i, j]
        special.append(rec)
    return {"points": along.points, "special_points": special}
