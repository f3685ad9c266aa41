"""mpmath normal forms, l1 along Hopf points, and generalized-Hopf (Bautin) points."""

import math

import mpmath
import pytest

from ddecont.models.file import DDEModel
from ddecont.models.normal_form import first_lyapunov, generalized_hopf, lyapunov_along

PI = math.pi


def wright():
    return DDEModel(["y"], ["-alpha*y(t - 1)*(1 + y(t))"], {"alpha": 1.5}, {"y": 0})


def test_mp_matches_closed_form_at_30_and_50_digits():
    """Wright's equation at alpha = omega = pi/2 given to dps digits:
    l1 = -2 (3 pi - 2) / (5 (4 + pi^2)) (see test_normal_form_closed)."""
    m = wright()
    nf_f = first_lyapunov(m, {"alpha": PI / 2}, PI / 2)
    for dps in (30, 50):
        with mpmath.workdps(dps + 10):
            half_pi = mpmath.nstr(mpmath.pi / 2, dps + 10)
            closed = -2 * (3 * mpmath.pi - 2) / (5 * (4 + mpmath.pi ** 2))
            nf = first_lyapunov(m, {"alpha": half_pi}, half_pi, dps=dps)
            assert abs(nf.mp["l1"] - closed) < mpmath.mpf(10) ** (2 - dps)
    assert nf_f.l1 == pytest.approx(float(closed), rel=1e-14)


@pytest.mark.parametrize("path", ["examples/models/mackey_glass.toml",
                                  "examples/models/two_neuron.toml"])
def test_float_and_mp_agree_and_mp_is_self_consistent(path):
    """The float result agrees with the mpmath one to ~1e-12; mpmath at 30 and 45 digits
    (Hopf point refined at each precision) agree to 1e-28."""
    m = DDEModel.from_toml(path)
    if "mackey" in path:   # the file's comment: c = gamma (1 - n (1 - gamma/beta))
        c = 1 - 9.65 * 0.5
        omega = math.sqrt(c * c - 1)
        params = {"tau": math.acos(1 / c) / omega}
    else:   # (lam + 1)^2 = a b e^{-2 lam tau}, a b = -2.25: 1 + i w = 1.5 i e^{-i w tau}
        omega = math.sqrt(1.5 ** 2 - 1)
        params = {"tau": (PI / 2 - math.atan(omega)) / omega}
    nf_f = first_lyapunov(m, params, omega)
    nf30 = first_lyapunov(m, params, omega, dps=30, refine="tau")
    nf45 = first_lyapunov(m, params, omega, dps=45, refine="tau")
    assert nf_f.l1 == pytest.approx(nf30.l1, rel=1e-11)
    with mpmath.workdps(50):
        assert abs(nf30.mp["l1"] - nf45.mp["l1"]) < mpmath.mpf(10) ** -28 * abs(nf45.mp["l1"])
        assert abs(nf30.mp["omega"] - nf45.mp["omega"]) < mpmath.mpf(10) ** -28
    assert nf_f.criticality == nf30.criticality != "degenerate"


def test_linear_model_is_degenerate():
    """The damped oscillator with delayed feedback is linear: c1 = 0, degenerate."""
    m = DDEModel.from_toml("examples/models/oscillator.toml")
    # Hopf of lam^2 + 2 zeta lam + 1 + k e^{-lam tau}: solve for (omega, k) at tau = 1
    from ddecont.bifurcation import hopf_system
    sys_ = hopf_system(m.characteristic, "k", "tau").fix(tau=1.0)
    w, k = sys_.solve({"omega": 1.2, "k": 0.5})
    nf = first_lyapunov(m, {"k": k, "tau": 1.0}, abs(w))
    assert nf.c1 == 0 and nf.criticality == "degenerate"


def _rotating_model(tau=math.pi):
    """w' = (mu + i) w + b w(t - tau) + (nu + i g)|w|^2 w; b = 1/2, tau = pi: Hopf at
    mu = 0, omega = 1/2 for every nu, and c1 = 2 (nu + i g) / D, D = 1 + b tau e^{-i w tau}
    (test_normal_form_closed), so l1 = 0 at nu* = g b tau sin(w tau) / (1 + b tau cos(w tau))
    = g pi / 2: the rotating-wave branch turns back there."""
    eqs = ["mu*x(t) - y(t) + b*x(t - tau) + (x(t)**2 + y(t)**2)*(nu*x(t) - g*y(t))",
           "x(t) + mu*y(t) + b*y(t - tau) + (x(t)**2 + y(t)**2)*(g*x(t) + nu*y(t))"]
    return DDEModel(["x", "y"], eqs, {"mu": 0.0, "b": 0.5, "tau": tau, "nu": -1.0, "g": 1.0},
                    {"x": 0, "y": 0})


def test_lyapunov_along_and_bautin_closed_form():
    m = _rotating_model()
    pts = [{"omega": 0.5, "mu": 0.0, "nu": nu} for nu in (1.0, 1.3, 1.8, 2.2)]
    along = lyapunov_along(m, pts)
    assert along.sign_changes == [(1, 2)]
    assert [p["criticality"] for p in along.points] == ["supercritical"] * 2 + ["subcritical"] * 2
    bp = generalized_hopf(m, "mu", "nu", along.points[1], along.points[2], dps=30)
    assert bp.converged
    # closed form at the float value of tau (tau = pi rounded): Hopf point in mpmath
    with mpmath.workdps(40):
        tau, b = mpmath.mpf(math.pi), mpmath.mpf(0.5)
        w = mpmath.findroot(lambda w: w - 1 + b * mpmath.sin(w * tau), 0.5)
        nu_star = b * tau * mpmath.sin(w * tau) / (1 + b * tau * mpmath.cos(w * tau))
        mu_star = -b * mpmath.cos(w * tau)
        assert abs(mpmath.mpf(bp.mp[2]) - nu_star) < 1e-25
        assert abs(mpmath.mpf(bp.mp[1]) - mu_star) < 1e-25
        assert abs(mpmath.mpf(bp.mp[0]) - w) < 1e-25
    assert bp["nu"] == pytest.approx(PI / 2, abs=1e-10)
    assert bp.to_dict()["type"] == "generalized-hopf"


def test_bautin_scalar_quadratic_cubic():
    """x' = -a x(t - 1) + beta x^2 - gam x^3 at a = omega = pi/2 (beta = 1).

    By hand: B(u, v) = 2 beta u0 v0, C = -6 gam u0 v0 w0, phi = (1, -i),
    Delta(2 i w) = i pi - pi/2, Delta(0) = pi/2, p = 1/(1 + i pi/2):
    Re c1 = [beta^2 (72/(5 pi) - 8/5) - 6 gam] / (2 (1 + pi^2/4)), so l1 = 0 at
    gam* = beta^2 (12/(5 pi) - 4/15); the Hopf line a = pi/2 does not depend on gam.
    """
    m = DDEModel(["x"], ["-a*x(t - 1) + beta*x(t)**2 - gam*x(t)**3"],
                 {"a": 1.5, "beta": 1.0, "gam": 0.0}, {"x": 0})
    gstar = 12 / (5 * PI) - 4 / 15
    for gam in (0.2, 0.9):
        nf = first_lyapunov(m, {"a": PI / 2, "gam": gam}, PI / 2)
        re_c1 = (72 / (5 * PI) - 8 / 5 - 6 * gam) / (2 * (1 + PI ** 2 / 4))
        assert nf.c1.real == pytest.approx(re_c1, rel=1e-12)
    bp = generalized_hopf(m, "a", "gam", {"omega": PI / 2, "a": PI / 2, "gam": 0.2},
                          {"omega": PI / 2, "a": PI / 2, "gam": 0.9}, dps=30)
    assert bp.converged
    assert bp["gam"] == pytest.approx(gstar, abs=1e-12)
    assert bp["a"] == pytest.approx(PI / 2, abs=1e-12)
    assert bp["omega"] == pytest.approx(PI / 2, abs=1e-12)
    with mpmath.workdps(40):
        assert abs(mpmath.mpf(bp.mp[2]) - (12 / (5 * mpmath.pi) - mpmath.mpf(4) / 15)) < 1e-25


def test_lyapunov_along_reports_undefined_points():
    m = wright()
    out = lyapunov_along(m, [{"omega": PI / 2, "alpha": PI / 2}, {"omega": 1.0, "alpha": 1.0}])
    assert out.points[0]["criticality"] == "supercritical"
    assert out.points[1]["l1"] is None and "not a Hopf point" in out.points[1]["normal_form_error"]
    assert out.sign_changes == []


def test_hopf_curve_criticality_on_a_stability_locus():
    """The quadratic-cubic scalar model's Hopf locus a(gam) = pi/2 from
    ``stability_locus``: l1 > 0 below gam* = 12/(5 pi) - 4/15, < 0 above; one
    generalized-Hopf special point at gam* (closed form, test_bautin_scalar_quadratic_cubic)."""
    from ddecont.models.analysis import stability_locus
    from ddecont.models.normal_form import hopf_curve_criticality
    m = DDEModel(["x"], ["-a*x(t - 1) + beta*x(t)**2 - gam*x(t)**3"],
                 {"a": 1.5, "beta": 1.0, "gam": 0.0}, {"x": 0})
    curve = stability_locus(m, "hopf", "gam", "a", (0.0, 1.0), (0.5, 3.0), n=9)
    out = hopf_curve_criticality(m, curve)
    gstar = 12 / (5 * PI) - 4 / 15
    for p in out["points"]:
        assert p["criticality"] == ("subcritical" if p["gam"] < gstar else "supercritical")
    (bp,) = out["special_points"]
    assert bp["type"] == "generalized-hopf" and bp["converged"]
    assert bp["gam"] == pytest.approx(gstar, abs=1e-12)
    assert bp["a"] == pytest.approx(PI / 2, abs=1e-12)
