"""Characteristic functions evaluated from cached generated code: no sympy on a warm path.

:func:`cached_characteristic` returns a :class:`CompiledCharacteristicFunction`
for a derivation named ``name`` under a source key (a hash of whatever the
derivation depends on, see :func:`ddecont._cache.source_hash`).  On a cache
miss it runs ``build()`` (sympy), generates numpy source for every numeric
callable the engine uses -- ``f``, ``df/dlam``, ``d2f/dlam2``, ``df/dp``,
``d2f/(dlam dp)``, the neutral roots and the coefficients of the root-modulus
bound -- exactly as :func:`sympy.lambdify` prints them, stores the record and
loads the functions back from the record.  A cold and a warm function
therefore run the same code and give identical values.

The sympy expression (and everything derived from it: mpmath forms, delays)
is built lazily, on first access of ``.expr``, by the safe grammar parser
:func:`ddecont.symbolic.grammar.parse_expression_safe` -- never ``sympify``.
A record that fails any check (hash, structure, the AST whitelist of the
generated code, the expression pre-check) is discarded with one warning
line and re-derived.
"""

from __future__ import annotations

import re
from functools import cached_property
from typing import Callable

from . import _cache
from ._compiled import (GeneratedCodeError, LazyFunction, check_expression_text,
                        load_numpy_functions)
from .characteristic import CharacteristicFunction, NeutralRoot, lam_symbol
from .characteristic_dparam import (MAX_EXPRESSION, dparam_functions, dparam_table,
                                    expression_parser, mp_lam_derivative, mpmath_functions,
                                    round_trips)

__all__ = ["CompiledCharacteristicFunction", "cached_characteristic", "characteristic_record"]

_IDENT = re.compile(r"^(?!__)[A-Za-z_][A-Za-z0-9_]*$")


def _function_table(cf: CharacteristicFunction, dparam: bool = True):
    """``{name: (args, expr)}`` of every numeric callable (the parameter derivatives only
    with ``dparam``), and the bound layout (or error)."""
    import sympy as sp

    syms = cf.parameter_symbols
    args = (lam_symbol(),) + syms
    table = {"f": (args, cf.expr), "dlam": (args, cf.dlam_expr), "d2lam": (args, cf.d2lam_expr)}
    if dparam:
        table.update(dparam_table(cf))
    for i, nr in enumerate(cf.neutral_roots):
        table[f"neutral_{i}"] = (syms, sp.sympify(nr.value))
    try:
        poly = cf.polynomial_coefficient_expressions
    except (ValueError, sp.PolynomialError):
        poly = None
    for j, c in enumerate(poly or ()):
        table[f"poly_{j}"] = (syms, c, False)
    try:
        lead, delayed, delays = cf.bound_expressions
    except (ValueError, sp.PolynomialError) as exc:
        # the bound is not available (the same error is raised where it is asked for)
        return table, {"error": str(exc)}, poly
    for j, c in enumerate(lead):
        table[f"lead_{j}"] = (syms, c)
    for k, cs in enumerate(delayed):
        for j, c in enumerate(cs):
            table[f"delayed_{k}_{j}"] = (syms, c)
        table[f"delay_{k}"] = (syms, delays[k])
    return table, {"lead": len(lead), "delayed": [len(cs) for cs in delayed]}, poly


def characteristic_record(cf: CharacteristicFunction) -> dict:
    """The cache payload of ``cf``: expression strings and generated numpy source.

    The parameter derivatives are left to their own entry (``"dparam": "entry"``, see
    :mod:`ddecont.characteristic_dparam`) when the expression string reads back exactly;
    otherwise they are printed here (``"inline"``)."""
    from .symbolic.codegen import numpy_source

    separate = round_trips(cf)
    table, bound, poly = _function_table(cf, dparam=not separate)
    try:
        delays = [str(d) for d in cf.delays]
    except ValueError:
        delays = []
    return {"kind": "characteristic", "name": cf.name, "parameters": list(cf.parameters),
            "defaults": {k: float(v) for k, v in cf.defaults.items()},
            "real_coefficients": bool(cf.real_coefficients), "expr": str(cf.expr),
            "neutral": [{"value": str(n.value), "multiplicity": int(n.multiplicity),
                         "reason": str(n.reason)} for n in cf.neutral_roots],
            "delays": delays, "bound": bound, "polynomial": None if poly is None else len(poly),
            "dparam": "entry" if separate else "inline", "code": numpy_source(table)}


def _expected(rec) -> dict:
    n = len(rec["parameters"])
    exp = {"f": n + 1, "dlam": n + 1, "d2lam": n + 1}
    if rec["dparam"] == "inline":
        exp.update({f"dp_{i}": n + 1 for i in range(n)})
        exp.update({f"dlam_dp_{i}": n + 1 for i in range(n)})
    exp.update({f"neutral_{i}": n for i in range(len(rec["neutral"]))})
    exp.update({f"poly_{j}": n for j in range(rec["polynomial"] or 0)})
    b = rec["bound"]
    if "error" not in b:
        exp.update({f"lead_{j}": n for j in range(b["lead"])})
        for k, m in enumerate(b["delayed"]):
            exp.update({f"delayed_{k}_{j}": n for j in range(m)})
            exp[f"delay_{k}"] = n
    return exp


def _check_record(rec) -> None:
    """Structure and types of a payload; raises :class:`GeneratedCodeError`."""
    def need(cond, what):
        if not cond:
            raise GeneratedCodeError(f"malformed record ({what})")

    need(isinstance(rec, dict) and rec.get("kind") == "characteristic", "kind")
    ps = rec.get("parameters")
    need(isinstance(ps, list) and all(isinstance(p, str) and _IDENT.match(p) for p in ps)
         and len(set(ps)) == len(ps) and "lam" not in ps, "parameters")
    need(isinstance(rec.get("name"), str), "name")
    d = rec.get("defaults")
    need(isinstance(d, dict) and all(k in ps and type(v) in (int, float) for k, v in d.items()),
         "defaults")
    need(isinstance(rec.get("real_coefficients"), bool), "real_coefficients")
    need(isinstance(rec.get("expr"), str) and isinstance(rec.get("code"), str), "expr/code")
    nr = rec.get("neutral")
    need(isinstance(nr, list) and all(
        isinstance(n, dict) and isinstance(n.get("value"), str) and isinstance(n.get("reason"), str)
        and type(n.get("multiplicity")) is int and n["multiplicity"] >= 1 for n in nr), "neutral")
    need(isinstance(rec.get("delays"), list) and all(isinstance(x, str) for x in rec["delays"]),
         "delays")
    b = rec.get("bound")
    need(isinstance(b, dict) and (
        (set(b) == {"error"} and isinstance(b["error"], str)) or
        (set(b) == {"lead", "delayed"} and type(b["lead"]) is int and 1 <= b["lead"] <= 1000
         and isinstance(b["delayed"], list) and len(b["delayed"]) <= 1000
         and all(type(m) is int and 1 <= m <= 1000 for m in b["delayed"]))), "bound")
    pn = rec.get("polynomial")
    need(pn is None or (type(pn) is int and 1 <= pn <= 1000), "polynomial")
    need(rec.get("dparam") in ("entry", "inline"), "dparam")
    names = set(ps) | {"lam"}
    for text in [rec["expr"], *(n["value"] for n in nr), *rec["delays"]]:
        check_expression_text(text, names, max_length=MAX_EXPRESSION, symbolic_exponents=True)


class CompiledCharacteristicFunction(CharacteristicFunction):
    """A :class:`CharacteristicFunction` whose numerics come from validated generated code.

    Built by :func:`cached_characteristic`; every public method of
    :class:`CharacteristicFunction` works.  ``expr`` and ``neutral_roots``
    are parsed from the record's strings on first access (sympy is imported
    then, not before).
    """

    def __init__(self, rec: dict, functions: dict, *, symbolic: CharacteristicFunction | None = None,
                 entry: tuple | None = None):
        # the dataclass __init__ is bypassed on purpose: no sympy work here
        self.parameters = tuple(rec["parameters"])
        self.name = rec["name"]
        self.defaults = dict(rec["defaults"])
        self.real_coefficients = rec["real_coefficients"]
        self._record = rec
        self._entry = entry  # (name, source) of the cache entry, if any
        fn = functions
        d = self.__dict__
        d["_f"], d["_df"], d["_d2f"] = fn["f"], fn["dlam"], fn["d2lam"]
        self._functions = fn  # the parameter derivatives are loaded on first use
        d["_neutral_num"] = [(fn[f"neutral_{i}"], n["multiplicity"])
                             for i, n in enumerate(rec["neutral"])]
        b = rec["bound"]
        if "error" not in b:
            n = len(b["delayed"])
            d["_bound_parts"] = ([fn[f"lead_{j}"] for j in range(b["lead"])],
                                 [[fn[f"delayed_{k}_{j}"] for j in range(m)]
                                  for k, m in enumerate(b["delayed"])],
                                 [fn[f"delay_{k}"] for k in range(n)])
        if rec["polynomial"] is not None:
            d["_poly_coeffs"] = [fn[f"poly_{j}"] for j in range(rec["polynomial"])]
        if symbolic is not None:
            d["_symbolic"] = symbolic

    # ----------------------------------------------------------- lazy parameter derivatives
    def _derivatives(self, prefix: str, attr: str) -> dict:
        """``{parameter: function}`` of ``prefix_i`` (validated and compiled now); a piece
        the whitelist refuses is reported once, its entry dropped, and the sympy-backed
        function's numerics are used instead.  Where the record leaves them to their own
        entry (``"dparam": "entry"``), they come from :func:`dparam_functions`."""
        if self._record["dparam"] == "entry":
            try:
                fns = self._dparam_functions
            except GeneratedCodeError:  # printed outside the whitelist: sympy-backed
                return getattr(self._symbolic, attr)
            return {p: fns[f"{prefix}_{i}"] for i, p in enumerate(self.parameters)}
        try:
            return {p: _loaded(self._functions[f"{prefix}_{i}"])
                    for i, p in enumerate(self.parameters)}
        except GeneratedCodeError as exc:
            if self._entry is not None:
                _cache.discard(*self._entry, str(exc), remove=True)
            return getattr(self._symbolic, attr)

    @cached_property
    def _dparam_functions(self) -> dict:
        return dparam_functions(self, self._entry, lambda: self._symbolic)

    # ----------------------------------------------------------- mpmath, from their own entry
    @cached_property
    def _mp_functions(self) -> dict:
        """``f``, ``df/dlam``, ``df/dp_i`` and the neutral roots as mpmath functions: entry
        ``<name>|mpmath`` (printed as ``lambdify(..., "mpmath", cse=True)`` prints each, so
        a warm and a cold function evaluate alike), built from the sympy side on a miss."""
        return mpmath_functions(self, self._entry, lambda: self._symbolic)

    @cached_property
    def _mp(self):
        return self._mp_functions["f"]

    @cached_property
    def _mp_df(self):
        return self._mp_functions["dlam"]

    @cached_property
    def _mp_dp(self) -> dict:
        return {p: self._mp_functions[f"dp_{i}"] for i, p in enumerate(self.parameters)}

    @cached_property
    def _neutral_mp(self):
        return [(self._mp_functions[f"neutral_{i}"], n["multiplicity"])
                for i, n in enumerate(self._record["neutral"])]

    @cached_property
    def _dp(self) -> dict:
        return self._derivatives("dp", "_dp")

    @cached_property
    def _dlam_dp(self) -> dict:
        return self._derivatives("dlam_dp", "_dlam_dp")

    # ----------------------------------------------------------- lazy symbolic side
    @cached_property
    def _symbolic(self) -> CharacteristicFunction:
        """The sympy-backed function, from the record's strings via the safe parser."""
        parse = expression_parser(self.parameters, self.name)
        neutral = [NeutralRoot(parse(n["value"]), n["multiplicity"], n["reason"])
                   for n in self._record["neutral"]]
        return CharacteristicFunction(parse(self._record["expr"]), self.parameters, neutral,
                                      name=self.name, defaults=self.defaults,
                                      real_coefficients=self.real_coefficients)

    @property
    def expr(self):
        return self._symbolic.expr

    @property
    def neutral_roots(self):
        return self._symbolic.neutral_roots

    @property
    def delay_labels(self) -> tuple:
        """The distinct non-zero delays as text (``str`` of :attr:`delays`), from the record."""
        return tuple(self._record["delays"])

    @property
    def neutral_root_labels(self) -> list[str]:
        return [n["value"] for n in self._record["neutral"]]

    @property
    def _syms(self):
        return self._symbolic._syms

    @cached_property
    def _bound_parts(self):
        raise ValueError(self._record["bound"]["error"])

    @cached_property
    def _poly_coeffs(self):
        raise ValueError(f"{self.name or 'f'} has delayed terms; not a polynomial")

    def to_dict(self) -> dict:
        return {"name": self.name, "characteristic": self._record["expr"],
                "parameters": list(self.parameters),
                "neutral_roots": [{"value": n["value"], "multiplicity": n["multiplicity"],
                                   "reason": n["reason"]} for n in self._record["neutral"]],
                "delays": list(self._record["delays"])}

    def __repr__(self) -> str:
        nr = ", ".join(self.neutral_root_labels) or "none"
        return (f"CharacteristicFunction({self.name!r}, parameters={list(self.parameters)}, "
                f"delays={self._record['delays']}, neutral_roots=[{nr}])")

    def mp_lam_derivative(self, j: int):
        """``d^j f/dlam^j`` in mpmath, from the cache (:mod:`ddecont.characteristic_dparam`)."""
        return mp_lam_derivative(self, self._entry, j)

    def one_delay_code(self, delay: str | None, split_symbolic):
        """The one-delay split's numerics from the cache (:mod:`ddecont.characteristic_split`;
        ``split_symbolic`` derives it when the cache has nothing usable)."""
        from .characteristic_split import memo_one_delay_code

        return memo_one_delay_code(self, self._entry, delay, split_symbolic)

    def shifted(self, name: str) -> CharacteristicFunction:
        """``f(mu + x)`` evaluated from this function's loaded code (no entry of its own)."""
        from .characteristic_shift import NumericShift

        return NumericShift(self, name)


def _loaded(fn):
    return fn.load() if isinstance(fn, LazyFunction) else fn


def _from_record(rec, **kw) -> CompiledCharacteristicFunction:
    _check_record(rec)
    n = len(rec["parameters"])
    lazy = [f"{pre}_{i}" for pre in ("dp", "dlam_dp") for i in range(n)
            if rec["dparam"] == "inline"]
    # parameter-dependent exponents ((p/p0)**n) are accepted: every caller passes floats,
    # complex numbers or arrays (CharacteristicFunction.param_values, the raw fast paths)
    fns = load_numpy_functions(rec["code"], _expected(rec), lazy=lazy, argument_exponents=True)
    return CompiledCharacteristicFunction(rec, fns, **kw)


def cached_characteristic(name: str, source: str, build: Callable[[], CharacteristicFunction],
                          *, shifts: bool = True) -> CharacteristicFunction:
    """The characteristic function ``build()`` through the derivation cache.

    Parameters
    ----------
    name : str
        Entry name (e.g. ``"swarm/ring/first-harmonic"``).
    source : str
        Source key: a hash of everything the derivation depends on.
    build : callable
        Returns the sympy-backed :class:`CharacteristicFunction` (cold path).
    shifts : bool
        Ignored (kept for callers): a shifted function
        (:meth:`CharacteristicFunction.shifted`) is evaluated from this one's code
        (:class:`~ddecont.characteristic_shift.NumericShift`) and has no entry of its own.

    Returns
    -------
    CompiledCharacteristicFunction
        Or the built function itself where the cache is off.
    """
    holder: dict = {}
    kw = {"entry": (name, source)}
    rec = _cache.load(name, source)
    if rec is not None:
        try:
            holder["cf"] = _from_record(rec, **kw)
            return holder["cf"]
        except GeneratedCodeError as exc:
            _cache.discard(name, source, str(exc))
    cf = build()
    rec = characteristic_record(cf)
    try:
        holder["cf"] = _from_record(rec, symbolic=cf, **kw)
    except GeneratedCodeError:
        # lambdify printed something outside the whitelist (e.g. Piecewise): the function is
        # then used as built (sympy-backed, same values), and nothing is cached
        return cf
    _cache.store(name, source, rec)
    return holder["cf"]
