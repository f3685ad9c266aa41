"""`ddecont derive` and the CLI frame: JSON contract, exit codes, no tracebacks."""

import json
import subprocess
import sys

import pytest
import sympy as sp

from ddecont.cli import main

ALLOWED = {"lam", "a", "tau", "m", "alpha", "beta"}


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", "ddecont", *args], capture_output=True, text=True)


@pytest.mark.parametrize("state,family", [("ring", "first-harmonic"), ("rotating", "homogeneous"),
                                          ("rotating", "nonhomogeneous"), ("ring", "other-harmonics")])
def test_derive_json_contract(state, family, capsys):
    assert main(["derive", "--state", state, "--family", family, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["state"] == state and out["family"] == family
    expr = sp.sympify(out["characteristic"])
    allowed = ALLOWED | ({"Omega", "R"} if state == "rotating" else set())
    assert {s.name for s in expr.free_symbols} <= allowed and sp.Symbol("lam") in expr.free_symbols
    for r in out["neutral_roots"]:
        root = sp.sympify(r)
        assert {s.name for s in root.free_symbols} <= allowed
    if state == "rotating":
        eqs = [sp.sympify(e) for e in out["equations"]]
        # Eq. (8) at a known solution: Omega tau = x with x^2 = tau^2 (1 - cos x) (a = m = 1)
        import mpmath
        tau = mpmath.mpf("2.6")
        x = mpmath.findroot(lambda x: x**2 - tau**2 * (1 - mpmath.cos(x)), 3.5)
        val = eqs[0].subs({"Omega": x / tau, "tau": tau, "a": 1, "m": 1})
        assert abs(complex(val)) < 1e-12


def test_first_harmonic_json_string_vanishes_at_neutral_root(capsys):
    main(["derive", "--state", "ring", "--json"])
    out = json.loads(capsys.readouterr().out)
    f = sp.sympify(out["characteristic"])
    root = sp.sympify(out["neutral_roots"][0])
    vals = {"a": sp.Rational(23, 10), "tau": sp.Rational(11, 10), "m": sp.Rational(7, 10), "alpha": sp.Rational(7, 5)}
    val = complex(f.subs("lam", root.subs(vals)).subs(vals).evalf(30))
    assert abs(val) < 1e-20


def test_text_and_latex_output(capsys):
    assert main(["derive", "--state", "ring"]) == 0
    text = capsys.readouterr().out
    assert "f(lam) =" in text and "neutral" in text
    assert main(["derive", "--state", "ring", "--latex"]) == 0
    assert "\\lambda" in capsys.readouterr().out


def test_bad_family_exits_2_without_traceback():
    r = run_cli("derive", "--state", "ring", "--family", "homogeneous")
    assert r.returncode == 2
    assert "does not exist for the ring state" in r.stderr and "Traceback" not in r.stderr


def test_version():
    r = run_cli("--version")
    assert r.returncode == 0 and r.stdout.startswith("ddecont ")
