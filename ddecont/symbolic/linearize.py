"""First-order expansion of equations about a solution.

A solution is given per unknown function, e.g. ``r(j, s) -> R + eps*B(j, s)``,
as a callable of the function's arguments so that it applies equally to
``r(i, t)`` and to delayed occurrences such as ``r(j, t - tau)``.  The
linearisation is ``d/d eps`` at ``eps = 0`` after substitution (derivatives are
carried through, so ``r'(i, t) -> eps*B'(i, t)`` when ``R`` is constant).
"""

from __future__ import annotations

from typing import Callable, Mapping

import sympy as sp

__all__ = ["EPS", "substitute_solution", "expand_first_order", "linearize"]

#: Bookkeeping parameter of the expansion.
EPS = sp.Symbol("epsilon")


def substitute_solution(expr: sp.Expr, solution: Mapping[sp.FunctionClass, Callable]) -> sp.Expr:
    """Replace every application ``F(*args)`` by ``solution[F](*args)`` and evaluate derivatives."""
    out = expr
    for func, repl in solution.items():
        out = out.replace(func, lambda *args, _r=repl: _r(*args))
    return out.doit()


def expand_first_order(expr: sp.Expr, eps: sp.Symbol = EPS) -> tuple[sp.Expr, sp.Expr]:
    """Return ``(expr|_{eps=0}, d expr/d eps |_{eps=0})``."""
    zeroth = expr.subs(eps, 0)
    first = sp.diff(expr, eps).subs(eps, 0)
    return zeroth, first


def linearize(expr: sp.Expr, solution: Mapping[sp.FunctionClass, Callable],
              eps: sp.Symbol = EPS) -> tuple[sp.Expr, sp.Expr]:
    """Substitute ``solution`` (containing ``eps``) and expand to first order.

    Returns ``(zeroth, first)``; ``zeroth`` must vanish when the unperturbed
    part of ``solution`` solves the equation (checked by the callers).
    """
    return expand_first_order(substitute_solution(expr, solution), eps)
