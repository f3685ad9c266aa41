"""Derivatives of a cached characteristic function, each kind a cache entry of its own.

``df/dp_i`` and ``d^2 f/(dlam dp_i)`` for every parameter are what continuation and Hopf
curves need; one-point stability never uses them.  Differentiating and printing them is
the larger half of a cold characteristic record (24 functions for Ivlev's model), so when
the record's expression string reads back as exactly the expression it was printed from
(:func:`round_trips`), the record leaves them out and they are derived on first use, from
the parsed expression, into the entry ``<name>|dparam`` (:func:`dparam_functions`).  The
parsed and the original expression being the same tree, the code is printed exactly as it
would have been at the cold derivation: the values are the same, bit for bit.

Two more kinds of the same form, both printed for mpmath and loaded by
:func:`ddecont._compiled.load_mpmath_functions`: ``<name>|mpmath`` (:func:`mpmath_functions`:
``f``, ``df/dlam``, ``df/dp_i`` and the neutral roots, for high-precision refinement) and
``<name>|mp-dlam:<j>`` (:func:`mp_lam_derivative`: ``d^j f/dlam^j``, for root
multiplicities, :func:`ddecont.verify.root_multiplicity`).

Every entry is untrusted like every other: its numpy source goes through
:func:`ddecont._compiled.load_numpy_functions` (the AST whitelist); a refused entry gives one
warning line and is re-derived.
"""

from __future__ import annotations

import re

from . import _cache
from ._compiled import GeneratedCodeError, load_numpy_functions
from .characteristic_symbols import lam_symbol, lambdify_function

__all__ = ["dparam_table", "dparam_functions", "expression_parser", "round_trips",
           "mp_lam_derivative", "mpmath_functions"]

#: Longest expression string the parser accepts from a record.
MAX_EXPRESSION = 2_000_000


def expression_parser(parameters, name: str):
    """``parse(text)``: a record's expression string to sympy by the safe grammar parser,
    with internal parameters (``_re_shift``) read as aliases (they are not grammar names)."""
    import sympy as sp

    from .symbolic.grammar import parse_expression_safe

    syms = {p: sp.Symbol(p) for p in parameters} | {"lam": lam_symbol()}
    alias = {p: f"ddecont_internal_{i}" for i, p in enumerate(parameters) if p.startswith("_")}
    for p, a in alias.items():
        syms[a] = syms.pop(p)
    where = f"derivation cache entry {name!r}"

    def parse(text):
        for p, a in alias.items():
            text = re.sub(rf"\b{re.escape(p)}\b", a, text)
        return parse_expression_safe(text, syms, where=where, max_length=MAX_EXPRESSION)

    return parse


def round_trips(cf) -> bool:
    """Whether ``str(cf.expr)`` parses back to ``cf.expr`` itself (the same tree, plain
    symbols): then derivatives taken later from the record are the cold ones."""
    try:
        return expression_parser(cf.parameters, cf.name)(str(cf.expr)) == cf.expr
    except ValueError:
        return False


def dparam_table(cf) -> dict:
    """``{dp_i: (args, df/dp_i), dlam_dp_i: (args, d2f/(dlam dp_i))}`` of a sympy-backed ``cf``."""
    syms = cf.parameter_symbols
    args = (lam_symbol(),) + syms
    table = {f"dp_{i}": (args, cf.expr.diff(s)) for i, s in enumerate(syms)}
    table.update({f"dlam_dp_{i}": (args, cf.dlam_expr.diff(s)) for i, s in enumerate(syms)})
    return table


def _expected(parameters) -> dict:
    n = len(parameters)
    return {f"{pre}_{i}": n + 1 for pre in ("dp", "dlam_dp") for i in range(n)}


def _code_entry(entry, suffix: str, kind: str, parameters, load, make_code, fallback=None):
    """The functions of the cache entry ``<name><suffix>`` (``entry = (name, source)`` of the
    characteristic record, or ``None``: nothing is read or stored).

    A stored record ``{kind, parameters, code}`` of this ``kind`` and these ``parameters``
    is loaded by ``load(code)`` (the AST-whitelisted loaders of :mod:`ddecont._compiled`);
    a malformed or refused one gives one warning and is discarded.  Otherwise
    ``make_code()`` prints fresh code, which is loaded and stored; if that code falls
    outside the whitelist, ``fallback()`` is returned instead (nothing is stored), or, with
    no ``fallback``, the :class:`GeneratedCodeError` is raised.
    """
    name = None if entry is None else entry[0] + suffix
    rec = None if entry is None else _cache.load(name, entry[1])
    if rec is not None:
        try:
            if not (isinstance(rec, dict) and set(rec) == {"kind", "parameters", "code"}
                    and rec["kind"] == kind and rec["parameters"] == list(parameters)
                    and isinstance(rec["code"], str)):
                raise GeneratedCodeError("malformed record")
            return load(rec["code"])
        except GeneratedCodeError as exc:
            _cache.discard(name, entry[1], str(exc))
    rec = {"kind": kind, "parameters": list(parameters), "code": make_code()}
    try:
        out = load(rec["code"])
    except GeneratedCodeError:
        if fallback is None:
            raise
        return fallback()
    if entry is not None:
        _cache.store(name, entry[1], rec)
    return out


def dparam_functions(cf, entry, symbolic) -> dict:
    """``{dp_i, dlam_dp_i: function}`` of a compiled ``cf``: from the entry
    ``<name>|dparam`` (``entry`` is ``(name, source)`` of ``cf``'s record, or ``None``: then
    nothing is stored), else derived from ``symbolic()`` (its sympy-backed function) and
    stored.

    Raises
    ------
    GeneratedCodeError
        If freshly printed code falls outside the whitelist (the caller then uses the
        sympy-backed functions, as for a record).
    """
    expected = _expected(cf.parameters)

    def make_code():
        from .symbolic.codegen import numpy_source

        return numpy_source(dparam_table(symbolic()))

    return _code_entry(entry, "|dparam", "characteristic-dparam", cf.parameters,
                       lambda code: load_numpy_functions(code, expected,
                                                         argument_exponents=True), make_code)


def mp_lam_derivative(cf, entry, j: int):
    """``d^j f/dlam^j`` of a compiled ``cf`` as an mpmath function of ``(lam, *parameters)``:
    the entry ``<name>|mp-dlam:<j>`` (printed as ``lambdify(..., "mpmath")`` prints it, no
    CSE, as :func:`ddecont.verify.root_multiplicity` lambdifies), else derived from
    ``cf.expr`` and stored; code outside the whitelist is lambdified and not stored."""
    from ._compiled import load_mpmath_functions

    expected = {"d": len(cf.parameters) + 1}
    derived = {}

    def symbolic():  # the derivative and its arguments, in sympy (only on a miss)
        if not derived:
            import sympy as sp

            by_name = {s.name: s for s in cf.expr.free_symbols}
            syms = [by_name.get(p, sp.Symbol(p)) for p in cf.parameters]
            derived.update(args=(cf.lam, *syms), expr=sp.diff(cf.expr, cf.lam, j))
        return derived["args"], derived["expr"]

    def make_code():
        from .symbolic.codegen import function_source

        return function_source("d", *symbolic(), False, "mpmath")

    def fallback():
        import sympy as sp

        return sp.lambdify(*symbolic(), modules="mpmath")

    return _code_entry(entry, f"|mp-dlam:{int(j)}", "characteristic-mp-dlam", cf.parameters,
                       lambda code: load_mpmath_functions(code, expected)["d"], make_code,
                       fallback)


def _mp_expected(parameters, n_neutral: int) -> dict:
    n = len(parameters)
    return {"f": n + 1, "dlam": n + 1, **{f"dp_{i}": n + 1 for i in range(n)},
            **{f"neutral_{i}": n for i in range(n_neutral)}}


def mpmath_functions(cf, entry, symbolic) -> dict:
    """The mpmath functions of a compiled ``cf`` (see ``_mp_functions``); ``entry`` is
    ``(name, source)`` of its cache entry or ``None`` (then nothing is stored), ``symbolic()``
    its sympy-backed function (for a miss)."""
    from ._compiled import load_mpmath_functions

    expected = _mp_expected(cf.parameters, len(cf.neutral_root_labels))
    tables = []

    def table():  # the expressions, in sympy (only on a miss)
        if not tables:
            sym = symbolic()
            args, syms = (lam_symbol(),) + sym.parameter_symbols, sym.parameter_symbols
            t = {"f": (args, sym.expr), "dlam": (args, sym.dlam_expr)}
            t.update({f"dp_{i}": (args, sym.expr.diff(x)) for i, x in enumerate(syms)})
            t.update({f"neutral_{i}": (syms, nr.value) for i, nr in enumerate(sym.neutral_roots)})
            tables.append(t)
        return tables[0]

    def make_code():
        from .symbolic.codegen import numpy_source

        return numpy_source(table(), "mpmath")

    def fallback():  # outside the whitelist: lambdified as the sympy side does
        return {k: lambdify_function(a, e, "mpmath") for k, (a, e) in table().items()}

    return _code_entry(entry, "|mpmath", "characteristic-mpmath", cf.parameters,
                       lambda code: load_mpmath_functions(code, expected), make_code, fallback)
