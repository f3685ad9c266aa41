"""Roots too far left for spectral collocation, located by the argument principle
(ddecont.roots.spectral_strip), against independent values.

* one delay, a small delayed coefficient: ``lam + a + b exp(-lam tau)``, every root
  ``-a + W_k(-b tau e^{a tau}) / tau`` (Lambert W, scipy), at several delays;
* two variables, two delays: ``det Delta = (lam + a)^2 - b1 b2 exp(-lam (tau1 + tau2))``
  factors into two Lambert-W families; each reported root is also checked by mpmath's
  ``findroot`` at 30 digits on the determinant;
* a partial result (neither method reaches the missing roots): the roots it certified,
  and its claim "the others lie left of Re lam = X" against Lambert W;
* the Nicholson point of the workflows report through the CLI (exit 0, the roots).
"""

import json
import re
import subprocess
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy as sp
from scipy.special import lambertw

from ddecont.characteristic import LAM, CharacteristicFunction
from ddecont.errors import RootCountError
from ddecont.models.file import DDEModel
from ddecont.models.stability import stability
from ddecont.roots.spectral import rightmost_roots

ROOT = Path(__file__).resolve().parents[1]
a, b, t1 = sp.symbols("a b tau1")
SCALAR = CharacteristicFunction(LAM + a + b * sp.exp(-LAM * t1), ("a", "b", "tau1"))


def _order(zs):
    """Decreasing real part (conjugate pairs tied), then decreasing imaginary part."""
    return sorted(zs, key=lambda z: (-round(z.real, 8), -z.imag))


def _lambert(av, bv, tau, branches=range(-8, 8)):
    return _order([-av + complex(lambertw(-bv * tau * np.exp(av * tau), k)) / tau
                   for k in branches])


@pytest.mark.parametrize("tau,bv,k", [(5.0, -7e-12, 3), (8.0, 1e-12, 4), (4.0, 1e-9, 5),
                                      (6.0, -1e-10, 6)])
def test_small_delayed_coefficient_roots_are_lambert_w(tau, bv, k):
    p = {"a": 0.175, "b": bv, "tau1": tau}
    res = rightmost_roots([[-0.175]], [tau], [[[-bv]]], k, cf=SCALAR, params=p)
    ref = _lambert(0.175, bv, tau)[:k]
    assert res.status == "ok" and len(res.roots) == k and res.unstable == 0
    for z, w in zip(res.roots, ref):
        assert abs(z - w) < 1e-10 * (1 + abs(w)), (res.roots, ref)
    assert res.multiplicities == [1] * k and len(res.methods) == k
    assert set(res.methods) <= {"collocation", "argument principle"}


def test_the_strip_search_is_what_finds_them():
    """At tau = 5, b = -7e-12 collocation at N = 384 resolves only the root near -a."""
    p = {"a": 0.175, "b": -7e-12, "tau1": 5.0}
    res = rightmost_roots([[-0.175]], [5.0], [[[7e-12]]], 3, cf=SCALAR, params=p)
    assert res.methods == ["collocation", "argument principle", "argument principle"]
    assert res.nodes == 384 and res.to_dict()["methods"] == res.methods


def test_partial_result_claims_hold():
    """b = 1e-300: the second root lies near Re lam = -698, beyond both methods' reach.
    With partial=True: the one certified root, status 'partial', and a note whose line
    Re lam = -X has the next Lambert-W root to its left."""
    p = {"a": 1.0, "b": 1e-300, "tau1": 1.0}
    with pytest.raises(RootCountError, match="only 1 of the 3 requested roots"):
        rightmost_roots([[-1.0]], [1.0], [[[-1e-300]]], 3, cf=SCALAR, params=p)
    res = rightmost_roots([[-1.0]], [1.0], [[[-1e-300]]], 3, cf=SCALAR, params=p, partial=True)
    ref = _lambert(1.0, 1e-300, 1.0)
    assert res.status == "partial" and len(res.roots) == 1 and abs(res.roots[0] - ref[0]) < 1e-14
    assert "--n-roots 1" in res.note and res.unstable == 0
    x = float(re.search(r"left of Re lam = (\S+) \(", res.note).group(1))
    assert ref[0].real > x > ref[1].real


TWO = """name = "two delays, two variables"
variables = ["x", "y"]
parameters = { a = 0.5, b1 = 1e-5, b2 = 1e-6, tau1 = 2.0, tau2 = 3.0 }
equations = ["-a*x(t) + b1*y(t - tau1)", "b2*x(t - tau2) - a*y(t)"]
equilibrium = { x = 0, y = 0 }
"""


@pytest.mark.parametrize("b2", [1e-6, -1e-6])
def test_two_variables_two_delays_against_lambert_w_and_findroot(tmp_path, b2):
    path = tmp_path / "two.toml"
    path.write_text(TWO)
    av, b1, t_1, t_2, k = 0.5, 1e-5, 2.0, 3.0, 6
    res = stability(DDEModel.from_toml(str(path)), k, params={"b2": b2})
    T, s = t_1 + t_2, np.sqrt(complex(b1 * b2))
    ref = _order([-av + 2 / T * complex(lambertw(sg * T / 2 * s * np.exp(av * T / 2), j))
                  for sg in (1, -1) for j in range(-6, 6)])[:k]
    assert res.status == "ok" and not res.unstable and len(res.rightmost) == k
    assert "argument principle" in res.methods
    mpmath.mp.dps = 30
    det = lambda z: (z + av) ** 2 - b1 * b2 * mpmath.exp(-z * T)  # noqa: E731
    for z, w in zip(res.rightmost, ref):
        assert abs(z - w) < 1e-10 * (1 + abs(w)), (res.rightmost, ref)
        hi = complex(mpmath.findroot(det, mpmath.mpc(w)))
        assert abs(z - hi) < 1e-10 * (1 + abs(hi))


def test_nicholson_point_from_the_workflows_report_via_cli():
    """p = 0.47569932, tau = 5: c = d (1 - ln(p/d)) ~ -7e-12; roots by Lambert W."""
    out = subprocess.run([sys.executable, "-m", "ddecont", "model", "stability",
                          str(ROOT / "examples/models/nicholson.toml"), "--set", "p=0.47569932",
                          "--set", "tau=5", "--n-roots", "4", "--json"],
                         capture_output=True, text=True, cwd=ROOT,
                         env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}, timeout=300)
    assert out.returncode == 0, out.stderr
    d = json.loads(out.stdout)
    c = 0.175 * (1 - np.log(0.47569932 / 0.175))
    ref = _lambert(0.175, -c, 5.0)[:4]
    got = [complex(*z) for z in d["rightmost"]]
    assert all(abs(z - w) < 1e-9 for z, w in zip(got, ref)) and d["status"] == "ok"
    assert d["methods"][0] == "collocation" and "argument principle" in d["methods"]


def test_partial_result_exits_1_with_one_warning_line(tmp_path):
    """tau = 1e-300: the ODE-like root -d + c (c = d (1 - ln(p/d))) and a partial result."""
    out = subprocess.run([sys.executable, "-m", "ddecont", "model", "stability",
                          str(ROOT / "examples/models/nicholson.toml"), "--set", "tau=1e-300",
                          "--json"], capture_output=True, text=True, cwd=ROOT,
                         env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}, timeout=300)
    assert out.returncode == 1
    d = json.loads(out.stdout)
    c = 0.175 * (1 - np.log(8.0 / 0.175))
    assert d["status"] == "partial" and len(d["rightmost"]) == 1 and d["unstable"] == 0
    assert abs(complex(*d["rightmost"][0]) - (c - 0.175)) < 1e-12
    lines = out.stderr.strip().splitlines()
    assert len(lines) == 1 and "warning" in lines[0] and "--n-roots 1" in lines[0]
    assert "delay 1e-300" in lines[0]


@pytest.mark.parametrize("setting,words", [("tau=1e300", "delay 1e+300"),
                                           ("tau=1e6", "delay 1e+06"),
                                           ("d=1e300", "coefficients"),
                                           ("p=1e300", "too many or too large")])
def test_extreme_values_are_named_in_the_users_terms(setting, words):
    out = subprocess.run([sys.executable, "-m", "ddecont", "model", "stability",
                          str(ROOT / "examples/models/nicholson.toml"), "--set", setting],
                         capture_output=True, text=True, cwd=ROOT,
                         env={"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}, timeout=300)
    err = out.stderr.strip().splitlines()
    assert out.returncode == 2 and len(err) == 1 and words in err[0], out.stderr
    assert "not certified" not in err[0] and "proposals" not in err[0]


def test_close_pair_in_a_large_strip_is_two_simple_roots(tmp_path):
    """The whole strip searched (no collocation roots kept): the moments of the large
    rectangle see the pair -0.5 +- 1.1e-5 as one double zero; located again in a small box
    it is the two Lambert-W roots."""
    from ddecont.roots.spectral_strip import strip_roots

    path = tmp_path / "two.toml"
    path.write_text(TWO)
    d = DDEModel.from_toml(str(path)).derive()
    vals = d.point({})
    res = strip_roots(d.cf, vals, 3, [])
    T, s = 5.0, np.sqrt(1e-11)
    ref = _order([-0.5 + 2 / T * complex(lambertw(sg * T / 2 * s * np.exp(0.5 * T / 2), j))
                  for sg in (1, -1) for j in range(-6, 6)])
    assert res.complete and [m for _, m in res.roots] == [1] * len(res.roots)
    assert res.count == len(res.roots) and len(res.roots) >= 3
    for (z, _), w in zip(res.roots[:4], ref):
        assert abs(z - w) < 1e-10 * (1 + abs(w))
