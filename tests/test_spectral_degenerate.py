"""Degenerate spectra in ddecont.roots.spectral, against independent values.

* ``det Delta`` a polynomial at the parameter values (a delayed coefficient 0, a
  triangular or nilpotent delayed coupling, commensurate delays cancelling): all its
  roots, checked against closed forms and ``numpy.roots``, with ``roots_exist``/``note``;
* a tiny but non-zero delayed term: infinitely many roots, the far ones out of the
  collocation's reach -- an error naming that, and the near root against Lambert W;
* multiple roots: multiplicities certified by disc counts (a squared determinant with a
  Jordan-type quadruple root at 0, its double real root against brentq);
* real roots of real systems have ``Im`` exactly 0 (Lambert W real branches); a complex
  system's nearly real root keeps its imaginary part (Lambert W of a complex argument).
"""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq
from scipy.special import lambertw

from ddecont.characteristic import LAM, CharacteristicFunction, NeutralRoot
from ddecont.errors import RootCountError
from ddecont.roots.delay_free import determinant_polynomial
from ddecont.roots.spectral import rightmost_roots

ROOT = Path(__file__).resolve().parents[1]
a, b, c, t1, t2 = sp.symbols("a b c tau1 tau2")
SCALAR = CharacteristicFunction(LAM + a + b * sp.exp(-LAM * t1), ("a", "b", "tau1"))


def _cli(tmp_path, text, *args):
    model = tmp_path / "m.toml"
    model.write_text(text)
    return subprocess.run([sys.executable, "-m", "ddecont", "model", "stability", str(model),
                           *args], capture_output=True, text=True,
                          env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin",
                               "DDECONT_CACHE_DIR": str(tmp_path / "c")})


def test_vanishing_delayed_term_gives_its_one_root():
    """x' = -a x - b x(t - tau) with b = 0: det Delta = lam + a, one root -a, K = 5 asked."""
    p = {"a": 1.3, "b": 0.0, "tau1": 1.0}
    res = rightmost_roots([[-1.3]], [1.0], [[[0.0]]], 5, cf=SCALAR, params=p)
    assert res.roots == [-1.3] and res.roots[0].imag == 0.0
    assert res.roots_exist == 1 and res.multiplicities == [1] and res.unstable == 0
    assert "only 1 distinct root" in res.note and "5 were asked for" in res.note
    assert res.certified_list


def test_model_file_zero_delay_cli(tmp_path):
    text = ('variables = ["x"]\nparameters = {a = 1.0, b = 0.0, tau = 1.0}\n'
            'equations = ["-a*x(t) - b*x(t - tau)"]\nequilibrium = {x = "0"}\n')
    out = _cli(tmp_path, text, "--json")
    assert out.returncode == 0, out.stderr
    res = json.loads(out.stdout)
    assert res["rightmost"] == [[-1.0, 0.0]] and res["roots_exist"] == 1 and res["note"]
    txt = _cli(tmp_path, text)
    assert txt.returncode == 0 and "only 1 distinct root" in txt.stdout
    # b = 0.5: infinitely many roots again (Lambert W: lam = -a + W(-b tau e^{a tau}) / tau)
    res = json.loads(_cli(tmp_path, text, "--json", "--set", "b=0.5", "--n-roots", "4").stdout)
    ref = [-1 + complex(lambertw(-0.5 * np.e, k)) for k in (0, -1, 1, -2)]
    got = [complex(*z) for z in res["rightmost"]]
    assert res["roots_exist"] is None and res["note"] == "" and len(got) == 4
    for z in ref[:2]:
        assert min(abs(z - w) for w in got) < 1e-11


@pytest.mark.parametrize("cval", [0.0, -0.5, 0.7])
def test_nilpotent_delayed_coupling_double_root(cval):
    """x' = c x + y(t - tau), y' = c y: det Delta = (lam - c)^2 (a Jordan block), one root."""
    cf = CharacteristicFunction(sp.expand((LAM - c) ** 2 + 0 * sp.exp(-LAM * t1)), ("c", "tau1"))
    A0 = cval * np.eye(2)
    A1 = np.array([[0.0, 1.0], [0.0, 0.0]])
    res = rightmost_roots(A0, [1.0], [A1], 3, cf=cf, params={"c": cval, "tau1": 1.0})
    assert len(res.roots) == 1 and res.multiplicities == [2] and res.roots_exist == 2
    assert abs(res.roots[0] - cval) < 1e-7  # a Jordan double root: sqrt(eps) accuracy
    assert res.unstable == (2 if cval > 0 else 0)
    assert [k for _, k in res.on_axis] == ([2] if cval == 0 else [])


def test_triangular_delayed_coupling_against_numpy_roots():
    """x' = -x + y(t - tau), y' = -2 y + 3 z, z' = -z/2: det Delta = (lam+1)(lam+2)(lam+1/2)."""
    A0 = np.array([[-1.0, 0, 0], [0, -2.0, 3.0], [0, 0, -0.5]])
    A1 = np.zeros((3, 3))
    A1[0, 1] = 1.0
    A1[1, 2] = -4.0  # upper triangular: the delays never reach the diagonal
    cf = CharacteristicFunction((LAM + 1) * (LAM + 2) * (LAM + sp.Rational(1, 2))
                                + 0 * sp.exp(-LAM * t1), ("tau1",))
    res = rightmost_roots(A0, [2.0], [A1], 6, cf=cf, params={"tau1": 2.0})
    ref = sorted(np.roots(np.poly(np.diag(A0))).real, reverse=True)
    assert np.allclose(res.roots, ref, atol=1e-12) and res.roots_exist == 3
    assert all(z.imag == 0.0 for z in res.roots)
    np.testing.assert_allclose(determinant_polynomial(A0, [2.0], [A1]), np.poly(np.diag(A0)),
                               atol=1e-14)


def test_commensurate_delays_cancelling():
    """A complex 2x2 system with det Delta = lam^2 + exp(-2 lam tau1) - exp(-lam tau2):
    a polynomial (lam^2) exactly when tau2 = 2 tau1, not otherwise."""
    A0 = np.array([[0.0, 1.0], [0.0, 0.0]])
    A1 = np.diag([1j, -1j])
    A2 = np.array([[0.0, 0.0], [1.0, 0.0]])
    lam = sp.Symbol("lam")
    z1, z2 = sp.symbols("z1 z2")
    M = lam * sp.eye(2) - sp.Matrix(A0) - z1 * sp.Matrix(A1) - z2 * sp.Matrix(A2)
    assert sp.expand(M.det() - (lam**2 + z1**2 - z2)) == 0  # the claimed determinant
    np.testing.assert_array_equal(determinant_polynomial(A0, [1.0, 2.0], [A1, A2]), [1, 0, 0])
    assert determinant_polynomial(A0, [1.0, 2.1], [A1, A2]) is None
    assert determinant_polynomial([[-1.0]], [1.0], [[[1e-300]]]) is None  # exact, not rounded


def test_tiny_delayed_term_too_far_left_is_an_error_naming_it():
    """b = 1e-300: infinitely many roots, all but one near Re lam = ln(1e-300) / tau."""
    p = {"a": 1.0, "b": 1e-300, "tau1": 1.0}
    res = rightmost_roots([[-1.0]], [1.0], [[[-1e-300]]], 1, cf=SCALAR, params=p)
    ref = -1.0 + complex(lambertw(-1e-300 * np.e, 0))
    assert abs(res.roots[0] - ref) < 1e-14 and res.roots_exist is None
    with pytest.raises(RootCountError, match="only 1 of the 3 requested roots were resolved"):
        rightmost_roots([[-1.0]], [1.0], [[[-1e-300]]], 3, cf=SCALAR, params=p)


def test_jordan_quadruple_root_certified():
    """Two copies of g = lam^2 - lam + 1 - e^{-lam tau} at tau = 1: g(0) = g'(0) = 0, so
    lam = 0 is 4-fold in det = g^2 (2 declared neutral); the double real root of g^2 is
    g's real root (brentq)."""
    g = LAM**2 - LAM + 1 - sp.exp(-LAM * t1)
    cf = CharacteristicFunction(sp.expand(g**2), ("tau1",),
                                neutral_roots=(NeutralRoot(sp.Integer(0), 2, "translation"),))
    A0 = np.array([[0, 0, 1.0, 0], [0, 0, 0, 1], [-1, 0, 1, 0], [0, -1, 0, 1]])
    A1 = np.zeros((4, 4))
    A1[2, 0] = A1[3, 1] = 1.0
    res = rightmost_roots(A0, [1.0], [A1], 2, cf=cf, params={"tau1": 1.0})
    assert res.multiplicities == [2, 2] and res.unstable == 0
    assert [k for _, k in res.on_axis] == [2] and abs(res.roots[0]) < 1e-6
    x = brentq(lambda v: v * v - v + 1 - np.exp(-v), -3.0, -1.0, xtol=1e-15)
    assert abs(res.roots[1] - x) < 1e-10


def test_failed_multiplicity_certificate_falls_back(monkeypatch):
    """A disc count that disagrees with the cluster size is not trusted: each proposal is
    polished alone, and the roots are still the Lambert-W ones (each double)."""
    import ddecont.roots.spectral_polish as polish

    calls = []
    monkeypatch.setattr(polish, "disc_count", lambda *args: calls.append(args) or -1)
    cf = CharacteristicFunction(sp.expand((LAM + a * sp.exp(-LAM * t1)) ** 2), ("a", "tau1"))
    res = rightmost_roots(np.zeros((2, 2)), [1.0], [-2.0 * np.eye(2)], 4, cf=cf,
                          params={"a": 2.0, "tau1": 1.0})
    ref = sorted((complex(lambertw(-2.0, k)) for k in range(-3, 3)),
                 key=lambda z: (-round(z.real, 10), -z.imag))[:4]
    assert calls and np.allclose(res.roots, ref, atol=1e-8) and res.multiplicities == [2] * 4


def test_real_roots_of_a_real_system_have_zero_imaginary_part():
    """x' = -a x(t - tau), a tau < 1/e: two real roots W_0, W_{-1} (-a tau) / tau."""
    cf = CharacteristicFunction(LAM + a * sp.exp(-LAM * t1), ("a", "tau1"))
    res = rightmost_roots([[0.0]], [1.0], [[[-0.3]]], 4, cf=cf, params={"a": 0.3, "tau1": 1.0})
    for z, k in zip(res.roots[:2], (0, -1)):
        assert z.imag == 0.0 and abs(z.real - lambertw(-0.3, k).real) < 1e-13


def test_complex_system_keeps_its_imaginary_part():
    """x' = i e x - a x(t - tau): lam = i e + W(-a tau e^{-i e tau}) / tau, Im ~ 1e-12."""
    e, av = 1e-12, 0.3
    cf = CharacteristicFunction(LAM - sp.I * c + a * sp.exp(-LAM * t1), ("a", "c", "tau1"))
    res = rightmost_roots([[1j * e]], [1.0], [[[-av]]], 2, cf=cf,
                          params={"a": av, "c": e, "tau1": 1.0})
    ref = 1j * e + complex(lambertw(-av * np.exp(-1j * e), 0))
    assert res.roots[0].imag != 0.0 and abs(res.roots[0].imag - ref.imag) < 1e-14


def test_swarm_mean_field_all_roots_double():
    """det Delta = g(lam)^2, g = lam^2 - lam + 1 - e^{-2 lam}: the 16 rightmost roots are g's
    (mpmath findroot at 30 digits), each certified double (two clusters meeting at one root
    once made it 4)."""
    import mpmath

    g = LAM**2 - LAM + 1 - sp.exp(-LAM * t1)
    cf = CharacteristicFunction(sp.expand(g**2), ("tau1",),
                                neutral_roots=(NeutralRoot(sp.Integer(0), 2, "translation"),))
    A0 = np.array([[0, 0, 1.0, 0], [0, 0, 0, 1], [-1, 0, 1, 0], [0, -1, 0, 1]])
    A1 = np.zeros((4, 4))
    A1[2, 0] = A1[3, 1] = 1.0
    res = rightmost_roots(A0, [2.0], [A1], 16, cf=cf, params={"tau1": 2.0})
    assert res.multiplicities == [2] * 16
    with mpmath.workdps(30):
        for z in res.roots:
            w = mpmath.findroot(lambda v: v * v - v + 1 - mpmath.exp(-2 * v), mpmath.mpc(z))
            assert abs(complex(w) - z) < 1e-11 * (1 + abs(z))
