"""Finite-N theory: characteristic functions of the exact Eq. (1) (``a/(N-1) sum_{j != i}``).

The paper's functions are the ``N >> 1`` limit.  Keeping the exact coupling,
agent ``i`` does not feel its own delayed position.  For the rotating state
(all summands equal on the state):

* the state (Eqs. 8-9) and the homogeneous family are unchanged;
* the non-homogeneous family gains the self-term
  ``-a/(N-1) e^{-lam tau} (delayed coupling of agent i)``, so the quartic of
  Eq. (11) becomes a quasi-polynomial that tends to it as ``N -> oo``
  (the difference is ``O(1/N)``; checked in the tests).

Derived from :func:`~ddecont.models.swarm.derivation.rotating_family_matrix`
with ``mean_field=False``, not typed in.  The ring's finite-N theory (whose
state itself shifts: ``m W^2 = a (1 + cos(W tau)/(N-1))``) is not built yet.
"""

from __future__ import annotations

from functools import lru_cache

import sympy as sp

from ...characteristic import CharacteristicFunction
from . import derivation as d
from .derivation import R, lam, tau

__all__ = ["rotating_nonhomogeneous_finite_n", "ring_first_harmonic_finite_n", "ring_finite_n_relations",
           "ring_state_finite_n"]

_E = sp.Symbol("E_delay")


def _cached(key: str, build) -> sp.Expr:
    """``build()`` in plain symbols, through the on-disk derivation cache of :mod:`.characteristic`."""
    from .characteristic import symbol_names, load_cached, parse_cached, store_cached

    rec = load_cached(key, ("expr",))
    if rec is not None:
        expr = parse_cached(rec, key, rec["expr"])
        if expr is not None:
            return expr
    expr = build()
    expr = expr.subs({s: sp.Symbol(s.name) for s in expr.free_symbols})
    store_cached(key, {"expr": str(expr), "symbols": symbol_names(expr)})
    return expr


def _to_E(expr: sp.Expr) -> sp.Expr:
    """Write every ``exp(c lam + rest)`` as ``exp(rest) * E**(-c/tau)`` with ``E = exp(-lam tau)``."""
    def repl(arg):
        arg = sp.expand(arg)
        c = arg.coeff(lam)
        return sp.exp(sp.expand(arg - c * lam)) * _E ** sp.simplify(-c / tau)
    return expr.replace(sp.exp, repl)


def _quasi_polynomial_det(M: sp.Matrix) -> dict:
    """``det M`` of a 2x2 matrix of polynomials in ``lam`` and ``exp(-lam tau)``: ``{k: c_k(lam)}``.

    ``det M = sum_k c_k(lam) exp(-k lam tau)``; exponentials are handled as
    powers of a placeholder ``E`` so that sympy never forms ``1/exp(...)``.
    """
    Q = M.applyfunc(_entry_in_E)
    det = sp.expand(Q[0, 0] * Q[1, 1] - Q[0, 1] * Q[1, 0])
    poly = sp.Poly(det, _E)  # raises if negative powers (advanced terms) remain
    return {k: sp.expand(c) for (k,), c in poly.terms()}


def _entry_in_E(e: sp.Expr) -> sp.Expr:
    """One matrix entry as ``polynomial in (lam, E) / c`` with ``c`` free of ``lam`` and ``E``."""
    num, den = sp.fraction(sp.together(e))
    num, den = sp.expand(_to_E(num)), sp.factor(_to_E(den))
    k = den.as_powers_dict().get(_E, 0)
    c = sp.simplify(den / _E**k)
    if c.has(lam) or c.has(_E):
        raise RuntimeError(f"entry has a lam-dependent denominator: {den}")
    return sp.expand(num * _E**(-k)) / c


@lru_cache(maxsize=None)
def _rotating_finite_n_expr() -> sp.Expr:
    terms = _quasi_polynomial_det(d.rotating_family_matrix("nonhomogeneous", mean_field=False))
    # det / R depends on R only through R^2: eliminate it with Eq. (9)
    terms = {k: sp.expand(sp.expand(c / R).subs(R, sp.sqrt(d.R2_FROM_STATE))) for k, c in terms.items()}
    # clear the lam-free denominators (powers of N - 1): sympy would otherwise fold exp(-k lam tau)
    # into expanded denominators
    fr = {k: sp.fraction(sp.together(c)) for k, c in terms.items()}
    D = sp.lcm_list([den for _, den in fr.values()])
    terms = {k: sp.expand(sp.cancel(num * D / den)) for k, (num, den) in fr.items()}
    return sum(c * sp.exp(-k * lam * tau) for k, c in terms.items())


@lru_cache(maxsize=None)
def rotating_nonhomogeneous_finite_n() -> CharacteristicFunction:
    """Non-homogeneous rotating modes of the exact N-agent equations.

    Parameters ``a, tau, m, alpha, beta, Omega, N`` (``Omega`` from Eq. 8 as
    for ``N >> 1``).  Normalised up to a ``lam``-free factor only (its leading
    coefficient is a polynomial in ``N`` and ``Omega``; denominators cleared).
    """
    expr = _cached("finite-n/rotating/nonhomogeneous", _rotating_finite_n_expr)
    return CharacteristicFunction(expr, ("a", "tau", "m", "alpha", "beta", "Omega", "N"),
                                  name="rotating nonhomogeneous (finite N)", real_coefficients=True,
                                  defaults={"m": 1.0, "alpha": 1.0, "beta": 1.0})


# ------------------------------------------------------------------------------------ the ring
W = sp.Symbol("W", positive=True)
rho = sp.Symbol("rho", positive=True)


@lru_cache(maxsize=None)
def _ring_exact():
    """Zeroth- and first-order exact (``j != i``) equations about a uniform ring of radius rho, speed W."""
    from ...symbolic.linearize import EPS, linearize
    from ...symbolic.network import NetworkEquation
    from .derivation import A, B, N, i, j, phi, r, theta_i, theta_j

    theta = {i: theta_i, j: theta_j}
    sol = {r: lambda ag, s: rho + EPS * B(ag, s),
           phi: lambda ag, s: theta[ag] + W * s + EPS * A(ag, s)}
    res, lin = [], []
    for eq in d.polar_form(mean_field=False):
        parts = [linearize(e, sol) for e in (eq.local, eq.summand, eq.self_term)]
        zeroth = NetworkEquation(parts[0][0], parts[1][0], parts[2][0], eq.pref, i, j, N)
        res.append(d.evaluate_sum(zeroth, theta_of=theta_j))
        lin.append(NetworkEquation(*(sp.expand(p[1]) for p in parts), eq.pref, i, j, N))
    return res, lin


@lru_cache(maxsize=None)
def ring_finite_n_relations() -> dict:
    """The exact ring's state relations, derived from the zeroth order (N >= 3).

    Returns ``{"W_equation": ..., "beta_rho2": ...}``: ``W_equation = 0`` is
    ``m W^2 = a (1 + cos(W tau)/(N-1))`` and ``beta rho^2 = beta_rho2`` is
    ``(alpha + a sin(W tau)/((N-1) W)) / W^2``.
    """
    from .derivation import N

    (tang, rad), _ = _ring_exact()
    br2 = sp.Symbol("br2", positive=True)
    sol = sp.solve(sp.expand(tang * (N - 1) / rho).subs(rho, sp.sqrt(br2 / d.beta)), br2)
    return {"W_equation": sp.expand(-rad / rho), "beta_rho2": sp.simplify(sol[0])}


@lru_cache(maxsize=None)
def _ring_first_harmonic_terms() -> dict:
    from ...symbolic.fourier import reduce_phase_sum
    from .derivation import A, Ahat, B, Bhat, N, i, j, t, theta_i, theta_j

    theta = {i: theta_i, j: theta_j}
    modes = {F: (lambda amp: (lambda ag, s: amp * sp.exp(lam * s - sp.I * theta[ag])))(amp)
             for F, amp in ((A, Ahat), (B, Bhat))}
    _, lin = _ring_exact()
    rows = []
    for eq in lin:
        eqm = eq.map(lambda e: sp.expand(e.replace(A, modes[A]).replace(B, modes[B]).doit()))
        csum = reduce_phase_sum(eqm.summand, theta_j, N)
        # every term carries the factor exp(lam t - i theta_i): dividing it out is evaluating at 0
        resid = sp.expand((eqm.local - eqm.pref * (csum - eqm.self_term)).subs({t: 0, theta_i: 0}))
        rows.append([resid.coeff(Ahat), resid.coeff(Bhat)])
    terms = _quasi_polynomial_det(sp.Matrix(rows))
    # column A carries a factor rho: det / rho depends on beta rho^2 only -> eliminate it
    br2 = ring_finite_n_relations()["beta_rho2"]
    terms = {k: sp.expand(sp.expand(c / rho).subs(rho, sp.sqrt(br2 / d.beta))) for k, c in terms.items()}
    fr = {k: sp.fraction(sp.together(c)) for k, c in terms.items()}
    D = sp.lcm_list([den for _, den in fr.values()])
    return {k: sp.expand(sp.cancel(num * D / den)) for k, (num, den) in fr.items()}


@lru_cache(maxsize=None)
def ring_first_harmonic_finite_n() -> CharacteristicFunction:
    """First harmonic (``A_j ~ exp(lam t - i theta_j)``) of the exact N-agent ring.

    Parameters ``a, tau, m, alpha, beta, N, W`` with ``W`` from
    :func:`ring_state_finite_n`; ``lam`` in the frame rotating with ``W``;
    normalised up to a ``lam``-free factor.  The translation root is
    ``lam = -i W`` (divided out).
    """
    from ...characteristic import NeutralRoot

    def build():
        return sum(c * sp.exp(-k * lam * tau) for k, c in _ring_first_harmonic_terms().items())

    expr = _cached("finite-n/ring/first-harmonic", build)
    return CharacteristicFunction(expr, ("a", "tau", "m", "alpha", "beta", "N", "W"),
                                  [NeutralRoot(-sp.I * sp.Symbol("W"), 1, "translation of the whole swarm")],
                                  name="ring first-harmonic (finite N)", real_coefficients=False,
                                  defaults={"m": 1.0, "alpha": 1.0, "beta": 1.0})


def ring_state_finite_n(*, a, tau, N, m=1.0, alpha=1.0, beta=1.0) -> dict:
    """Angular velocity ``W`` and radius ``rho`` of the exact N-agent ring (all co-rotating).

    Solves ``m W^2 = a (1 + cos(W tau)/(N-1))`` for the root in
    ``[sqrt(a (1 - 1/(N-1))/m), sqrt(a (1 + 1/(N-1))/m)]`` (it tends to Eq. 7's
    ``sqrt(a/m)``) and ``beta rho^2 W^2 = alpha + a sin(W tau)/((N-1) W)``.
    """
    import math

    from scipy.optimize import brentq

    from ..._validation import check_params

    p = check_params(a=a, tau=tau, m=m, alpha=alpha, beta=beta)
    if int(N) != N or N < 3:
        raise ValueError(f"parameter 'N' must be an integer >= 3, got {N!r}")
    a_, tau_, m_ = p["a"], p["tau"], p["m"]

    def g(w):
        return m_ * w**2 - a_ * (1 + math.cos(w * tau_) / (N - 1))

    lo = math.sqrt(a_ * (1 - 1 / (N - 1)) / m_) * (1 - 1e-12)
    hi = math.sqrt(a_ * (1 + 1 / (N - 1)) / m_) * (1 + 1e-12)
    Wv = brentq(g, lo, hi, xtol=1e-15, rtol=1e-15)
    br2w2 = p["alpha"] + a_ * math.sin(Wv * tau_) / ((N - 1) * Wv)
    if br2w2 <= 0:
        raise ValueError("no finite-N ring here: beta rho^2 W^2 <= 0")
    return {"W": Wv, "rho": math.sqrt(br2w2 / p["beta"]) / Wv}
