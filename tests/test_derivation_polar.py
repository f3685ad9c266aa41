"""Eq. (1) -> polar form (Eqs. 2-3), and the N >> 1 step."""

import numpy as np
import sympy as sp

from ddecont.models.swarm import derivation as d
from ddecont.models.swarm.derivation import N, a, alpha, beta, i, j, m, phi, r, t, tau


def _paper_polar():
    """Eqs. (2)-(3) as printed, rearranged to local = a/(N-1) * coupling."""
    ri, pi_ = r(i, t), phi(i, t)
    rd, pd = ri.diff(t), pi_.diff(t)
    g = alpha - beta * (ri**2 * pd**2 + rd**2)
    tan_local = m * ri * pi_.diff(t, 2) - g * ri * pd + 2 * m * rd * pd
    rad_local = m * ri.diff(t, 2) - g * rd - m * ri * pd**2
    tan_summand = r(j, t - tau) * sp.sin(phi(j, t - tau) - pi_)
    rad_summand = r(j, t - tau) * sp.cos(phi(j, t - tau) - pi_) - ri
    return (tan_local, tan_summand), (rad_local, rad_summand)


def test_polar_form_matches_eqs_2_3():
    derived = d.polar_form(mean_field=False)
    for eq, (local, summand) in zip(derived, _paper_polar()):
        assert sp.simplify(eq.local - local) == 0
        assert sp.simplify(eq.summand - summand) == 0
        assert sp.simplify(eq.pref - a / (N - 1)) == 0
        # the exact form excludes j = i: the self term is the summand at j = i
        assert sp.simplify(eq.self_term - summand.subs(j, i)) == 0


def test_mean_field_step_is_explicit():
    for eq in d.polar_form(mean_field=True):
        assert eq.self_term == 0
        assert sp.simplify(eq.pref - a / N) == 0


def test_polar_components_agree_with_cartesian_eq1_numerically():
    """Evaluate Eq. (1)'s Cartesian residual at random data and project it by hand."""
    rng = np.random.default_rng(1)
    s = sp.symbols("r0 r1 r2 p0 p1 p2 rj pj")
    r0, r1, r2, p0, p1, p2, rj, pj = s
    tan, rad = d.polar_form(mean_field=False)
    rep = {r(i, t).diff(t, 2): r2, phi(i, t).diff(t, 2): p2}
    rep1 = {r(i, t).diff(t): r1, phi(i, t).diff(t): p1}
    rep0 = {r(i, t): r0, phi(i, t): p0, r(j, t - tau): rj, phi(j, t - tau): pj}

    def ev(e):
        return e.subs(rep).subs(rep1).subs(rep0)

    f_tan = sp.lambdify((s, m, alpha, beta), ev(tan.local) - ev(tan.summand) * 1.0)
    f_rad = sp.lambdify((s, m, alpha, beta), ev(rad.local) - ev(rad.summand) * 1.0)
    for _ in range(5):
        vals = rng.uniform(0.3, 2.0, size=8)
        M_, AL, BE = rng.uniform(0.5, 2.0, size=3)
        R0, R1, R2, P0, P1, P2, RJ, PJ = vals
        e_r = np.array([np.cos(P0), np.sin(P0)])
        e_p = np.array([-np.sin(P0), np.cos(P0)])
        vel = R1 * e_r + R0 * P1 * e_p
        acc = (R2 - R0 * P1**2) * e_r + (2 * R1 * P1 + R0 * P2) * e_p
        xj = RJ * np.array([np.cos(PJ), np.sin(PJ)])
        xi = R0 * e_r
        # residual of m x'' - (alpha - beta|x'|^2) x' - (x_j - x_i) with unit coupling weight
        res = M_ * acc - (AL - BE * vel @ vel) * vel - (xj - xi)
        assert np.isclose(f_tan(vals, M_, AL, BE), res @ e_p, rtol=1e-12, atol=1e-12)
        assert np.isclose(f_rad(vals, M_, AL, BE), res @ e_r, rtol=1e-12, atol=1e-12)
