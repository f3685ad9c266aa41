"""A model file's derivation through the on-disk cache, keyed by the file's content.

Three entries of :mod:`ddecont._cache` per model file, all under the source key
:func:`source_key` -- the SHA-256 of the file's text, the name the model takes
when the file names none, the sympy version and the sources of the derivation:

``model/derivation``
    the model's names and defaults, the equilibrium's kind, and generated
    numpy source (no CSE, as :func:`sympy.lambdify` prints it by default) of
    every function :class:`~ddecont.models.linearization.ModelDerivation`
    evaluates (listed there);
``model/characteristic`` (and ``model/characteristic-factor``)
    ``det Delta`` (and its repeated factor) through
    :func:`ddecont.characteristic_cache.cached_characteristic`.

On a hit :meth:`DDEModel.from_toml <ddecont.models.file.DDEModel.from_toml>`
builds the model from the record without parsing its equations (they are
parsed, with sympy, when first needed), and nothing is simplified.  On a miss
the symbolic derivation runs, the functions are generated and loaded back
from the record, so that a cold and a warm derivation evaluate the same code.
The record's code passes the AST whitelist of :mod:`ddecont._compiled` and
runs without builtins; a record that fails any check is discarded with one
warning line and re-derived.  Generated code outside the whitelist (e.g.
``Piecewise`` of ``Heaviside``/``Min``/``Max``) is used as lambdified and not
cached.
"""

from __future__ import annotations

import hashlib
import re
from functools import lru_cache
from pathlib import Path

import numpy as np

from .. import _cache
from .._compiled import GeneratedCodeError, load_numpy_functions
from .linearization import ModelDerivation, symbolic_text

__all__ = ["source_key", "lookup", "model_derivation", "model_record", "expected_functions",
           "RECORD"]

#: Entry names.
RECORD, CHARACTERISTIC, FACTOR = "model/derivation", "model/characteristic", \
    "model/characteristic-factor"
_IDENT = re.compile(r"^(?!__)[A-Za-z_][A-Za-z0-9_]*$")
#: Longest message string (delay or equilibrium expression) accepted from a record.
MAX_TEXT = 20000
_SOURCES = ("derivation.py", "derivation_cache.py", "linearization.py", "file.py", "parse.py",
            "closed_form.py")
#: ``closed_form_status`` of a record: that of :mod:`.closed_form`, or "not-needed" (given).
CLOSED_FORM_STATUSES = ("not-needed", "found", "none", "skipped", "timeout", "failed")


@lru_cache(maxsize=None)
def _derivation_sources() -> str:
    here = Path(__file__).parent
    core = here.parent
    paths = [here / n for n in _SOURCES] + sorted((core / "symbolic").glob("*.py")) + [
        core / n for n in ("characteristic.py", "characteristic_cache.py",
                           "characteristic_dparam.py", "characteristic_split.py",
                           "roots/one_delay.py", "_compiled.py", "_cache.py")]
    return _cache.source_hash(paths, "sympy " + _cache.sympy_version())


def source_key(text: str, default_name: str | None) -> str:
    """Key of a model file's entries: its text, the name it takes when it gives none, the
    sympy version and the derivation's sources."""
    h = hashlib.sha256(text.encode("utf-8", "surrogatepass"))
    h.update(b"\0" + (default_name or "").encode("utf-8", "surrogatepass") + b"\0")
    h.update(_derivation_sources().encode())
    return h.hexdigest()


# ---------------------------------------------------------------- the record
def expected_functions(rec: dict) -> dict:
    """``{name: number of arguments}`` of the generated functions of a record."""
    m = rec["model"]
    n, p, m_d = len(m["variables"]), len(m["parameters"]), len(m["delays"])
    q = p + len(rec["equilibrium_names"])
    exp = {f"delay_{k}": p for k in range(m_d)}
    if rec["equilibrium_kind"] == "symbolic":
        exp.update({f"eq_{i}": p for i in range(n)})
    else:
        exp.update({f"guess_{i}": p for i in range(n)})
        exp.update({f"F_{i}": n + p for i in range(n)})
        exp.update({f"J_{i}_{j}": n + p for i in range(n) for j in range(n)})
        exp.update({f"Fp_{k}_{i}": n + p for k in range(p) for i in range(n)})
    exp.update({f"chkF_{i}": n + p for i in range(n)})
    exp.update({f"chkJ_{i}_{j}": n + p for i in range(n) for j in range(n * (m_d + 1))})
    for j, delayed in enumerate(rec["jacobians"]):
        exp.update({f"A_{j}_{r}_{c}": q for r in range(n) for c in range(n)})
        if delayed:
            exp[f"tau_{j}"] = q
    return exp


def _code_table(model, lin) -> dict:
    """``{name: (args, expr, cse=False)}`` of every function of the record."""
    import sympy as sp

    psyms, cur, n = lin.psyms, lin.cur, len(model.variables)
    table = {f"delay_{k}": (psyms, d) for k, d in enumerate(model.delays)}
    if lin.numeric is None:
        table.update({f"eq_{i}": (psyms, sp.sympify(lin.equilibrium[v]))
                      for i, v in enumerate(model.variables)})
    else:
        xs, Fv, guess = lin.numeric
        args = list(xs) + psyms
        table.update({f"guess_{i}": (psyms, sp.sympify(g)) for i, g in enumerate(guess)})
        table.update({f"F_{i}": (args, Fv[i]) for i in range(n)})
        J = Fv.jacobian(xs)
        table.update({f"J_{i}_{j}": (args, J[i, j]) for i in range(n) for j in range(n)})
        for k, s in enumerate(psyms):
            dF = sp.diff(Fv, s)
            table.update({f"Fp_{k}_{i}": (args, dF[i]) for i in range(n)})
    F, J = lin.checks
    table.update({f"chkF_{i}": (list(cur) + psyms, F[i]) for i in range(n)})
    table.update({f"chkJ_{i}_{j}": (list(cur) + psyms, J[i, j]) for i in range(n)
                  for j in range(J.shape[1])})
    qsyms = psyms + [sp.Symbol(x) for x in lin.eq_names]
    for j, (k, A) in enumerate(lin.jacobians.items()):
        table.update({f"A_{j}_{r}_{c}": (qsyms, A[r, c]) for r in range(n) for c in range(n)})
        if k != 0:
            table[f"tau_{j}"] = (qsyms, k)
    return {name: (args, expr, False) for name, (args, expr) in table.items()}


def model_record(model, lin) -> tuple[dict, dict]:
    """``(record, code table)`` of a linearised model (the cache payload)."""
    from ..symbolic.codegen import numpy_source

    table = _code_table(model, lin)
    h, k = lin.factor
    rec = {"kind": "model-derivation",
           "model": {"variables": list(model.variables), "parameters": list(model.parameters),
                     "defaults": {p: float(v) for p, v in model.defaults.items()},
                     "name": model.name, "description": model.description,
                     "delays": [str(d) for d in model.delays]},
           "equilibrium_kind": lin.kind, "equilibrium_source": lin.source,
           "closed_form_status": lin.closed_form_status,
           "equilibrium_message": lin.equilibrium_message,
           "equilibrium_names": list(lin.eq_names),
           "equilibrium": {v: str(e) for v, e in lin.equilibrium.items()},
           "repeated": int(k), "factor": h is not None,
           "jacobians": [k_ != 0 for k_ in lin.jacobians],
           "code": numpy_source(table), "text": None}
    text = symbolic_text(lin)
    if _text_problem(rec, text) is None:  # else printed from sympy each time, not cached
        rec["text"] = text
    return rec, table


def _text_problem(rec: dict, text) -> str | None:
    """Why the printed derivation ``text`` of a record is refused, or ``None``: it must be
    :func:`~ddecont.models.linearization.symbolic_text`'s layout for the record's sizes,
    and every string an expression of the whitelist (names: parameters, equilibrium
    unknowns, ``lam``; the equilibrium strings too)."""
    from .._compiled import check_expression_text

    m = rec["model"]
    n, n_j = len(m["variables"]), len(rec["jacobians"])

    def square(x):
        return isinstance(x, list) and len(x) == n and all(
            isinstance(r, list) and len(r) == n for r in x)

    if not (isinstance(text, dict) and set(text) == {"jacobians", "characteristic_matrix",
                                                      "determinant", "determinant_factored"}
            and isinstance(text["jacobians"], list) and len(text["jacobians"]) == n_j
            and all(isinstance(j, list) and len(j) == 2 and square(j[1])
                    for j in text["jacobians"]) and square(text["characteristic_matrix"])):
        return "malformed printed derivation"
    strings = [text["determinant"], text["determinant_factored"],
               *(e for row in text["characteristic_matrix"] for e in row),
               *(s for k, A in text["jacobians"] for s in [k, *(e for row in A for e in row)]),
               *rec["equilibrium"].values()]
    names = set(m["parameters"]) | set(rec["equilibrium_names"]) | {"lam"}
    try:
        for e in strings:
            if not isinstance(e, str):
                return "malformed printed derivation"
            check_expression_text(e, names, symbolic_exponents=True)
    except GeneratedCodeError as exc:
        return str(exc)
    return None


def record_text(rec: dict, key: str | None):
    """The checked printed derivation of a record (see :func:`_text_problem`), or ``None``
    when it has none; a refused one is reported once and its entry removed (the next run
    re-derives and rewrites it; this one prints the derivation from sympy)."""
    text = rec.get("text")
    if text is None:
        return None
    problem = _text_problem(rec, text)
    if problem is None:
        return text
    if key is not None:
        _cache.discard(RECORD, key, problem, remove=True)
    return None


def _need(cond, what):
    if not cond:
        raise GeneratedCodeError(f"malformed record ({what})")


def _names(x, what, limit=1000) -> list:
    _need(isinstance(x, list) and len(x) <= limit and len(set(x)) == len(x) and all(
        isinstance(s, str) and _IDENT.match(s) for s in x), what)
    return x


def _texts(x, what) -> None:
    _need(all(isinstance(s, str) and len(s) <= MAX_TEXT for s in x), what)


def check_record(rec) -> None:
    """Structure and types of a payload; raises :class:`GeneratedCodeError`."""
    _need(isinstance(rec, dict) and rec.get("kind") == "model-derivation", "kind")
    m = rec.get("model")
    _need(isinstance(m, dict) and set(m) == {"variables", "parameters", "defaults", "name",
                                             "description", "delays"}, "model")
    vs, ps = _names(m["variables"], "variables", 64), _names(m["parameters"], "parameters")
    _need(vs and not set(vs) & set(ps), "variables")
    d = m["defaults"]
    _need(isinstance(d, dict) and set(d) == set(ps) and all(type(v) is float for v in d.values()),
          "defaults")
    _need(isinstance(m["delays"], list) and len(m["delays"]) <= 1000, "delays")
    _texts([m["name"], m["description"], *m["delays"]], "texts")
    _need(rec.get("equilibrium_kind") in ("symbolic", "numeric")
          and rec.get("equilibrium_source") in ("given", "solved"), "equilibrium kind")
    _need(rec.get("closed_form_status") in CLOSED_FORM_STATUSES
          and isinstance(rec.get("equilibrium_message"), str), "closed-form status")
    _texts([rec["equilibrium_message"]], "equilibrium_message")
    names = _names(rec.get("equilibrium_names"), "equilibrium_names", 64)
    _need(len(names) == (len(vs) if rec["equilibrium_kind"] == "numeric" else 0)
          and not set(names) & (set(ps) | set(vs)), "equilibrium_names")
    eq = rec.get("equilibrium")
    _need(isinstance(eq, dict) and set(eq) == set(vs), "equilibrium")
    _texts(eq.values(), "equilibrium")
    _need(type(rec.get("repeated")) is int and 1 <= rec["repeated"] <= 64
          and isinstance(rec.get("factor"), bool), "repeated")
    js = rec.get("jacobians")
    _need(isinstance(js, list) and 1 <= len(js) <= len(m["delays"]) + 1
          and all(isinstance(j, bool) for j in js), "jacobians")
    _need(isinstance(rec.get("code"), str), "code")
    _need("text" in rec, "text")  # checked where it is used: record_text


def _functions(rec: dict, table: dict | None):
    """``(functions, validated)``: the record's code through the whitelist, or (cold path
    only, ``table`` given) the same expressions lambdified where the code is refused."""
    try:
        # every argument is a float (ModelDerivation converts): x**n may be generated
        return load_numpy_functions(rec["code"], expected_functions(rec),
                                    argument_exponents=True), True
    except GeneratedCodeError:
        if table is None:
            raise
    import sympy as sp

    # d/dx Heaviside(x) = DiracDelta(x): 0 where x != 0, undefined (nan) at the jump, so a
    # model is refused there by the "defined at the equilibrium" check, not by a NameError
    modules = [{"DiracDelta": _dirac_delta}, "numpy"]
    return {name: sp.lambdify(tuple(args), expr, modules=modules, cse=cse)
            for name, (args, expr, cse) in table.items()}, False


def _dirac_delta(x, k=0):
    x = np.asarray(x, dtype=float)
    return np.where(x == 0, np.nan, 0.0)


def lookup(key: str):
    """The checked record under ``key``, or ``None`` (missing, or discarded with a warning)."""
    rec = _cache.load(RECORD, key)
    if rec is None:
        return None
    try:
        check_record(rec)
    except GeneratedCodeError as exc:
        _cache.discard(RECORD, key, str(exc))
        return None
    return rec


# ---------------------------------------------------------------- the derivation
def model_derivation(model, key: str | None, rec: dict | None = None) -> ModelDerivation:
    """The derivation of ``model``: from the record under ``key`` (or ``rec``, already
    looked up) when it is intact, else derived symbolically (and stored under ``key``).

    ``key`` ``None``: not cached (a model built in Python); the functions are generated
    and loaded the same way.
    """
    from ..characteristic_cache import cached_characteristic

    memo: dict = {}

    def lin():
        if "lin" not in memo:
            from .derivation import linearise

            memo["lin"] = linearise(model)
        return memo["lin"]

    if rec is None and key is not None:
        rec = lookup(key)
    d = None
    if rec is not None:
        try:
            d = ModelDerivation(model, rec, _functions(rec, None)[0], lin)
        except GeneratedCodeError as exc:
            _cache.discard(RECORD, key, str(exc))
            model.parse()  # names and defaults from the file, not from the refused record
    if d is None:
        rec, table = model_record(model, lin())
        fns, valid = _functions(rec, table)
        d = ModelDerivation(model, rec, fns, lin)
        d.__dict__["_symbolic"] = lin()
        if valid and key is not None:
            _cache.store(RECORD, key, rec)

    def built():
        if "cf" not in memo:
            from .derivation import characteristic
            from .parse import ModelError

            defaults = dict(model.defaults)
            if d.equilibrium_kind == "numeric":
                try:
                    e0 = d.solve_equilibrium()
                    defaults.update({n: e0[v] for n, v in zip(d.equilibrium_names,
                                                              model.variables)})
                except ModelError:
                    pass  # no equilibrium at the defaults: reported when a point is asked for
            memo["cf"] = characteristic(model, lin(), defaults)
        return memo["cf"]

    d.cache_key = key
    if key is None:
        d.cf, d.cf_curves = built()
        return d
    d.cf = cached_characteristic(CHARACTERISTIC, key, lambda: built()[0])
    d.cf_curves = d.cf if not rec["factor"] else cached_characteristic(
        FACTOR, key, lambda: built()[1])
    return d
