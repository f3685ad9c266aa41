"""Stability of a :class:`~ddecont.models.file.DDEModel`'s equilibrium at one parameter point.

Kept apart from :mod:`ddecont.models.analysis` (loci and codimension-two points) so that
``ddecont stability --model FILE`` imports only the root finders: with the model's
derivation cached (:mod:`ddecont.models.derivation_cache`) it runs without sympy or scipy.
"""

from __future__ import annotations

from .._result import JsonResult
from ..characteristic import merge_params

__all__ = ["ModelStability", "stability"]


class ModelStability(JsonResult):
    """Stability of a model's equilibrium at one parameter point.

    Attributes: ``stable`` (bool), ``unstable`` (roots with ``Re lam > 0``),
    ``on_axis`` (other roots on the axis), ``rightmost`` (complex roots,
    rightmost first, neutral roots excluded), ``params``, ``equilibrium``,
    ``equilibrium_kind``, ``neutral_roots``; ``roots_exist`` (``None``, or where the
    characteristic function is a polynomial at ``params``, how many non-neutral roots it
    has with multiplicity) and ``note`` (why fewer roots than asked are listed, or empty).
    """

    def __init__(self, stable, unstable, on_axis, rightmost, params, equilibrium, kind, neutral,
                 roots_exist=None, note=""):
        self.stable, self.unstable, self.on_axis = bool(stable), int(unstable), list(on_axis)
        self.rightmost = [complex(z) for z in rightmost]
        self.params, self.equilibrium = dict(params), dict(equilibrium)
        self.equilibrium_kind = kind
        self.neutral_roots = list(neutral)
        self.roots_exist = None if roots_exist is None else int(roots_exist)
        self.note = str(note)

    def __repr__(self):
        r = ", ".join(f"{z:.6g}" for z in self.rightmost[:3])
        return (f"ModelStability(stable={self.stable}, unstable={self.unstable}, "
                f"rightmost=[{r}], equilibrium={self.equilibrium_kind})")

    def to_dict(self) -> dict:
        c = lambda z: [z.real, z.imag]  # noqa: E731
        return {"stable": self.stable, "unstable": self.unstable,
                "on_axis": [[c(complex(z)), k] for z, k in self.on_axis],
                "rightmost": [c(z) for z in self.rightmost], "params": self.params,
                "equilibrium": self.equilibrium, "equilibrium_kind": self.equilibrium_kind,
                "neutral_roots": [[c(complex(z)), k] for z, k in self.neutral_roots],
                "roots_exist": self.roots_exist, "note": self.note}


def stability(model, n_rightmost: int = 2, *, params=None, **kw) -> ModelStability:
    """Count unstable roots and locate the ``n_rightmost`` rightmost ones at ``params``.

    ``params`` is a mapping ``{name: value}`` of model parameters (any names the
    model declares; defaults filled); keywords are accepted too (for names that
    do not clash with ``model``, ``n_rightmost`` or ``params``).

    The roots come from :func:`~ddecont.roots.spectral.rightmost_roots`
    (Chebyshev collocation of the linearisation, each root Newton-polished on
    ``det Delta`` and the list checked against certified counts); the count is
    the certified :func:`~ddecont.roots.count_unstable`.  Exactly
    ``n_rightmost`` roots are returned, however far left they lie -- unless the
    characteristic function is a polynomial at ``params`` (no delayed term survives) with
    fewer distinct roots: then all of them, and ``roots_exist``/``note`` say so.
    """
    from ..roots import count_unstable
    from ..roots.spectral import rightmost_roots
    from .linearization import delay_matrices

    d = model.derive()
    vals = d.point(merge_params(params, kw))
    cnt = count_unstable(d.cf, params=vals)
    res = rightmost_roots(*delay_matrices(d, vals), n_rightmost, cf=d.cf, params=vals)
    eq = d.solve_equilibrium({p: vals[p] for p in model.parameters})
    return ModelStability(cnt.stable, cnt.count, cnt.on_axis, res.roots,
                          {p: vals[p] for p in model.parameters}, eq, d.equilibrium_kind,
                          cnt.neutral_roots_divided, res.roots_exist, res.note)
