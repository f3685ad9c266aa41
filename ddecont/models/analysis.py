"""Stability, stability-deciding Hopf/fold loci and codimension-two points of a DDEModel.

Everything goes through the model's
:class:`~ddecont.characteristic.CharacteristicFunction` and the model-free
engine (``count_unstable``, ``rightmost``, ``hopf_system``, ``fold_system``);
a numeric equilibrium enters the defining systems as extra unknowns with the
equilibrium equations appended (:meth:`ModelDerivation.equilibrium_block`).

Conventions: ``lam = i omega``, ``omega >= 0`` reported (real coefficients);
the *stability-deciding* locus is, for each value of ``p1`` on a grid, the
lowest ``p2`` in ``[p2_min, p2_max]`` at which a root of the requested kind
(Hopf: ``+-i omega``, ``omega > 0``; fold: ``lam = 0`` beyond the neutral roots)
crosses the imaginary axis, i.e. where the unstable count first changes.  It
is a view of the curves continued by :mod:`ddecont.models.curves` (no grid scan).
"""

from __future__ import annotations


import numpy as np

from .._result import JsonResult
from ..bifurcation import fold_system, hopf_system
from ..bifurcation.blocks import (EquationBlock, cf_values, deflated_zero_coefficient,
                                  zero_root_multiplicity)
from ..bifurcation.systems import DefiningSystem
from .parse import ModelError
from .stability import ModelStability, stability  # noqa: F401 (the one-point analysis lives there)

__all__ = ["ModelStability", "ModelCurve", "stability", "stability_locus", "degenerate_fold"]

#: Fractions of each range at which :func:`degenerate_fold` samples the box (Gauss-Legendre
#: nodes on [0, 1]: no symmetric point of the box).
FOLD_CHECK_AT = (0.5 - 0.5 / 3 ** 0.5, 0.5, 0.5 + 0.5 / 3 ** 0.5)
#: ``|g(0)|`` below this times ``max |g|`` on ``|lam| = 1/2`` is zero (rounding).
FOLD_CHECK_TOL = 1e-10


def degenerate_fold(S, box) -> str | None:
    """Why the fold condition ``g(0; p) = 0`` of ``S`` (a :class:`ModelSystems`) holds
    throughout ``box``, or ``None`` when it does not.

    ``g = f / lam^k`` with the neutral roots at 0 divided out
    (:func:`~ddecont.bifurcation.blocks.zero_root_multiplicity`).  Where ``g(0)``
    vanishes (to rounding: ``FOLD_CHECK_TOL`` times ``max |g(lam)|`` at
    ``lam = +-1/2, i/2``) at all 9 points ``FOLD_CHECK_AT`` of the box, ``lam = 0`` is a
    root of ``f`` of multiplicity above ``k`` for every parameter value there (a family
    of equilibria not divided out, or divided with too low a multiplicity): a fold curve
    cannot be told from the rest of the box.  Points where the model is not defined are
    skipped; with none left there is no claim (``None``).
    """
    cf = S.cf
    (lo1, hi1), (lo2, hi2) = box
    ks, n = set(), 0
    for a in FOLD_CHECK_AT:
        for b in FOLD_CHECK_AT:
            try:
                vals = S.point(lo1 + a * (hi1 - lo1), lo2 + b * (hi2 - lo2))
                k = zero_root_multiplicity(cf, vals)
                g0 = abs(deflated_zero_coefficient(cf, vals, 0, k))
                scale = max(abs(complex(cf.deflated(z, vals))) for z in (0.5, -0.5, 0.5j))
            except (ModelError, ValueError, ArithmeticError):
                continue
            if not g0 <= FOLD_CHECK_TOL * scale:
                return None
            ks.add(k)
            n += 1
    if n == 0:
        return None
    k = max(ks)
    if k == 0:
        return (f"the fold condition is degenerate: det Delta(0; p) vanishes at all {n} "
                "points sampled in the box, and no neutral root lam = 0 is known to divide "
                "out (a family of equilibria not proved for all parameter values?); declare "
                "it in the model file: neutral_roots = [\"0\"]")
    return (f"the fold condition is degenerate: det Delta(lam) / lam^{k} vanishes at lam = 0 "
            f"at all {n} points sampled in the box: the neutral root lam = 0 has multiplicity "
            f"above {k} for every parameter value there; declare its multiplicity in "
            "neutral_roots")


class ModelCurve(JsonResult):
    """A stability-deciding Hopf or fold locus: ``points`` (dicts ``{p1, p2, "omega"}``)
    and ``special_points`` (dicts with ``"type"`` and the same keys)."""

    def __init__(self, kind, p1, p2, points, special_points, fixed, gaps):
        self.kind, self.p1, self.p2 = kind, p1, p2
        self.points, self.special_points = list(points), list(special_points)
        self.fixed, self.gaps = dict(fixed), list(gaps)

    def column(self, key) -> np.ndarray:
        return np.array([p[key] for p in self.points])

    def __repr__(self):
        sp_ = ", ".join(s["type"] for s in self.special_points) or "none"
        return (f"ModelCurve({self.kind!r} in ({self.p1}, {self.p2}), {len(self.points)} points, "
                f"special points: {sp_})")

    def to_dict(self) -> dict:
        out = {"kind": self.kind, "free": [self.p1, self.p2], "fixed": self.fixed,
               "points": self.points, "special_points": self.special_points,
               "p1_without_crossing": self.gaps}
        if getattr(self, "curves", None) is not None:
            out["curves"] = [c.to_dict() for c in self.curves.curves]
            out["status"], out["message"] = str(self.curves.status), self.curves.message
        return out


class ModelSystems:
    """Float-level defining systems of one model in the plane ``(p1, p2)``."""

    def __init__(self, model, p1, p2, fixed):
        self.d = d = model.derive()
        # loci from the repeated factor h of det = c h**k (simple Hopf roots of h)
        self.cf, self.p1, self.p2 = d.cf_curves, p1, p2
        for p in (p1, p2):
            if p not in model.parameters:
                raise ModelError(f"--free: {p!r} is not a parameter of the model "
                                 f"{list(model.parameters)}")
        if p1 == p2:
            raise ModelError("--free: the two free parameters must differ")
        self.fixed = {k: v for k, v in d.parameter_values(fixed).items() if k not in (p1, p2)}
        self.eq_block = d.equilibrium_block()
        self.eq_names = list(d.equilibrium_names)

    def _extend(self, system):
        if self.eq_block is None:
            return system
        fixed = {k: v for k, v in system.fixed.items() if k not in self.eq_names}
        return DefiningSystem(system.unknowns + tuple(self.eq_names),
                              system.blocks + (self.eq_block,), fixed, system.kind)

    def point(self, v1, v2) -> dict:
        return self.d.point({**self.fixed, self.p1: v1, self.p2: v2})

    def hopf(self):
        return self._extend(hopf_system(self.cf, self.p1, self.p2, self.fixed))

    def fold(self):
        return self._extend(fold_system(self.cf, self.p1, self.p2, self.fixed))

    def with_fold_test(self, system, order):
        cf = self.cf

        def res(v):
            return [deflated_zero_coefficient(cf, cf_values(cf, v), order)]
        return DefiningSystem(system.unknowns, system.blocks + (
            EquationBlock(f"g{order}(0)", 1, res, None, tuple(cf.parameters)),),
            system.fixed, system.kind)

    def eq_guess(self, v1, v2) -> dict:
        vals = self.point(v1, v2)
        return {n: vals[n] for n in self.eq_names}


def stability_locus(model, kind: str, p1: str, p2: str, p1_range, p2_range=(0.0, 10.0), *,
                    n: int = 25, m: int = 41, fixed=None, progress=None,
                    criticality: bool = True, resume=None, model_hash=None,
                    isolas: bool = True, n_grid: int | None = None) -> ModelCurve:
    """The stability-deciding ``kind`` (``"hopf"``/``"fold"``) locus over ``p1_range``,
    as a view of every curve continued in the box (:func:`ddecont.models.curves.model_curves`).

    Parameters
    ----------
    model : DDEModel
    kind : {"hopf", "fold"}
    p1, p2 : str
        The free parameters; the locus is ``p2(p1)``.
    p1_range, p2_range : (float, float)
        The box; the view is sampled at ``n`` values of ``p1`` (``m`` is accepted for
        compatibility and unused: curves are continued, not scanned).
    criticality : bool
        For Hopf curves: ``l1`` and ``criticality`` on every point, generalized-Hopf
        points where ``l1`` changes sign (:mod:`ddecont.models.criticality`).
    fixed : mapping, optional
        Values of the other parameters (default: the model's).
    resume, model_hash : optional
        A JSON-lines resume file and the model file's hash
        (:func:`ddecont.models.curves.model_curves`).
    isolas, n_grid : optional
        The grid check for closed curves no scan line meets, and its grid size
        (:func:`ddecont.models.curves.model_curves`).

    Returns
    -------
    ModelCurve
        ``points``: the lowest crossing ``p2`` at each ``p1`` (``p1_without_crossing``
        where there is none); ``special_points``: those of all continued curves
        (``bogdanov-takens``, ``zero-hopf``, ``double-hopf``, ``turning-point``,
        ``cusp``); ``curves``: the :class:`CurveSet` itself.
    """
    from .curves import envelope, model_curves
    curves = model_curves(model, kind, p1, p2, p1_range, p2_range, params=fixed,
                          progress=progress, resume=resume, model_hash=model_hash,
                          isolas=isolas, n_grid=n_grid)
    points, gaps = envelope(curves, n)
    out = ModelCurve(kind, p1, p2, points, [], curves.model_systems.fixed, gaps)
    out.curves = curves
    if criticality and kind == "hopf":
        from .criticality import attach_curve_criticality
        attach_curve_criticality(model, out)
    out.special_points = sorted((s.to_record() for s in curves.special_points),
                                key=lambda r: r[p1])
    return out
