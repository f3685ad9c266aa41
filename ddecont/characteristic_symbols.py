"""The sympy side of a characteristic function: the symbol ``lam``, neutral roots, delay terms.

* :func:`lam_symbol` -- the one symbol ``lam`` every characteristic function uses for the
  stability exponent (created on first use, so that importing the core does not import sympy);
* :class:`NeutralRoot` -- a root forced by a symmetry, valid for all parameter values;
* :func:`exp_decomposition` -- ``f = sum_k c_k(lam) exp(-lam d_k)``, the delay terms;
* :func:`lambdify_function` -- the numeric code generation used for every generated callable.

All of them are importable from :mod:`ddecont.characteristic`, which builds on them.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # sympy is imported where used: a warm cached path does not need it
    import sympy as sp

__all__ = ["NeutralRoot", "exp_decomposition"]


@lru_cache(maxsize=None)
def lam_symbol():
    import sympy as sp

    return sp.Symbol("lam")


@dataclass(frozen=True)
class NeutralRoot:
    """A root forced by a symmetry, valid for all parameter values.

    Attributes
    ----------
    value : sympy.Expr
        The root as an expression in the parameters (e.g. ``-I*sqrt(a/m)``).
    multiplicity : int
        How many times it is divided out.
    reason : str
        The symmetry responsible (translation, rotation, ...).
    """

    value: sp.Expr
    multiplicity: int = 1
    reason: str = ""

    def to_dict(self) -> dict:
        return {"value": str(self.value), "multiplicity": self.multiplicity,
                "reason": self.reason}


def exp_decomposition(expr: sp.Expr, lam: sp.Symbol | None = None):
    """Split ``expr`` into ``sum_k c_k(lam) * exp(-lam * d_k)``.

    Every ``exp`` atom must have an argument affine in ``lam``:
    ``exp(-d*lam + c) = exp(c) * exp(-d*lam)``.  Products of exponentials
    combine their delays.  Returns a dict ``{d_k: c_k}`` with ``d_k`` sympy
    expressions in the parameters (``0`` for the undelayed part) and ``c_k``
    polynomials in ``lam`` whose coefficients may be complex expressions in
    the parameters (including the constant factors ``exp(c)``).

    Raises
    ------
    ValueError
        If an exponential is not of that form (the function is then not the
        characteristic function of a DDE with constant delays).
    """
    import sympy as sp

    lam = lam_symbol() if lam is None else lam
    expr = sp.expand(expr, power_exp=True, mul=True, multinomial=True)
    terms = sp.Add.make_args(expr)
    out: dict = {}
    for term in terms:
        delay = sp.Integer(0)
        coeff = sp.Integer(1)
        for factor in sp.Mul.make_args(term):
            base, ex = factor.as_base_exp()
            if isinstance(factor, sp.exp) or base == sp.E:
                arg = factor.args[0] if isinstance(factor, sp.exp) else ex
                arg = sp.expand(arg)
                d = -arg.coeff(lam, 1)
                rest = sp.simplify(arg + d * lam)
                if rest.has(lam):
                    raise ValueError(f"exponential {factor} is not affine in {lam}")
                delay += d
                coeff *= sp.exp(rest)
            elif isinstance(base, sp.exp) and ex.is_Integer:
                arg = sp.expand(base.args[0] * ex)
                d = -arg.coeff(lam, 1)
                delay += d
                coeff *= sp.exp(sp.simplify(arg + d * lam))
            elif ex.is_Integer and ex < 0 and base.has(lam):
                # expand() pushes exp(-lam d) into a denominator:
                # c exp(-lam d)/(a + b) becomes c/(a exp(lam d) + b exp(lam d)).
                inner = exp_decomposition(base, lam)
                if len(inner) != 1 or any(c.has(lam) for c in inner.values()):
                    raise ValueError(f"{factor} has {lam} in a denominator")
                (d_in, c_in), = inner.items()
                delay += d_in * ex
                coeff *= c_in ** ex
            else:
                coeff *= factor
        delay = sp.simplify(delay)
        out[delay] = out.get(delay, 0) + coeff
    return {d: sp.expand(c) for d, c in out.items()}


def lambdify_function(args, expr, module):
    import sympy as sp

    return sp.lambdify(args, expr, modules=module, cse=True)
