"""Linear equations of globally coupled networks, and their modal reduction.

An equation of agent ``i`` in a network with global (all-to-all) coupling is
held as

    local_i  =  pref * ( sum_{j=1}^{N} S_j  -  self_i )

where ``local_i`` involves only agent ``i``'s unknowns, ``S_j`` is the
coupling summand (unknowns of agent ``j``, possibly delayed, and of agent
``i``), ``self_i`` is ``S_j`` at ``j = i`` (present in the exact
``sum_{j != i}`` form, absent in the ``N >> 1`` form) and ``pref`` is the
coupling prefactor (``a/(N-1)`` or ``a/N``).  This is the form of Eqs. (2)-(5)
and (10) of Hindes et al.; nothing here is specific to that model.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import sympy as sp

__all__ = ["NetworkEquation"]


@dataclass(frozen=True)
class NetworkEquation:
    """``local = pref * (sum_j summand - self_term)`` for agent ``i``.

    Attributes
    ----------
    local, summand, self_term, pref : sympy.Expr
    i, j : sympy.Symbol
        Index symbols of the agent and of the summation.
    N : sympy.Symbol
        Number of agents.
    """

    local: sp.Expr
    summand: sp.Expr
    self_term: sp.Expr
    pref: sp.Expr
    i: sp.Symbol
    j: sp.Symbol
    N: sp.Symbol

    def map(self, fn) -> "NetworkEquation":
        """Apply ``fn`` to ``local``, ``summand`` and ``self_term``."""
        return replace(self, local=fn(self.local), summand=fn(self.summand),
                       self_term=fn(self.self_term))

    def mean_field(self, coupling_strength: sp.Expr) -> "NetworkEquation":
        """The ``N >> 1`` replacement: ``a/(N-1) sum_{j != i} -> a/N sum_j``.

        The self term (one of ``N - 1`` summands) is dropped and the
        prefactor becomes ``coupling_strength / N``.
        """
        return replace(self, self_term=sp.Integer(0), pref=coupling_strength / self.N)

    def split_summand(self, j_functions) -> tuple[sp.Expr, sp.Expr]:
        """Split ``summand`` into the part linear in ``j``'s unknowns and the rest.

        ``j_functions`` is an iterable of function classes; an application
        ``F(j, ...)`` of one of them (or its derivative) counts as agent ``j``'s
        unknown.  Returns ``(j_part, rest)``.
        """
        j_part, rest = sp.Integer(0), sp.Integer(0)
        for term in sp.Add.make_args(sp.expand(self.summand)):
            if any(app.args[0] == self.j for F in j_functions for app in term.atoms(F)):
                j_part += term
            else:
                rest += term
        return j_part, rest

    def __str__(self) -> str:
        return f"{self.local} = {self.pref} * (Sum_j[{self.summand}] - ({self.self_term}))"
