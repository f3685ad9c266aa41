"""Generated numpy functions of a model file, cached beside its derivation.

The derivation (:mod:`ddecont.models.derivation_cache`) holds what one-point
analyses evaluate.  Other commands evaluate other functions of the same
equations -- the vector field and its Jacobians (periodic orbits,
:mod:`ddecont.models.vector_field`), the collapsed equilibrium equations and
their gradients (equilibrium branches, :mod:`ddecont.models.equilibria`).
:func:`cached_functions` keeps each such set as one entry of
:mod:`ddecont._cache`:

``{"kind": name, "meta": {...}, "code": numpy source}``

under the key :func:`entry_key` -- the model's source key (the file's text,
the sympy version and the derivation's sources) hashed with the sources of
the module that builds the functions, so that a change of either re-derives.
The code is printed as :func:`sympy.lambdify` prints it (``modules="numpy"``,
no CSE), so that warm functions evaluate bit for bit as the lambdified ones.

Everything read back is untrusted: the code passes the AST whitelist of
:mod:`ddecont._compiled` and runs without builtins, ``meta`` is checked by the
caller's ``expected`` (which raises :class:`GeneratedCodeError` on anything
malformed); a refused entry is reported with one warning line and rebuilt.
Code outside the whitelist (e.g. ``Piecewise``) is used as lambdified and not
cached.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable

from .. import _cache
from .._compiled import GeneratedCodeError, load_mpmath_functions, load_numpy_functions

__all__ = ["entry_key", "cached_functions"]


def entry_key(model, builder_file: str) -> str | None:
    """Key of an entry of ``model`` built by the module ``builder_file`` (a path), or
    ``None`` for a model not read from a file (nothing cached)."""
    key = model.__dict__.get("_cache", (None, None))[0]
    if key is None:
        return None
    return _cache.source_hash([Path(builder_file), Path(__file__)], key)


def cached_functions(model, name: str, builder_file: str,
                     build: Callable[[], tuple[dict, dict]],
                     expected: Callable[[dict], dict], *, cse: bool = False,
                     lists: bool = False, modules: str = "numpy") -> tuple[dict, dict]:
    """``(meta, {function name: callable})`` of entry ``name`` of ``model``.

    Parameters
    ----------
    build : callable
        Cold path: returns ``(meta, table)``, ``meta`` JSON data and ``table``
        ``{function name: (argument symbols, sympy expression)}``.
    expected : callable
        ``expected(meta)``: ``{function name: number of arguments}``; raises
        :class:`GeneratedCodeError` if ``meta`` is malformed (it is read from disk).
    cse, lists : bool
        Print with common-subexpression elimination (as ``lambdify(..., cse=True)``),
        and let a function return a (nested) list of expressions (an expression of
        the table may then be a nested list, as ``lambdify`` takes it).
    modules : {"numpy", "mpmath"}
        The printer and the functions of the code (mpmath: every argument an mpmath
        number; :func:`ddecont._compiled.load_mpmath_functions`).
    """
    load = _loader(modules, lists)
    key = entry_key(model, builder_file)
    rec = None if key is None else _cache.load(name, key)
    if rec is not None:
        try:
            if not (isinstance(rec, dict) and set(rec) == {"kind", "meta", "code"}
                    and rec["kind"] == name and isinstance(rec["meta"], dict)):
                raise GeneratedCodeError("malformed record")
            fns = load(rec["code"], expected(rec["meta"]))
            return rec["meta"], fns
        except GeneratedCodeError as exc:
            _cache.discard(name, key, str(exc))
    meta, table = build()
    from ..symbolic.codegen import numpy_source

    rec = {"kind": name, "meta": meta,
           "code": numpy_source({n: (args, e, cse) for n, (args, e) in table.items()},
                                modules)}
    try:
        fns = load(rec["code"], expected(meta))
    except GeneratedCodeError:
        import sympy as sp

        return meta, {n: sp.lambdify(tuple(args), e, modules, cse=cse)
                      for n, (args, e) in table.items()}
    if key is not None:
        _cache.store(name, key, rec)
    return meta, fns


def _loader(modules: str, lists: bool):
    if modules == "mpmath":
        return lambda code, expected: load_mpmath_functions(code, expected, lists=lists)
    # every caller passes floats or float arrays: parameter exponents are safe
    return lambda code, expected: load_numpy_functions(code, expected, argument_exponents=True,
                                                       lists=lists)


def check_int_list(x, limit: int, what: str) -> list:
    """``x`` a list of distinct ints in ``range(limit)`` (a field of a read ``meta``)."""
    if not (isinstance(x, list) and len(set(x)) == len(x)
            and all(type(i) is int and 0 <= i < limit for i in x)):
        raise GeneratedCodeError(f"malformed record ({what})")
    return x


def need(cond, what: str) -> None:
    """Raise :class:`GeneratedCodeError` ``malformed record (what)`` unless ``cond``."""
    if not cond:
        raise GeneratedCodeError(f"malformed record ({what})")
