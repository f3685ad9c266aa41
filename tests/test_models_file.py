"""User DDE models (ddecont.models.file) against known results.

Every expected value is written here independently of the derivation: closed-form
characteristic functions, Hopf loci solved by hand, Lambert-W roots (scipy).
"""

import mpmath
import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq
from scipy.special import lambertw

from ddecont.characteristic import LAM
from ddecont.models.analysis import stability, stability_locus
from ddecont.models.file import DDEModel
from ddecont.models.points import refine_points

EX = "examples/models/"


@pytest.fixture(autouse=True)
def _cwd(monkeypatch, request):
    monkeypatch.chdir(request.config.rootpath)


def same(expr, text, **syms):
    loc = {s: sp.Symbol(s) for s in syms.get("names", [])}
    return sp.simplify(expr - sp.sympify(text, locals={**loc, "lam": LAM})) == 0


def test_oscillator_minimal_file_and_python_api_agree():
    m = DDEModel.from_toml(EX + "oscillator.toml")
    d = m.derive()
    assert d.equilibrium_kind == "symbolic"
    assert same(d.determinant, "lam**2 + 2*zeta*lam + 1 + k*exp(-lam*tau)",
                names=["zeta", "k", "tau"])
    x, v = sp.Function("x"), sp.Function("v")
    t, zeta, k, tau = sp.symbols("t zeta k tau")
    m2 = DDEModel(["x", "v"], [v(t), -2 * zeta * v(t) - x(t) - k * x(t - tau)],
                  {"zeta": 0.1, "k": 0.5, "tau": 1.0})  # equilibrium solved for
    assert sp.simplify(m2.derive().determinant - d.determinant) == 0


def oscillator_lowest_tau(k, zeta=0.1):
    """Lowest tau of lam^2 + 2 zeta lam + 1 + k e^{-lam tau} = 0 at lam = i w."""
    best = (np.inf, None)
    for u in np.roots([1, 4 * zeta**2 - 2, 1 - k**2]):
        if abs(u.imag) > 1e-12 or u.real <= 0:
            continue
        w = np.sqrt(u.real)
        ang = np.arctan2(2 * zeta * w, w**2 - 1) % (2 * np.pi)  # k e^{-i w tau} = w^2-1 - 2i zeta w
        best = min(best, (ang / w, w))
    return best


def test_oscillator_hopf_locus_closed_form():
    m = DDEModel.from_toml(EX + "oscillator.toml")
    c = stability_locus(m, "hopf", "k", "tau", (0.3, 1.0), (0.0, 10.0), n=5)
    assert len(c.points) == 5
    for p in c.points:
        tau, w = oscillator_lowest_tau(p["k"])
        assert p["tau"] == pytest.approx(tau, abs=1e-9)
        assert p["omega"] == pytest.approx(w, abs=1e-9)


def test_hutchinson_hopf_at_r_tau_pi_over_2():
    m = DDEModel.from_toml(EX + "hutchinson.toml")
    assert same(m.derive().determinant, "lam + r*exp(-lam*tau)", names=["r", "tau"])
    assert stability(m, r=1.0, tau=0.95 * np.pi / 2).stable
    assert stability(m, r=1.0, tau=1.05 * np.pi / 2).unstable == 2
    c = stability_locus(m, "hopf", "r", "tau", (0.5, 2.0), (0.0, 5.0), n=4)
    for p in c.points:  # tau = pi / (2 r), omega = r = pi / (2 tau)
        assert p["tau"] == pytest.approx(np.pi / (2 * p["r"]), abs=1e-9)
        assert p["omega"] == pytest.approx(np.pi / (2 * p["tau"]), abs=1e-9)


def test_hutchinson_equilibrium_solved_with_guess():
    text = open(EX + "hutchinson.toml").read().replace('equilibrium = { x = "K" }',
                                                       "equilibrium_guess = { x = 0.9 }")
    d = DDEModel.from_string(text).derive()
    assert d.equilibrium_source == "solved" and d.equilibrium["x"] == sp.Symbol("K")


def test_hayes_boundary_and_bt_to_30_digits():
    m = DDEModel.from_toml(EX + "hayes.toml")
    tau = 1.0
    h = stability_locus(m, "hopf", "a", "b", (-2, 1.5), (-5.0, 0.0), n=15)
    assert h.points and max(p["a"] for p in h.points) <= 1 / tau
    for p in h.points:  # a = w cot(w tau), b = -w / sin(w tau)
        w = p["omega"]
        assert p["a"] == pytest.approx(w / np.tan(w * tau), abs=1e-9)
        assert p["b"] == pytest.approx(-w / np.sin(w * tau), abs=1e-9)
    f = stability_locus(m, "fold", "a", "b", (-2, 1.5), (-5.0, 5.0), n=8)
    for p in f.points:
        assert p["b"] == pytest.approx(-p["a"], abs=1e-10)
    bt = [s for s in h.special_points if s["type"] == "bogdanov-takens"]
    assert len(bt) == 1
    (r,) = refine_points(m, type("C", (), {**h.__dict__, "special_points": bt})(), 30)
    assert r["converged"]
    assert abs(mpmath.mpf(r["a"]) - 1 / mpmath.mpf(tau)) < mpmath.mpf(10) ** -25
    assert abs(mpmath.mpf(r["b"]) + 1 / mpmath.mpf(tau)) < mpmath.mpf(10) ** -25


def test_two_neuron_rightmost_root_lambert_w():
    m = DDEModel.from_toml(EX + "two_neuron.toml")
    assert same(m.derive().determinant, "(lam + 1)**2 - a*b*exp(-2*lam*tau)",
                names=["a", "b", "tau"])
    for a, b, tau in ((-1.5, 1.5, 1.0), (0.8, 0.9, 0.7), (-0.5, 0.5, 2.0)):
        res = stability(m, a=a, b=b, tau=tau)
        s = np.sqrt(complex(a * b))
        # lam + 1 = +-s e^{-lam tau}: lam = -1 + W_j(+-s tau e^tau) / tau
        cands = [-1 + complex(lambertw(sg * s * tau * np.exp(tau), j)) / tau
                 for sg in (1, -1) for j in range(-3, 4)]
        assert res.rightmost[0].real == pytest.approx(max(z.real for z in cands), abs=1e-8)
        assert res.stable == (max(z.real for z in cands) < 0)


def test_two_neuron_hopf_locus():
    m = DDEModel.from_toml(EX + "two_neuron.toml")
    b = 1.5
    c = stability_locus(m, "hopf", "a", "tau", (-3, -1.0), (0.0, 6.0), n=5)
    assert len(c.points) == 5
    for p in c.points:
        ab = p["a"] * b
        w = np.sqrt(-ab - 1)  # |1 + i w|^2 = |ab|
        # e^{-2 i w tau} = (1 + i w)^2 / (ab): lowest tau > 0
        tau = (-np.angle((1 + 1j * w) ** 2 / ab) % (2 * np.pi)) / (2 * w)
        assert p["omega"] == pytest.approx(w, abs=1e-9)
        assert p["tau"] == pytest.approx(tau, abs=1e-9)


def test_swarm_mean_field_characteristic_and_hopf():
    m = DDEModel.from_toml(EX + "swarm_meanfield.toml")
    d = m.derive()
    assert same(d.determinant, "(m*lam**2 - alpha*lam + a - a*exp(-lam*tau))**2 / m**2",
                names=["m", "alpha", "a", "tau"])
    (nr,) = d.cf.neutral_roots
    assert nr.value == 0 and nr.multiplicity == 2
    c = stability_locus(m, "hopf", "a", "tau", (1.0, 3.0), (0.0, 4.0), n=4)
    assert c.points
    mm, al = 1.0, 1.0
    for p in c.points:
        a = p["a"]
        w = np.sqrt(2 * mm * a - al**2) / mm  # |a - m w^2 + i(-alpha w)| = a
        tau = (np.arctan2(al * w / a, 1 - mm * w**2 / a) % (2 * np.pi)) / w
        assert p["omega"] == pytest.approx(w, abs=1e-8)
        assert p["tau"] == pytest.approx(tau, abs=1e-8)


def test_mackey_glass_hopf():
    m = DDEModel.from_toml(EX + "mackey_glass.toml")
    d = m.derive()
    assert d.equilibrium_kind == "symbolic"
    beta, gamma = 2.0, 1.0
    c = stability_locus(m, "hopf", "n", "tau", (6.0, 12.0), (0.0, 3.0), n=4)
    assert len(c.points) == 4
    for p in c.points:
        cc = gamma * (1 - p["n"] + p["n"] * gamma / beta)
        w = np.sqrt(cc**2 - gamma**2)
        assert p["omega"] == pytest.approx(w, abs=1e-9)
        assert p["tau"] == pytest.approx(np.arccos(gamma / cc) / w, abs=1e-9)


def test_numeric_equilibrium_matches_brentq_and_lambert_w():
    m = DDEModel(["x"], ["-x(t) + a*tanh(x(t - tau)) + c"], {"a": -3.0, "c": 0.4, "tau": 1.0})
    d = m.derive()
    assert d.equilibrium_kind == "numeric"
    for tau in (0.3, 1.2):
        xs = brentq(lambda x: -x - 3.0 * np.tanh(x) + 0.4, -5, 5)
        assert d.solve_equilibrium(tau=tau)["x"] == pytest.approx(xs, abs=1e-10)
        bb = -3.0 / np.cosh(xs) ** 2  # lam + 1 - bb e^{-lam tau}
        lam = -1 + complex(lambertw(bb * tau * np.exp(tau), 0)) / tau
        res = stability(m, tau=tau)
        assert res.rightmost[0].real == pytest.approx(lam.real, abs=1e-8)
    # its Hopf locus in (a, tau) with the equilibrium as extra unknowns
    c = stability_locus(m, "hopf", "a", "tau", (-4.0, -3.0), (0.05, 3.0), n=3)
    for p in c.points:
        xs = brentq(lambda x: -x + p["a"] * np.tanh(x) + 0.4, -5, 5)
        bb = p["a"] / np.cosh(xs) ** 2
        w = np.sqrt(bb**2 - 1)
        assert p["omega"] == pytest.approx(w, abs=1e-8)
        assert p["tau"] == pytest.approx(np.arccos(1 / bb) / w, abs=1e-8)


def test_heaviside_of_a_state_linearises_away_from_the_jump_and_is_refused_at_it():
    """d/dx Heaviside = DiracDelta: 0 away from the jump, so x' = -x + a H(x(t - tau) - 1/2)
    + b x(t - tau) about x* = 0 has f = lam + 1 - b e^{-lam tau} (Lambert W); an
    equilibrium on the jump is refused with a message, not a NameError."""
    from ddecont.models.file import ModelError

    text = ('variables = ["x"]\nparameters = { a = 1.0, b = 0.5, tau = 1.0 }\n'
            'equations = ["-x(t) + a*Heaviside(x(t - tau) - 0.5) + b*x(t - tau)"]\n'
            'equilibrium = { x = 0.0 }\n')
    res = stability(DDEModel.from_string(text), 1)
    b, tau = 0.5, 1.0
    want = -1 + lambertw(b * tau * np.exp(tau), 0) / tau   # lam + 1 = b e^{-lam tau}
    assert res.unstable == 0 and abs(res.rightmost[0] - want) < 1e-10
    on_jump = text.replace("a = 1.0, b = 0.5", "a = 2.0, b = 0.0").replace(  # H(0) = 1/2
        "{ x = 0.0 }", "{ x = 1.0 }").replace("- 0.5) +", "- 1.0) +")
    with pytest.raises(ModelError, match="not differentiable at the equilibrium"):
        stability(DDEModel.from_string(on_jump), 1)
