"""ddecont.models.swarm.stability: checked against independent references.

References used here, none of them the code under test:
* Eq. (6) and Eq. (11) typed in from the paper (numpy / mpmath), Eq. (8)
  solved here with brentq, R from Eq. (9);
* the homogeneous family's 2x2 determinant typed in from Eq. (10) with
  ``A_j = A, B_j = B``;
* dense Newton-from-grid root searches, numpy.roots, closed-form polynomials,
  the Routh-Hurwitz conditions of ``conditions.rotating_hurwitz_conditions``;
* the scaling symmetry and the mirror symmetry derived in the comments.
"""

import math

import mpmath
import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

from ddecont.characteristic import CharacteristicFunction, NeutralRoot
from ddecont.errors import StateDoesNotExist
from ddecont.models.swarm import conditions
from ddecont.models.swarm.characteristic import (ring_other_harmonics, rotating_homogeneous,
                                                 rotating_nonhomogeneous)
from ddecont.models.swarm.stability import (StabilityMap, StabilityResult,
                                            polynomial_unstable_counts, stability, stability_map)
from ddecont.roots import count_unstable


# ----------------------------------------------------------------- independent references
def eq6(lam, a, tau, m=1.0, alpha=1.0, lib=np):
    """Eq. (6) times both denominators, as printed in the paper."""
    w = lib.sqrt(a / m)
    E = lib.exp(-tau * (lam + 1j * w))
    return ((m * lam**2 + 2 * alpha * lam - a / 2 * E) * (m * lam**2 - a / 2 * E)
            + (2 * w * (m * lam + alpha) - a / 2j * E) * (2 * m * w * lam - a / 2j * E))


def eq6_ratio_mp(lam, a, tau, m=1, alpha=1):
    """Eq. (6) exactly as printed (sum of two ratios), in mpmath."""
    w = mpmath.sqrt(mpmath.mpf(a) / m)
    E = mpmath.exp(-tau * (lam + 1j * w))
    return ((m * lam**2 + 2 * alpha * lam - a / 2 * E) / (2 * m * w * lam - a / (2j) * E)
            + (2 * w * (m * lam + alpha) - a / (2j) * E) / (m * lam**2 - a / 2 * E))


def omega_eq8(a, tau, m=1.0, branch=0):
    """Largest root of m W^2 = a (1 - cos W tau) with W tau in (2 pi n, 2 pi (n+1))."""
    g = lambda W: m * W**2 - a * (1 - math.cos(W * tau))  # noqa: E731
    lo, hi = 2 * math.pi * branch / tau, 2 * math.pi * (branch + 1) / tau
    xs = np.linspace(lo + 1e-9, hi - 1e-9, 4001)
    vals = [g(x) for x in xs]
    roots = [brentq(g, xs[i], xs[i + 1], xtol=1e-15) for i in range(len(xs) - 1)
             if vals[i] * vals[i + 1] < 0]
    return max(roots)


def eq11_poly(a, tau, m=1.0, alpha=1.0, beta=1.0, Omega=None):
    """Eq. (11) times its denominators as a numpy polynomial (R from Eq. 9)."""
    W = Omega
    bR2 = (alpha - a * math.sin(W * tau) / W) / W**2  # beta R^2
    P = np.polynomial.Polynomial
    lam = P([0, 1])
    n1 = 2 * m * W * lam - a * math.sin(W * tau)
    d1 = m * lam**2 - lam * (alpha - 3 * bR2 * W**2) + a * math.cos(W * tau)
    n2 = m * lam**2 - m * W**2 - lam * (alpha - bR2 * W**2) + a
    d2 = W * (alpha - 3 * bR2 * W**2 - 2 * m * lam)
    return n1 * d2 - n2 * d1


def homogeneous_det(lam, a, tau, Omega, m=1.0, alpha=1.0, beta=1.0):
    """Eq. (10) with A_j = A, B_j = B (sums -> A, B), determinant of the 2x2 system / R."""
    W, E = Omega, np.exp(-lam * tau)
    bR2 = (alpha - a * np.sin(W * tau) / W) / W**2
    c, s = np.cos(W * tau), np.sin(W * tau)
    m11 = m * lam**2 - lam * (alpha - 3 * bR2 * W**2) + a * c - a * E * c   # times R
    m12 = W * (2 * m * lam - alpha + 3 * bR2 * W**2) + a * E * s
    m21 = a * s - 2 * m * W * lam - a * E * s                              # times R
    m22 = m * lam**2 - m * W**2 - lam * (alpha - bR2 * W**2) + a - a * E * c
    return m11 * m22 - m12 * m21


def newton_grid(f, df, re, im, n=48, iters=80):
    """Distinct roots reached by Newton's method from an n x n grid of starts."""
    X, Y = np.meshgrid(np.linspace(*re, n), np.linspace(*im, n))
    z = (X + 1j * Y).ravel()
    with np.errstate(all="ignore"):
        for _ in range(iters):
            z = z - f(z) / df(z)
        ok = np.isfinite(z) & (np.abs(f(z)) < 1e-9 * (1 + np.abs(z)) ** 4)
    out = []
    for r in z[ok]:
        if all(abs(r - q) > 1e-7 for q in out):
            out.append(r)
    return np.array(out)


def num_d(f, h=1e-7):
    return lambda z: (f(z + h) - f(z - h)) / (2 * h)


# ----------------------------------------------------------------------------- ring
@pytest.mark.parametrize("a,tau", [(3.243, 1.5), (3.243, 1.6), (1.0, 3.0), (4.0, 0.8),
                                   (2.0, 4.0)])
def test_ring_count_matches_newton_search_of_paper_eq6(a, tau):
    res = stability("ring", a=a, tau=tau)
    f = lambda z: eq6(z, a, tau)  # noqa: E731
    roots = newton_grid(f, num_d(f), (-0.6, 6.0), (-8.0, 8.0))
    neutral = -1j * math.sqrt(a)
    roots = roots[np.abs(roots - neutral) > 1e-6]
    assert res.unstable == int(np.sum(roots.real > 1e-9))
    assert res.families["first-harmonic"].unstable == res.unstable
    # the rightmost non-neutral root is the rightmost one Newton found
    best = roots[np.argmax(roots.real)]
    assert abs(best - res.rightmost) < 1e-7
    assert res.stable == (res.unstable == 0)


def test_ring_paper_points():
    assert stability("ring", a=3.243, tau=1.5).stable
    r = stability("ring", a=3.243, tau=1.6)
    assert not r.stable and r.unstable == 1 and r.rightmost.real > 0


@pytest.mark.parametrize("a,tau", [(3.243, 1.6), (2.0, 4.0)])
def test_ring_rightmost_is_root_of_eq6_at_high_precision(a, tau):
    z = stability("ring", a=a, tau=tau).rightmost
    with mpmath.workdps(40):
        zp = mpmath.findroot(lambda x: eq6_ratio_mp(x, mpmath.mpf(a), mpmath.mpf(tau)),
                             mpmath.mpc(z))
        assert abs(eq6_ratio_mp(zp, mpmath.mpf(a), mpmath.mpf(tau))) < mpmath.mpf(10) ** -30
    assert abs(complex(zp) - z) < 1e-10


def test_ring_other_harmonics_stable_numerically_and_reported_as_proved():
    res = stability("ring", a=2.0, tau=1.0)
    fam = res.families["other-harmonics"]
    assert fam.status == "proved" and fam.unstable == 0 and "Routh-Hurwitz" in fam.method
    # rightmost of the cubic cofactor vs numpy.roots of m l^3 + 2 alpha l^2 + 4 a l + 4 a alpha/m
    r = np.roots([1, 2, 8, 8])
    assert abs(fam.rightmost - r[np.argmax(r.real + 1e-9 * r.imag)]) < 1e-10
    rng = np.random.default_rng(5)
    cf = ring_other_harmonics()
    for a, tau, m, al in rng.uniform(0.1, 5, size=(5, 4)):
        assert count_unstable(cf, a=a, tau=tau, m=m, alpha=al).count == 0


def test_ring_mirror_counter_rotating_ring_same_count():
    # the counter-rotating ring's first harmonic is conj(f(conj lam)): Eq. (6) with i -> -i
    s = ("(m*lam**2+2*alpha*lam - a/2*E)*(m*lam**2 - a/2*E) + "
         "(2*w*(m*lam+alpha) + a/(2*I)*E)*(2*m*w*lam + a/(2*I)*E)")
    s = s.replace("E", "exp(-tau*(lam - I*w))").replace("w", "sqrt(a/m)")
    cf = CharacteristicFunction.from_string(
        s, ["a", "tau", "m", "alpha", "beta"], defaults={"m": 1, "alpha": 1, "beta": 1},
        neutral_roots=[NeutralRoot(sp.sympify("I*sqrt(a/m)"), 1, "translation")])
    for a, tau in [(3.243, 1.6), (1.0, 3.0), (2.0, 4.0)]:
        assert count_unstable(cf, a=a, tau=tau).count == stability("ring", a=a, tau=tau).unstable


# ------------------------------------------------------------------------- rotating
ROT_POINTS = [(3.5, 1.059), (3.5, 2.0), (1.0, 4.0), (2.0, 1.3), (5.0, 0.85), (0.5, 6.0)]


@pytest.mark.parametrize("a,tau", ROT_POINTS)
def test_rotating_quartic_count_vs_numpy_roots_of_paper_eq11(a, tau):
    res = stability("rotating", a=a, tau=tau)
    W = omega_eq8(a, tau)
    assert abs(res.Omega - W) < 1e-10
    R2 = (1 - a * math.sin(W * tau) / W) / W**2
    assert abs(res.R - math.sqrt(R2)) < 1e-10
    r = eq11_poly(a, tau, Omega=W).roots()
    fam = res.families["nonhomogeneous"]
    assert fam.unstable == int(np.sum(r.real > 0))
    assert abs(fam.rightmost.real - r.real.max()) < 1e-9
    assert abs(eq11_poly(a, tau, Omega=W)(fam.rightmost)) < 1e-9


def test_rotating_quartic_against_routh_hurwitz_conditions():
    conds = conditions.rotating_hurwitz_conditions()
    syms = [sp.Symbol(n) for n in ("a", "tau", "m", "alpha", "Omega")]
    fns = [sp.lambdify(syms, sp.sympify(str(e)), "math") for e in conds.values()]
    rng = np.random.default_rng(11)
    seen = set()
    for _ in range(40):
        a, tau = rng.uniform(0.3, 6), rng.uniform(0.5, 5)
        try:
            res = stability_map("rotating", [a], [tau])
        except StateDoesNotExist:
            continue
        if res.status[0, 0] == "absent":
            continue
        W = res.Omega[0, 0]
        hurwitz = all(fn(a, tau, 1.0, 1.0, W) > 0 for fn in fns)
        q = res.families["nonhomogeneous"][0, 0]
        assert hurwitz == (q == 0)
        seen.add(hurwitz)
    assert seen == {True, False}


@pytest.mark.parametrize("a,tau", [(3.5, 2.0), (1.0, 4.0), (3.5, 1.059)])
def test_homogeneous_family_vs_newton_search_and_neutral_roots_excluded(a, tau):
    res = stability("rotating", a=a, tau=tau)
    W = res.Omega
    f = lambda z: homogeneous_det(z, a, tau, W)  # noqa: E731
    # the symmetry roots 0, +-i Omega are roots of the typed-in determinant
    for n in (0, 1j * W, -1j * W):
        assert abs(f(np.array([n]))[0]) < 1e-10
    roots = newton_grid(f, num_d(f), (-1.0, 6.0), (-9.0, 9.0), n=56)
    keep = np.all([np.abs(roots - n) > 1e-6 for n in (0, 1j * W, -1j * W)], axis=0)
    roots = roots[keep]
    fam = res.families["homogeneous"]
    assert fam.unstable == int(np.sum(roots.real > 1e-9))
    best = roots[np.argmax(roots.real + 1e-9 * roots.imag)]
    assert abs(fam.rightmost.real - best.real) < 1e-7 and abs(abs(fam.rightmost.imag) - abs(best.imag)) < 1e-7
    assert min(abs(fam.rightmost - n) for n in (0, 1j * W, -1j * W)) > 1e-3
    assert fam.rightmost.real < 0  # the neutral roots (Re = 0) are not the rightmost
    assert res.unstable == fam.unstable + res.families["nonhomogeneous"].unstable


def test_rotating_marginal_on_double_hopf_locus():
    # c3 = 0 <=> alpha Omega = 2 a sin(Omega tau); Omega (Eq. 8) does not involve alpha
    a, tau = 3.5, 1.059
    W = omega_eq8(a, tau)
    alpha = 2 * a * math.sin(W * tau) / W
    res = stability("rotating", a=a, tau=tau, alpha=alpha)
    fam = res.families["nonhomogeneous"]
    assert fam.status == "on-axis" and len(fam.on_axis) == 4
    # the quartic is even there: m^2 w^4 - c2 w^2 + c0 = 0 gives the two frequencies
    p = eq11_poly(a, tau, alpha=alpha, Omega=W).coef
    w2 = np.roots([p[4], -p[2], p[0]])
    assert np.allclose(sorted(np.abs([z.imag for z in fam.on_axis])),
                       sorted(np.repeat(np.sqrt(w2.real), 2)), atol=1e-8)
    assert res.families["homogeneous"].unstable == 0 == res.unstable
    assert res.marginal and not res.stable
    assert "marginal" in res.reason


def test_rotating_branch_selection_and_mirror():
    a, tau = 5.0, 4.0
    r1 = stability("rotating", a=a, tau=tau, branch=1)
    assert 2 * math.pi < r1.Omega * tau < 4 * math.pi
    assert abs(r1.Omega - omega_eq8(a, tau, branch=1)) < 1e-10
    r = eq11_poly(a, tau, Omega=r1.Omega).roots()
    assert r1.families["nonhomogeneous"].unstable == int(np.sum(r.real > 0))
    r0 = stability("rotating", a=a, tau=tau)
    assert 0 < r0.Omega * tau < 2 * math.pi
    # mirror Omega -> -Omega: both functions are even in Omega, counts equal
    Om = sp.Symbol("Omega")
    for cf in (rotating_nonhomogeneous(), rotating_homogeneous()):
        assert sp.simplify(cf.expr - cf.expr.subs(Om, -Om)) == 0
        cf_count = count_unstable(cf, a=a, tau=tau, Omega=-r1.Omega).count
        assert cf_count == r1.families[cf.name.split()[-1]].unstable


def test_rotating_does_not_exist():
    with pytest.raises(StateDoesNotExist, match="a\\*tau\\^2/m > 2"):
        stability("rotating", a=1.0, tau=1.0)
    with pytest.raises(StateDoesNotExist, match="R\\^2"):
        stability("rotating", a=3.5, tau=1.059, alpha=0.01)


# --------------------------------------------------------------------- symmetry
@pytest.mark.parametrize("state,a,tau", [("ring", 3.243, 1.6), ("ring", 2.0, 1.0),
                                         ("rotating", 3.5, 1.059), ("rotating", 1.0, 4.0)])
def test_scaling_symmetry(state, a, tau):
    # t = T s, r = L x with T = m/alpha, L = m/sqrt(alpha beta) turns Eq. (1) into
    # x'' = (1 - |x'|^2) x' + a' sum(...), a' = a m/alpha^2, tau' = tau alpha/m; lam' = lam T.
    base = stability(state, a=a, tau=tau)
    c = 1.7  # (m, alpha, a, tau, beta) -> (m, c alpha, c^2 a, tau/c, any beta): lam -> c lam
    s1 = stability(state, a=c**2 * a, tau=tau / c, alpha=c, beta=2.3)
    c2 = 0.6  # (m, a, tau) -> (c m, a/c, c tau): T -> c T, lam -> lam/c
    s2 = stability(state, a=a / c2, tau=c2 * tau, m=c2, beta=0.4)
    for s, k in ((s1, c), (s2, 1 / c2)):
        assert s.unstable == base.unstable
        assert {n: f.unstable for n, f in s.families.items()} == \
            {n: f.unstable for n, f in base.families.items()}
        assert abs(s.rightmost - k * base.rightmost) < 1e-8 * (1 + abs(s.rightmost))
        if state == "rotating":
            assert abs(s.Omega - k * base.Omega) < 1e-10
    if state == "rotating":  # R = L R'
        assert abs(s1.R / base.R - 1 / math.sqrt(c * 2.3)) < 1e-10
        assert abs(s2.R / base.R - c2 / math.sqrt(0.4)) < 1e-10


# ------------------------------------------------------------------- polynomials
def test_polynomial_counts_closed_form():
    cases = {(1.0, -2.0, 3.0): (1, 0), (-1.0, -2.0, 0.5): (0, 0), (2.0, 0.1, 0.1): (3, 0)}
    for (r1, r2, r3), (n, _) in cases.items():
        p = np.poly([r1, r2, complex(r3, 1.0), complex(r3, -1.0)]).real
        cnt, roots, axis, cert = polynomial_unstable_counts(p[None, :])
        assert cnt[0] == sum(x > 0 for x in (r1, r2, r3, r3)) and cert[0] and not axis.any()
    # (lam^2 + 4)(lam + 1)(lam - 3): a pair on the axis, one unstable root
    p = np.polymul(np.polymul([1, 0, 4], [1, 1]), [1, -3])
    cnt, roots, axis, cert = polynomial_unstable_counts(p)
    assert cnt[0] == 1 and axis.sum() == 2 and cert[0]
    with pytest.raises(ValueError):
        polynomial_unstable_counts([[0.0, 1.0, 2.0]])


# --------------------------------------------------------------------------- maps
def test_ring_map_agrees_with_point_calls_and_round_trips():
    a, tau = np.array([1.0, 3.243, 4.5]), np.array([0.7, 1.5, 1.6, 3.0])
    M = stability_map("ring", a, tau)
    assert M.unstable.shape == (3, 4)
    for i, ai in enumerate(a):
        for j, tj in enumerate(tau):
            s = stability("ring", a=ai, tau=tj)
            assert M.unstable[i, j] == s.unstable
            assert (M.status[i, j] == "stable") == s.stable
    back = StabilityMap.from_json(M.to_json())
    assert np.array_equal(back.unstable, M.unstable) and list(back.a) == list(a)
    d = M.to_dict()
    assert len(d["unstable"]) == 3 and all(len(row) == 4 for row in d["unstable"])


def test_rotating_map_agrees_with_point_calls_and_argument_principle():
    a, tau = np.array([1.0, 3.5, 5.0]), np.array([0.8, 1.059, 2.0, 4.0])
    M = stability_map("rotating", a, tau)
    q = rotating_nonhomogeneous()
    d = M.to_dict()
    for i, ai in enumerate(a):
        for j, tj in enumerate(tau):
            try:
                s = stability("rotating", a=ai, tau=tj)
            except StateDoesNotExist:
                assert M.status[i, j] == "absent" and d["unstable"][i][j] is None
                assert d["Omega"][i][j] is None
                continue
            assert d["unstable"][i][j] == s.unstable == M.unstable[i, j]
            ap = count_unstable(q, a=ai, tau=tj, Omega=s.Omega).count
            assert M.families["nonhomogeneous"][i, j] == ap
    assert (M.status == "absent").any() and (M.status != "absent").any()


def test_result_json_round_trip_and_bad_input():
    r = stability("rotating", a=3.5, tau=1.059)
    back = StabilityResult.from_json(r.to_json())
    assert back.unstable == r.unstable and back.rightmost == r.rightmost and back.Omega == r.Omega
    assert back.families["homogeneous"].rightmost == r.families["homogeneous"].rightmost
    assert back.a == 3.5 and "rotating" in repr(back)
    for kw, name in [({"state": "disc"}, "state"), ({"a": -1.0}, "'a'"), ({"tau": "x"}, "'tau'"),
                     ({"branch": -1}, "branch"), ({"branch": 1.5}, "branch")]:
        args = {"state": "rotating", "a": 3.5, "tau": 1.059, **kw}
        with pytest.raises(ValueError, match=name):
            stability(args.pop("state"), **args)
    with pytest.raises(ValueError, match="branch"):
        stability("ring", a=1.0, tau=1.0, branch=1)
    with pytest.raises(ValueError, match="tau_values"):
        stability_map("ring", [1.0], [-1.0])
    with pytest.raises(ValueError, match="on_failure"):
        stability_map("ring", [1.0], [1.0], on_failure="ignore")
