"""Functions derived from a characteristic function, cached on it: :func:`derived_function`.

The one cache of what is derived from a :class:`~ddecont.characteristic.CharacteristicFunction`
(stored on the function itself, so it lives exactly as long as the function; no global table
keyed by ``id``), and its main client, the shifted function :func:`shifted_function`
``g(mu; p, x) = f(mu + x; p)`` that counts roots right of ``Re lam = x`` and bounds them
left of the axis.  Both are importable from :mod:`ddecont.characteristic`.
"""

from __future__ import annotations

from typing import Callable

__all__ = ["derived_function", "shifted_function", "shifted_symbolic", "SHIFT_PARAMETER"]


def shifted_symbolic(cf, name: str):
    """The sympy-backed ``g(mu; p, x) = f(mu + x; p)`` of ``cf``, with the shift ``x`` a
    new last parameter ``name`` and the neutral roots ``lam_n - x``."""
    import sympy as sp

    from .characteristic import CharacteristicFunction, NeutralRoot

    x = sp.Symbol(name)
    return CharacteristicFunction(
        cf.expr.subs(cf.lam, cf.lam + x), tuple(cf.parameters) + (name,),
        [NeutralRoot(n.value - x, n.multiplicity, n.reason) for n in cf.neutral_roots],
        name=f"{cf.name} shifted", defaults=dict(cf.defaults),
        real_coefficients=cf.real_coefficients)


def derived_function(cf, key: str, build: Callable[[], object]):
    """``build()``, computed once per characteristic function ``cf`` and ``key``.

    The one cache of functions derived from a characteristic function (shifted
    functions for counts right of a line, and the like): stored on ``cf`` itself,
    so it lives exactly as long as ``cf`` (no global table keyed by ``id``).
    """
    memo = cf.__dict__.setdefault("_derived_memo", {})
    if key not in memo:
        memo[key] = build()
    return memo[key]


#: Name of the shift parameter ``x`` of :func:`shifted_function`.
SHIFT_PARAMETER = "_re_shift"


def shifted_function(cf):
    """``g(mu; p, x) = f(mu + x; p)``, ``x`` the parameter :data:`SHIFT_PARAMETER`.

    Built once per ``cf`` (:func:`derived_function`) by :meth:`CharacteristicFunction.shifted`:
    the neutral roots become ``lam_n - x``.  Counts of ``g`` are counts of ``f`` right of
    ``Re lam = x``; the modulus bound of ``g`` at ``x = -sigma`` bounds the roots of ``f``
    with ``Re lam >= -sigma`` about ``-sigma``.
    """
    return derived_function(cf, "shifted:" + SHIFT_PARAMETER,
                            lambda: cf.shifted(SHIFT_PARAMETER))
