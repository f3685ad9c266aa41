"""The engine's mpmath codimension-two systems (bifurcation/codim2.py), side counts
(bifurcation/sides.py) and mp_newton's error estimate, against closed forms and an
independent mpmath formulation.

Independent values:

* Hayes' equation ``x' = a x + b x(t - tau)``, ``f = lam - a - b e^{-lam tau}``:
  Bogdanov-Takens at ``a = 1/tau``, ``b = -1/tau`` (``f(0) = f'(0) = 0``);
* ``f = (lam - p)(lam + q e^{-lam tau})``: zero-Hopf at ``p = 0``,
  ``q = omega = pi / (2 tau)``;
* ``f = lam + (p^2 + q^2) e^{-lam tau}``: the Hopf circle ``p^2 + q^2 = pi/(2 tau)``
  turns in ``p`` at ``q = 0``;
* ``x' = -a x(t - t1) - b x(t - t2)``: a double-Hopf point as the self-crossing of
  the Hopf curve ``(a(w), b(w))`` (solved for ``(a, b)`` from the two real
  equations), by ``mpmath.findroot`` -- a different formulation.
"""

import mpmath
import numpy as np
import pytest

from ddecont.bifurcation.codim2 import (MpSystem, bogdanov_takens_system, double_hopf_system,
                                        hopf_curve, turning_point_system, zero_hopf_system)
from ddecont.bifurcation.mp_refine import decimal_values, dedupe, refine
from ddecont.bifurcation.sides import curve_normal, side_counts, side_offsets
from ddecont.characteristic import CharacteristicFunction
from ddecont.verify import mp_newton

from _two_delay_reference import double_hopf_point  # noqa: E402

HAYES = CharacteristicFunction.from_string("lam - a - b*exp(-lam*tau)", ["a", "b", "tau"])
ZH = CharacteristicFunction.from_string("(lam - p)*(lam + q*exp(-lam*tau))", ["p", "q", "tau"])
LOOP = CharacteristicFunction.from_string("lam + (p**2 + q**2)*exp(-lam*tau)", ["p", "q", "tau"])
TWO = CharacteristicFunction.from_string("lam + a*exp(-lam*t1) + b*exp(-lam*t2)",
                                         ["a", "b", "t1", "t2"])
TOL30 = mpmath.mpf(10) ** -30


def test_hayes_bogdanov_takens_closed_form_30_digits():
    with mpmath.workdps(50):
        fixed = decimal_values({"tau": 0.3})
        assert fixed["tau"] == mpmath.mpf("0.3")  # the decimal, not the double
        r = refine(bogdanov_takens_system(HAYES, ("a", "b")), [3.3, -3.4], fixed, 30,
                   check_digits=True)
        assert r.converged
        assert abs(r.x[0] - 1 / mpmath.mpf("0.3")) < TOL30
        assert abs(r.x[1] + 1 / mpmath.mpf("0.3")) < TOL30
        assert mpmath.nstr(r.rounded[0], 30) == mpmath.nstr(mpmath.mpf(10) / 3, 30)


def test_zero_hopf_closed_form():
    with mpmath.workdps(50):
        tau = mpmath.mpf("0.7")
        r = refine(zero_hopf_system(ZH, ("p", "q")), [2.2, 0.01, 2.3], {"tau": tau}, 30,
                   check_digits=True)
        assert r.converged
        w, p, q = r.x
        assert abs(p) < TOL30
        assert abs(q - mpmath.pi / (2 * tau)) < TOL30 and abs(abs(w) - mpmath.pi / (2 * tau)) < TOL30


def test_turning_point_of_a_hopf_circle():
    with mpmath.workdps(50):
        tau = mpmath.mpf("1.3")
        curve = hopf_curve(LOOP, ("p", "q"))
        assert not curve.square and curve.unknowns == ("omega", "p", "q")
        r = refine(turning_point_system(curve, "p"), [1.2, 1.1, 0.05], {"tau": tau}, 30,
                   check_digits=True)
        assert r.converged
        w, p, q = r.x
        assert abs(q) < TOL30 and abs(p - mpmath.sqrt(mpmath.pi / (2 * tau))) < TOL30
        assert abs(w - mpmath.pi / (2 * tau)) < TOL30
        # the tangent there is vertical: no p-component, and it is a null vector of J
        t = curve.tangent(r.x, {"tau": tau})
        assert abs(t[1]) < mpmath.mpf(10) ** -25 * max(abs(v) for v in t)
        J = curve.J(r.x, {"tau": tau})
        assert all(abs(sum(a * b for a, b in zip(row, t))) < mpmath.mpf(10) ** -30 for row in J)


def _two_delay_reference(t1, t2):
    """Self-crossing of the Hopf curve ``(a(w), b(w))`` by findroot (at the current dps)."""
    return double_hopf_point(t1, t2, ("2.567", "5.350"))


def test_double_hopf_two_delays_against_findroot():
    with mpmath.workdps(60):
        t1, t2 = mpmath.mpf("1.1"), mpmath.mpf(2)
        w1, w2, a, b = _two_delay_reference(t1, t2)
        system = double_hopf_system(TWO, ("a", "b"))
        r = refine(system, [2.74, 5.19, -3.04, -4.34], {"t1": t1, "t2": t2}, 30,
                   check_digits=True)
        assert r.converged
        assert abs(r.x[0] - w1) < TOL30 and abs(r.x[1] - w2) < TOL30
        assert abs(r.x[2] - a) < TOL30 and abs(r.x[3] - b) < TOL30
        # the analytic Jacobian agrees with central differences
        Ja = system.J(r.x, {"t1": t1, "t2": t2})
        Jf = MpSystem(system.unknowns, system.equations, system.F).J(r.x, {"t1": t1, "t2": t2})
        assert max(abs(u - v) for ra, rf in zip(Ja, Jf) for u, v in zip(ra, rf)) < 1e-15


def test_double_hopf_order_and_complex_coefficients():
    # the same point with unknowns reordered and the undivided Im f (complex-coefficient form)
    with mpmath.workdps(50):
        fixed = {"t1": mpmath.mpf("1.1"), "t2": mpmath.mpf(2)}
        s = double_hopf_system(TWO, ("a", "b"), real=False, order=("a", "b", "omega1", "omega2"))
        assert s.equations[1] == "Im f(i w1) = 0"
        r = refine(s, [-3.04, -4.34, 2.74, 5.19], fixed, 30)
        w1, w2, a, b = _two_delay_reference(fixed["t1"], fixed["t2"])
        assert abs(r.x[0] - a) < TOL30 and abs(r.x[3] - w2) < TOL30


def test_mp_newton_error_estimate_bounds_the_error():
    F = lambda x: [x[0] ** 2 - 2]  # noqa: E731
    J = lambda x: [[2 * x[0]]]  # noqa: E731
    res = mp_newton(F, J, [1.4], dps=40, xtol=mpmath.mpf(10) ** -40)
    assert res.converged and res.error_estimate is not None
    with mpmath.workdps(60):
        assert abs(res.x[0] - mpmath.sqrt(2)) < mpmath.mpf(10) ** -40
    # a double root converges only linearly: the step test refuses what the residual accepts
    G = lambda x: [(x[0] - 1) ** 2]  # noqa: E731
    H = lambda x: [[2 * (x[0] - 1)]]  # noqa: E731
    loose = mp_newton(G, H, [1.5], dps=30, maxiter=60)
    strict = mp_newton(G, H, [1.5], dps=30, maxiter=60, xtol=mpmath.mpf(10) ** -30)
    assert loose.converged and abs(loose.x[0] - 1) > mpmath.mpf(10) ** -20
    assert not strict.converged and "xtol" in strict.message


def test_dedupe_keeps_one_of_coinciding_points():
    pts = [{"type": "zero-hopf", "a": "1.000000000000000000000000000001", "seen": ["x"]},
           {"type": "zero-hopf", "a": "1.0", "seen": ["y"]},
           {"type": "double-hopf", "a": "1.0", "seen": ["z"]},
           {"type": "zero-hopf", "a": "1.0001", "seen": ["w"]}]

    def join(kept, q):
        kept["seen"] = kept["seen"] + q["seen"]
    out = dedupe(pts, 30, ("a",), merge=join)
    assert [(p["type"], p["seen"]) for p in out] == [
        ("zero-hopf", ["x", "y"]), ("double-hopf", ["z"]), ("zero-hopf", ["w"])]


def test_side_offsets_lie_at_distance_r_from_every_curve():
    n1 = curve_normal(1.0, 2.0)      # tangent (1, 2): normal towards larger p2
    n2 = curve_normal(0.0, 1.0)      # vertical curve: normal towards larger p1
    assert n1[1] > 0 and abs(np.hypot(*n1) - 1) < 1e-15 and n2 == (1.0, 0.0)
    r = 1e-3
    for signs, v in side_offsets({"A": n1, "B": n2}, r):
        assert np.allclose([np.dot(n1, v), np.dot(n2, v)], r * np.array(signs), atol=1e-15)
    # a count that is the number of curves on whose + side the offset lies
    def count(d1, d2):
        return {"unstable": int(np.dot(n1, (d1, d2)) > 0) + int(np.dot(n2, (d1, d2)) > 0)}
    got = side_counts({"A": n1, "B": n2}, r, count, ("da", "dtau"))
    assert [(s["side"]["A"], s["side"]["B"], s["unstable"]) for s in got] == [
        ("+", "+", 2), ("+", "-", 1), ("-", "+", 1), ("-", "-", 0)]
    one = side_counts({"A": n1}, r, count)
    assert [s["side"]["A"] for s in one] == ["+", "-"] and set(one[0]) >= {"d1", "d2"}
    with pytest.raises(ValueError):
        side_offsets({"A": n1, "B": n2, "C": n1}, r)
