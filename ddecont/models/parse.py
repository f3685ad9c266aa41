"""Parsing of user DDE models: equations in ``x(t)`` / ``x(t - tau)`` notation.

Model files are untrusted: the text of an equation is parsed by
:func:`ddecont.symbolic.grammar.parse_expression_safe`, which cannot execute
code (numbers, the model's names, whitelisted functions such as ``exp`` and
``tanh``, arithmetic and powers only), with the model's variables bound to
undefined functions and its parameters to symbols.
Each application of a variable must have the single argument ``t`` or
``t - d`` with a delay ``d`` that is an expression in the parameters only.

Errors are :class:`ModelError` naming the place in the file
(``equations[1]: unknown symbol 'q'``).
"""

from __future__ import annotations

import keyword
import math
import re
from functools import lru_cache
from typing import TYPE_CHECKING

from ..errors import DdecontError

if TYPE_CHECKING:  # sympy is imported where used: a model read from the cache needs none
    import sympy as sp

__all__ = ["ModelError", "T", "parse_expression", "check_name", "split_states"]

_NAME = re.compile(r"^[A-Za-z][A-Za-z0-9_]*$")


def __getattr__(name):
    #: ``T``: the time symbol ``t`` of model equations (created on first access).
    if name == "T":
        return _time_symbol()
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


@lru_cache(maxsize=None)
def _time_symbol():
    import sympy as sp

    return sp.Symbol("t")


@lru_cache(maxsize=None)
def _reserved() -> frozenset:
    """Names a variable or parameter may not take: the time ``t``, the characteristic
    variable ``lam``, ``omega``, ``oo``, and every function and constant of the grammar."""
    from ..symbolic.grammar import reserved_names

    return frozenset({"t", "lam", "oo", "omega"} | reserved_names())


class ModelError(DdecontError, ValueError):
    """A model description is malformed; the message names the place (``equations[1]: ...``)."""


def check_name(name, where: str) -> str:
    """A valid variable or parameter name (identifier, not reserved)."""
    if not isinstance(name, str) or not _NAME.match(name):
        raise ModelError(f"{where}: {name!r} is not a valid name (letters, digits, '_')")
    if keyword.iskeyword(name):
        raise ModelError(f"{where}: the name {name!r} is reserved (a Python keyword, which "
                         f"cannot appear in an expression); rename it")
    if name in _reserved():
        from ..symbolic.grammar import reserved_names

        what = ("a function" if name in reserved_names() - {"pi", "E", "I"} else
                "a constant" if name in {"pi", "E", "I", "oo"} else "a reserved symbol")
        raise ModelError(f"{where}: the name {name!r} is reserved ({what} of model "
                         f"expressions); rename it")
    return name


def parse_expression(text, where: str, variables: dict, parameters: dict,
                     allow_states: bool = True) -> sp.Expr:
    """Parse ``text`` into a sympy expression, checking every name.

    Parameters
    ----------
    text : str or sympy.Expr or number
    where : str
        Location for messages (``"equations[0]"``).
    variables : dict
        ``{name: sympy Function}``.
    parameters : dict
        ``{name: Symbol}``.
    allow_states : bool
        Whether variables may occur (not in delays or equilibrium values).
    """
    import sympy as sp
    from sympy.core.function import AppliedUndef

    from ..symbolic.grammar import ExpressionError, parse_expression_safe

    T = _time_symbol()
    if isinstance(text, bool):
        raise ModelError(f"{where}: expected an expression, got {text!r}")
    if isinstance(text, (int, float)):
        if not math.isfinite(text):
            raise ModelError(f"{where}: {text!r} is not finite")
        return sp.Rational(repr(text)) if isinstance(text, float) else sp.Integer(text)
    if isinstance(text, sp.Basic):
        expr = text
    elif isinstance(text, str):
        try:
            expr = parse_expression_safe(text, {"t": T, **variables, **parameters},
                                         where=where)
        except ExpressionError as exc:
            raise ModelError(str(exc)) from None
    else:
        raise ModelError(f"{where}: expected a string expression, got {type(text).__name__}")
    if not isinstance(expr, sp.Expr):
        raise ModelError(f"{where}: {text!r} is not an expression")
    for f in expr.atoms(AppliedUndef):
        name = f.func.__name__
        if name not in variables:
            raise ModelError(f"{where}: unknown function {name!r}")
        if not allow_states:
            raise ModelError(f"{where}: the variable {name!r} may not appear here")
    known = set(parameters) | ({"t"} if allow_states else set())
    for s in expr.free_symbols:
        if s.name not in known:
            if s.name in variables:
                raise ModelError(f"{where}: variable {s.name!r} used without its argument; "
                                 f"write {s.name}(t) or {s.name}(t - tau)")
            raise ModelError(f"{where}: unknown symbol {s.name!r}")
    if expr.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
        raise ModelError(f"{where}: {text!r} is not finite")
    return expr


def split_states(expr: sp.Expr, where: str, variables: dict, defaults: dict):
    """Check every ``x(t)`` / ``x(t - d)`` application and collect the delays.

    Returns the set of delays ``d`` (sympy expressions in the parameters,
    positive at ``defaults``) of the applications ``x(t - d)`` in ``expr``.
    """
    import sympy as sp
    from sympy.core.function import AppliedUndef

    T = _time_symbol()
    delays = set()
    for f in expr.atoms(AppliedUndef):
        name = f.func.__name__
        if len(f.args) != 1:
            raise ModelError(f"{where}: variable {name!r} takes one argument (t or t - delay), "
                             f"got {len(f.args)} in {f}")
        d = sp.expand(T - f.args[0])
        if d.has(T) or d.atoms(AppliedUndef):
            raise ModelError(f"{where}: argument of {name!r} must be t or t - delay, got {f.args[0]}")
        if d != 0:
            val = complex(sp.N(d.subs(defaults)))
            if abs(val.imag) > 0 or not val.real > 0:
                raise ModelError(f"{where}: delay {d} of {name!r} is not positive "
                                 f"(= {val.real:g} at the parameter values)")
            delays.add(d)
        if f.has(sp.Derivative):
            raise ModelError(f"{where}: derivatives are not allowed on the right-hand side")
    if expr.has(sp.Derivative):
        raise ModelError(f"{where}: derivatives are not allowed on the right-hand side")
    return delays
