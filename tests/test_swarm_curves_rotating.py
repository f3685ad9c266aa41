"""Rotating-state loci (``swarm_curve``) checked against the paper's equations typed from the paper.

Independent evaluations: Eq. (8), Eq. (9) and Eq. (11) in its printed ratio form (mpmath,
30 digits), Eq. (12) as printed; numpy.roots of the quartic; mpmath ``findroot`` on the
3 x 3 systems of the codimension-two points from perturbed starts; a brute-force scan of the
quartic's unstable roots in tau for the composite line.  ``m = alpha = beta = 1``.
"""

import math

import mpmath
import numpy as np
import pytest

from ddecont.models.swarm.curves import swarm_curve
from ddecont.models.swarm.rotating_curves import quartic_roots

A_MIN, A_MAX = 0.5, 5.0


def eq8(a, tau, Om, m=1):
    return m * Om**2 - a * (1 - mpmath.cos(Om * tau))


def R2(a, tau, Om, al=1, be=1):
    return (al - a * mpmath.sin(Om * tau) / Om) / (be * Om**2)  # Eq. (9) squared


def eq11(lam, a, tau, Om, m=1, al=1, be=1):
    """Eq. (11) as printed (ratio form); R from Eq. (9)."""
    r2 = R2(a, tau, Om, al, be)
    return ((2 * m * Om * lam - a * mpmath.sin(Om * tau))
            / (m * lam**2 - lam * (al - 3 * be * r2 * Om**2) + a * mpmath.cos(Om * tau))
            - (m * lam**2 - m * Om**2 - lam * (al - be * r2 * Om**2) + a)
            / (Om * (al - 3 * be * r2 * Om**2 - 2 * m * lam)))


def eq12(a, tau, Om, m=1, al=1, be=1):
    """Eq. (12) as printed, times its denominator."""
    r2 = R2(a, tau, Om, al, be)
    return mpmath.sin(Om * tau) * Om * (al - 3 * be * r2 * Om**2) - mpmath.cos(Om * tau) * (m * Om**2 - a)


def dh_eq(a, tau, Om, al=1, be=1):
    """Double-Hopf locus in the paper's variables: beta R^2 Omega^2 = alpha/2."""
    return be * R2(a, tau, Om, al, be) * Om**2 - al / 2


def tau_at_fixed_a(h, a, tau, Om):
    """tau of the locus {Eq. 8, h = 0} on the line a (mpmath findroot, 30 digits)."""
    with mpmath.workdps(30):
        a = mpmath.mpf(a)
        sol = mpmath.findroot(lambda t, o: [eq8(a, t, o), h(a, t, o)],
                              (mpmath.mpf(tau), mpmath.mpf(Om)))
        return float(sol[0]), float(sol[1])


@pytest.fixture(scope="module")
def sn():
    return swarm_curve("rotating-saddle-node", A_MIN, A_MAX)


@pytest.fixture(scope="module")
def dh():
    return swarm_curve("rotating-double-hopf", A_MIN, A_MAX)


@pytest.fixture(scope="module")
def boundary():
    return swarm_curve("rotating-boundary", A_MIN, A_MAX)


def test_saddle_node_points_solve_eq12_to_1e10_and_have_a_zero_root(sn):
    pts = sn.points
    assert len(pts) > 20 and sn.status == "ok"
    for p in pts[::5]:
        t, o = tau_at_fixed_a(eq12, p["a"], p["tau"], p["Omega"])
        assert abs(t - p["tau"]) < 1e-10 and abs(o - p["Omega"]) < 1e-10
        with mpmath.workdps(30):
            assert abs(eq11(mpmath.mpf("1e-25"), p["a"], t, o)) < 1e-12
        r = quartic_roots(p["a"], p["tau"], p["Omega"])
        assert np.min(np.abs(r)) < 1e-8


def test_double_hopf_points_have_two_imaginary_pairs(dh):
    pts = [p for p in dh.points if None not in p["omegas"]]
    assert len(pts) > 50
    for p in pts[::6]:
        t, o = tau_at_fixed_a(dh_eq, p["a"], p["tau"], p["Omega"])
        assert abs(t - p["tau"]) < 1e-10
        with mpmath.workdps(30):
            for w in p["omegas"]:
                val = abs(eq11(mpmath.mpc(0, w), p["a"], t, o))
                scale = abs(eq11(mpmath.mpc(0, w + 0.5), p["a"], t, o))
                assert val < 1e-12 * max(1, scale)
        r = quartic_roots(p["a"], p["tau"], p["Omega"])
        assert np.all(np.abs(r.real) < 1e-8)
        assert sorted(np.abs(r.imag))[::2] == pytest.approx(sorted(p["omegas"]), rel=1e-8)


def test_points_are_dense_in_a(sn, dh, boundary):
    for c in (sn, dh, boundary):
        for b in c.branches:
            gaps = np.abs(np.diff([p["a"] for p in b]))
            assert gaps.max() <= (A_MAX - A_MIN) / 50


def test_unstable_counts_on_either_side_by_brute_force(dh, sn):
    for c in (dh, sn):
        for s in c.segments:
            b = c.branches[s["branch"]]
            p = b[(s["start"] + s["stop"]) // 2]
            for side, key in ((-1, "unstable_below"), (1, "unstable_above")):
                t = p["tau"] + side * 1e-5
                with mpmath.workdps(30):  # Omega on the primary branch, then the quartic's roots
                    o = mpmath.findroot(lambda o: eq8(p["a"], t, o), p["Omega"])
                n = int(np.sum(quartic_roots(p["a"], t, float(o)).real > 0))
                assert n == s[key]


def test_appendix_zero_hopf_point_by_mpmath(sn, dh):
    """Saddle-node meets double-Hopf: {Eq. 8, Eq. 12, beta R^2 Omega^2 = alpha/2}, lam = 0 double."""
    z1 = [s for s in sn.special_points if s["type"] == "zero-hopf"]
    z2 = [s for s in dh.special_points if s["type"] == "zero-hopf"]
    assert len(z1) == 1 and len(z2) == 1
    with mpmath.workdps(30):
        x = mpmath.findroot(lambda a, t, o: [eq8(a, t, o), eq12(a, t, o), dh_eq(a, t, o)],
                            (z1[0]["a"] * 1.02, z1[0]["tau"] * 0.98, z1[0]["Omega"] * 1.01))
    for z in (z1[0], z2[0]):
        assert z["a"] == pytest.approx(float(x[0]), abs=1e-9)
        assert z["tau"] == pytest.approx(float(x[1]), abs=1e-9)
    r = np.sort(np.abs(quartic_roots(float(x[0]), float(x[1]), float(x[2]))))
    assert r[0] < 1e-6 and r[1] < 1e-6  # double zero root (c0 = c1 = 0)
    # the double-Hopf locus changes type there: one imaginary pair below, two above in a
    types = {s["type"] for s in dh.segments}
    assert types == {"hopf", "double-hopf"}
    seg_h = [s for s in dh.segments if s["type"] == "hopf"][0]
    assert (seg_h["unstable_below"], seg_h["unstable_above"]) == (3, 1)
    seg_dh = [s for s in dh.segments if s["type"] == "double-hopf"][0]
    assert (seg_dh["unstable_below"], seg_dh["unstable_above"]) == (4, 0) and seg_dh["stability_boundary"]


def test_appendix_saddle_node_turning_point_by_mpmath(sn):
    """Turning point in a: {Eq. 8, Eq. 12, det d(Eq8, Eq12)/d(tau, Omega) = 0}; two branches before it."""
    tp = [s for s in sn.special_points if s["type"] == "turning-point"]
    assert len(tp) == 1

    def det(a, t, o):
        J = [[mpmath.diff(lambda tt: f(a, tt, o), t), mpmath.diff(lambda oo: f(a, t, oo), o)]
             for f in (eq8, eq12)]
        return J[0][0] * J[1][1] - J[0][1] * J[1][0]

    with mpmath.workdps(30):
        x = mpmath.findroot(lambda a, t, o: [eq8(a, t, o), eq12(a, t, o), det(a, t, o)],
                            (tp[0]["a"] * 0.99, tp[0]["tau"] * 1.01, tp[0]["Omega"] * 0.99))
    assert tp[0]["a"] == pytest.approx(float(x[0]), abs=1e-8)
    assert tp[0]["tau"] == pytest.approx(float(x[1]), abs=1e-6)

    def crossings(a):  # sign changes of Eq. 12 on the primary branch, scanned in x = Omega tau
        xs = np.linspace(1e-3, 2 * math.pi - 1e-3, 20001)
        Om = np.sqrt(a * (1 - np.cos(xs)))
        t = xs / Om
        r2 = (1 - a * np.sin(xs) / Om) / Om**2
        g = np.sin(xs) * Om * (1 - 3 * r2 * Om**2) - np.cos(xs) * (Om**2 - a)
        ok = (r2[:-1] > 0) & (t[:-1] < 6)
        return int(np.sum(ok & (np.sign(g[:-1]) != np.sign(g[1:]))))

    assert crossings(float(x[0]) - 1e-3) == 2 and crossings(float(x[0]) + 1e-3) == 0


def _max_unstable_tau(a, taus, guess=1.2):
    best = None
    for t in taus:
        with mpmath.workdps(20):
            try:
                o = float(mpmath.findroot(lambda o: eq8(a, t, o), guess))
            except ValueError:
                continue
        if o <= 1e-6 or o * t >= 2 * math.pi or R2(a, t, o) <= 0:
            continue
        if np.sum(quartic_roots(a, t, o).real > 0) > 0:
            best = t
    return best


def test_composite_line_and_its_apparent_discontinuity(boundary, sn):
    """Fig. 1a red: the max-tau line jumps at the saddle-node turning point (brute-force scan)."""
    b = boundary
    jumps = [s for s in b.special_points if "jump" in s]
    assert len(jumps) == 1
    j = jumps[0]
    tp = [s for s in sn.special_points if s["type"] == "turning-point"][0]
    assert j["a"] == pytest.approx(tp["a"], abs=1e-9)
    assert j["jump"]["from"] == "rotating-saddle-node" and j["jump"]["to"] == "rotating-double-hopf"
    # brute force on both sides of the turning point: the largest unstable tau jumps down
    taus = np.linspace(1.85, 2.1, 1001)
    left = _max_unstable_tau(tp["a"] - 2e-3, taus)
    right = _max_unstable_tau(tp["a"] + 2e-3, taus)
    assert left - right > 0.03
    assert left > j["jump"]["tau_from"] - 1e-3  # just before the turn: upper saddle-node branch
    t_sn, _ = tau_at_fixed_a(eq12, tp["a"] - 2e-3, left, tp["Omega"])
    assert abs(t_sn - left) <= 0.25 / 1000 + 1e-12
    t_dh, o_dh = tau_at_fixed_a(dh_eq, tp["a"] + 2e-3, right, tp["Omega"])
    assert abs(t_dh - right) <= 0.25 / 1000 + 1e-12  # just after the turn: double-Hopf locus
    t_to, _ = tau_at_fixed_a(dh_eq, j["jump"]["a"], j["jump"]["tau_to"], o_dh)
    assert t_to == pytest.approx(j["jump"]["tau_to"], abs=1e-10)
    # away from the jump the line matches the brute-force scan to the scan's resolution
    for a in (0.6, 2.0, 4.0):
        p = min(b.points, key=lambda q: abs(q["a"] - a))
        lo, hi = p["tau"] - 0.05, p["tau"] + 0.05
        bf = _max_unstable_tau(p["a"], np.linspace(lo, hi, 501), p["Omega"])
        assert abs(bf - p["tau"]) <= (hi - lo) / 500 + 1e-12
        assert p["unstable_above"] == 0 and p["unstable_below"] > 0
        assert p["homogeneous_unstable_above"] == 0
    assert "apparent discontinuity" in b.info["explanation"]


def test_rotating_hopf_locus_at_small_a():
    """The w^2 = kappa Hopf locus (absent for a in [0.5, 5]) at small a: a pair crosses (count +-2)."""
    c = swarm_curve("rotating-hopf", 0.1, 0.3, tau_max=6.0)
    assert c.status == "ok" and c.points
    for p in c.points[:: max(1, len(c.points) // 8)]:
        with mpmath.workdps(30):
            o = mpmath.findroot(lambda o: eq8(p["a"], p["tau"], o), p["Omega"])
            val = abs(eq11(mpmath.mpc(0, p["omega"]), p["a"], p["tau"], o))
            scale = abs(eq11(mpmath.mpc(0, p["omega"] + 0.5), p["a"], p["tau"], o))
        if p["Omega"] > 0.05:  # Eq. (11)'s ratio form is ill-conditioned where the state is born
            assert val < 1e-9 * scale
        r = quartic_roots(p["a"], p["tau"], p["Omega"])
        assert np.min(np.abs(r - 1j * p["omega"])) < 1e-8
        assert p["omega"] ** 2 == pytest.approx(p["Omega"] ** 2 + p["a"], rel=1e-12)
    for s in c.segments:
        assert abs(s["unstable_above"] - s["unstable_below"]) == 2
    assert swarm_curve("rotating-hopf", A_MIN, A_MAX).status == "empty"


def test_rotating_hopf_meets_double_hopf_and_saddle_node():
    """On the w^2 = kappa locus: zero-Hopf (c0 = 0: roots 0 and +-i sqrt(kappa)) and the meeting
    with the c3 = 0 locus (even quartic, one pair at +-i sqrt(kappa)); m = alpha = 1."""
    c = swarm_curve("rotating-hopf", 0.1, 0.3, tau_max=6.0)
    kinds = sorted(s["type"] for s in c.special_points)
    assert kinds == ["type-change", "zero-hopf"]
    for s in c.special_points:
        r = quartic_roots(s["a"], s["tau"], s["Omega"])
        k = math.sqrt(s["Omega"] ** 2 + s["a"])
        assert np.min(np.abs(r - 1j * k)) < 1e-7
        if s["type"] == "zero-hopf":
            assert np.min(np.abs(r)) < 1e-7
        else:  # c3 = c1 = 0 there: the quartic is even, roots come in pairs +-lam
            assert np.sort(r) == pytest.approx(np.sort(-r), abs=1e-7)
            with mpmath.workdps(30):  # independent: beta R^2 Omega^2 = alpha/2 there
                assert abs(dh_eq(s["a"], s["tau"], s["Omega"])) < 1e-9
