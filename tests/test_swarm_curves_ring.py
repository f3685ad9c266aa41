"""The ring's Hopf boundary (``swarm_curve("ring-hopf")``) against Eq. (6) typed from the paper.

Independent checks: Eq. (6) in its printed ratio form at lam = i omega in mpmath (30 digits),
mpmath ``findroot`` for tau on a line a = const, the argument-principle counts of
``count_unstable`` just below/above the curve and along a scan in tau (the lowest unstable
tau by bisection on the count), and the double-Hopf switch of the lowest family.
"""

import math

import mpmath
import numpy as np
import pytest

from ddecont.models.swarm.characteristic import ring_first_harmonic
from ddecont.models.swarm.curves import swarm_curve
from ddecont.roots import count_unstable


def eq6(lam, a, tau, m=1, al=1):
    s = mpmath.sqrt(mpmath.mpf(a) / m)
    E = mpmath.exp(-tau * (lam + 1j * s))
    return ((m * lam**2 + 2 * al * lam - a / 2 * E) / (2 * m * s * lam - a / (2j) * E)
            + (2 * s * (m * lam + al) - a / (2j) * E) / (m * lam**2 - a / 2 * E))


def hopf_at(a, w, tau):
    """(omega, tau) of Eq. (6) on the line a, from a nearby start (mpmath, 30 digits)."""
    with mpmath.workdps(30):
        a = mpmath.mpf(a)
        f = lambda w, t: [mpmath.re(eq6(1j * w, a, t)), mpmath.im(eq6(1j * w, a, t))]  # noqa: E731
        x = mpmath.findroot(f, (mpmath.mpf(w), mpmath.mpf(tau)))
        return float(x[0]), float(x[1])


@pytest.fixture(scope="module")
def ring():
    return swarm_curve("ring-hopf", 0.5, 5.0)


def test_points_solve_eq6_to_1e10(ring):
    pts = ring.points
    assert ring.status == "ok" and len(pts) >= 51
    assert np.max(np.diff([p["a"] for p in pts])) <= 4.5 / 50
    for p in pts[::10]:
        w, t = hopf_at(p["a"], p["omega"], p["tau"])
        assert abs(t - p["tau"]) < 1e-10 and abs(w - p["omega"]) < 1e-9
        assert p["omega_lab"] == pytest.approx(p["omega"] + math.sqrt(p["a"]), rel=1e-14)


def test_count_changes_by_one_across_the_curve(ring):
    cf = ring_first_harmonic()
    for p in ring.points[::20]:
        below = count_unstable(cf, a=p["a"], tau=p["tau"] - 1e-3).count
        above = count_unstable(cf, a=p["a"], tau=p["tau"] + 1e-3).count
        assert (below, above) == (0, 1)  # complex coefficients: one root crosses, not a pair
    seg = ring.segments[0]
    assert (seg["unstable_below"], seg["unstable_above"]) == (0, 1) and seg["stability_boundary"]


@pytest.mark.parametrize("k", [11, 61])  # a = 0.995, 3.245 (lines of the envelope)
def test_lowest_unstable_tau_by_bisection_on_the_count(ring, k):
    cf = ring_first_harmonic()
    p = ring.points[k]
    a = p["a"]
    taus = np.linspace(0.05, 6.0, 120)
    n = [count_unstable(cf, a=a, tau=t).count for t in taus]
    j = next(i for i, c in enumerate(n) if c > 0)
    assert all(c == 0 for c in n[:j])
    lo, hi = taus[j - 1], taus[j]
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if count_unstable(cf, a=a, tau=mid).count == 0 else (lo, mid)
    assert 0.5 * (lo + hi) == pytest.approx(p["tau"], abs=1e-7)


def test_family_switch_is_a_double_hopf_point():
    c = swarm_curve("ring-hopf", 6.0, 12.0, tau_max=2.0)
    dh = [s for s in c.special_points if s["type"] == "double-hopf"]
    assert len(dh) == 1
    s = dh[0]
    with mpmath.workdps(30):
        for w in s["omegas"]:
            val = abs(eq6(mpmath.mpc(0, w), s["a"], s["tau"]))
            scale = abs(eq6(mpmath.mpc(0, w + 0.5), s["a"], s["tau"]))
            assert val < 1e-10 * max(1, scale)
    # independent: on lines either side, the lowest Hopf tau (mpmath) belongs to different omegas
    lo = [hopf_at(s["a"] - 0.05, w, s["tau"]) for w in s["omegas"]]
    hi = [hopf_at(s["a"] + 0.05, w, s["tau"]) for w in s["omegas"]]
    assert np.argmin([t for _, t in lo]) != np.argmin([t for _, t in hi])
    fams = {p["family"] for p in c.points}
    assert len(fams) == 2
