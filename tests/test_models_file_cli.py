"""``ddecont model ...`` and bad model files: exit code 2 with a located one-line message."""

import json

import numpy as np
import pytest

from ddecont.cli import main

EX = "examples/models/"
GOOD = '''variables = ["x", "v"]
parameters = { zeta = 0.1, k = 0.5, tau = 1.0 }
equations = ["v(t)", "-2*zeta*v(t) - x(t) - k*x(t - tau)"]
'''


@pytest.fixture(autouse=True)
def _cwd(monkeypatch, request):
    monkeypatch.chdir(request.config.rootpath)


def run(capsys, *argv):
    rc = main(list(argv))
    out, err = capsys.readouterr()
    return rc, out, err


def test_stability_json_hutchinson(capsys):
    # r tau = 1.6 > pi/2: one unstable pair; rightmost root of lam + e^{-1.6 lam}
    rc, out, _ = run(capsys, "model", "stability", EX + "hutchinson.toml", "--set", "tau=1.6",
                     "--json")
    d = json.loads(out)
    assert rc == 0 and d["stable"] is False and d["unstable"] == 2
    from scipy.special import lambertw
    lam = complex(lambertw(-1.6, 0)) / 1.6  # lam e^{lam tau} = -1
    assert d["rightmost"][0][0] == pytest.approx(lam.real, abs=1e-8)
    rc, out, _ = run(capsys, "model", "stability", EX + "hutchinson.toml", "--set", "tau=1.5",
                     "--json")
    assert json.loads(out)["stable"] is True


def test_curve_json_keys_and_values(capsys):
    rc, out, _ = run(capsys, "model", "curve", "hopf", EX + "hutchinson.toml", "--free", "r",
                     "tau", "--range", "r", "0.5", "2", "--p2-max", "5", "--n", "3", "--json")
    d = json.loads(out)
    assert rc == 0 and len(d["points"]) == 3
    for p in d["points"]:
        assert set(p) == {"r", "tau", "omega"}
        assert p["tau"] == pytest.approx(np.pi / (2 * p["r"]), abs=1e-9)


def test_points_and_derive(capsys):
    rc, out, _ = run(capsys, "model", "points", "fold", EX + "hayes.toml", "--free", "a", "b",
                     "--range", "a", "-2", "1.5", "--p2-min", "-5", "--p2-max", "5", "--n", "8",
                     "--digits", "40", "--json")
    d = json.loads(out)
    (p,) = d["points"]
    assert rc == 0 and p["type"] == "bogdanov-takens" and p["converged"]
    from mpmath import mpf
    assert abs(mpf(p["a"]) - 1) < mpf(10) ** -35 and abs(mpf(p["b"]) + 1) < mpf(10) ** -35
    assert float(p["residual"]) < 1e-35
    rc, out, _ = run(capsys, "model", "derive", EX + "oscillator.toml", "--json")
    d = json.loads(out)
    import sympy as sp
    k, tau, zeta, lam = sp.symbols("k tau zeta lam")
    loc = {"k": k, "tau": tau, "zeta": zeta, "lam": lam}
    assert sp.simplify(sp.sympify(d["determinant"], locals=loc) - (lam**2 + 2 * zeta * lam + 1
                                                       + k * sp.exp(-lam * tau))) == 0
    assert sp.sympify(d["characteristic_matrix"][1][0], locals=loc) == 1 + k * sp.exp(-lam * tau)


@pytest.mark.parametrize("change, message", [
    (('"v(t)"', '"v(t) + q"'), "equations[0]: unknown symbol 'q'"),
    (('"v(t)"', '"foo(v(t))"'), "equations[0]: unknown function 'foo'"),
    (('"v(t)"', '"v(t) +"'), "equations[0]: cannot parse"),
    (('x(t - tau)', 'x(t + tau)'), "equations[1]: delay -tau of 'x' is not positive"),
    (('x(t - tau)', 'x(t, tau)'), "equations[1]: variable 'x' takes one argument"),
    (('x(t - tau)', 'x(2*t)'), "equations[1]: argument of 'x' must be t or t - delay"),
    (('"v(t)", ', ''), "equations: 1 equation(s) for 2 variable(s)"),
    (('"v(t)"', '"v"'), "equations[0]: variable 'v' used without its argument"),
    (('k = 0.5', 'k = "a"'), "parameters.k:"),
    (('variables', 'variabls'), "unknown key 'variabls'"),
    (('= [', '= [[ '), "invalid TOML"),
])
def test_bad_input_exit_2(tmp_path, capsys, change, message):
    f = tmp_path / "m.toml"
    f.write_text(GOOD.replace(*change))
    rc, out, err = run(capsys, "model", "stability", str(f))
    assert rc == 2 and out == ""
    assert message in err and "Traceback" not in err and len(err.strip().splitlines()) == 1
    assert str(f) in err


def test_equilibrium_not_found_and_bad_neutral_root(tmp_path, capsys):
    f = tmp_path / "m.toml"
    f.write_text('variables = ["x"]\nparameters = { c = 1.0, tau = 1.0 }\n'
                 'equations = ["-exp(x(t - tau)) - c"]\n')  # -e^x - c = 0 has no real root
    rc, _, err = run(capsys, "model", "stability", str(f))
    assert rc == 2 and "equilibrium: cannot be found" in err
    f.write_text(GOOD + 'neutral_roots = ["1"]\n')
    rc, _, err = run(capsys, "model", "stability", str(f))
    assert rc == 2 and "neutral_roots[0]: '1' is not a root" in err
    f.write_text(GOOD + 'equilibrium = { x = 0.0 }\n')
    rc, _, err = run(capsys, "model", "stability", str(f))
    assert rc == 2 and "equilibrium: no value for variable(s) ['v']" in err
    rc, _, err = run(capsys, "model", "stability", str(tmp_path / "missing.toml"))
    assert rc == 2 and "cannot read the model file" in err
    rc, _, err = run(capsys, "model", "stability", EX + "oscillator.toml", "--set", "tau=-1")
    assert rc == 2 and "delay tau must be positive" in err
    rc, _, err = run(capsys, "model", "curve", "hopf", EX + "oscillator.toml", "--free", "k",
                     "q", "--range", "k", "0", "1")
    assert rc == 2 and "'q' is not a parameter" in err
