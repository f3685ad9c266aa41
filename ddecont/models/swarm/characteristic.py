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

The symbolic results (also those of :mod:`.finite_n`) are cached on disk (``$DDECONT_CACHE_DIR`` or
``~/.cache/ddecont``), keyed by a hash of the derivation's source and the
sympy version; ``DDECONT_NO_CACHE=1`` disables the cache.
"""

from __future__ import annotations

import hashlib
import json
import os
from functools import lru_cache
from pathlib import Path

import sympy as sp

from ...characteristic import LAM, CharacteristicFunction, NeutralRoot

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


def _cache_path() -> Path | None:
    if os.environ.get("DDECONT_NO_CACHE"):
        return None
    here = Path(__file__).parent
    h = hashlib.sha256(sp.__version__.encode())
    for name in _SOURCES:
        h.update((here / name).read_bytes())
    for p in sorted((here.parent.parent / "symbolic").glob("*.py")):
        h.update(p.read_bytes())
    base = Path(os.environ.get("DDECONT_CACHE_DIR", Path.home() / ".cache" / "ddecont"))
    return base / f"swarm-{h.hexdigest()[:16]}.json"


def _derive(state: str, family: str) -> dict:
    """Run the derivation for one family; returns sympy objects."""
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

    with mpmath.workdps(60):
        tau = mpmath.mpf(13) / 5
        x = mpmath.findroot(lambda x: x**2 - tau**2 * (1 - mpmath.cos(x)), 3.5864)  # x = Omega tau
        Om = x / tau
    return {d.a: 1, d.tau: sp.Rational(13, 5), d.m: 1, d.alpha: 1, d.beta: 1,
            d.Omega: sp.Float(str(Om), 55)}


def _plain(expr: sp.Expr) -> sp.Expr:
    """Replace assumption-carrying symbols by plain ones (what ``sympify`` of the string gives)."""
    return expr.subs({s: sp.Symbol(s.name) for s in expr.free_symbols})


def load_cached(key: str):
    """The record stored under ``key`` in the on-disk derivation cache, or ``None``."""
    path = _cache_path()
    if path is None or not path.exists():
        return None
    try:
        return json.loads(path.read_text()).get(key)
    except (OSError, ValueError):
        return None


def store_cached(key: str, record: dict) -> None:
    """Store ``record`` (JSON-able, sympy objects as ``srepr`` strings) under ``key``, atomically.

    A read-only cache location is not an error: the derivation is simply redone next time.
    """
    path = _cache_path()
    if path is None:
        return
    try:
        store = json.loads(path.read_text()) if path.exists() else {}
    except (OSError, ValueError):
        store = {}
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        store[key] = record
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(store))
        tmp.replace(path)
    except OSError:
        pass


@lru_cache(maxsize=None)
def symbolic_family(state: str, family: str) -> dict:
    """Symbolic data of a family: ``expr``, ``display`` (with ``R``), ``neutral`` (NeutralRoot list).

    All in plain symbols ``lam, a, tau, m, alpha, beta, Omega, R``.
    """
    if (state, family) not in FAMILIES:
        raise ValueError(f"unknown family {family!r} for state {state!r}; "
                         f"choose from {', '.join('/'.join(k) for k in FAMILIES)}")
    key = f"{state}/{family}"
    rec = load_cached(key)
    if rec is not None:
        return {"expr": sp.sympify(rec["expr"]), "display": sp.sympify(rec["display"]),
                "neutral": [NeutralRoot(sp.sympify(n["value"]), n["multiplicity"], n["reason"])
                            for n in rec["neutral"]]}
    out = _derive(state, family)
    out = {"expr": _plain(out["expr"]), "display": _plain(out["display"]),
           "neutral": [NeutralRoot(_plain(n.value), n.multiplicity, n.reason) for n in out["neutral"]]}
    store_cached(key, {"expr": sp.srepr(out["expr"]), "display": sp.srepr(out["display"]),
                       "neutral": [{"value": sp.srepr(n.value), "multiplicity": n.multiplicity,
                                    "reason": n.reason} for n in out["neutral"]]})
    return out


@lru_cache(maxsize=None)
def characteristic_function(state: str, family: str) -> CharacteristicFunction:
    """The numeric :class:`CharacteristicFunction` of one family (see the module table)."""
    sym = symbolic_family(state, family)
    params = RING_PARAMS if state == "ring" else ROTATING_PARAMS
    return CharacteristicFunction(sym["expr"], params, sym["neutral"],
                                  name=f"{state} {family}", defaults=DEFAULTS)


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
