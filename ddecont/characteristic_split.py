"""The one-delay split of a cached characteristic function, as a cache entry of its own.

:func:`ddecont.roots.one_delay.split_one_delay` writes ``f = P(lam) + Q(lam)
exp(-(lam + i sigma) tau)`` symbolically and evaluates the coefficients of ``P``, ``Q`` and
``sigma`` with mpmath functions lambdified from the split.  For a cached function
(:class:`~ddecont.characteristic_cache.CompiledCharacteristicFunction`) that is the one sympy
work left on a warm Hopf-curve run with the delay free; :func:`one_delay_code` stores its
outcome under ``<name>|one-delay:<delay>``:

* the delay's name, the other parameters, the number of coefficients of ``P``, the text of
  ``sigma`` (for messages), and the mpmath source of the coefficient functions, printed as
  ``lambdify(..., "mpmath")`` prints them (no CSE, as ``one_delay`` lambdifies), so a warm
  split evaluates exactly as a cold one;
* or the refusal's message (a function not of the form), so a warm refusal needs no sympy
  either.

The entry is untrusted: the names are checked against the function's parameters, ``sigma``
by the sympy-string AST whitelist, the code by :func:`ddecont._compiled.load_mpmath_functions`;
a refused entry gives one warning line and is re-derived.
"""

from __future__ import annotations

import re

from . import _cache
from ._compiled import GeneratedCodeError, check_expression_text, load_mpmath_functions

__all__ = ["one_delay_code", "memo_one_delay_code"]

_IDENT = re.compile(r"^(?!__)[A-Za-z_][A-Za-z0-9_]*$")
#: Longest refusal message or ``sigma`` text accepted from an entry.
MAX_TEXT = 20000


def _expected(rec) -> dict:
    n = len(rec["names"])
    return {f"c_{j}": n for j in range(rec["n_p"] + rec["n_q"] + 1)}


def _check(rec, parameters) -> None:
    def need(cond, what):
        if not cond:
            raise GeneratedCodeError(f"malformed record ({what})")

    need(isinstance(rec, dict) and rec.get("kind") == "one-delay-split", "kind")
    need(rec.get("parameters") == list(parameters), "parameters")
    if "error" in rec:
        need(set(rec) == {"kind", "parameters", "error"} and isinstance(rec["error"], str)
             and len(rec["error"]) <= MAX_TEXT, "error")
        return
    need(set(rec) == {"kind", "parameters", "tau", "names", "n_p", "n_q", "sigma", "code"},
         "fields")
    names = rec["names"]
    need(rec["tau"] in parameters and isinstance(names, list)
         and names == [p for p in parameters if p != rec["tau"]], "names")
    need(all(type(rec[k]) is int and 1 <= rec[k] <= 1000 for k in ("n_p", "n_q")), "degrees")
    need(isinstance(rec["sigma"], str) and len(rec["sigma"]) <= MAX_TEXT
         and isinstance(rec["code"], str), "sigma/code")
    check_expression_text(rec["sigma"], set(names), max_length=MAX_TEXT)


def _derive(cf, delay, split_symbolic):
    """The record of ``cf``'s split (or refusal), and its functions (``None`` if refused)."""
    import sympy as sp

    from .symbolic.codegen import numpy_source

    base = {"kind": "one-delay-split", "parameters": list(cf.parameters)}
    try:
        s = split_symbolic(cf, delay)
    except ValueError as exc:
        return {**base, "error": str(exc)}, None
    exprs = [sp.sympify(e) for e in s.p + s.q + [s.sigma]]
    table = {f"c_{j}": (s.symbols, e, False) for j, e in enumerate(exprs)}
    rec = {**base, "tau": s.tau.name, "names": list(s.names), "n_p": len(s.p), "n_q": len(s.q),
           "sigma": str(s.sigma), "code": numpy_source(table, "mpmath")}
    try:
        fns = load_mpmath_functions(rec["code"], _expected(rec))
    except GeneratedCodeError:  # outside the whitelist: lambdified as one_delay does, unstored
        return None, [sp.lambdify(s.symbols, e, modules="mpmath") for e in exprs]
    return rec, [fns[f"c_{j}"] for j in range(len(exprs))]


def one_delay_code(cf, entry, delay: str | None, split_symbolic):
    """``(tau name, other names, len(P), sigma text, [mpmath functions of P, Q, sigma])`` of
    ``cf``'s one-delay split; ``entry`` is ``(name, source)`` of ``cf``'s record (``None``:
    nothing is stored); ``split_symbolic(cf, delay)`` is the engine's symbolic split
    (:func:`ddecont.roots.one_delay.split_symbolic`, passed in: this core module does not
    import the engine), called only when nothing usable is cached.

    Raises
    ------
    ValueError
        When ``cf`` is not of the one-delay form (the split's own message).
    """
    name = None if entry is None else f"{entry[0]}|one-delay:{delay or ''}"
    rec = None if entry is None else _cache.load(name, entry[1])
    fns = None
    if rec is not None:
        try:
            _check(rec, cf.parameters)
            if "error" not in rec:
                loaded = load_mpmath_functions(rec["code"], _expected(rec))
                fns = [loaded[f"c_{j}"] for j in range(len(loaded))]
        except GeneratedCodeError as exc:
            _cache.discard(name, entry[1], str(exc))
            rec = None
    if rec is None:
        rec, fns = _derive(cf, delay, split_symbolic)
        if rec is not None and entry is not None:
            _cache.store(name, entry[1], rec)
        if rec is None:  # unstorable code: the split itself is at hand
            s = split_symbolic(cf, delay)
            return s.tau.name, s.names, len(s.p), str(s.sigma), fns
    if "error" in rec:
        raise ValueError(rec["error"])
    return rec["tau"], tuple(rec["names"]), rec["n_p"], rec["sigma"], fns


def memo_one_delay_code(cf, entry, delay: str | None, split_symbolic):
    """:func:`one_delay_code`, computed once per ``cf`` and ``delay`` (a refusal too)."""
    memo = cf.__dict__.setdefault("_one_delay_memo", {})
    if delay not in memo:
        try:
            memo[delay] = one_delay_code(cf, entry, delay, split_symbolic)
        except ValueError as exc:
            memo[delay] = str(exc)
    if isinstance(memo[delay], str):
        raise ValueError(memo[delay])
    return memo[delay]
