"""Stability of a :class:`~ddecont.models.file.DDEModel`'s equilibrium at one parameter point.

Kept apart from :mod:`ddecont.models.analysis` (loci and codimension-two points) so that
``ddecont stability --model FILE`` imports only the root finders: with the model's
derivation cached (:mod:`ddecont.models.derivation_cache`) it runs without sympy or scipy.
"""

from __future__ import annotations

import math

from .._result import JsonResult
from ..characteristic import merge_params
from ..errors import RootCountError

__all__ = ["ModelStability", "stability"]


class ModelStability(JsonResult):
    """Stability of a model's equilibrium at one parameter point.

    Attributes: ``stable`` (bool), ``unstable`` (roots with ``Re lam > 0``),
    ``on_axis`` (other roots on the axis), ``rightmost`` (complex roots,
    rightmost first, neutral roots excluded), ``params``, ``equilibrium``,
    ``equilibrium_kind``, ``neutral_roots``; ``roots_exist`` (``None``, or where the
    characteristic function is a polynomial at ``params``, how many non-neutral roots it
    has with multiplicity) and ``note`` (why fewer roots than asked are listed, or empty);
    ``status`` (``"ok"``, or ``"partial"`` when fewer roots than asked could be resolved
    although more exist: the count is certified, ``note`` says how many and why; the CLI
    then exits 1) and ``methods`` (how each root of ``rightmost`` was found:
    ``"collocation"``, ``"argument principle"`` or ``"polynomial"``).
    """

    def __init__(self, stable, unstable, on_axis, rightmost, params, equilibrium, kind, neutral,
                 roots_exist=None, note="", status="ok", methods=()):
        self.stable, self.unstable, self.on_axis = bool(stable), int(unstable), list(on_axis)
        self.rightmost = [complex(z) for z in rightmost]
        self.params, self.equilibrium = dict(params), dict(equilibrium)
        self.equilibrium_kind = kind
        self.neutral_roots = list(neutral)
        self.roots_exist = None if roots_exist is None else int(roots_exist)
        self.note = str(note)
        self.status, self.methods = str(status), [str(m) for m in methods]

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
                "roots_exist": self.roots_exist, "note": self.note, "status": self.status,
                "methods": list(self.methods)}


def stability(model, n_rightmost: int = 2, *, params=None, **kw) -> ModelStability:
    """Count unstable roots and locate the ``n_rightmost`` rightmost ones at ``params``.

    ``params`` is a mapping ``{name: value}`` of model parameters (any names the
    model declares; defaults filled); keywords are accepted too (for names that
    do not clash with ``model``, ``n_rightmost`` or ``params``).

    The roots come from :func:`~ddecont.roots.spectral.rightmost_roots`
    (Chebyshev collocation of the linearisation, each root Newton-polished on
    ``det Delta`` and the list checked against certified counts); the count is
    the certified :func:`~ddecont.roots.count_unstable`.  Roots too far left for
    collocation are located by the argument principle (:mod:`~ddecont.roots.spectral_strip`).
    Exactly ``n_rightmost`` roots are returned -- unless the characteristic function is a
    polynomial at ``params`` (no delayed term survives) with fewer distinct roots: then all
    of them, and ``roots_exist``/``note`` say so; or unless neither method reaches that far
    (within its cost cap): then the roots it certified, ``status="partial"`` and a ``note``.
    """
    from ..roots import count_unstable
    from ..roots.spectral import rightmost_roots
    from .linearization import delay_matrices

    d = model.derive()
    vals = d.point(merge_params(params, kw))
    system = delay_matrices(d, vals)
    try:
        cnt = count_unstable(d.cf, params=vals)
        res = rightmost_roots(*system, n_rightmost, cf=d.cf, params=vals, partial=True)
    except RootCountError as exc:
        raise _out_of_reach(d.cf, vals, system, exc) from exc
    note = res.note + (_short_delay(system, res) if res.status == "partial" else "")
    eq = d.solve_equilibrium({p: vals[p] for p in model.parameters})
    return ModelStability(cnt.stable, cnt.count, cnt.on_axis, res.roots,
                          {p: vals[p] for p in model.parameters}, eq, d.equilibrium_kind,
                          cnt.neutral_roots_divided, res.roots_exist, note, res.status,
                          res.methods)


#: Turns of ``exp(-lam tau)`` along the imaginary axis up to the modulus bound beyond which
#: a failed count is reported as "delays or coefficients too large".
TURNS_MAX = 1e4


def _out_of_reach(cf, vals, system, exc) -> Exception:
    """The error for a count or list that failed: in the user's terms where the delays times
    the size of the roots to be searched are beyond reach, else ``exc`` itself.

    Every root with ``Re lam >= 0`` has ``|lam| <= rho`` (the modulus bound); along that part
    of the imaginary axis ``exp(-lam tau)`` turns ``rho tau / pi`` times, and the certified
    count must follow each turn (its budget is 200000 evaluations per contour)."""
    _, delays, _ = system
    tau = max(delays) if delays else 0.0
    try:
        rho = float(cf.modulus_bound(vals))
    except (ValueError, ArithmeticError):
        return exc
    turns = rho * tau / math.pi
    if not (turns > TURNS_MAX or not math.isfinite(turns)):
        return exc
    return RootCountError(
        f"the delays or the coefficients are too large to analyse at {vals}: a root with "
        f"Re lam >= 0 can lie anywhere with |lam| <= {rho:.3g} (the modulus bound, from the "
        f"coefficients' size), and there exp(-lam tau) with the delay {tau:.3g} turns about "
        f"{turns:.3g} times, more than the certified root count can follow (about "
        f"{TURNS_MAX:g}); give a smaller delay or smaller coefficients")


def _short_delay(system, res) -> str:
    """What a partial list means when the largest delay is short: the roots beyond reach
    are those of the delayed terms, near ``Re lam = ln(tau |A|) / tau`` for the delay
    ``tau`` and delayed matrices of size ``|A|`` (far left: the DDE behaves there as the ODE
    without delay)."""
    import numpy as np

    _, delays, mats = system
    if not delays:
        return ""
    tau = max(delays)
    a = max(float(np.abs(np.asarray(m)).max()) for m in mats)
    if not (a > 0 and tau * a < 1e-3):
        return ""
    x = math.log(tau * a) / tau
    return (f"; with the delay {tau:.3g} this short (delayed coefficients of size {a:.3g}), "
            f"the equation behaves like the ODE without delay and its other roots lie near "
            f"Re lam = ln(tau |A|) / tau = {x:.3g}, far beyond reach")
