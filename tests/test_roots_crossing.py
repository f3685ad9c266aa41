"""ddecont.roots.crossing: Hopf crossings of one-delay quasi-polynomials, against independent values.

References, none of them the code under test:
* Hayes' equation ``lam = a + b exp(-lam tau)`` in closed form: ``omega =
  sqrt(b^2 - a^2)``, ``cos(omega tau) = -a/b``, ``sin(omega tau) = -omega/b``;
* ``f(i omega; tau_k)`` and ``|P(i omega)|^2 - |Q(i omega)|^2`` typed in here and
  evaluated in mpmath at 30 digits; a dense sign scan of that ``W``;
* the root ``lam(tau)`` followed by ``mpmath.findroot`` at ``tau +- h`` (central
  difference of the crossing speed);
* the paper's Eq. (6) (ring first harmonic) typed in from the paper;
* argument-principle counts (:func:`ddecont.roots.count_unstable`) between the
  crossings, for the stability switches.
"""

import math

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from ddecont.characteristic import CharacteristicFunction
from ddecont.roots.crossing import (characteristic_hopf_points, crossing_frequencies,
                                    crossing_polynomial, hopf_crossings, stability_switches)

LAM, A, B, TAU, S = sp.symbols("lam a b tau s")


def hayes_closed_form(a, b, tau_max):
    """Crossings of lam = a + b exp(-lam tau), omega > 0: [(omega, tau)] (needs |b| > |a|)."""
    w = math.sqrt(b * b - a * a)
    theta = math.acos(-a / b)  # in [0, pi]: sin(theta) >= 0
    if -w / b < 0:  # sin(omega tau) = -omega/b < 0 (b > 0): the angle in (pi, 2 pi)
        theta = 2 * math.pi - theta
    out, t = [], theta / w
    while t <= tau_max:
        out.append((w, t))
        t += 2 * math.pi / w
    return out


@settings(max_examples=40, deadline=None)
@given(st.floats(-3.0, 3.0), st.floats(0.05, 3.0), st.sampled_from([-1.0, 1.0]))
def test_hayes_closed_form(a, excess, sign):
    b = sign * (abs(a) + excess)  # |b| > |a|: crossings exist
    tau_max = 3 * 2 * math.pi / math.sqrt(b * b - a * a)  # at least two crossings
    got = hopf_crossings([1.0, -a], [-b], tau_max)
    want = hayes_closed_form(a, b, tau_max)
    assert len(got) == len(want) > 0
    for h, (w, t) in zip(got, want):
        assert abs(h.omega - w) < 1e-9 * (1 + w) and abs(h.tau - t) < 1e-9 * (1 + t)
        assert h.direction == 1  # W = w^2 + a^2 - b^2: W' = 2 w > 0, every crossing destabilises


def test_hayes_without_crossings_and_model_free_entry():
    assert hopf_crossings([1.0, -2.0], [0.5], 50.0) == []  # |b| < |a|
    cf = CharacteristicFunction(LAM - A - B * sp.exp(-LAM * TAU), ["a", "b", "tau"])
    got = characteristic_hopf_points(cf, {"a": -0.5, "b": -2.0}, tau_max=10.0)
    want = hayes_closed_form(-0.5, -2.0, 10.0)
    assert np.allclose([(h.omega, h.tau) for h in got], want, rtol=1e-12, atol=0)
    got = characteristic_hopf_points(cf, a=-0.5, b=-2.0, tau_max=10.0, dps=30)
    with mpmath.workdps(30):
        w = mpmath.sqrt(mpmath.mpf(4) - mpmath.mpf("0.25"))
        t0 = mpmath.acos(mpmath.mpf("-0.25")) / w
        assert abs(got[0].omega - w) < mpmath.mpf(10) ** -27
        assert abs(got[0].tau - t0) < mpmath.mpf(10) ** -27


# --------------------------------------------------------------- complex coefficients
# P = lam^2 + (0.2 + 0.3i) lam + (4 - 0.5i), Q = (3 - 0.4i) lam + (2 + 0.6i), sigma = 0.35:
# W has four real roots, two of each sign, with crossings in both directions
P_C = [("1", "0"), ("0.2", "0.3"), ("4", "-0.5")]
Q_C = [("3", "-0.4"), ("2", "0.6")]
SIGMA = "0.35"


def _mp(cs):
    return [mpmath.mpc(re, im) for re, im in cs]  # exact decimals at the working precision


def f_mp(lam, tau):
    """f = P + Q exp(-(lam + i sigma) tau), typed in with mpmath."""
    P, Q = _mp(P_C), _mp(Q_C)
    Pv = P[0] * lam**2 + P[1] * lam + P[2]
    Qv = Q[0] * lam + Q[1]
    return Pv + Qv * mpmath.exp(-(lam + 1j * mpmath.mpf(SIGMA)) * tau)


def _pq_abs2(w):
    """|P(i w)|^2 - |Q(i w)|^2 directly (no coefficient convolution)."""
    lam = 1j * mpmath.mpf(w)
    P, Q = _mp(P_C), _mp(Q_C)
    return abs(P[0] * lam**2 + P[1] * lam + P[2]) ** 2 - abs(Q[0] * lam + Q[1]) ** 2


def test_complex_case_is_a_root_at_30_digits_and_both_signs_appear():
    with mpmath.workdps(30):
        got = hopf_crossings(_mp(P_C), _mp(Q_C), 30, sigma=mpmath.mpf(SIGMA), dps=30)
        assert got and {h.omega > 0 for h in got} == {True, False}
        assert len({h.omega for h in got}) == 4
        for h in got:
            assert abs(f_mp(mpmath.mpc(0, h.omega), h.tau)) < mpmath.mpf(10) ** -26
    flt = hopf_crossings([complex(*map(float, c)) for c in P_C],
                         [complex(*map(float, c)) for c in Q_C], 30, sigma=float(SIGMA))
    assert len(flt) == len(got)
    for a, b in zip(flt, got):
        assert abs(a.omega - float(b.omega)) < 1e-11 and abs(a.tau - float(b.tau)) < 1e-10
        assert a.k == b.k and a.direction == b.direction


def test_crossing_frequencies_are_every_sign_change_of_W():
    with mpmath.workdps(30):
        W = crossing_polynomial(_mp(P_C), _mp(Q_C))
        omegas = crossing_frequencies(W, dps=30)
        for w in omegas:
            assert abs(_pq_abs2(w)) < mpmath.mpf(10) ** -25
        # W is a quartic with positive leading coefficient: its real roots lie in |w| < 10
        lam = 1j * np.linspace(-10, 10, 20001)
        P = [complex(float(r), float(i)) for r, i in P_C]
        Q = [complex(float(r), float(i)) for r, i in Q_C]
        vals = np.abs(P[0] * lam**2 + P[1] * lam + P[2]) ** 2 - np.abs(Q[0] * lam + Q[1]) ** 2
        changes = int(np.sum(vals[:-1] * vals[1:] < 0))
        assert changes == len(omegas) == len(crossing_frequencies(W))


def _root_near(tau, z0):
    return mpmath.findroot(lambda z: f_mp(z, tau), z0, tol=mpmath.mpf(10) ** -25)


def test_crossing_direction_against_a_finite_difference_of_the_root():
    h = mpmath.mpf(10) ** -8
    with mpmath.workdps(30):
        got = hopf_crossings(_mp(P_C), _mp(Q_C), 12, sigma=mpmath.mpf(SIGMA), dps=30)
        assert {x.direction for x in got} == {1, -1}  # this case has both kinds
        for x in got:
            z0 = mpmath.mpc(0, x.omega)
            zp, zm = _root_near(x.tau + h, z0), _root_near(x.tau - h, z0)
            fd = (zp - zm) / (2 * h)
            assert abs(fd - x.dlam_dtau) < 1e-6 * abs(x.dlam_dtau)
            assert x.direction == (1 if mpmath.re(fd) > 0 else -1)


def test_hayes_direction_against_finite_difference_float():
    a, b = 0.3, -1.2
    for x in hopf_crossings([1.0, -a], [-b], 20.0):
        roots = []
        for t in (x.tau - 1e-6, x.tau + 1e-6):
            g = lambda z, t=t: z - a - b * mpmath.exp(-z * t)  # noqa: E731
            roots.append(mpmath.findroot(g, mpmath.mpc(0, x.omega)))
        fd = complex((roots[1] - roots[0]) / 2e-6)
        assert abs(fd - x.dlam_dtau) < 1e-5 * abs(x.dlam_dtau)


# --------------------------------------------------------------- model-free entry point
def test_model_free_entry_with_a_rotating_frame_shift():
    # f = P + Q exp(-lam tau - i s tau): sigma = s, found from the symbolic expression
    P = LAM**2 + (sp.Rational(1, 5) + sp.Rational(3, 10) * sp.I) * LAM + A
    Q = (3 - sp.Rational(2, 5) * sp.I) * LAM + B
    cf = CharacteristicFunction(P + Q * sp.exp(-LAM * TAU - sp.I * S * TAU), ["a", "b", "s", "tau"])
    with mpmath.workdps(40):
        vals = {"a": mpmath.mpc("4", "-0.5"), "b": mpmath.mpc("2", "0.6"), "s": mpmath.mpf(SIGMA)}
    got = characteristic_hopf_points(cf, vals, tau_max=30, dps=30)
    with mpmath.workdps(30):
        assert len(got) > 10 and all(abs(f_mp(mpmath.mpc(0, h.omega), h.tau)) <
                                     mpmath.mpf(10) ** -25 for h in got)
        direct = hopf_crossings(_mp(P_C), _mp(Q_C), 30, sigma=mpmath.mpf(SIGMA), dps=30)
    assert [(h.k, h.direction) for h in got] == [(h.k, h.direction) for h in direct]
    flt = characteristic_hopf_points(cf, {"a": 4 - 0.5j, "b": 2 + 0.6j, "s": 0.35}, tau_max=30)
    assert np.allclose([(h.omega, h.tau) for h in flt],
                       [(float(h.omega), float(h.tau)) for h in got], rtol=1e-10, atol=0)


@pytest.mark.parametrize("expr, params, match", [
    (LAM + sp.exp(-LAM * A) + sp.exp(-LAM * TAU), ["a", "tau"], "2 delays"),
    (LAM + A, ["a", "tau"], "0 delays"),
    (LAM + A * sp.exp(-2 * LAM * TAU), ["a", "tau"], "not one parameter"),
    (LAM + TAU + A * sp.exp(-LAM * TAU), ["a", "tau"], "undelayed part depends"),
    (LAM + A * TAU * sp.exp(-LAM * TAU), ["a", "tau"], "otherwise than"),
    (LAM + A * sp.exp(-LAM * TAU + TAU), ["a", "tau"], "complex shift"),
    (LAM + sp.exp(-LAM * TAU) / (LAM + A), ["a", "tau"], "not a polynomial|lam in a denominator"),
    (LAM + sp.exp(-LAM * TAU) / LAM, ["a", "tau"], "not a polynomial|lam in a denominator"),
])
def test_model_free_entry_refuses_other_forms(expr, params, match):
    cf = CharacteristicFunction(expr, params)
    with pytest.raises(ValueError, match=match):
        characteristic_hopf_points(cf, {"a": 1.0}, tau_max=5.0)


def test_model_free_entry_parameter_errors():
    cf = CharacteristicFunction(LAM - A - B * sp.exp(-LAM * TAU), ["a", "b", "tau"])
    with pytest.raises(ValueError, match="'b' is required"):
        characteristic_hopf_points(cf, {"a": 1.0}, tau_max=5.0)
    with pytest.raises(ValueError, match="unknown parameter"):
        characteristic_hopf_points(cf, {"a": 1.0, "b": 2.0, "c": 3.0}, tau_max=5.0)
    with pytest.raises(ValueError, match="not a parameter"):
        characteristic_hopf_points(cf, {"a": 1.0, "b": 2.0}, tau_max=5.0, delay="c")


# --------------------------------------------------------------- the swarm's ring
def eq6_mp(lam, a, tau, m=1, alpha=1):
    """Eq. (6) times both denominators, as printed in the paper (mpmath)."""
    w = mpmath.sqrt(mpmath.mpf(a) / m)
    E = mpmath.exp(-tau * (lam + 1j * w))
    return ((m * lam**2 + 2 * alpha * lam - a / 2 * E) * (m * lam**2 - a / 2 * E)
            + (2 * w * (m * lam + alpha) - a / 2j * E) * (2 * m * w * lam - a / 2j * E))


@pytest.mark.parametrize("a", ["0.5", "3.243", "5"])
def test_ring_first_harmonic_points_solve_eq6(a):
    from ddecont.models.swarm.characteristic import ring_first_harmonic
    from ddecont.models.swarm.ring_curves import ring_hopf_points_at

    cf = ring_first_harmonic()
    got = characteristic_hopf_points(cf, {"a": a, "m": 1, "alpha": 1, "beta": 1}, tau_max=6,
                                     dps=30)
    with mpmath.workdps(30):
        for h in got:
            assert abs(eq6_mp(mpmath.mpc(0, h.omega), mpmath.mpf(a), h.tau)) < \
                mpmath.mpf(10) ** -24
            assert h.omega + mpmath.sqrt(mpmath.mpf(a)) != 0  # the neutral root is left out
    # the swarm's generated-code path gives the same points
    swarm = ring_hopf_points_at(float(a), 6.0)
    assert np.allclose(swarm, [(float(h.omega), float(h.tau)) for h in got], rtol=1e-12, atol=0)


# --------------------------------------------------------------- stability switches
def test_stability_switches_against_the_argument_principle():
    from ddecont.roots import count_unstable

    # the complex case, constants typed in exactly, tau the only parameter
    P = LAM**2 + (sp.Rational(1, 5) + sp.Rational(3, 10) * sp.I) * LAM + 4 - sp.I / 2
    Q = (3 - sp.Rational(2, 5) * sp.I) * LAM + 2 + sp.Rational(3, 5) * sp.I
    cf = CharacteristicFunction(P + Q * sp.exp(-LAM * TAU - sp.Rational(7, 20) * sp.I * TAU),
                                ["tau"])
    segs = stability_switches([complex(*map(float, c)) for c in P_C],
                              [complex(*map(float, c)) for c in Q_C], 5.0, sigma=0.35)
    steps = {b[2] - a[2] for a, b in zip(segs, segs[1:])}
    assert segs[0][2] == 0 and steps == {1, -1}  # stable at tau = 0; both directions occur
    for lo, hi, n in segs:
        assert count_unstable(cf, tau=0.5 * (lo + hi)).count == n


def test_stability_switches_hayes_and_refusals():
    from ddecont.errors import RootCountError

    a, b = -0.5, -2.0  # stable at tau = 0 (a + b < 0); pairs enter at every tau_k
    segs = stability_switches([1.0, -a], [-b], 12.0)
    taus = [t for _, t in hayes_closed_form(a, b, 12.0)]
    assert np.allclose([hi for _, hi, _ in segs[:-1]], taus, rtol=1e-12, atol=0)
    assert [n for _, _, n in segs] == [2 * k for k in range(len(taus) + 1)]
    with pytest.raises(ValueError, match="retarded"):
        stability_switches([1.0, 1.0], [0.5, 1.0], 5.0)
    with pytest.raises(RootCountError):  # P + Q = lam^2 + 1: roots +-i at tau = 0
        stability_switches([1.0, 0.0, 0.5], [0.5], 5.0)
