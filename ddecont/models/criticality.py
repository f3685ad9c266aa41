"""Hopf criticality on every Hopf point a model analysis reports (issue "Beyond linear
stability").

The first Lyapunov coefficient ``l1`` (:func:`ddecont.models.normal_form.first_lyapunov`,
characteristic-matrix method, DDE-BIFTOOL's normalisation: ``l1 = Re c1 / omega``) is
attached to

* the ``hopf`` special points of equilibrium branches
  (:func:`attach_equilibria_criticality`), at the branch's own equilibrium;
* every point of every continued Hopf curve (:func:`attach_curve_criticality`), at the
  curve's own equilibrium where it carries one; a sign change of ``l1`` between two
  neighbouring points is refined to a generalized-Hopf (Bautin) point with mpmath
  (:func:`ddecont.models.normal_form.generalized_hopf`) and added to the special points.

``criticality`` is ``supercritical`` (``l1 < 0``), ``subcritical`` (``l1 > 0``) or
``degenerate``; where ``l1`` is undefined (e.g. a double Hopf eigenvalue forced by a
symmetry) both are ``None`` and ``normal_form_error`` says why.  Nothing is silently
dropped: every Hopf point carries the three keys or the error.
"""

from __future__ import annotations

from typing import Mapping

__all__ = ["attach_equilibria_criticality", "attach_curve_criticality", "criticality_of"]


def criticality_of(model, params: Mapping[str, float], omega: float,
                   equilibrium: Mapping[str, float] | None = None) -> dict:
    """``{"l1", "criticality"}`` at one Hopf point, or ``None`` values and ``normal_form_error``."""
    from ..bifurcation.normal_form import NormalFormError
    from .normal_form import first_lyapunov

    try:
        nf = first_lyapunov(model, dict(params), float(omega), equilibrium=equilibrium)
    except (NormalFormError, ArithmeticError, ValueError) as exc:
        return {"l1": None, "criticality": None, "normal_form_error": str(exc)}
    return {"l1": float(nf.l1), "criticality": nf.criticality}


def attach_equilibria_criticality(model, result):
    """Add ``l1``/``criticality`` to the ``hopf`` special points of an ``EquilibriumResult``.

    Each point is evaluated at its own branch's equilibrium (``SpecialPoint.state``) and
    parameters (``SpecialPoint.params``, the fixed ones filled in).  Returns ``result``.
    """
    for sp_ in result.special_points:
        if str(sp_.kind) != "hopf" or not sp_.omegas:
            continue
        params = {**result.fixed, **{k: v for k, v in sp_.params.items()
                                     if k in model.parameters}}
        eq = {v: sp_.state[v] for v in model.variables if v in sp_.state} or None
        if eq is not None and len(eq) != len(model.variables):
            eq = None
        sp_.data.update(criticality_of(model, params, abs(sp_.omegas[0]), eq))
    return result


def _record_equilibrium(model, rec, eq_names):
    eq = {v: rec[n] for n, v in zip(eq_names, model.variables) if n in rec}
    return eq if len(eq) == len(model.variables) else None


def attach_curve_criticality(model, curve, *, dps: int = 30):
    """Add ``l1``/``criticality`` to every point of the Hopf curves of a ``ModelCurve``.

    ``curve.curves`` (a ``CurveSet``) is updated in place: each record gets ``l1`` and
    ``criticality``; each sign change of ``l1`` between neighbouring records of one curve
    becomes a ``generalized-hopf`` special point (refined with mpmath at ``dps`` digits;
    ``converged`` says whether the refinement met its tolerance).  The stability-deciding
    view ``curve.points`` keeps its keys (``p1, p2, omega``).  Returns ``curve``.
    """
    from ..continuation.branch import SpecialPoint, Status
    from .normal_form import decimal_strings, generalized_hopf

    cs = getattr(curve, "curves", None)
    if curve.kind != "hopf" or cs is None:
        return curve
    eq_names = tuple(model.derive().equilibrium_names)
    p1, p2 = curve.p1, curve.p2

    def annotate(records):
        signs = []
        for rec in records:
            if "omega" not in rec:
                signs.append(None)
                continue
            params = {**curve.fixed, p1: rec[p1], p2: rec[p2]}
            rec.update(criticality_of(model, params, rec["omega"],
                                      _record_equilibrium(model, rec, eq_names)))
            c = rec["criticality"]
            signs.append(None if c in (None, "degenerate") else (1 if rec["l1"] > 0 else -1))
        return signs

    # the fixed parameters as the decimals typed (0.1 is "0.1", not the double nearest to
    # it); generalized_hopf makes them mpmath numbers once, at its working precision
    exact = decimal_strings(curve.fixed)
    for c in cs.curves:
        signs = annotate(c.records)
        for i in range(len(signs) - 1):
            if signs[i] is None or signs[i + 1] is None or signs[i] == signs[i + 1]:
                continue
            a, b = c.records[i], c.records[i + 1]
            data = {"curve": c.index, "between": [i, i + 1]}
            try:
                gh = generalized_hopf(model, p1, p2, a, b, dps=dps, fixed=exact)
                x = [float(v) for v in gh.x]
                status = Status.REFINED if gh.converged else Status.NOT_CONVERGED
                residual = float(gh.residual)
                decimals = dict(zip(("omega", p1, p2), gh.mp))
                data.update(converged=bool(gh.converged), digits=gh.dps)
                if gh.message:
                    data["message"] = gh.message
            except (ArithmeticError, ValueError) as exc:
                x = [(a["omega"] + b["omega"]) / 2, (a[p1] + b[p1]) / 2, (a[p2] + b[p2]) / 2]
                status, residual, decimals = Status.NOT_CONVERGED, float("nan"), None
                data.update(converged=False, message=str(exc))
            cs.special_points.append(SpecialPoint(
                "generalized-hopf", i, x, 0.0, data=data, params={p1: x[1], p2: x[2]},
                omegas=(x[0],), residual=residual, status=status, decimals=decimals))
    return curve
