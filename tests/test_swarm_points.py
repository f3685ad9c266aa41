"""``special_points``: codimension-two and turning points, checked against independent values.

Independent values (m = alpha = beta = 1):

* zero-Hopf point, derived by hand from the Appendix's conditions.  On the double-Hopf locus
  ``sin(Omega tau) = Omega / (2 a)`` (c3 = 0); with Eq. (8) ``cos(Omega tau) = 1 - Omega^2/a``,
  ``sin^2 + cos^2 = 1`` gives ``Omega^2 = 2 a - 1/4``; then ``c0 = -2 Omega^4 + 4 a Omega^2
  - Omega^2 + a^2 = a^2 - a + 1/8 = 0``, so ``a = (2 + sqrt 2)/4``, ``Omega = (1 + sqrt 2)/2``,
  ``sin = 1/sqrt 2``, ``cos = -1/sqrt 2``, ``Omega tau = 3 pi / 4``, ``tau = 3 pi (sqrt 2 - 1)/2``;
  the quartic is ``lam^2 (lam^2 + c2)`` with ``c2 = 8 a - Omega^2 - 1 = (9 + 6 sqrt 2)/4``, so
  ``lam = 0`` is double and ``+-i w`` with ``w = sqrt 3 (1 + sqrt 2)/2 = sqrt 3 Omega``;
* the saddle-node turning point re-solved as the maximum of ``a`` along the saddle-node curve
  parametrised by ``x = Omega tau``: Eq. (12) as printed with Eq. (9) and Eq. (8)
  (``a = m Omega^2 / (1 - cos x)``) gives ``Omega(x) = 2 alpha sin x (1 - cos x) / (m (3 sin^2 x
  + cos^2 x))``, and ``da/dx = 0`` is solved by ``mpmath.findroot`` (tau eliminated);
* Eq. (11) in its printed ratio form, cross-multiplied, for the roots and the counts on each
  side (``mpmath.polyroots`` of its interpolated coefficients, Omega from Eq. (8) by findroot);
* Eq. (6) in its printed ratio form for the ring's double-Hopf points, re-solved by
  ``mpmath.findroot`` (4 x 4) at higher precision.
"""

import mpmath
import pytest

from ddecont.models.swarm.special_points import SpecialPoints, _refine, special_points


@pytest.fixture(scope="module")
def pts30():
    return special_points(digits=30)


@pytest.fixture(scope="module")
def pts50():
    return special_points(digits=50, a_max=10.0)


def _one(res, kind, curve):
    got = [p for p in res.points if p["type"] == kind and p["curve"] == curve]
    assert len(got) == 1, [(p["type"], p["curve"]) for p in res.points]
    return got[0]


# --------------------------------------------------------------- paper's equations, typed in
def eq8(a, tau, Om, m=1):
    return m * Om**2 - a * (1 - mpmath.cos(Om * tau))


def eq11_numerator(lam, a, tau, Om, m=1, al=1, be=1):
    """Eq. (11) as printed (ratio form A/B - C/D), cross-multiplied: A D - C B; R from Eq. (9)."""
    r2 = (al - a * mpmath.sin(Om * tau) / Om) / (be * Om**2)
    A = 2 * m * Om * lam - a * mpmath.sin(Om * tau)
    B = m * lam**2 - lam * (al - 3 * be * r2 * Om**2) + a * mpmath.cos(Om * tau)
    C = m * lam**2 - m * Om**2 - lam * (al - be * r2 * Om**2) + a
    D = Om * (al - 3 * be * r2 * Om**2 - 2 * m * lam)
    return A * D - C * B


def eq11_roots(a, tau, Om):
    """Roots of the cross-multiplied Eq. (11): quartic coefficients by exact interpolation."""
    nodes = [mpmath.mpf(k) for k in (-2, -1, 0, 1, 2)]
    V = mpmath.matrix([[z**j for j in range(5)] for z in nodes])
    c = mpmath.lu_solve(V, mpmath.matrix([eq11_numerator(z, a, tau, Om) for z in nodes]))
    return mpmath.polyroots([c[j] for j in range(4, -1, -1)], maxsteps=200, extraprec=200)


def eq6(lam, a, tau, m=1, al=1):
    s = mpmath.sqrt(mpmath.mpf(a) / m)
    E = mpmath.exp(-tau * (lam + 1j * s))
    return ((m * lam**2 + 2 * al * lam - a / 2 * E) / (2 * m * s * lam - a / (2j) * E)
            + (2 * s * (m * lam + al) - a / (2j) * E) / (m * lam**2 - a / 2 * E))


def closed_form_zero_hopf():
    s2 = mpmath.sqrt(2)
    a = (2 + s2) / 4
    Om = (1 + s2) / 2
    return a, 3 * mpmath.pi * (s2 - 1) / 2, Om, mpmath.sqrt(3) * Om


# ------------------------------------------------------------------------------------ tests
def test_default_region_has_the_expected_points(pts30):
    kinds = sorted((p["type"], p["curve"]) for p in pts30.points)
    assert kinds == [("double-hopf", "ring-hopf"), ("turning-point", "rotating-saddle-node"),
                     ("zero-hopf", "rotating-saddle-node")]
    assert all(p["verified"] and not p["reasons"] for p in pts30.points)
    zh = _one(pts30, "zero-hopf", "rotating-saddle-node")
    assert zh["curves"] == ["rotating-saddle-node", "rotating-double-hopf"]
    assert zh["reported_on"] == ["rotating-double-hopf", "rotating-saddle-node"]  # merged
    ring = _one(pts30, "double-hopf", "ring-hopf")
    assert ring["on_envelope"] is False  # two higher Hopf families cross above the boundary
    assert pts30.params["a_min"] == 0.5 and pts30.params["a_max"] == 5.0


def test_zero_hopf_closed_form_all_30_digits(pts30):
    zh = _one(pts30, "zero-hopf", "rotating-saddle-node")
    a, tau, Om, _ = closed_form_zero_hopf()
    with mpmath.workdps(50):
        a, tau, Om, _ = closed_form_zero_hopf()
        for key, exact in (("a", a), ("tau", tau), ("Omega", Om)):
            assert zh[key] == mpmath.nstr(exact, 30, strip_zeros=False), key
            ulp = mpmath.mpf(10) ** (mpmath.floor(mpmath.log10(abs(exact))) - 29)
            assert abs(mpmath.mpf(zh[key]) - exact) <= ulp / 2  # correctly rounded
    assert zh["conditions"] == ["Eq. 8", "c0 = 0", "c3 = 0"]


def test_zero_hopf_axis_roots_double_zero_and_pair(pts30):
    zh = _one(pts30, "zero-hopf", "rotating-saddle-node")
    roots = zh["axis_roots"]
    assert len(roots) == 3 and zh["zero_root_multiplicity"] == 2  # nothing else on the axis
    with mpmath.workdps(50):
        a, tau, Om, w = closed_form_zero_hopf()
        zero = [r for r in roots if abs(mpmath.mpf(r["im"])) < 1e-20]
        assert len(zero) == 1 and zero[0]["multiplicity"] == zero[0]["taylor_multiplicity"] == 2
        pair = sorted((r for r in roots if r is not zero[0]), key=lambda r: float(r["im"]))
        assert [r["multiplicity"] for r in pair] == [1, 1]
        for r, sign in zip(pair, (-1, 1)):
            assert abs(mpmath.mpf(r["im"]) - sign * w) < mpmath.mpf(10) ** -29
            assert abs(mpmath.mpf(r["re"])) < mpmath.mpf(10) ** -25
        # the printed Eq. (11): i w is a root, 0 a double root (N(0) = N'(0) = 0, N''(0) != 0)
        N = lambda z: eq11_numerator(z, a, tau, Om)  # noqa: E731
        assert abs(N(1j * w)) < 1e-40
        assert abs(N(0)) < 1e-40 and abs(mpmath.diff(N, 0)) < 1e-30
        assert abs(mpmath.diff(N, 0, 2)) > 1e-2
    # the argument-principle count in double precision agrees
    assert all(c["agrees"] for c in zh["axis_check"])


def _turning_point_by_max_a(dps):
    """Maximum of a along the saddle-node curve, tau eliminated (see module docstring)."""
    with mpmath.workdps(dps):
        def Om(x):
            return 2 * mpmath.sin(x) * (1 - mpmath.cos(x)) / (3 * mpmath.sin(x)**2 + mpmath.cos(x)**2)

        def a(x):
            return Om(x)**2 / (1 - mpmath.cos(x))

        x = mpmath.findroot(lambda x: mpmath.diff(a, x), mpmath.mpf("2.4766"))
        return a(x), x / Om(x), Om(x), mpmath.diff(a, x, 2)


def test_saddle_node_turning_point_independent(pts30, pts50):
    for res, D in ((pts30, 30), (pts50, 50)):
        tp = _one(res, "turning-point", "rotating-saddle-node")
        with mpmath.workdps(D + 20):
            ai, ti, oi, curvature = _turning_point_by_max_a(D + 20)
            for key, ref in (("a", ai), ("tau", ti), ("Omega", oi)):
                assert abs(mpmath.mpf(tp[key]) - ref) < mpmath.mpf(10) ** (-D + 1) * abs(ref), key
            # it is a maximum of a: the saddle-node curve lies at smaller a
            assert curvature < 0 and abs(eq8(ai, ti, oi)) < mpmath.mpf(10) ** (-D)
    assert float(tp["a"]) == pytest.approx(0.8770831863, abs=1e-10)
    assert float(tp["tau"]) == pytest.approx(1.9782566532, abs=1e-10)


def test_turning_point_axis_roots_and_sides(pts30):
    tp = _one(pts30, "turning-point", "rotating-saddle-node")
    assert len(tp["axis_roots"]) == 1 and tp["zero_root_multiplicity"] == 1
    assert tp["axis_roots"][0]["taylor_multiplicity"] == 1
    sides = {s["side"]["rotating-saddle-node"]: s for s in tp["unstable_sides"]}
    assert sides["+"]["da"] > 0 and abs(sides["+"]["dtau"]) < 1e-12  # normal = +a at a turning point
    # beyond the tip (a > a_tp) no saddle-node curve: the stable side; inside: one real root > 0
    assert (sides["+"]["unstable"], sides["-"]["unstable"]) == (0, 1)


def test_residuals_below_target(pts30, pts50):
    for res, D in ((pts30, 30), (pts50, 50)):
        assert res.digits == D and len(res) >= 3
        for p in res.points:
            assert p["residual"] < 10.0 ** (5 - D), (p["type"], p["residual"])
            assert p["verified"], p["reasons"]
            mant = p["a"].split("e")[0].replace("-", "").replace(".", "").lstrip("0")
            assert len(mant) == D


def _count_eq11(a, tau, Om0):
    Om = mpmath.findroot(lambda o: eq8(a, tau, o), Om0)
    return sum(1 for r in eq11_roots(a, tau, Om) if mpmath.re(r) > 1e-20)


def test_unstable_sides_recounted_with_eq11(pts30):
    with mpmath.workdps(40):
        for p in pts30.points:
            if p["state"] != "rotating":
                continue
            a, tau, Om = (mpmath.mpf(p[k]) for k in ("a", "tau", "Omega"))
            for s in p["unstable_sides"]:
                assert s["unstable"] == _count_eq11(a + s["da"], tau + s["dtau"], Om), (p["type"], s)
    zh = _one(pts30, "zero-hopf", "rotating-saddle-node")
    counts = {tuple(s["side"].values()): s["unstable"] for s in zh["unstable_sides"]}
    # crossing the saddle-node moves one real root; crossing the double-Hopf locus two pairs
    # (true double-Hopf, c0 > 0) or one pair (c0 < 0)
    assert sorted(abs(counts[("+", s)] - counts[("-", s)]) for s in "+-") == [1, 1]
    assert sorted(abs(counts[(s, "+")] - counts[(s, "-")]) for s in "+-") == [2, 4]


def test_ring_double_hopf_points_independent(pts50):
    ring = sorted((p for p in pts50.points if p["state"] == "ring"), key=lambda p: float(p["a"]))
    assert [p["type"] for p in ring] == ["double-hopf", "double-hopf"]
    assert [p["on_envelope"] for p in ring] == [False, True]
    env = ring[1]
    assert float(env["a"]) == pytest.approx(8.8555, abs=1e-4)  # the lowest family switches
    with mpmath.workdps(70):
        for p in ring:
            a, tau = mpmath.mpf(p["a"]), mpmath.mpf(p["tau"])
            w1, w2 = (mpmath.mpf(w) for w in p["omegas"])

            def F(a, tau, w1, w2):
                f1, f2 = eq6(1j * w1, a, tau), eq6(1j * w2, a, tau)
                return [mpmath.re(f1), mpmath.im(f1), mpmath.re(f2), mpmath.im(f2)]

            x = mpmath.findroot(F, (mpmath.mpf(float(a)), mpmath.mpf(float(tau)),
                                    mpmath.mpf(float(w1)), mpmath.mpf(float(w2))))
            for got, ref in zip((a, tau, w1, w2), x):
                assert abs(got - ref) < mpmath.mpf(10) ** -48 * max(1, abs(ref))
            axis = [r for r in p["axis_roots"] if not r["neutral"]]
            assert sorted(float(r["im"]) for r in axis) == sorted([float(w1), float(w2)])
            assert all(r["multiplicity"] == 1 for r in axis)
            neutral = [r for r in p["axis_roots"] if r["neutral"]]
            assert len(neutral) == 1 and abs(mpmath.mpf(neutral[0]["im"]) + mpmath.sqrt(a)) < 1e-45
            counts = {tuple(s["side"].values()): s["unstable"] for s in p["unstable_sides"]}
            for s in "+-":  # complex coefficients: one root crosses each Hopf curve
                assert abs(counts[("+", s)] - counts[("-", s)]) == 1
                assert abs(counts[(s, "+")] - counts[(s, "-")]) == 1
    assert min(s["unstable"] for s in env["unstable_sides"]) == 0  # below the ring's boundary


def test_json_round_trip_and_repr(pts30):
    again = SpecialPoints.from_json(pts30.to_json())
    assert again.to_dict() == pts30.to_dict() and again.digits == 30
    assert "zero-hopf" in repr(pts30) and "SpecialPoints(3 points" in repr(pts30)
    assert len(pts30.of_type("turning-point")) == 1 and pts30.all_verified


def test_point_that_cannot_be_verified_says_why():
    p = {"m": 1.0, "alpha": 1.0, "beta": 1.0, "a_min": 0.5, "a_max": 5.0, "tau_max": 4.5,
         "branch": 0}
    bad = {"state": "rotating", "spec": ("turning", "c0"), "type": "turning-point",
           "curves": ["rotating-saddle-node"], "guess": [3.0, 0.3, 2.5], "reported_on": []}
    out = _refine(bad, p, 30)
    assert out["verified"] is False and out["reasons"]


@pytest.mark.parametrize("kw, name", [({"digits": 10}, "digits"), ({"digits": 30.5}, "digits"),
                                      ({"a_min": 3, "a_max": 2}, "a_min"), ({"m": -1}, "m"),
                                      ({"branch": -1}, "branch"), ({"tau_max": "x"}, "tau_max")])
def test_bad_input_names_the_parameter(kw, name):
    with pytest.raises(ValueError, match=name):
        special_points(**kw)
