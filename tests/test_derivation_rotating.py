"""Rotating state: Eqs. (8)-(9), linearisation (Eqs. 10-11 of the source), mode families, Eq. (11)/(12) forms,
saddle-node (Eq. 12/13), the double-Hopf reduction c1 = kappa c3, and neutral roots.

Equation numbers: the issues cite the quartic as Eq. (11) and the saddle-node condition as Eq. (12); in the
paper's LaTeX source (numbered in order) they are Eqs. (12) and (13).  The tests name the LaTeX labels too.
"""

import numpy as np
import sympy as sp
from scipy.optimize import brentq

from ddecont.models.swarm import conditions as c
from ddecont.models.swarm import derivation as d
from ddecont.models.swarm.derivation import (A, B, N, Omega, R, a, alpha, beta, i, j, lam, m, t, tau)
from ddecont.models.swarm.states import rotating_state

S, C = sp.sin(Omega * tau), sp.cos(Omega * tau)


def test_state_relations_match_eqs_8_9():
    rel = d.rotating_state_relations(mean_field=False)
    # eq:Rotating1: 0 = m Omega^2 - a (1 - cos Omega tau)
    assert sp.simplify(rel["omega_equation"] + (m * Omega**2 - a * (1 - C))) == 0
    # eq:Rotating2: R = sqrt((alpha - a sin(Omega tau)/Omega)/beta)/|Omega|
    assert sp.simplify(rel["R2"] - (alpha - a * S / Omega) / (beta * Omega**2)) == 0
    # the exact (j != i) and the N >> 1 forms give the same state
    rel_mf = d.rotating_state_relations(mean_field=True)
    assert sp.simplify(rel_mf["R2"] - rel["R2"]) == 0


def _paper_linear():
    """eq:LinRotating1/2 as printed (LHS = a e^{-lam tau}/N sum_j [...]), as NetworkEquations in A, B."""
    Ai, Bi = A(i, t), B(i, t)
    Aj, Bj = A(j, t - tau), B(j, t - tau)
    D = sp.Derivative
    lhs1 = (R * (m * D(Ai, t, 2) - (alpha - 3 * beta * R**2 * Omega**2) * D(Ai, t) + a * C * Ai)
            + Omega * (2 * m * D(Bi, t) + (-alpha + 3 * beta * R**2 * Omega**2) * Bi))
    s1 = R * C * Aj - S * Bj
    lhs2 = ((a * R * S * Ai - 2 * m * R * Omega * D(Ai, t))
            + (m * D(Bi, t, 2) - m * Omega**2 * Bi - (alpha - beta * R**2 * Omega**2) * D(Bi, t) + a * Bi))
    s2 = R * S * Aj + C * Bj
    return [(lhs1, s1), (lhs2, s2)]


def test_linearisation_matches_printed_equations():
    for eq, (lhs, s) in zip(d.rotating_linearization(mean_field=True), _paper_linear()):
        j_part, rest = eq.split_summand((A, B))
        # local side: move the j-independent part of the sum (N times it) to the left
        local = sp.expand(eq.local - eq.pref * eq.N * rest)
        assert sp.simplify(sp.expand(local - lhs.doit())) == 0
        assert sp.simplify(sp.expand(j_part - s)) == 0
        assert sp.simplify(eq.pref - a / N) == 0


def test_nonhomogeneous_quartic_is_eq11_times_denominators():
    q = d.rotating_quartic(eliminate_R=False)
    c_ = alpha - 3 * beta * R**2 * Omega**2
    n1 = 2 * m * Omega * lam - a * S
    d1 = m * lam**2 - lam * c_ + a * C
    n2 = m * lam**2 - m * Omega**2 - lam * (alpha - beta * R**2 * Omega**2) + a
    d2 = Omega * (c_ - 2 * m * lam)
    cleared = sp.expand(n1 * d2 - n2 * d1)  # (n1/d1 - n2/d2) * d1 * d2
    ratio = sp.simplify(sp.Poly(q, lam).LC() / sp.Poly(cleared, lam).LC())
    assert not ratio.has(lam)
    assert sp.expand(q - ratio * cleared) == 0
    assert sp.degree(q, lam) == 4


def test_saddle_node_is_eq12():
    q = d.rotating_quartic(eliminate_R=False)
    c0 = sp.expand(q.subs(lam, 0))
    # c0 / (a cos * Omega (alpha - 3 beta R^2 Omega^2)) = tan - (m Omega^2 - a)/(Omega (alpha - 3 beta R^2 Omega^2))
    c_ = alpha - 3 * beta * R**2 * Omega**2
    assert sp.simplify(c0 / (a * C * Omega * c_) - c.saddle_node_paper()) == 0


def test_c1_is_kappa_times_c3_on_the_state():
    assert sp.simplify(c.c1_over_c3() - (Omega**2 + a / m)) == 0
    # and it is a consequence of Eq. (8): off the state manifold the ratio is not kappa
    P = sp.Poly(d.rotating_quartic(True), lam)
    c4, c3, c2, c1, c0 = P.all_coeffs()
    off = {a: 1.3, tau: 0.7, m: 1.1, alpha: 0.9, Omega: 0.8}  # Eq. (8) violated here
    assert abs(float((c1 - (Omega**2 + a / m) * c3).subs(off))) > 1e-3


def test_double_hopf_condition_is_alpha_omega_minus_2a_sin():
    cond = c.double_hopf_condition()
    assert sp.simplify(cond - (alpha * Omega - 2 * a * S)) == 0


def _state_on(cond_fn, a_val, tau_lo, tau_hi):
    """Solve cond(tau) = 0 along the rotating state at fixed a, m = alpha = beta = 1 (brentq)."""
    def g(tv):
        st = rotating_state(a=a_val, tau=tv)
        return cond_fn(st)
    tv = brentq(g, tau_lo, tau_hi, xtol=1e-14)
    return rotating_state(a=a_val, tau=tv)


def _quartic_roots(st):
    P = sp.Poly(d.rotating_quartic(True), lam)
    vals = {a: st.a, tau: st.tau, m: st.m, alpha: st.alpha, Omega: st.Omega}
    return np.roots([complex(co.subs(vals)) for co in P.all_coeffs()])


def _find_bracket(fn, a_val, taus):
    vals = []
    for tv in taus:
        try:
            vals.append(fn(rotating_state(a=a_val, tau=tv)))
        except Exception:
            vals.append(np.nan)
    for k in range(len(taus) - 1):
        if np.isfinite(vals[k]) and np.isfinite(vals[k + 1]) and vals[k] * vals[k + 1] < 0:
            return taus[k], taus[k + 1]
    return None


def test_double_hopf_points_have_two_imaginary_pairs():
    cond = lambda st: st.alpha * st.Omega - 2 * st.a * np.sin(st.Omega * st.tau)  # noqa: E731
    a_val = 3.5
    br = _find_bracket(cond, a_val, np.linspace(0.8, 3.0, 200))
    assert br is not None
    st = _state_on(cond, a_val, *br)
    roots = _quartic_roots(st)
    assert np.allclose(roots.real, 0, atol=1e-6)
    # and the two frequencies solve m^2 W^2 - c2 W + c0 = 0 (W = w^2)
    W = sp.Symbol("W")
    poly = c.double_hopf_frequency_polynomial().subs(
        {a: st.a, tau: st.tau, m: 1, alpha: 1, Omega: st.Omega})
    Ws = sorted(float(sp.re(x)) for x in sp.Poly(poly, W).nroots())
    assert np.allclose(sorted(np.abs(roots.imag) ** 2)[::2], Ws, rtol=1e-6)


def test_hopf_condition_gives_imaginary_pair_at_sqrt_kappa():
    hc = sp.lambdify((a, tau, m, alpha, Omega), c.hopf_condition())
    found = False
    cond = lambda st: hc(st.a, st.tau, st.m, st.alpha, st.Omega)  # noqa: E731
    # the single-Hopf locus lives at small a near the Appendix region (a ~ 0.1-0.2, tau ~ 3-5)
    for a_val in (0.1, 0.2):
        br = _find_bracket(cond, a_val, np.linspace(np.sqrt(2 / a_val) * 1.0001, 6.0, 600))
        if br is None:
            continue
        st = _state_on(cond, a_val, *br)
        roots = _quartic_roots(st)
        kap = st.Omega**2 + st.a / st.m
        assert np.min(np.abs(roots - 1j * np.sqrt(kap))) < 1e-6
        found = True
    assert found


def test_homogeneous_family_neutral_roots_numerically():
    from ddecont.models.swarm.characteristic import rotating_homogeneous

    h = rotating_homogeneous()
    st = rotating_state(a=2.0, tau=2.2)
    p = dict(a=2.0, tau=2.2, Omega=st.Omega)
    scale = abs(h(1.0 + 0j, **p))
    for z in (0.0, 1j * st.Omega, -1j * st.Omega):
        assert abs(h(z, **p)) < 1e-12 * scale
    assert abs(h(0.5j * st.Omega, **p)) > 1e-6 * scale


def test_homogeneous_family_is_the_mean_field_centre_of_mass_equation():
    """Independent route (by hand, Cartesian): identical agents move with their centre of mass z, which obeys
    m z'' = (alpha - beta |z'|^2) z' + a (z(t - tau) - z).  With z = (R + u + i v) e^{i Omega t} and
    (u, v) = (U, V) e^{lam t}, the real and imaginary parts give a 2x2 matrix whose determinant must be a
    lam-independent multiple of the homogeneous family's function."""
    from ddecont.models.swarm.characteristic import rotating_homogeneous

    mv, al, be, av, tv = 1.3, 0.8, 1.7, 2.0, 2.2
    st = rotating_state(a=av, tau=tv, m=mv, alpha=al, beta=be)
    Om, Rv = st.Omega, st.R
    g0 = al - be * Rv**2 * Om**2
    cs, sn = np.cos(Om * tv), np.sin(Om * tv)

    def det_cart(lm):
        E = np.exp(-lm * tv)
        m11 = mv * (lm**2 - Om**2) - g0 * lm - av * (E * cs - 1)
        m12 = -2 * mv * Om * lm + g0 * Om - av * E * sn
        m21 = 2 * mv * Om * lm - g0 * Om + 2 * be * Om**3 * Rv**2 + av * E * sn
        m22 = mv * (lm**2 - Om**2) - g0 * lm + 2 * be * Om**2 * Rv**2 * lm - av * (E * cs - 1)
        return m11 * m22 - m12 * m21

    h = rotating_homogeneous()
    p = dict(a=av, tau=tv, m=mv, alpha=al, beta=be, Omega=Om)
    rng = np.random.default_rng(5)
    zs = rng.normal(size=6) + 1j * rng.normal(size=6)
    ratios = [det_cart(z) / complex(h(z, **p)) for z in zs]
    assert np.allclose(ratios, ratios[0], rtol=1e-9)
