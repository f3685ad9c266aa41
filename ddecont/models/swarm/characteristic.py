"""The swarm's characteristic functions as :class:`~ddecont.characteristic.CharacteristicFunction`.

Generated from the symbolic derivation (:mod:`.derivation`, :mod:`.conditions`),
never typed in.  Families::

    ring/first-harmonic       Eq. (6) times its denominators (complex coefficients)   neutral: -i sqrt(a/m)
    ring/other-harmonics      lam (m lam^3 + 2 alpha lam^2 + 4 a lam + 4 a alpha/m)   neutral: 0
    rotating/nonhomogeneous   quartic, Eq. (11) times its denominators                 none
    rotating/homogeneous      keeps exp(-lam tau) (centre-of-mass family)              neutral: 0, +-i Omega

Parameters of every function: ``a, tau, m, alpha, beta`` (defaults
``m = alpha = beta = 1``) and, for the rotating state, ``Omega`` (solve Eq. 8
with :func:`~ddecont.models.swarm.states.rotating_state`); ``R`` is
eliminated with Eq. (9), so ``beta`` drops out of the rotating functions and
the ring's (it only sets the length scale).

The symbolic results (also those of :mod:`.finite_n`) and the generated numpy
code of every family are cached on disk (:mod:`ddecont._cache`:
``$DDECONT_CACHE_DIR``, ``$XDG_CACHE_HOME/ddecont`` or ``~/.cache/ddecont``),
keyed by a hash of the derivation's source and the sympy version;
``DDECONT_NO_CACHE=1`` disables the cache.  A warm
:func:`characteristic_function` imports no sympy
(:mod:`ddecont.characteristic_cache`).
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from ... import _cache
from ..._compiled import GeneratedCodeError, check_expression_text
from ...characteristic import CharacteristicFunction, NeutralRoot
from ...characteristic_cache import cached_characteristic

__all__ = ["FAMILIES", "characteristic_function", "symbolic_family", "ring_first_harmonic",
           "ring_other_harmonics", "rotating_nonhomogeneous", "rotating_homogeneous"]

RING_PARAMS = ("a", "tau", "m", "alpha", "beta")
ROTATING_PARAMS = RING_PARAMS + ("Omega",)
DEFAULTS = {"m": 1.0, "alpha": 1.0, "beta": 1.0}

#: (state, family) pairs and their descriptions.
FAMILIES = {
    ("ring", "first-harmonic"): "ring state, first harmonic k = 1 (Eq. 6 times its denominators)",
    ("ring", "other-harmonics"): "ring state, every harmonic k != +-1 (no delayed coupling)",
    ("rotating", "nonhomogeneous"): "rotating state, modes with sum A_j = sum B_j = 0 (Eq. 11)",
    ("rotating", "homogeneous"): "rotating state, homogeneous modes A_j = A, B_j = B (mean field)",
}

_SOURCES = ("derivation.py", "conditions.py", "characteristic.py", "finite_n.py")


@lru_cache(maxsize=None)
def source_key() -> str:
    """Hash of the derivation's sources (this folder's, ``symbolic/``, the core) and sympy's version."""
    here = Path(__file__).parent
    core = here.parent.parent
    paths = [here / n for n in _SOURCES] + sorted((core / "symbolic").glob("*.py")) + \
        [core / n for n in ("characteristic.py", "characteristic_cache.py",
                            "characteristic_dparam.py", "characteristic_split.py",
                            "roots/one_delay.py", "_compiled.py", "_cache.py")]
    return _cache.source_hash(paths, "sympy " + _cache.sympy_version())


def _derive(state: str, family: str) -> dict:
    """Run the derivation for one family; returns sympy objects."""
    import sympy as sp

    from ...characteristic import LAM
    from . import conditions as c
    from . import derivation as d
    from ...symbolic.neutral import neutral_root

    if state == "ring" and family == "first-harmonic":
        f, _ = d.ring_first_harmonic_determinant()
        lead = sp.Poly(sp.expand(f).subs(sp.exp(-LAM * d.tau), 0), LAM).LC()
        f = sp.expand(f * d.m**2 / lead)  # normalise: leading term m^2 lam^4, as in Eq. (6)
        roots = [neutral_root(f, -sp.I * sp.sqrt(d.a / d.m), "translation of the whole swarm")]
        return {"expr": f, "display": f, "neutral": roots}
    if state == "ring" and family == "other-harmonics":
        p, _ = d.ring_other_harmonic_polynomial()
        p = sp.expand(p * d.m / sp.Poly(p, LAM).LC())
        roots = [neutral_root(p, sp.Integer(0),
                              "rotation (k = 0) / continuous family of phase arrangements (k >= 2)")]
        return {"expr": p, "display": p, "neutral": roots}
    if state == "rotating" and family == "nonhomogeneous":
        return {"expr": d.rotating_quartic(True), "display": d.rotating_quartic(False),
                "neutral": []}
    if state == "rotating" and family == "homogeneous":
        h = d.rotating_homogeneous_determinant(True)
        w = _state_witness(d)
        roots = [neutral_root(h, sp.Integer(0), "rotation about the centre of the circle",
                              c.on_state, witness=w),
                 neutral_root(h, sp.I * d.Omega, "translation of the whole swarm", c.on_state,
                              witness=w),
                 neutral_root(h, -sp.I * d.Omega, "translation of the whole swarm", c.on_state,
                              witness=w)]
        return {"expr": h, "display": d.rotating_homogeneous_determinant(False), "neutral": roots}
    raise ValueError(f"unknown family {family!r} for state {state!r}; "
                     f"choose from {sorted(FAMILIES)}")


def _state_witness(d) -> dict:
    """A point on the rotating-state manifold (Eq. 8 to 50 digits): a = 1, tau = 13/5, m = alpha = 1."""
    import mpmath
    import sympy as sp

    with mpmath.workdps(60):
        tau = mpmath.mpf(13) / 5
        x = mpmath.findroot(lambda x: x**2 - tau**2 * (1 - mpmath.cos(x)), 3.5864)  # x = Omega tau
        Om = x / tau
    return {d.a: 1, d.tau: sp.Rational(13, 5), d.m: 1, d.alpha: 1, d.beta: 1,
            d.Omega: sp.Float(str(Om), 55)}


def _plain(expr: sp.Expr) -> sp.Expr:
    """Replace assumption-carrying symbols by plain ones (what parsing the string gives)."""
    import sympy as sp

    return expr.subs({s: sp.Symbol(s.name) for s in expr.free_symbols})


def load_cached(key: str, expressions=()):
    """The record stored under ``key`` in the derivation cache, or ``None``.

    ``expressions``: keys of the record holding expression strings; each is
    pre-checked (:func:`ddecont._compiled.check_expression_text`) against the
    record's ``symbols``, and a record that fails is discarded (warned).
    """
    rec = _cache.load(f"swarm/{key}", source_key())
    if rec is None:
        return None
    try:
        if not isinstance(rec, dict):
            raise GeneratedCodeError("malformed record")
        names = rec.get("symbols")
        if not (isinstance(names, list) and all(isinstance(n, str) and n.isidentifier()
                                                and not n.startswith("_") for n in names)):
            raise GeneratedCodeError("malformed symbol list")
        for k in expressions:
            check_expression_text(rec.get(k), names, max_length=2_000_000)
    except GeneratedCodeError as exc:
        _cache.discard(f"swarm/{key}", source_key(), str(exc))
        return None
    return rec


def store_cached(key: str, record: dict) -> None:
    """Store ``record`` (JSON-able; expressions as ``str``, with their ``symbols``) under ``key``.

    A read-only cache location is not an error: the derivation is simply redone next time.
    """
    _cache.store(f"swarm/{key}", source_key(), record)


def parse_cached(rec: dict, key: str, text: str):
    """A cached expression string as sympy, by the safe grammar parser (``None`` if refused)."""
    import sympy as sp

    from ...symbolic.grammar import ExpressionError, parse_expression_safe

    syms = {n: sp.Symbol(n) for n in rec["symbols"]}
    try:
        return parse_expression_safe(text, syms, where=f"derivation cache entry {key}",
                                     max_length=2_000_000)
    except ExpressionError as exc:
        _cache.discard(f"swarm/{key}", source_key(), str(exc))
        return None


def cached_functions(key: str, expected: dict, build_source) -> dict:
    """Numpy functions ``{name: callable}`` from generated source through the derivation cache.

    ``expected`` maps each function name to its number of arguments;
    ``build_source()`` (sympy, cold path) returns the source
    (:func:`ddecont.symbolic.codegen.numpy_source`).  A cached source that
    fails the AST whitelist (:func:`ddecont._compiled.load_numpy_functions`)
    is discarded with a warning and rebuilt.
    """
    from ..._compiled import load_numpy_functions

    rec = load_cached(key)
    if rec is not None:
        try:
            return load_numpy_functions(rec.get("code"), expected)
        except GeneratedCodeError as exc:
            _cache.discard(f"swarm/{key}", source_key(), str(exc))
    code = build_source()
    fns = load_numpy_functions(code, expected)
    store_cached(key, {"code": code, "symbols": []})
    return fns


def symbol_names(*exprs) -> list[str]:
    return sorted({s.name for e in exprs for s in e.free_symbols})


@lru_cache(maxsize=None)
def symbolic_family(state: str, family: str) -> dict:
    """Symbolic data of a family: ``expr``, ``display`` (with ``R``), ``neutral`` (NeutralRoot list).

    All in plain symbols ``lam, a, tau, m, alpha, beta, Omega, R``.
    """
    if (state, family) not in FAMILIES:
        raise ValueError(f"unknown family {family!r} for state {state!r}; "
                         f"choose from {', '.join('/'.join(k) for k in FAMILIES)}")
    key = f"{state}/{family}"
    rec = load_cached(key, ("expr", "display"))
    if rec is not None:
        out = _symbolic_from_record(rec, key)
        if out is not None:
            return out
    out = _derive(state, family)
    out = {"expr": _plain(out["expr"]), "display": _plain(out["display"]),
           "neutral": [NeutralRoot(_plain(n.value), n.multiplicity, n.reason) for n in out["neutral"]]}
    store_cached(key, {"expr": str(out["expr"]), "display": str(out["display"]),
                       "symbols": symbol_names(out["expr"], out["display"],
                                              *(n.value for n in out["neutral"])),
                       "neutral": [{"value": str(n.value), "multiplicity": n.multiplicity,
                                    "reason": n.reason} for n in out["neutral"]]})
    return out


def _symbolic_from_record(rec: dict, key: str):
    try:
        neutral = rec["neutral"]
        if not isinstance(neutral, list) or not all(
                isinstance(n, dict) and isinstance(n.get("value"), str)
                and type(n.get("multiplicity")) is int and isinstance(n.get("reason"), str)
                for n in neutral):
            raise GeneratedCodeError("malformed neutral roots")
        for n in neutral:
            check_expression_text(n["value"], rec["symbols"])
    except (GeneratedCodeError, KeyError) as exc:
        _cache.discard(f"swarm/{key}", source_key(), str(exc))
        return None
    parts = [parse_cached(rec, key, t) for t in (rec["expr"], rec["display"])]
    values = [parse_cached(rec, key, n["value"]) for n in neutral]
    if any(p is None for p in parts + values):
        return None
    return {"expr": parts[0], "display": parts[1],
            "neutral": [NeutralRoot(v, n["multiplicity"], n["reason"])
                        for v, n in zip(values, neutral)]}


@lru_cache(maxsize=None)
def characteristic_function(state: str, family: str) -> CharacteristicFunction:
    """The numeric :class:`CharacteristicFunction` of one family (see the module table)."""
    if (state, family) not in FAMILIES:
        symbolic_family(state, family)  # raises the message naming the families
    params = RING_PARAMS if state == "ring" else ROTATING_PARAMS

    def build():
        sym = symbolic_family(state, family)
        return CharacteristicFunction(sym["expr"], params, sym["neutral"],
                                      name=f"{state} {family}", defaults=DEFAULTS)

    return cached_characteristic(f"swarm/{state}/{family}/numeric", source_key(), build)


def ring_first_harmonic() -> CharacteristicFunction:
    """Ring state, first harmonic (Eq. 6 times its denominators); neutral root ``-i sqrt(a/m)``."""
    return characteristic_function("ring", "first-harmonic")


def ring_other_harmonics() -> CharacteristicFunction:
    """Ring state, harmonics ``k != +-1``: ``lam (m lam^3 + 2 alpha lam^2 + 4 a lam + 4 a alpha/m)``."""
    return characteristic_function("ring", "other-harmonics")


def rotating_nonhomogeneous() -> CharacteristicFunction:
    """Rotating state, non-homogeneous modes: the quartic of Eq. (11) (parameters include ``Omega``)."""
    return characteristic_function("rotating", "nonhomogeneous")


def rotating_homogeneous() -> CharacteristicFunction:
    """Rotating state, homogeneous modes (keeps the delay); neutral roots ``0, +-i Omega``."""
    return characteristic_function("rotating", "homogeneous")
