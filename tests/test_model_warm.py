"""Warm model-file paths beyond one-point stability (issue 13, item 2): the printed derivation
(``model derive``), the vector field (``model orbits``), and the equilibrium branches'
generic-state characteristic function and equation block (``model equilibria``) come from
the content-keyed cache without simplifying; every entry read back is untrusted (tampered,
truncated, planted code: one warning, re-derived, the same values)."""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ddecont import _cache
from ddecont.models.derivation_cache import RECORD
from ddecont.models.equilibria import equilibrium_block, state_characteristic
from ddecont.models.file import DDEModel
from ddecont.models.vector_field import vector_field

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _cache_helpers import rewrite_entry  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "examples" / "models"
HUT = MODELS / "hutchinson.toml"
VF, BLOCK, STATE = "model/vector-field", "model/equilibrium-block", "model/state-characteristic"


def _entry(cache_dir, name):
    (path,) = [p for p in cache_dir.iterdir() if p.name.startswith(_cache._slug(name) + "-")]
    return path


# ---------------------------------------------------------------- what each entry evaluates
X = np.array([[0.3, 1.7, -0.4]])
Y = np.array([[1.1, 0.2, 2.5]])
P = np.array([1.3, 2.0, 0.7])  # r, K, tau


def _vf_values(model):
    vf = vector_field(model)
    return [vf.f(X, [Y], P), *vf.jacobians(X, [Y], P), *(vf.dfdp(X, [Y], P, j) for j in range(3)),
            vf.delays(P), vf.delay_gradients(P), vf.translations, vf.is_linear()]


def _block_values(model):
    b = equilibrium_block(model)
    out = []
    for x in (0.3, 1.7, -0.4):
        v = {"x": x, "r": 1.3, "K": 2.0, "tau": 0.7}
        g = b.gradient(v)
        out += [b.residual(v), *(g[k] for k in ("x", "r", "K", "tau"))]
    return out


LAM = np.array([0.3 + 1.1j, -0.2 + 2.5j, 1.0 + 0.0j, -1.5 - 0.7j])


def _state_values(model):
    cf = state_characteristic(model)
    vals = {"r": 1.3, "K": 2.0, "tau": 0.7, "x": 0.9}
    return [cf(LAM, vals), cf.dlam(LAM, vals), cf.modulus_bound(vals),
            *(cf.dparam(q, LAM, vals) for q in cf.parameters)]


VALUES = {VF: _vf_values, BLOCK: _block_values, STATE: _state_values}


def _same(a, b):
    return all(np.array_equal(np.asarray(x), np.asarray(y)) for x, y in zip(a, b, strict=True))


def test_vector_field_and_block_match_closed_forms(cache):
    """Hutchinson F = r x (1 - y/K): the cold and the warm functions against the hand
    derivatives, and equal bit for bit."""
    m = DDEModel.from_toml(HUT)
    m.derive()  # stores the derivation record too: a warm model is then read from it
    cold = _vf_values(m)
    warm_model = DDEModel.from_toml(HUT)
    warm = _vf_values(warm_model)
    assert warm_model.__dict__.get("_pending") is not None  # the file was not parsed
    assert _same(cold, warm)
    x, y, (r, K, tau) = X[0], Y[0], P
    f, A0, A1, dr, dK, dtau, taus, dtaus, tr, lin = warm
    assert np.allclose(f[0], r * x * (1 - y / K), rtol=1e-15)
    assert np.allclose(A0[:, 0, 0], r * (1 - y / K), rtol=1e-15)
    assert np.allclose(A1[:, 0, 0], -r * x / K, rtol=1e-15)
    assert np.allclose(dr[0], x * (1 - y / K)) and np.allclose(dK[0], r * x * y / K ** 2)
    assert np.all(dtau == 0) and taus.tolist() == [tau] and dtaus.tolist() == [[0, 0, 1]]
    assert tr == () and lin is False
    b_cold = _block_values(DDEModel.from_toml(HUT))
    b_warm = _block_values(DDEModel.from_toml(HUT))
    assert _same(b_cold, b_warm)
    for i, x in enumerate((0.3, 1.7, -0.4)):
        F, gx, gr, gK, gt = b_warm[5 * i:5 * i + 5]
        assert np.allclose(F, r * x * (1 - x / K)) and np.allclose(gx, r * (1 - 2 * x / K))
        assert np.allclose(gr, x * (1 - x / K)) and np.allclose(gK, r * x ** 2 / K ** 2)
        assert np.all(gt == 0)


def test_state_characteristic_warm_equals_cold_and_closed_form(cache):
    """det Delta about the state x: proportional to lam - r (1 - x/K) + (r x/K) e^{-lam tau}."""
    cold = _state_values(DDEModel.from_toml(HUT))
    warm = _state_values(DDEModel.from_toml(HUT))
    assert _same(cold, warm)
    r, K, tau, x = 1.3, 2.0, 0.7, 0.9
    ref = LAM - r * (1 - x / K) + r * x / K * np.exp(-LAM * tau)
    ratio = warm[0] / ref
    assert np.allclose(ratio, ratio[0], rtol=1e-13) and abs(ratio[0]) > 0


def test_translations_of_the_mean_field_model(cache):
    """The swarm mean field depends on z(t - tau) - z(t) only: translations in z1 and z2."""
    path = MODELS / "swarm_meanfield.toml"
    cold = vector_field(DDEModel.from_toml(path))
    warm = vector_field(DDEModel.from_toml(path))
    assert cold.translations == warm.translations == (0, 1)
    assert cold.is_linear() is warm.is_linear() is False


def test_warm_paths_run_no_sympy_derivation(cache, monkeypatch):
    """Once cached, none of the three builds simplifies, differentiates or lambdifies."""
    for fn in VALUES.values():
        fn(DDEModel.from_toml(HUT))
    import sympy

    def refuse(*a, **k):
        raise AssertionError("sympy work on a warm path")

    for name in ("simplify", "lambdify", "diff", "Matrix"):
        monkeypatch.setattr(sympy, name, refuse)
    for fn in VALUES.values():
        fn(DDEModel.from_toml(HUT))


PAYLOAD = "__import__('os').system('touch {marker}')"


def _plant(code, marker):
    """A payload statement at the top of the first function's body."""
    return re.sub(r"^(def [^\n]*:\n)", lambda m: m.group(1) + "    x_ = " +
                  PAYLOAD.format(marker=marker) + "\n", code, count=1, flags=re.M)


def _cases(marker):
    return {
        "planted __import__": (lambda p: p.__setitem__("code", _plant(p["code"], marker)), True),
        "attribute": (lambda p: p.__setitem__("code", _plant(p["code"], marker).replace(
            PAYLOAD.format(marker=marker), "().__class__")), True),
        "missing function": (lambda p: p.__setitem__("code", re.sub(
            r"^def \w+\(", "def other(", p["code"], count=1, flags=re.M)), True),
        "wrong hash": (lambda p: p.__setitem__("code", p["code"] + "\n"), False),
        "truncated": (None, None),
    }


def _meta_case(name):
    """A structurally wrong payload (rehashed) for each entry."""
    return {VF: lambda p: p["meta"].__setitem__("translations", [7]),
            BLOCK: lambda p: p["meta"].__setitem__("x", 1),
            STATE: lambda p: p.__setitem__("parameters", ["__import__"])}[name]


@pytest.mark.parametrize("name", [VF, BLOCK, STATE])
@pytest.mark.parametrize("case", list(_cases("m")) + ["meta"])
def test_hostile_entry_is_detected_and_rederived(cache, tmp_path, capsys, name, case):
    marker = tmp_path / "MARKER"
    cold = VALUES[name](DDEModel.from_toml(HUT))
    path = _entry(cache, name)
    if case == "truncated":
        text = path.read_text()
        path.write_text(text[: len(text) // 2])
    elif case == "meta":
        rewrite_entry(path, _meta_case(name), True)
    else:
        mutate, rehash = _cases(marker)[case]
        rewrite_entry(path, mutate, rehash)
    capsys.readouterr()
    again = VALUES[name](DDEModel.from_toml(HUT))
    err = capsys.readouterr().err
    assert not marker.exists()
    assert _same(cold, again)
    assert err.count("\n") == 1 and "derivation cache" in err and "re-deriving" in err, err
    VALUES[name](DDEModel.from_toml(HUT))  # rewritten: the next load is clean and silent
    assert capsys.readouterr().err == ""


# ---------------------------------------------------------------- model derive
def _derive_dict(path):
    return DDEModel.from_toml(path).derive().to_dict()


@pytest.mark.parametrize("name", sorted(p.name for p in MODELS.glob("*.toml")))
def test_printed_derivation_warm_equals_cold(cache, name):
    cold = _derive_dict(MODELS / name)
    m = DDEModel.from_toml(MODELS / name)
    warm = m.derive().to_dict()
    assert warm == cold
    assert "_symbolic" not in m.derive().__dict__  # printed from the record, not re-derived


def test_printed_derivation_of_two_delays_is_the_closed_form(cache):
    """x' = -a x(t - tau1) - b x(t - tau2) - c x^3 at x = 0: A_0 = 0, A_k = -a, -b."""
    _derive_dict(MODELS / "two_delays.toml")
    d = _derive_dict(MODELS / "two_delays.toml")
    assert d["jacobians"] == {"0": [["0"]], "tau1": [["-a"]], "tau2": [["-b"]]}
    assert d["characteristic_matrix"] == [["a*exp(-lam*tau1) + b*exp(-lam*tau2) + lam"]]


def _text_cases(marker):
    pay = PAYLOAD.format(marker=marker)
    return {
        "planted __import__": lambda p: p["text"].__setitem__("determinant", pay),
        "attribute": lambda p: p["text"]["characteristic_matrix"][0].__setitem__(
            0, "lam.__class__"),
        "layout": lambda p: p["text"].__setitem__("jacobians", [["0", "x"]]),
        "not a string": lambda p: p["text"].__setitem__("determinant_factored", 3),
    }


@pytest.mark.parametrize("case", list(_text_cases("m")))
def test_hostile_printed_derivation(cache, tmp_path, capsys, case):
    marker = tmp_path / "MARKER"
    path = MODELS / "two_delays.toml"
    cold = _derive_dict(path)
    rewrite_entry(_entry(cache, RECORD), _text_cases(marker)[case], True)
    capsys.readouterr()
    again = _derive_dict(path)
    err = capsys.readouterr().err
    assert not marker.exists() and again == cold
    assert err.count("\n") == 1 and "re-deriving" in err, err
    assert _derive_dict(path) == cold  # the entry was removed: re-derived and rewritten
    m = DDEModel.from_toml(path)
    assert m.derive().to_dict() == cold and "_symbolic" not in m.derive().__dict__
    assert capsys.readouterr().err == ""


def test_warm_derive_command_imports_no_sympy(tmp_path):
    env = {**os.environ, "PYTHONPATH": str(ROOT), "DDECONT_CACHE_DIR": str(tmp_path / "c")}
    env.pop("DDECONT_NO_CACHE", None)
    model = str(MODELS / "two_neuron.toml")
    code = ("import sys, contextlib, io\nfrom ddecont.cli import main\nbuf = io.StringIO()\n"
            "with contextlib.redirect_stdout(buf):\n"
            f"    rc = main(['model', 'derive', {model!r}, '--json'])\n"
            "print(buf.getvalue())\n"
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'sympy', 'scipy'}))\n")
    runs = [subprocess.run([sys.executable, "-c", code], env=env, check=True, text=True,
                           capture_output=True) for _ in range(2)]  # cold, warm
    (cold, cold_mods), (warm, warm_mods) = [r.stdout.rsplit("\n", 2)[:2] for r in runs]
    assert warm_mods == "[]" and "sympy" in cold_mods, (cold_mods, warm_mods)
    assert json.loads(warm) == json.loads(cold) and runs[1].stderr == ""
    # x1' = -x1 + a tanh(x2(t - tau)), x2' = -x2 + b tanh(x1(t - tau)) at 0: tanh' = 1
    assert json.loads(warm)["jacobians"]["tau"] == [["0", "a"], ["b", "0"]]


def test_usage_errors_come_before_loading(tmp_path):
    """A missing --free is reported without reading the model (here: no such file)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "DDECONT_CACHE_DIR": str(tmp_path / "c")}
    code = ("import sys\nfrom ddecont.cli import main\n"
            "try:\n    rc = main(sys.argv[1:])\nexcept SystemExit as exc:\n    rc = exc.code\n"
            "print(rc, sorted({m.split('.')[0] for m in sys.modules} & {'sympy', 'scipy'}))\n")
    for cmd in (["curve", "hopf"], ["points"]):
        r = subprocess.run([sys.executable, "-c", code, *cmd, "--model", str(tmp_path / "none"),
                            "--json"], env=env, text=True, capture_output=True)
        assert "--free P1 P2 is required" in r.stderr and r.stderr.count("\n") == 1, r.stderr
        assert r.stdout == "2 []\n", r.stdout


# ---------------------------------------------------------------- Taylor derivatives
TAYLOR = "model/taylor"


def _taylor_values(model):
    from ddecont.models.taylor import taylor

    tay = taylor(model)
    params = {"r": 1.3, "K": 2.0, "tau": 0.7}
    pt = tay.at(params, {"x": 2.0})
    return [*pt.A, pt.taus, pt._T2, pt._T3, *(a for p in ("r", "K", "tau") for a in pt.dA[p]),
            tay.residual([1.5], params, False), tay.delay_values(params)]


VALUES[TAYLOR] = _taylor_values


def test_taylor_warm_equals_cold_and_closed_form(cache):
    """Hutchinson at x* = K: A_0 = r (1 - x/K) = 0, A_1 = -r x/K = -r, F_xy = -r/K (x: the
    current state, y: the delayed one), no third derivative; F(1.5) = r 1.5 (1 - 1.5/K)."""
    cold = _taylor_values(DDEModel.from_toml(HUT))
    warm = _taylor_values(DDEModel.from_toml(HUT))
    assert _same(cold, warm)
    r, K = 1.3, 2.0
    A0, A1, taus, T2, T3 = warm[:5]
    assert A0.tolist() == [[0.0]] and A1.tolist() == [[-r]] and taus == [0.7]
    assert np.allclose(T2[0], [[0, -r / K], [-r / K, 0]], rtol=1e-15) and not T3.any()
    assert np.isclose(warm[-2][0], r * 1.5 * (1 - 1.5 / K)) and warm[-1] == [0.7]


@pytest.mark.parametrize("case", list(_cases("m")) + ["meta"])
def test_hostile_taylor_entry(cache, tmp_path, capsys, case):
    marker = tmp_path / "MARKER"
    cold = _taylor_values(DDEModel.from_toml(HUT))
    path = _entry(cache, TAYLOR)
    if case == "truncated":
        path.write_text(path.read_text()[:100])
    elif case == "meta":
        rewrite_entry(path, lambda p: p["meta"].__setitem__("idx2", [[0, 1, 0]]), True)
    else:
        mutate, rehash = _cases(marker)[case]
        rewrite_entry(path, mutate, rehash)
    capsys.readouterr()
    again = _taylor_values(DDEModel.from_toml(HUT))
    err = capsys.readouterr().err
    assert not marker.exists() and _same(cold, again)
    assert err.count("\n") == 1 and "re-deriving" in err, err
    _taylor_values(DDEModel.from_toml(HUT))
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("src, ok", [
    ("def f(x, p):\n    x0 = x*p\n    return [[x0, 0], [], [(1/2)*x**2]]\n", True),
    ("def f(x, p):\n    return [x.__class__]\n", False),
    ("def f(x, p):\n    return [[x], (x,)]\n", False),
    ("def f(x, p):\n    return exp([x])\n", False),          # a list only as the value
    ("def f(x, p):\n    y = [x]\n    return y\n", False),
    ("def f(x, p):\n    return [__import__('os')]\n", False),
    ("def f(x, p):\n    return [*x]\n", False),
])
def test_list_returns_whitelist(src, ok):
    from ddecont._compiled import GeneratedCodeError, load_numpy_functions

    if ok:
        f = load_numpy_functions(src, {"f": 2}, lists=True)["f"]
        assert f(2.0, 3.0) == [[6.0, 0], [], [2.0]]
        with pytest.raises(GeneratedCodeError):
            load_numpy_functions(src, {"f": 2})  # lists only where asked for
    else:
        with pytest.raises(GeneratedCodeError):
            load_numpy_functions(src, {"f": 2}, lists=True)


def _warm_run(tmp_path, argv):
    """``(cold stdout, warm stdout, warm modules)`` of ``argv`` run twice in fresh processes."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "DDECONT_CACHE_DIR": str(tmp_path / "c")}
    env.pop("DDECONT_NO_CACHE", None)
    code = ("import sys, contextlib, io\nfrom ddecont.cli import main\nbuf = io.StringIO()\n"
            "with contextlib.redirect_stdout(buf):\n"
            f"    rc = main({argv!r})\n"
            "print(buf.getvalue())\n"
            "print(sorted({m.split('.')[0] for m in sys.modules} & {'sympy', 'scipy'}))\n")
    runs = [subprocess.run([sys.executable, "-c", code], env=env, check=True, text=True,
                           capture_output=True) for _ in range(2)]
    (cold, _), (warm, mods) = [r.stdout.rsplit("\n", 2)[:2] for r in runs]
    return json.loads(cold), json.loads(warm), mods


def test_warm_hopf_curves_import_no_sympy(tmp_path):
    """x' = -a x(t - 1) - b x(t - 2) - c x^3: at a = 0 the Hopf point is b = omega = pi/4
    (i w = -b e^{-2 i w})."""
    cold, warm, mods = _warm_run(tmp_path, [
        "curve", "hopf", "--model", str(MODELS / "two_delays.toml"), "--free", "a", "b",
        "--range", "a", "0", "1", "--range", "b", "0", "1", "--isola-grid", "0", "--json",
        "--quiet"])
    assert mods == "['scipy']" and warm == cold  # scipy: brentq and root of the engine
    p0 = min(warm["points"], key=lambda p: p["a"])
    assert p0["a"] == 0 and abs(p0["b"] - np.pi / 4) < 1e-12 and abs(p0["omega"] - np.pi / 4) < 1e-12


def test_warm_orbits_import_no_sympy(tmp_path):
    """Hutchinson (r = 1): the orbits start at the Hopf point tau = pi/2 with period 2 pi."""
    cold, warm, mods = _warm_run(tmp_path, [
        "model", "orbits", str(HUT), "--free", "tau", "--range", "tau", "1.5", "1.7",
        "--max-steps", "3", "--json"])
    assert mods == "['scipy']" and warm == cold
    first = warm["points"][0]
    assert abs(first["tau"] - np.pi / 2) < 1e-3 and abs(first["period"] - 2 * np.pi) < 1e-2


# ---------------------------------------------------------------- mpmath code
TAYLOR_MP = "model/taylor-mp"


def _taylor_mp_values(model):
    import mpmath

    from ddecont.models.taylor import taylor

    tay = taylor(model)
    with mpmath.workdps(40):
        params = {"r": mpmath.mpf("1.3"), "K": mpmath.mpf(2), "tau": mpmath.mpf("0.7")}
        pt = tay.at(params, {"x": mpmath.mpf(2)}, mp=True)
        x = tay.refine_equilibrium([mpmath.mpf("1.9")], params)
        return [pt.A[0][0, 0], pt.A[1][0, 0], pt._T2[0, 0, 1], x[0],
                tay.residual([mpmath.mpf("1.5")], params, True)[0]]


def test_mpmath_taylor_warm_equals_cold_and_closed_form(cache):
    """In mpmath: A_1 = -r, F_xy = -r/K, Newton finds x* = K, F(1.5) = r 1.5 (1 - 1.5/K)."""
    import mpmath

    cold = _taylor_mp_values(DDEModel.from_toml(HUT))
    warm = _taylor_mp_values(DDEModel.from_toml(HUT))
    assert cold == warm
    with mpmath.workdps(40):
        r, K = mpmath.mpf("1.3"), mpmath.mpf(2)
        assert warm[0] == 0 and warm[1] == -r and abs(warm[2] + r / K) < mpmath.mpf(10) ** -38
        assert abs(warm[3] - K) < mpmath.mpf(10) ** -28
        assert abs(warm[4] - r * mpmath.mpf("1.5") * (1 - mpmath.mpf("1.5") / K)) < 1e-38


@pytest.mark.parametrize("case", list(_cases("m")))
def test_hostile_mpmath_taylor_entry(cache, tmp_path, capsys, case):
    marker = tmp_path / "MARKER"
    cold = _taylor_mp_values(DDEModel.from_toml(HUT))
    path = _entry(cache, TAYLOR_MP)
    if case == "truncated":
        path.write_text(path.read_text()[:100])
    else:
        mutate, rehash = _cases(marker)[case]
        rewrite_entry(path, mutate, rehash)
    capsys.readouterr()
    again = _taylor_mp_values(DDEModel.from_toml(HUT))
    err = capsys.readouterr().err
    assert not marker.exists() and again == cold
    assert err.count("\n") == 1 and "re-deriving" in err, err
    _taylor_mp_values(DDEModel.from_toml(HUT))
    assert capsys.readouterr().err == ""


def test_mpmath_code_evaluates_as_lambdify():
    """Every printed form (constants, raw mpf tuples, rationals, translated names, abs)
    evaluates exactly as sympy's own mpmath lambdification."""
    import inspect

    import mpmath
    import sympy as sp

    from ddecont._compiled import load_mpmath_functions

    x, y = sp.symbols("x y")
    exprs = [sp.pi * x, sp.E * x, sp.Abs(x), sp.conjugate(x), sp.re(x), sp.im(x), sp.sign(x),
             sp.asin(x / 9), sp.atan2(x, y), sp.log(x), sp.Float("1e-300") * x,
             -sp.Float(2.5) * x, sp.Rational(-3, 7) * x, x ** sp.Rational(1, 3), sp.exp(-x),
             1 / (1 + x ** 9.65), sp.sinh(x), sp.Integer(10) ** 40 * x, sp.I * x,
             sp.tanh(x * y) ** 2]
    f = sp.lambdify([x, y], exprs, "mpmath", cse=True)
    g = load_mpmath_functions(inspect.getsource(f).replace("_lambdifygenerated", "g"),
                              {"g": 2}, lists=True)["g"]
    with mpmath.workdps(40):
        a, b = mpmath.mpf("0.7"), mpmath.mpf("1.3")
        assert f(a, b) == g(a, b)


@pytest.mark.parametrize("src", [
    "def g(x, y):\n    return mpf('1')\n",                 # a string
    "def g(x, y):\n    return mpf((0, 5, -1, 7))\n",        # bits do not match the mantissa
    "def g(x, y):\n    return mpf((2, 5, -1, 3))\n",        # sign not 0/1
    "def g(x, y):\n    return mpf((0, 5, 10**9, 3))\n",     # not a plain int exponent
    "def g(x, y):\n    return mpf((0, 5, 10000000, 3))\n",  # exponent out of range
    "def g(x, y):\n    return mpf(x)\n",
    "def g(x, y):\n    return mpf(1, 2)\n",
    "def g(x, y):\n    return conj.__globals__\n",
    "def g(x, y):\n    return 10**mpf((0, 1, 20, 1))\n",    # a huge constant exponent
    "def g(x, y):\n    return __import__('os')\n",
    "def g(x, y):\n    return findroot(x, y)\n",            # an mpmath name not on the list
])
def test_mpmath_whitelist_refuses(src):
    from ddecont._compiled import GeneratedCodeError, load_mpmath_functions

    with pytest.raises(GeneratedCodeError):
        load_mpmath_functions(src, {"g": 2})


def test_numpy_code_may_not_call_mpf():
    from ddecont._compiled import GeneratedCodeError, load_numpy_functions

    with pytest.raises(GeneratedCodeError):
        load_numpy_functions("def g(x, y):\n    return mpf(3)*x\n", {"g": 2})


def test_warm_normal_form_imports_no_sympy(tmp_path):
    """Hutchinson (r = K = 1): the Hopf point is tau = pi/2, omega = 1 (r tau = pi/2), and it
    is supercritical (Wright's equation: the bifurcating orbits are stable)."""
    cold, warm, mods = _warm_run(tmp_path, [
        "model", "normal-form", str(HUT), "--free", "tau", "--omega", "1", "--json"])
    assert mods == "[]" and warm == cold
    assert abs(warm["params"]["tau"] - np.pi / 2) < 1e-15 and warm["params"]["r"] == 1.0
    assert abs(warm["omega"] - 1) < 1e-15 and warm["criticality"] == "supercritical"


# ---------------------------------------------------------------- characteristic, mpmath
TWO = MODELS / "two_delays.toml"
CF_MP = "model/characteristic|mpmath"


def _cf_mp_values(model):
    import mpmath

    cf = model.derive().cf
    with mpmath.workdps(40):
        lam = mpmath.mpc("0.3", "1.1")
        p = {"a": "1.25", "b": "0.5", "c": "1", "tau1": "1", "tau2": "2"}
        return [cf.mp(lam, p), cf.mp_dlam(lam, p), *(cf.mp_dparam(q, lam, p)
                                                      for q in cf.parameters)]


def test_characteristic_mpmath_warm_equals_cold_and_closed_form(cache, monkeypatch):
    """f = lam + a e^{-lam tau1} + b e^{-lam tau2} (x = 0; c enters only at third order)."""
    import mpmath

    cold = _cf_mp_values(DDEModel.from_toml(TWO))
    import sympy

    def refuse(*a, **k):
        raise AssertionError("sympy work on a warm path")

    monkeypatch.setattr(sympy, "lambdify", refuse)
    monkeypatch.setattr(sympy, "diff", refuse)
    warm = _cf_mp_values(DDEModel.from_toml(TWO))
    assert warm == cold
    with mpmath.workdps(40):
        lam, a, b = mpmath.mpc("0.3", "1.1"), mpmath.mpf("1.25"), mpmath.mpf("0.5")
        e1, e2 = mpmath.exp(-lam), mpmath.exp(-2 * lam)
        ref = [lam + a * e1 + b * e2, 1 - a * e1 - 2 * b * e2, e1, e2, 0, -a * lam * e1,
               -b * lam * e2]
        assert all(abs(u - v) < mpmath.mpf(10) ** -37 for u, v in zip(warm, ref, strict=True))


@pytest.mark.parametrize("case", list(_cases("m")))
def test_hostile_characteristic_mpmath_entry(cache, tmp_path, capsys, case):
    marker = tmp_path / "MARKER"
    cold = _cf_mp_values(DDEModel.from_toml(TWO))
    path = _entry(cache, CF_MP)
    if case == "truncated":
        path.write_text(path.read_text()[:100])
    else:
        mutate, rehash = _cases(marker)[case]
        rewrite_entry(path, mutate, rehash)
    capsys.readouterr()
    again = _cf_mp_values(DDEModel.from_toml(TWO))
    err = capsys.readouterr().err
    assert not marker.exists() and again == cold
    assert err.count("\n") == 1 and "re-deriving" in err, err
    _cf_mp_values(DDEModel.from_toml(TWO))
    assert capsys.readouterr().err == ""
