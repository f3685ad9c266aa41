"""Hostile and tricky model files through the CLI (issue 12).

Every injection form, in every place a model file holds an expression, is
refused with exit 2 and one stderr line, and runs nothing: the payloads would
create a marker file, which must stay absent.  Legitimate but tricky inputs
work, with roots checked against independent values (Lambert W, eigenvalues
in closed form).  Invalid models (undefined right-hand side at the
equilibrium, negative delays at ``--set`` values, too many variables,
reserved names) are refused; delay-free models are analysed as ODEs.
"""

import json

import numpy as np
import pytest
from scipy.special import lambertw

from ddecont.characteristic import CharacteristicFunction
from ddecont.cli import main
from ddecont.symbolic.grammar import ExpressionError

HAYES = """variables = ["x"]
parameters = { a = -1.0, b = 0.5, tau = 1.0 }
"""
EQ = "a*x(t) + b*x(t - tau)"


def payloads(marker):
    m = str(marker)
    return {
        "import-system": f"__import__('os').system('touch {m}')",
        "import": "__import__('os')",
        "exec": f"exec(\"open('{m}', 'w')\")",
        "eval": f"eval(\"open('{m}', 'w')\")",
        "open": f"open('{m}', 'w')",
        "lambda-call": f"(lambda: open('{m}', 'w'))()",
        "lambda": "(lambda q: q)",
        "class-walk": "().__class__.__bases__[0].__subclasses__()",
        "attribute": "x(t).__class__",
        "dunder": "__builtins__",
        "getattr": f"getattr(__import__('os'), 'system')('touch {m}')",
        "power-tower": "10**10**10",
        "huge-power": "2**99999999",
        "megabyte": "+".join(["x(t)"] * 200000),
        "nested": "(" * 1000 + "1" + ")" * 1000,
    }


def model_text(slot, payload):
    s = json.dumps(payload)  # a valid TOML basic string
    if slot == "equation":
        return HAYES + f'equations = [{json.dumps(EQ + " + " + payload)}]\n'
    if slot == "equilibrium":
        return HAYES + f'equations = ["{EQ}"]\nequilibrium = {{ x = {s} }}\n'
    if slot == "equilibrium_guess":
        return HAYES + f'equations = ["{EQ}"]\nequilibrium_guess = {{ x = {s} }}\n'
    if slot == "neutral_string":
        return HAYES + f'equations = ["{EQ}"]\nneutral_roots = [{s}]\n'
    if slot == "neutral_table":
        return HAYES + f'equations = ["{EQ}"]\nneutral_roots = [{{ value = {s}, reason = "r" }}]\n'
    raise AssertionError(slot)


def run(capsys, *argv):
    rc = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    return rc, out, err


def refused(rc, out, err, *fragments):
    assert rc == 2, (rc, out, err)
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    for f in fragments:
        assert f in err, err


SLOTS = ["equation", "equilibrium", "equilibrium_guess", "neutral_string", "neutral_table"]
KINDS = list(payloads("M"))
CLI = {
    "model": lambda f: ["model", "stability", f],
    "stability": lambda f: ["stability", "--model", f],
    "curve": lambda f: ["curve", "hopf", "--model", f, "--free", "b", "tau", "--range", "b",
                        "-3", "-1.5", "--n", "3"],
    "points": lambda f: ["points", "--model", f, "--kind", "hopf", "--free", "b", "tau",
                         "--range", "b", "-3", "-1.5", "--n", "3"],
}


@pytest.mark.parametrize("slot", SLOTS)
@pytest.mark.parametrize("kind", KINDS)
def test_injection_refused_and_runs_nothing(tmp_path, capsys, monkeypatch, slot, kind):
    monkeypatch.chdir(tmp_path)
    marker = tmp_path / "PWNED"
    f = tmp_path / "evil.toml"
    f.write_text(model_text(slot, payloads(marker)[kind]))
    command = CLI[list(CLI)[(SLOTS.index(slot) + KINDS.index(kind)) % len(CLI)]]
    rc, out, err = run(capsys, *command(f))
    refused(rc, out, err, str(f))
    assert not marker.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["evil.toml"]


@pytest.mark.parametrize("kind, message", [
    ("import-system", "attribute access not allowed"),
    ("exec", "function 'exec' is not allowed"),
    ("eval", "function 'eval' is not allowed"),
    ("open", "function 'open' is not allowed"),
    ("lambda", "lambda not allowed"),
    ("dunder", "name '__builtins__' is not allowed"),
    ("power-tower", "exponent 10**10 too large"),
    ("megabyte", "expression too long"),
    ("nested", "nested too deeply"),
])
def test_refusal_names_place_and_problem(tmp_path, capsys, kind, message):
    f = tmp_path / "evil.toml"
    f.write_text(model_text("equation", payloads(tmp_path / "M")[kind]))
    refused(*run(capsys, "model", "stability", f), "equations[0]: ", message)
    f.write_text(model_text("equilibrium", payloads(tmp_path / "M")[kind]))
    refused(*run(capsys, "model", "stability", f), "equilibrium.x: ", message)


def test_characteristic_from_string_refuses_code(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    for text in (f"lam + __import__('os').system('touch {tmp_path / 'M'}')",
                 "lam + ().__class__", "lam**(10**10)", "lam - a - exec('1')"):
        with pytest.raises(ExpressionError, match="characteristic function: "):
            CharacteristicFunction.from_string(text, ["a"])
    assert list(tmp_path.iterdir()) == []


# ---------------------------------------------------------------- legitimate, tricky
def hayes_rightmost(c, b, tau):
    """Rightmost root of lam - c + b exp(-lam tau): mu = lam - c solves mu e^{mu tau} =
    -b e^{-c tau}, so mu = W_k(-b tau e^{-c tau}) / tau; the rightmost over branches."""
    z = -b * tau * np.exp(-c * tau)
    return max((c + complex(lambertw(z, k)) / tau for k in range(-3, 4)), key=lambda r: r.real)


@pytest.mark.parametrize("eq, eqm, c, b, tau", [
    ("-x(t) + 0.5*x(t-tau)^3 + 0.25*x(t - tau)", "0", -1.0, -0.25, 1.0),
    ("1e-3*x(t) - x(t - tau)", "0", 1e-3, 1.0, 1.0),
    ("exp(-x(t - tau1)) - 1", "0", 0.0, 1.0, 0.7),
    ("-x(t) + 0.5*tanh(x(t-tau))", "0", -1.0, -0.5, 1.0),
    ("-(x(t)) - -x(t - tau)/2", "0", -1.0, -0.5, 1.0),
    ("sin(x(t - tau)) * (-1) + 0*pi", "0", 0.0, 1.0, 1.0),
])
def test_tricky_but_legitimate(tmp_path, capsys, eq, eqm, c, b, tau):
    f = tmp_path / "ok.toml"
    f.write_text(f'variables = ["x"]\nparameters = {{ tau = {tau}, tau1 = {tau} }}\n'
                 f'equations = ["{eq}"]\nequilibrium = {{ x = {eqm} }}\n')
    rc, out, err = run(capsys, "model", "stability", f, "--json")
    assert rc == 0, err
    d = json.loads(out)
    expect = hayes_rightmost(c, b, tau)
    got = complex(*d["rightmost"][0])
    assert got.real == pytest.approx(expect.real, abs=1e-8)
    assert abs(got.imag) == pytest.approx(abs(expect.imag), abs=1e-8)
    assert d["stable"] is (expect.real < 0)


def test_power_caret_is_exponent():
    # x(t-tau)^3 means x(t-tau)**3 (not Python's xor), with the usual precedence
    cf = CharacteristicFunction.from_string("lam + 2^2*exp(-lam*tau)", ["tau"])
    assert complex(cf(0.0, tau=1.0)) == pytest.approx(4.0)


# ---------------------------------------------------------------- invalid models
def test_hutchinson_k_zero_refused(capsys):
    refused(*run(capsys, "model", "stability", "examples/models/hutchinson.toml", "--set", "K=0"),
            "examples/models/hutchinson.toml: equations[0]: the right-hand side is not defined "
            "at the equilibrium x = 0 for r=1, K=0, tau=1")


def test_hutchinson_k_nonzero_still_works(capsys):
    rc, out, err = run(capsys, "model", "stability", "examples/models/hutchinson.toml",
                       "--set", "K=2", "--json")
    assert rc == 0, err
    # linearisation at x = K: lam + r e^{-lam tau} (independent of K), r = tau = 1
    expect = hayes_rightmost(0.0, 1.0, 1.0)
    assert json.loads(out)["rightmost"][0][0] == pytest.approx(expect.real, abs=1e-8)


def test_complex_closed_form_equilibrium_refused(capsys):
    # Mackey-Glass x* = (beta/gamma - 1)**(1/n) is not real for beta < gamma
    refused(*run(capsys, "model", "stability", "examples/models/mackey_glass.toml", "--set",
                 "beta=0.5"), "mackey_glass.toml: equilibrium: x = ", "not a finite real number")


@pytest.mark.parametrize("cmd", ["model", "stability", "curve"])
def test_delay_negative_at_set_values(tmp_path, capsys, cmd):
    f = tmp_path / "d.toml"
    f.write_text('variables = ["x"]\nparameters = { a = 0.5, b = -0.5, tau = 1.0 }\n'
                 'equations = ["-x(t) + b*x(t - (tau - a))"]\n')
    refused(*run(capsys, *CLI[cmd](f), "--set", "a=2"), "delay -a + tau must be positive")


def test_delay_negative_at_defaults(tmp_path, capsys):
    f = tmp_path / "d.toml"
    f.write_text('variables = ["x"]\nparameters = { tau = -1.0 }\nequations = ["-x(t - tau)"]\n')
    refused(*run(capsys, "model", "stability", f), "is not positive")


@pytest.mark.parametrize("name", ["exp", "pi", "I", "E", "sin", "t", "lam", "Abs", "lambda",
                                  "None", "import"])
def test_reserved_parameter_names(tmp_path, capsys, name):
    f = tmp_path / "r.toml"
    f.write_text(f'variables = ["x"]\nparameters = {{ {name} = 1.0 }}\n'
                 f'equations = ["-x(t)"]\n')
    refused(*run(capsys, "model", "stability", f), f"parameters.{name}: the name '{name}' is "
                                                   "reserved")


def test_reserved_variable_name(tmp_path, capsys):
    f = tmp_path / "r.toml"
    f.write_text('variables = ["tanh"]\nparameters = { k = 1.0 }\nequations = ["-k"]\n')
    refused(*run(capsys, "model", "stability", f), "variables[0]: the name 'tanh' is reserved")


def test_too_many_variables_refused_at_once(tmp_path, capsys):
    import time
    n = 30
    vs = ", ".join(f'"x{i}"' for i in range(n))
    eqs = ", ".join(f'"-x{i}(t) + a*tanh(x{(i - 1) % n}(t - tau)) + 0.1"' for i in range(n))
    f = tmp_path / "big.toml"
    f.write_text(f"variables = [{vs}]\nparameters = {{ a = 0.5, tau = 1.0 }}\n"
                 f"equations = [{eqs}]\n")
    t0 = time.perf_counter()
    refused(*run(capsys, "model", "stability", f), "30 variables; at most 8")
    assert time.perf_counter() - t0 < 5


# ---------------------------------------------------------------- ODEs (no delay)
@pytest.mark.parametrize("k", [1.0, -1.0, 2.5])
def test_scalar_ode(tmp_path, capsys, k):
    f = tmp_path / "ode.toml"
    f.write_text(f'variables = ["x"]\nparameters = {{ k = {k} }}\nequations = ["-k*x(t)"]\n')
    rc, out, err = run(capsys, "model", "stability", f, "--json")
    assert rc == 0, err
    d = json.loads(out)
    # x' = -k x: the single root lam = -k
    assert d["unstable"] == (1 if k < 0 else 0) and d["stable"] is (k > 0)
    assert len(d["rightmost"]) == 1
    assert complex(*d["rightmost"][0]) == pytest.approx(-k, abs=1e-10)


@pytest.mark.parametrize("kk, c", [(1.0, 0.2), (2.0, 3.0), (1.0, -0.4)])
def test_planar_ode(tmp_path, capsys, kk, c):
    f = tmp_path / "ode2.toml"
    f.write_text(f'variables = ["x", "v"]\nparameters = {{ kk = {kk}, c = {c} }}\n'
                 'equations = ["v(t)", "-kk*x(t) - c*v(t)"]\n')
    rc, out, err = run(capsys, "model", "stability", f, "--json")
    assert rc == 0, err
    d = json.loads(out)
    # lam^2 + c lam + kk = 0
    ev = np.roots([1.0, c, kk])
    assert d["unstable"] == int(np.sum(ev.real > 0))
    got = sorted((complex(*z) for z in d["rightmost"]), key=lambda z: (z.real, z.imag))
    want = sorted(ev, key=lambda z: (z.real, z.imag))
    assert len(got) == 2
    for g, w in zip(got, want):
        assert g == pytest.approx(w, abs=1e-9)


def test_larger_system_shows_progress_and_is_right(tmp_path, capsys, cache):
    """A cold derivation (private, empty cache) of a five-variable system prints its two
    progress lines; the determinant matches the circulant closed form."""
    import sympy as sp
    n = 5
    vs = ", ".join(f'"x{i}"' for i in range(n))
    eqs = ", ".join(f'"-x{i}(t) + c*x{(i - 1) % n}(t - tau)"' for i in range(n))
    f = tmp_path / "ring5.toml"
    f.write_text(f"variables = [{vs}]\nparameters = {{ c = 0.5, tau = 1.0 }}\n"
                 f"equations = [{eqs}]\n"
                 f"equilibrium = {{ {', '.join(f'x{i} = 0' for i in range(n))} }}\n")
    rc, out, err = run(capsys, "model", "derive", f, "--json")
    assert rc == 0, err
    lines = err.strip().splitlines()
    assert len(lines) == 2 and "deriving the characteristic determinant of 5 variables" in lines[0]
    assert "derived in" in lines[1]
    # circulant: det = (lam + 1)^5 - c^5 exp(-5 lam tau)
    c, tau, lam = sp.symbols("c tau lam")
    from ddecont.symbolic.grammar import parse_expression_safe
    det = parse_expression_safe(json.loads(out)["determinant"], {"c": c, "tau": tau, "lam": lam})
    for z in (0.3 + 0.7j, -1.2 + 2j):
        pt = {c: 0.5, tau: 1.0, lam: z}
        want = (z + 1) ** 5 - 0.5 ** 5 * np.exp(-5 * z)
        assert complex(det.subs(pt)) == pytest.approx(want, rel=1e-12)
