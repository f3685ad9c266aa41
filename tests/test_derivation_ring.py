"""Ring state: Eq. (7), Eqs. (4)-(5), Fourier reduction, Eq. (6), other harmonics."""

import numpy as np
import pytest
import sympy as sp

from ddecont.models.swarm import derivation as d
from ddecont.models.swarm.derivation import (A, B, N, a, alpha, beta, i, j, lam, m, t, tau,
                                             theta_i, theta_j)
from ddecont.symbolic.fourier import geometric_sum_proof, reduce_phase_sum
from ddecont.symbolic.network import NetworkEquation
from ddecont.symbolic.routh import prove_hurwitz_stable

rho = sp.sqrt(m * alpha / (beta * a))
w = sp.sqrt(a / m)


def _effective(eq: NetworkEquation):
    """(local - pref * sum of the j-independent part, j-part of the summand)."""
    j_part, rest = eq.split_summand((A, B))
    local = sp.simplify(eq.local - eq.pref * reduce_phase_sum(rest, theta_j, eq.N))
    return sp.expand(local), sp.expand(j_part)


def _paper_eqs_4_5():
    Ai, Bi = A(i, t), B(i, t)
    Aj, Bj = A(j, t - tau), B(j, t - tau)
    ang = theta_j - theta_i - w * tau
    lhs4 = rho * (m * Ai.diff(t, 2) + 2 * alpha * Ai.diff(t)) + 2 * w * (m * Bi.diff(t) + alpha * Bi)
    s4 = Bj * sp.sin(ang) + (Aj - Ai) * rho * sp.cos(ang)
    lhs5 = m * Bi.diff(t, 2) - 2 * m * sp.sqrt(alpha / beta) * Ai.diff(t)
    s5 = Bj * sp.cos(ang) - (Aj - Ai) * rho * sp.sin(ang)
    return [NetworkEquation(lhs, s, sp.Integer(0), a / N, i, j, N) for lhs, s in ((lhs4, s4), (lhs5, s5))]


def test_eq7_solves_the_mean_field_equations():
    assert d.ring_linearization()["residual0"] == [0, 0]


def test_linearisation_matches_eqs_4_5():
    for derived, paper in zip(d.ring_linearization()["equations"], _paper_eqs_4_5()):
        loc_d, jp_d = _effective(derived)
        loc_p, jp_p = _effective(paper)
        assert sp.simplify(loc_d - loc_p) == 0
        assert sp.simplify(sp.expand_trig(jp_d - jp_p)) == 0
        assert sp.simplify(derived.pref - paper.pref) == 0


def test_root_of_unity_orthogonality_by_geometric_series():
    jj = sp.Symbol("jj", integer=True, positive=True)
    q = sp.Symbol("q", integer=True)
    s = geometric_sum_proof(q, N, jj)
    # for integer q not a multiple of N the closed form's numerator 1 - exp(2 pi i q) vanishes
    for qv, Nv in ((1, 5), (3, 7), (-2, 9)):
        assert sp.simplify(s.subs({q: qv, N: Nv})) == 0
    assert sp.simplify(s.subs({q: 0})) == N


def test_only_first_harmonic_reaches_delayed_coupling():
    _, coupling_k = d.ring_harmonic_matrix(d.k)  # any k != +-1 (mod N)
    M1, coupling_1 = d.ring_harmonic_matrix(1)
    # for k != +-1 the delayed sums vanish: what is left has no exp(-lam tau)
    for c in coupling_k:
        assert not c.has(sp.exp(-lam * tau)) and not sp.expand(c).has(tau)
    for c in coupling_1:
        assert sp.expand(c).has(tau)
    # k = -1 also reaches it (it is the complex conjugate of k = 1)
    _, coupling_m1 = d.ring_harmonic_matrix(-1)
    assert any(sp.expand(c).has(tau) for c in coupling_m1)


def _paper_eq6_parts():
    E = sp.exp(-tau * (lam + sp.I * w))
    n1 = m * lam**2 + 2 * alpha * lam - a / 2 * E
    d1 = 2 * m * w * lam - a / (2 * sp.I) * E
    n2 = 2 * w * (m * lam + alpha) - a / (2 * sp.I) * E
    d2 = m * lam**2 - a / 2 * E
    return n1, d1, n2, d2


def test_first_harmonic_is_eq6_times_denominators():
    f, content = d.ring_first_harmonic_determinant()
    n1, d1, n2, d2 = _paper_eq6_parts()
    eq6 = n1 / d1 + n2 / d2
    # Eq. (6) times its denominators d1*d2: n1*d2 + n2*d1
    cleared = sp.expand(n1 * d2 + n2 * d1, power_exp=True)
    # the lam-free factor: ratio of the lam^4 coefficients of the undelayed parts
    lc = [sp.Poly(sp.expand(e).subs(sp.exp(-lam * tau), 0), lam).LC() for e in (f, cleared)]
    ratio = sp.simplify(lc[0] / lc[1])
    assert not ratio.has(lam) and ratio != 0
    assert sp.expand(f - ratio * cleared, power_exp=True) == 0
    # and numerically at random complex lam and parameters
    rng = np.random.default_rng(0)
    fnum = sp.lambdify((lam, a, tau, m, alpha, beta), f / ratio)
    pnum = sp.lambdify((lam, a, tau, m, alpha, beta), eq6 * d1 * d2)
    for _ in range(5):
        z = complex(*rng.normal(size=2))
        p = rng.uniform(0.5, 3, size=5)
        assert np.isclose(fnum(z, *p), pnum(z, *p), rtol=1e-11)


def test_minus_first_harmonic_is_the_conjugate():
    M1, _ = d.ring_harmonic_matrix(1)
    Mm1, _ = d.ring_harmonic_matrix(-1)
    f1 = sp.lambdify((lam, a, tau, m, alpha, beta), M1.det())
    fm1 = sp.lambdify((lam, a, tau, m, alpha, beta), Mm1.det())
    z = 0.3 + 0.7j
    p = (2.0, 1.3, 1.1, 0.9, 1.2)
    assert np.isclose(fm1(z, *p), np.conj(f1(np.conj(z), *p)), rtol=1e-12)


def test_other_harmonics_polynomial_and_routh_hurwitz():
    poly, _ = d.ring_other_harmonic_polynomial()
    # independent hand derivation: lam (m lam^3 + 2 alpha lam^2 + 4 a lam + 4 a alpha/m)
    expected = lam * (m * lam**3 + 2 * alpha * lam**2 + 4 * a * lam + 4 * a * alpha / m)
    ratio = sp.simplify(poly / expected)
    assert not ratio.has(lam)
    # lam = 0 is always a root; the cubic cofactor is Hurwitz for every positive parameter
    assert sp.expand(poly).subs(lam, 0) == 0
    cubic = sp.cancel(poly / lam)
    proof = prove_hurwitz_stable(cubic, lam)
    assert proof["proved"], proof
    # cross-check numerically: random positive parameters, numpy roots in Re < 0
    rng = np.random.default_rng(3)
    cub = sp.Poly(cubic, lam)
    for _ in range(20):
        vals = dict(zip((a, m, alpha, beta), rng.uniform(0.01, 50, size=4)))
        roots = np.roots([float(c.subs(vals)) for c in cub.all_coeffs()])
        assert np.all(roots.real < 0)


def test_translation_root_of_first_harmonic():
    f, _ = d.ring_first_harmonic_determinant()
    assert sp.simplify(f.subs(lam, -sp.I * w)) == 0


@pytest.mark.parametrize("wrong", [sp.I * w, 0])
def test_other_imaginary_points_are_not_identically_roots(wrong):
    f, _ = d.ring_first_harmonic_determinant()
    val = sp.N(f.subs(lam, wrong).subs({a: 2, tau: 1, m: 1, alpha: 1, beta: 1}))
    assert abs(complex(val)) > 1e-3
