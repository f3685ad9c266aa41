"""Generated numpy source for sympy expressions (what the derivation cache stores).

:func:`numpy_source` prints each expression exactly as :func:`sympy.lambdify`
(``modules="numpy"``, common-subexpression elimination) prints it, renamed to
a chosen function name, so that the cached functions evaluate bit for bit as
freshly lambdified ones.  The text is loaded back by
:func:`ddecont._compiled.load_numpy_functions`, which validates it first.
"""

from __future__ import annotations

import inspect
import re
from typing import Mapping, Sequence

import sympy as sp

__all__ = ["numpy_source", "function_source"]

_HEADER = re.compile(r"^def _lambdifygenerated\(")


def function_source(name: str, args: Sequence[sp.Symbol], expr: sp.Expr, cse: bool = True,
                    modules: str = "numpy") -> str:
    """Source of ``def name(args): ... return expr`` (lambdify's printing for ``modules``,
    ``"numpy"`` or ``"mpmath"``; CSE by default)."""
    fn = sp.lambdify(tuple(args), expr, modules=modules, cse=cse)
    src = inspect.getsource(fn)
    if not _HEADER.match(src):
        raise RuntimeError(f"unexpected lambdify output for {name}: {src[:60]!r}")
    return _HEADER.sub(f"def {name}(", src, count=1).rstrip() + "\n"


def numpy_source(functions: Mapping[str, tuple], modules: str = "numpy") -> str:
    """One module of functions ``{name: (args, expr)}`` or ``{name: (args, expr, cse)}``
    (``modules="mpmath"``: printed for mpmath, loaded by
    :func:`ddecont._compiled.load_mpmath_functions`)."""
    return "\n".join(function_source(n, *spec, modules=modules) if len(spec) == 3 else
                     function_source(n, *spec, True, modules) for n, spec in functions.items())
