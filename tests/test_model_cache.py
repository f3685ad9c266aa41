"""The model-file derivation cache: keyed by the file's content, warm == cold bit for bit,
tampered entries detected and re-derived, and a warm ``stability --model`` without sympy.

Independent values: the closed forms of the shipped models (``two_delays``:
``f = lam + a e^{-lam tau1} + b e^{-lam tau2}``; Mackey-Glass:
``f = lam + gamma - c e^{-lam tau}``, ``c = gamma (1 - n (1 - gamma/beta))`` and
``x* = (beta/gamma - 1)^(1/n)`` to 40 digits by mpmath), a fresh
:func:`sympy.lambdify` of the derivation's own Jacobian matrices, and for a numerically
solved equilibrium the residual of ``-x + a tanh(x) + c`` written with numpy.
"""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import mpmath
import numpy as np
import pytest
import sympy as sp

from ddecont import _cache
from ddecont.models.derivation_cache import CHARACTERISTIC, RECORD
from ddecont.models.file import DDEModel
from ddecont.models.linearization import delay_matrices

from _cache_helpers import rewrite_entry  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "examples" / "models"
SHIPPED = sorted(p.name for p in MODELS.glob("*.toml"))


def _points(model, n, seed):
    rng = np.random.default_rng(seed)
    return [{k: v * (1 + 0.3 * rng.uniform(-1, 1)) for k, v in model.defaults.items()}
            for _ in range(n)]


def _lam(n=40, seed=3):
    rng = np.random.default_rng(seed)
    return rng.normal(size=n) * 2 + 1j * rng.normal(size=n) * 4


def _values(d, p, lam):
    """Everything the one-point analyses evaluate, at ``p``."""
    vals = d.point(p)
    out = [d.cf(lam, vals), d.cf.dlam(lam, vals), d.cf.d2lam(lam, vals),
           d.cf.neutral(vals), d.cf.modulus_bound(vals),
           list(d.solve_equilibrium({k: vals[k] for k in d.model.parameters}).values())]
    out += [d.cf.dparam(q, lam, vals) for q in d.cf.parameters]
    A0, taus, mats = delay_matrices(d, vals)
    return out + [A0, taus, *mats], vals


def _entry(cache_dir, name):
    (path,) = [p for p in cache_dir.iterdir() if p.name.startswith(_cache._slug(name) + "-")]
    return path


@pytest.mark.parametrize("name", SHIPPED)
def test_warm_equals_cold_bit_for_bit(cache, name):
    cold = DDEModel.from_toml(MODELS / name).derive()
    warm_model = DDEModel.from_toml(MODELS / name)
    assert "_pending" in warm_model.__dict__  # read from the record: equations not parsed
    warm = warm_model.derive()
    assert warm_model.__dict__.get("_pending") is not None  # ... nor needed to evaluate
    lam = _lam()
    for p in _points(cold.model, 12, seed=len(name)):
        a, vals = _values(cold, p, lam)
        b, _ = _values(warm, p, lam)
        for x, y in zip(a, b):
            assert np.array_equal(np.asarray(x), np.asarray(y)), (name, p)
        # the delay matrices against a fresh lambdify of the symbolic Jacobians
        syms = [sp.Symbol(q) for q in cold.cf.parameters]
        args = [vals[q] for q in cold.cf.parameters]
        ref = [np.asarray(sp.lambdify(syms, A, "numpy")(*args), complex)
               for A in cold.jacobians.values()]
        A0, _, mats = delay_matrices(warm, vals)
        got = [A0, *mats] if len(ref) == len(mats) + 1 else mats
        assert all(np.array_equal(r, g) for r, g in zip(ref, got))
    assert warm.equilibrium_kind == cold.equilibrium_kind
    assert str(warm.determinant) == str(cold.determinant)  # the symbolic side, on demand
    assert warm_model.name == cold.model.name and [str(e) for e in warm_model.equations] == [
        str(e) for e in cold.model.equations]


def test_closed_forms_two_delays_and_mackey_glass(cache):
    lam = _lam(60, seed=9)
    for _ in range(2):  # cold, then warm
        d = DDEModel.from_toml(MODELS / "two_delays.toml").derive()
        for p in _points(d.model, 10, seed=1):
            v = d.point(p)
            ref = lam + v["a"] * np.exp(-lam * v["tau1"]) + v["b"] * np.exp(-lam * v["tau2"])
            np.testing.assert_allclose(d.cf(lam, v), ref, rtol=1e-13, atol=1e-13)
        d = DDEModel.from_toml(MODELS / "mackey_glass.toml").derive()
        for p in _points(d.model, 10, seed=2):
            v = d.point(p)
            be, ga, n, tau = v["beta"], v["gamma"], v["n"], v["tau"]
            c = ga * (1 - n * (1 - ga / be))
            np.testing.assert_allclose(d.cf(lam, v), lam + ga - c * np.exp(-lam * tau),
                                       rtol=1e-12, atol=1e-12)
            with mpmath.workdps(40):
                x = (mpmath.mpf(be) / mpmath.mpf(ga) - 1) ** (1 / mpmath.mpf(n))
            # double-precision evaluation of the closed form: within 2 ulp
            assert abs(d.solve_equilibrium(p)["x"] - float(x)) <= 2 * np.spacing(float(x))


def test_numeric_equilibrium_warm_equals_cold(cache, tmp_path):
    f = tmp_path / "tanh.toml"
    f.write_text('variables = ["x"]\nparameters = { a = -3.0, c = 0.4, tau = 1.0 }\n'
                 'equations = ["-x(t) + a*tanh(x(t - tau)) + c"]\n')
    cold = DDEModel.from_toml(f).derive()
    warm = DDEModel.from_toml(f).derive()
    assert cold.equilibrium_kind == warm.equilibrium_kind == "numeric"
    bc, bw = cold.equilibrium_block(), warm.equilibrium_block()
    lam = _lam()
    for p in _points(cold.model, 8, seed=4):
        a, vals = _values(cold, p, lam)
        b, _ = _values(warm, p, lam)
        assert all(np.array_equal(np.asarray(x), np.asarray(y)) for x, y in zip(a, b))
        x = vals["x_eq"]
        assert abs(-x + vals["a"] * np.tanh(x) + vals["c"]) < 1e-12
        assert np.array_equal(bc.residual(vals), bw.residual(vals))
        gc, gw = bc.gradient(vals), bw.gradient(vals)
        assert all(np.array_equal(gc[k], gw[k]) for k in gc)
        assert gw["x_eq"][0] == pytest.approx(-1 + vals["a"] / np.cosh(x) ** 2, rel=1e-14)


def test_keyed_by_content(cache, tmp_path):
    DDEModel.from_toml(MODELS / "two_delays.toml").derive()
    n0 = len(list(cache.iterdir()))
    same = tmp_path / "elsewhere" / "two_delays.toml"
    same.parent.mkdir()
    shutil.copy(MODELS / "two_delays.toml", same)
    m = DDEModel.from_toml(same)
    assert "_pending" in m.__dict__ and len(list(cache.iterdir())) == n0
    assert m.source == str(same)  # messages name the file read, not the one cached
    edited = tmp_path / "two_delays.toml"
    edited.write_text((MODELS / "two_delays.toml").read_text() + "# a comment\n")
    m2 = DDEModel.from_toml(edited)
    assert "_pending" not in m2.__dict__
    m2.derive()
    assert len(list(cache.iterdir())) > n0


def _rewrite(path, mutate, rehash=True):
    rewrite_entry(path, mutate, rehash)


PAYLOAD = "__import__('os').system('touch {marker}')"


def _cases(marker):
    pay = PAYLOAD.format(marker=marker)
    return {
        "code: call": (RECORD, lambda p: p.__setitem__("code", p["code"].replace(
            "def delay_0(a, b, c, tau1, tau2):\n",
            f"def delay_0(a, b, c, tau1, tau2):\n    x_ = {pay}\n")), True),
        "code: attribute": (RECORD, lambda p: p.__setitem__("code", p["code"].replace(
            "def eq_0(a, b, c, tau1, tau2):\n",
            "def eq_0(a, b, c, tau1, tau2):\n    x_ = ().__class__\n")), True),
        "code: missing function": (RECORD, lambda p: p.__setitem__(
            "code", p["code"].replace("def chkF_0(", "def other(")), True),
        "structure: name": (RECORD, lambda p: p["model"].__setitem__(
            "variables", ["__import__"]), True),
        "structure: default": (RECORD, lambda p: p["model"]["defaults"].__setitem__(
            "a", "1.0"), True),
        "wrong hash": (RECORD, lambda p: p["model"]["defaults"].__setitem__("a", 7.0), False),
        "characteristic code": (CHARACTERISTIC, lambda p: p.__setitem__(
            "code", pay + "\n" + p["code"]), True),
    }


@pytest.mark.parametrize("case", list(_cases("m")))
def test_tampered_entry_detected_and_rederived(cache, tmp_path, capsys, case):
    marker = tmp_path / "MARKER"
    path = MODELS / "two_delays.toml"
    cold = DDEModel.from_toml(path).derive()
    name, mutate, rehash = _cases(marker)[case]
    _rewrite(_entry(cache, name), mutate, rehash)
    capsys.readouterr()
    d = DDEModel.from_toml(path).derive()
    lam = _lam()
    for p in _points(cold.model, 4, seed=11):
        a, _ = _values(cold, p, lam)
        b, _ = _values(d, p, lam)
        assert all(np.array_equal(np.asarray(x), np.asarray(y)) for x, y in zip(a, b))
    err = capsys.readouterr().err
    assert not marker.exists()
    assert err.count("\n") == 1 and "derivation cache" in err and "re-deriving" in err, err
    m = DDEModel.from_toml(path)  # rewritten: the next load is clean, silent and warm
    m.derive()
    assert "_pending" in m.__dict__ and capsys.readouterr().err == ""


@pytest.mark.parametrize("garble", ["truncate", "garbage", "empty"])
def test_truncated_or_garbled_record(cache, capsys, garble):
    path = MODELS / "hutchinson.toml"
    cold = DDEModel.from_toml(path).derive()
    entry = _entry(cache, RECORD)
    text = entry.read_text()
    entry.write_text({"truncate": text[: len(text) // 2], "garbage": "\x00\xff{{{",
                      "empty": ""}[garble])
    capsys.readouterr()
    d = DDEModel.from_toml(path).derive()
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "re-deriving" in err
    v = {"r": 1.3, "K": 2.0, "tau": 0.7}
    assert d.solve_equilibrium(v) == cold.solve_equilibrium(v) == {"x": 2.0}


def test_warm_stability_command_imports_no_sympy_nor_scipy(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT), "DDECONT_CACHE_DIR": str(tmp_path / "c")}
    env.pop("DDECONT_NO_CACHE", None)
    model = str(MODELS / "two_delays.toml")
    code = ("import sys, contextlib, io\nfrom ddecont.cli import main\nbuf = io.StringIO()\n"
            "with contextlib.redirect_stdout(buf):\n"
            f"    rc = main(['stability', '--model', {model!r}, '--json', '--n-roots', '3'])\n"
            "print(buf.getvalue())\n"
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'sympy', 'scipy'}))\n")
    runs = [subprocess.run([sys.executable, "-c", code], env=env, check=True, text=True,
                           capture_output=True) for _ in range(2)]  # cold, warm
    (cold, cold_mods), (warm, warm_mods) = [r.stdout.rsplit("\n", 2)[:2] for r in runs]
    assert warm_mods == "[]" and "sympy" in cold_mods, (cold_mods, warm_mods)
    assert json.loads(warm) == json.loads(cold) and runs[1].stderr == ""
    res = json.loads(warm)
    # each reported root is a root of the closed form at the defaults
    for re_, im_ in res["rightmost"]:
        z = complex(re_, im_)
        f = z + 1.0 * np.exp(-z) + 0.5 * np.exp(-2 * z)
        assert abs(f) < 1e-10 * (1 + abs(z))
    assert res["unstable"] == sum(1 for re_, _ in res["rightmost"] if re_ > 0)


@pytest.mark.parametrize("src", [
    "def f(x):\n    k = 10\n    return 10**10**k\n",        # a constant-valued local
    "def f(x):\n    x = 9\n    return 10**10**x\n",         # an argument rebound to a constant
    "def f(x):\n    return x**(x + 10**10**10)\n",          # a constant tower inside
    "def f(x):\n    return 10**10**pi\n",
])
def test_argument_exponents_refuse_integer_towers(src):
    from ddecont._compiled import GeneratedCodeError, load_numpy_functions

    with pytest.raises(GeneratedCodeError):
        load_numpy_functions(src, {"f": 1}, argument_exponents=True)


def test_argument_exponents_accept_powers_of_parameters():
    from ddecont._compiled import GeneratedCodeError, load_numpy_functions

    src = "def f(x, n):\n    k = x/2\n    return (k - 1)**(1/n) + x**n\n"
    with pytest.raises(GeneratedCodeError):
        load_numpy_functions(src, {"f": 2})  # the default stays strict
    f = load_numpy_functions(src, {"f": 2}, argument_exponents=True)["f"]
    assert f(6.0, 2.0) == 2.0**0.5 + 36.0


@pytest.mark.parametrize("text, ok", [
    ("alpha*(p_eq/p0)**n*exp(-lam*tau1)", True),     # Hes1's Hill coefficient, a parameter
    ("lam**(n - 1) + 1", True),
    ("lam**(10**10)", False),                         # a numeric tower: refused
    ("lam**(n + 10**10**10)", False),                 # a tower inside a symbolic exponent
    ("lam**q", False),                                # q is not a name of the function
])
def test_expression_text_symbolic_exponents(text, ok):
    """Cached characteristic-function strings may have parameter exponents (the grammar
    parses them, bounding every numeric exponent); numeric towers stay refused."""
    from ddecont._compiled import GeneratedCodeError, check_expression_text

    names = {"lam", "alpha", "p_eq", "p0", "n", "tau1"}
    with pytest.raises(GeneratedCodeError):
        check_expression_text("lam**n", names)       # the default stays strict
    if ok:
        check_expression_text(text, names, symbolic_exponents=True)
    else:
        with pytest.raises(GeneratedCodeError):
            check_expression_text(text, names, symbolic_exponents=True)
