"""User-facing summary of one derived family: what ``ddecont derive`` prints.

The Python API mirrors the CLI: :func:`derive` returns a :class:`DerivedFamily`
with ``to_dict()`` (the JSON contract of ``ddecont derive --json``),
``to_json()``, ``text()`` and ``latex()``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import sympy as sp

from ..._result import JsonResult
from .characteristic import FAMILIES, symbolic_family

__all__ = ["DerivedFamily", "derive", "DEFAULT_FAMILY"]

#: The family ``ddecont derive`` shows when none is named.
DEFAULT_FAMILY = {"ring": "first-harmonic", "rotating": "nonhomogeneous"}


@dataclass
class DerivedFamily(JsonResult):
    """A characteristic function with its neutral roots and, for the rotating state, Eqs. (8)-(9).

    Attributes
    ----------
    state, family : str
    characteristic : sympy.Expr
        ``f(lam)`` in ``lam, a, tau, m, alpha, beta`` (and ``Omega, R`` for the
        rotating state); ``f = 0`` is the characteristic equation.
    neutral_roots : list of NeutralRoot
    equations : list of sympy.Eq
        State relations (rotating state only): Eq. (8) and Eq. (9).
    reduced : sympy.Expr
        The function the numerics use (rotating state: ``R`` eliminated).
    """

    json_indent = 2

    state: str
    family: str
    characteristic: sp.Expr
    neutral_roots: list
    equations: list = field(default_factory=list)
    reduced: sp.Expr = None

    def __post_init__(self):
        if self.reduced is None:
            self.reduced = self.characteristic

    def to_dict(self) -> dict:
        """The JSON contract of ``ddecont derive --json``.

        Every string parses with plain ``sympy.sympify``.  Because sympify
        reads the bare name ``beta`` as sympy's beta *function*, a ``beta``
        that cannot be eliminated is written ``Symbol('beta')``.  The rotating
        state's ``characteristic`` has ``R`` eliminated with Eq. (9) (so it is
        free of ``beta``); ``characteristic_with_R`` keeps the paper's ``R``.
        """
        out = {"state": self.state, "family": self.family,
               "description": FAMILIES[(self.state, self.family)],
               "characteristic": sympify_safe(self.reduced),
               "neutral_roots": [sympify_safe(n.value) for n in self.neutral_roots],
               "neutral_root_details": [n.to_dict() for n in self.neutral_roots]}
        if self.state == "rotating":
            out["characteristic_with_R"] = sympify_safe(self.characteristic)
            out["equations"] = [sympify_safe(e.lhs - e.rhs) for e in self.equations]
        return out

    @classmethod
    def from_dict(cls, d: dict) -> "DerivedFamily":
        """The family that ``d`` (a :meth:`to_dict`) names, derived again (or read from the cache).

        The expression strings are never parsed (``sympify`` evaluates its input): the family is
        re-derived from ``state`` and ``family``, and ``d`` must equal its :meth:`to_dict`, else
        ``ValueError``.
        """
        try:
            state, family = d["state"], d["family"]
        except (KeyError, TypeError):
            raise ValueError("a derived family needs 'state' and 'family'") from None
        out = derive(state, family)
        if out.to_dict() != d:
            raise ValueError(f"the {state} state's {family} family does not derive to this record")
        return out

    def text(self) -> str:
        lines = [f"{self.state} state, {self.family}: {FAMILIES[(self.state, self.family)]}",
                 "characteristic equation f(lam) = 0 with", f"  f(lam) = {self.characteristic}"]
        if self.neutral_roots:
            lines.append("neutral (symmetry) roots, divided out by the numerics:")
            lines += [f"  lam = {n.value}  (multiplicity {n.multiplicity}; {n.reason})"
                      for n in self.neutral_roots]
        else:
            lines.append("neutral (symmetry) roots: none")
        if self.equations:
            lines.append("state relations (Eqs. 8-9):")
            lines += [f"  {e.lhs} = {e.rhs}" for e in self.equations]
        return "\n".join(lines)

    def latex(self) -> str:
        lines = [f"% {self.state} state, {self.family}",
                 f"f(\\lambda) = {sp.latex(self.characteristic)} = 0"]
        lines += [f"\\lambda_{{\\mathrm{{neutral}}}} = {sp.latex(n.value)}" for n in self.neutral_roots]
        lines += [sp.latex(e) for e in self.equations]
        return "\n".join(lines).replace("lam", "\\lambda")

    def __repr__(self) -> str:
        return (f"DerivedFamily(state={self.state!r}, family={self.family!r}, "
                f"neutral_roots={[str(n.value) for n in self.neutral_roots]})")


def sympify_safe(expr) -> str:
    """``str(expr)`` that plain ``sympy.sympify`` parses back to the same symbols."""
    text = str(expr)
    if sp.Symbol("beta") in sp.sympify(expr).free_symbols:
        import re

        text = re.sub(r"\bbeta\b", "Symbol('beta')", text)
    return text


def _state_equations() -> list:
    from . import derivation as d

    rel = d.rotating_state_relations()
    plain = {s: sp.Symbol(s.name) for s in rel["R2"].free_symbols | rel["omega_equation"].free_symbols}
    omega_eq = -rel["omega_equation"]  # m Omega^2 - a (1 - cos(Omega tau)), the sign of Eq. (8)
    R = sp.Symbol("R")
    return [sp.Eq(sp.expand(omega_eq).subs(plain), 0), sp.Eq(R**2, rel["R2"].subs(plain))]


def derive(state: str, family: str | None = None) -> DerivedFamily:
    """Derive (or load from the cache) one family's characteristic function.

    Parameters
    ----------
    state : {"ring", "rotating"}
    family : str, optional
        ``first-harmonic`` or ``other-harmonics`` (ring); ``nonhomogeneous``
        or ``homogeneous`` (rotating).  Default: the stability-deciding one
        the paper studies (:data:`DEFAULT_FAMILY`).
    """
    if state not in DEFAULT_FAMILY:
        raise ValueError(f"state must be 'ring' or 'rotating', got {state!r}")
    family = family or DEFAULT_FAMILY[state]
    if (state, family) not in FAMILIES:
        valid = [f for s, f in FAMILIES if s == state]
        raise ValueError(f"family {family!r} does not exist for the {state} state; "
                         f"choose from {valid}")
    sym = symbolic_family(state, family)
    eqs = _state_equations() if state == "rotating" else []
    return DerivedFamily(state, family, sym["display"], list(sym["neutral"]), eqs, sym["expr"])
