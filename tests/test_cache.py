"""The derivation cache: checked entries, tampering detected and re-derived, warm == cold.

Independent values: a fresh sympy-lambdified :class:`CharacteristicFunction`
and the closed form ``lam^2 + a lam + b exp(-lam tau)`` written with numpy.
"""

import os
import stat
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

from ddecont import _cache

from _cache_helpers import rewrite_entry  # noqa: E402
from ddecont._compiled import GeneratedCodeError, check_expression_text, load_numpy_functions
from ddecont.characteristic import LAM, CharacteristicFunction, NeutralRoot
from ddecont.characteristic_cache import CompiledCharacteristicFunction, cached_characteristic

ROOT = Path(__file__).resolve().parents[1]
a, b, tau = sp.symbols("a b tau")
EXPR = LAM**2 + a * LAM + b * sp.exp(-LAM * tau)
NAME = "test/quasi-polynomial"


def _build():
    return CharacteristicFunction(EXPR, ("a", "b", "tau"), [NeutralRoot(-a + 0 * b, 1, "none")],
                                  name="test", defaults={"b": 1.0})


def _closed(lam, a_, b_, t_):
    return lam**2 + a_ * lam + b_ * np.exp(-lam * t_)


def _points(n=200, seed=1):
    rng = np.random.default_rng(seed)
    lam = rng.normal(size=n) * 3 + 1j * rng.normal(size=n) * 5
    return lam, rng.uniform(0.1, 3, n), rng.uniform(0.1, 3, n), rng.uniform(0.1, 5, n)


def _entry(cache_dir):
    (path,) = [p for p in cache_dir.iterdir() if p.name.startswith("test_quasi-polynomial-")]
    return path


def _rewrite(path, mutate, rehash=True):
    rewrite_entry(path, mutate, rehash)


def _assert_values(cf):
    lam, av, bv, tv = _points()
    ref = _build()
    got = cf(lam, a=av, b=bv, tau=tv)
    np.testing.assert_allclose(got, _closed(lam, av, bv, tv), rtol=1e-12, atol=1e-12)
    assert np.array_equal(got, ref(lam, a=av, b=bv, tau=tv))
    assert np.array_equal(cf.dlam(lam, a=av, b=bv, tau=tv), ref.dlam(lam, a=av, b=bv, tau=tv))
    np.testing.assert_allclose(cf.dparam("tau", lam, a=av, b=bv, tau=tv),
                               -lam * bv * np.exp(-lam * tv), rtol=1e-12, atol=1e-12)


def test_folder_mode_0700_and_entry_0600(cache):
    cf = cached_characteristic(NAME, "k1", _build)
    assert isinstance(cf, CompiledCharacteristicFunction)
    assert stat.S_IMODE(os.stat(cache).st_mode) == 0o700
    assert stat.S_IMODE(os.stat(_entry(cache)).st_mode) == 0o600


def test_warm_equals_cold_at_random_points(cache):
    cold = cached_characteristic(NAME, "k1", _build)
    warm = cached_characteristic(NAME, "k1", lambda: pytest.fail("re-derived a warm entry"))
    lam, av, bv, tv = _points(500, seed=7)
    for meth in ("__call__", "dlam", "d2lam"):
        assert np.array_equal(getattr(cold, meth)(lam, a=av, b=bv, tau=tv),
                              getattr(warm, meth)(lam, a=av, b=bv, tau=tv))
    for i in range(20):
        p = {"a": av[i], "b": bv[i], "tau": tv[i]}
        assert np.array_equal(cold.deflated(lam, **p), warm.deflated(lam, **p))
        np.testing.assert_allclose(warm.deflated(lam, **p),
                                   _closed(lam, *p.values()) / (lam + av[i]), rtol=1e-12)
    _assert_values(warm)
    # the modulus bound of a fresh symbolic function, and the lazily parsed expression
    assert warm.modulus_bound(a=1.3, b=0.7, tau=2.0) == _build().modulus_bound(a=1.3, b=0.7, tau=2.0)
    assert sp.simplify(warm.expr - EXPR) == 0
    assert warm.neutral(a=2.0, b=1.0, tau=1.0) == [(-2.0 + 0j, 1)]


PAYLOAD = "__import__('os').system('touch {marker}')"


def _tamper_cases(marker):
    pay = PAYLOAD.format(marker=marker)
    return {
        "expression": (lambda p: p.__setitem__("expr", pay), True),
        "neutral root": (lambda p: p["neutral"][0].__setitem__("value", pay), True),
        "code: call in a function": (lambda p: p.__setitem__(
            "code", p["code"].replace("def f(lam, a, b, tau):\n",
                                      f"def f(lam, a, b, tau):\n    x_ = {pay}\n")), True),
        "code: top-level statement": (lambda p: p.__setitem__("code", pay + "\n" + p["code"]), True),
        "code: attribute": (lambda p: p.__setitem__(
            "code", p["code"].replace("def dlam(lam, a, b, tau):\n",
                                      "def dlam(lam, a, b, tau):\n    x_ = ().__class__\n")), True),
        "code: huge power": (lambda p: p.__setitem__(
            "code", p["code"].replace("def d2lam(lam, a, b, tau):\n",
                                      "def d2lam(lam, a, b, tau):\n    x_ = 10**10**10\n")), True),
        "wrong hash": (lambda p: p.__setitem__("expr", "lam**2"), False),
    }


@pytest.mark.parametrize("case", ["expression", "neutral root", "code: call in a function",
                                  "code: top-level statement", "code: attribute",
                                  "code: huge power", "wrong hash"])
def test_tampered_entry_detected_runs_nothing_rederived(cache, tmp_path, capsys, case):
    marker = tmp_path / "MARKER"
    cached_characteristic(NAME, "k1", _build)
    path = _entry(cache)
    mutate, rehash = _tamper_cases(marker)[case]
    _rewrite(path, mutate, rehash)
    capsys.readouterr()
    cf = cached_characteristic(NAME, "k1", _build)
    _ = cf.expr, cf.neutral_roots
    err = capsys.readouterr().err
    assert not marker.exists()
    assert err.count("\n") == 1 and "derivation cache" in err and "re-deriving" in err, err
    _assert_values(cf)
    # rewritten: the next load is clean and silent
    cached_characteristic(NAME, "k1", lambda: pytest.fail("entry was not rewritten"))
    assert capsys.readouterr().err == ""


@pytest.mark.parametrize("garble", ["truncate", "garbage", "empty", "not an object"])
def test_truncated_or_garbled_entry(cache, capsys, garble):
    cached_characteristic(NAME, "k1", _build)
    path = _entry(cache)
    text = path.read_text()
    path.write_text({"truncate": text[: len(text) // 2], "garbage": "\x00\xff{{{",
                     "empty": "", "not an object": "[1, 2, 3]"}[garble])
    capsys.readouterr()
    cf = cached_characteristic(NAME, "k1", _build)
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "re-deriving" in err
    _assert_values(cf)


def test_group_writable_folder_is_refused(cache, capsys):
    cached_characteristic(NAME, "k1", _build)
    os.chmod(cache, 0o777)
    capsys.readouterr()
    cf = cached_characteristic(NAME, "k1", _build)
    err = capsys.readouterr().err
    assert "writable by group or others" in err and err.count("\n") == 1
    _assert_values(cf)


def test_group_writable_entry_is_refused(cache, capsys):
    cached_characteristic(NAME, "k1", _build)
    os.chmod(_entry(cache), 0o666)
    capsys.readouterr()
    cached_characteristic(NAME, "k1", _build)
    assert "writable by group or others" in capsys.readouterr().err


def test_other_source_key_is_another_entry(cache):
    cached_characteristic(NAME, "k1", _build)
    cached_characteristic(NAME, "k2", _build)
    assert len([p for p in cache.iterdir() if p.suffix == ".json"]) == 2


def test_xdg_cache_home(tmp_path, monkeypatch):
    monkeypatch.delenv("DDECONT_CACHE_DIR", raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "xdg"))
    assert _cache.cache_dir(create=True) == tmp_path / "xdg" / "ddecont"
    assert stat.S_IMODE(os.stat(tmp_path / "xdg" / "ddecont").st_mode) == 0o700


@pytest.mark.parametrize("src", [
    "import os\n", "def f(x):\n    return x.real\n", "def f(x):\n    return open(x)\n",
    "def f(x):\n    return [x]\n", "def f(x):\n    return 'a'\n", "def f(x=1):\n    return x\n",
    "def f(x):\n    y = lambda: 1\n    return x\n", "def f(x):\n    return x**x\n",
    "def f(x):\n    exp = x\n    return exp\n", "def f(x, y):\n    return x\n",
    "def f(x):\n    return x\ndef g(x):\n    return x\n", "@exp\ndef f(x):\n    return x\n",
])
def test_code_whitelist_refuses(src):
    with pytest.raises(GeneratedCodeError):
        load_numpy_functions(src, {"f": 1})


def test_code_whitelist_accepts_lambdify_output():
    fns = load_numpy_functions("def f(x, p):\n    x0 = exp(-x*p)\n    return 1j*x**(3/2) - x0\n",
                               {"f": 2})
    x = np.array([0.5, 2.0])
    np.testing.assert_allclose(fns["f"](x, 1.5), 1j * x**1.5 - np.exp(-1.5 * x), rtol=1e-15)
    assert fns["f"].__globals__["__builtins__"] == {}


@pytest.mark.parametrize("text", ["__import__('os').system('x')", "a.b", "a[0]", "'s'",
                                  "lambda: 1", "q + 1", "exp(a, b=1)", "a**b"])
def test_expression_precheck_refuses(text):
    with pytest.raises(GeneratedCodeError):
        check_expression_text(text, {"a", "lam"})


def test_warm_swarm_stability_imports_no_sympy(tmp_path):
    """A warm ring / rotating stability computation in a fresh process never imports sympy
    (nor scipy: Eq. 8's primary branch is bisected to adjacent doubles)."""
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    code = ("import sys\nfrom ddecont.models.swarm.stability import stability\n"
            "r = stability('ring', a=3.243, tau=1.6)\nring = sorted(m for m in sys.modules "
            "if m.split('.')[0] in ('sympy', 'scipy'))\n"
            "q = stability('rotating', a=3.5, tau=1.059)\n"
            "print(r.unstable, q.unstable, ring, 'sympy' in sys.modules, 'scipy' in sys.modules)\n")
    subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True)  # warm
    out = subprocess.run([sys.executable, "-c", code], env=env, check=True, capture_output=True,
                         text=True)
    # structural test; the counts are those of this process's own computation
    from ddecont.models.swarm.stability import stability

    ref = [str(stability("ring", a=3.243, tau=1.6).unstable),
           str(stability("rotating", a=3.5, tau=1.059).unstable)]
    assert out.stdout.split() == ref + ["[]", "False", "False"], out.stdout + out.stderr
    assert out.stderr == ""


def test_swarm_record_with_payload_is_discarded(cache, tmp_path, capsys):
    """A planted swarm entry (valid hash, payload expression) is refused before any parsing."""
    from ddecont.models.swarm.characteristic import load_cached, parse_cached, store_cached

    marker = tmp_path / "MARKER"
    store_cached("test/planted", {"expr": PAYLOAD.format(marker=marker), "symbols": ["a"]})
    assert load_cached("test/planted", ("expr",)) is None
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "re-deriving" in err and not marker.exists()
    rec = {"symbols": ["a"]}
    assert parse_cached(rec, "test/planted", "().__class__") is None and not marker.exists()


def test_swarm_family_expression_matches_the_derivation():
    """The lazily parsed ``expr`` of a cached family equals the symbolic derivation's."""
    from ddecont.models.swarm.characteristic import characteristic_function, symbolic_family

    for state, family in (("ring", "first-harmonic"), ("rotating", "nonhomogeneous")):
        cf = characteristic_function(state, family)
        assert sp.expand(cf.expr - symbolic_family(state, family)["expr"]) == 0
        assert cf.neutral_root_labels == [str(n.value) for n in cf.neutral_roots]


def test_function_outside_the_whitelist_is_used_uncached(cache):
    """A derivation whose printed code is not whitelisted (Heaviside) is used as built, not cached."""
    x = sp.Symbol("a")
    build = lambda: CharacteristicFunction(LAM + sp.Heaviside(x) + 1, ("a",))  # noqa: E731
    cf = cached_characteristic("test/heaviside", "k", build)
    assert not isinstance(cf, CompiledCharacteristicFunction)
    assert complex(cf(0.5, a=2.0)) == 2.5 + 0j  # 0.5 + H(2) + 1
    assert not any(p.name.startswith("test_heaviside") for p in cache.iterdir()) \
        if cache.exists() else True


def _build_inline():
    """``_build`` with a positive ``a``: its string does not read back as the same tree (the
    parser's ``a`` has no assumptions), so the record holds dp_i / dlam_dp_i inline."""
    ap = sp.Symbol("a", positive=True)
    return CharacteristicFunction(EXPR.subs(a, ap), ("a", "b", "tau"),
                                  [NeutralRoot(-ap + 0 * b, 1, "none")], name="test",
                                  defaults={"b": 1.0})


def test_parameter_derivatives_load_lazily_and_a_tampered_one_is_caught(cache, tmp_path, capsys):
    """dp_i / dlam_dp_i are validated on first use: a planted call there never runs, is
    reported once, the entry is dropped, and the values are the symbolic function's.
    (Inline derivatives; those in an entry of their own: tests/test_characteristic_dparam.py.)"""
    marker = tmp_path / "MARKER"
    _build = _build_inline
    assert cached_characteristic(NAME, "k1", _build)._record["dparam"] == "inline"
    path = _entry(cache)
    pay = PAYLOAD.format(marker=marker)
    _rewrite(path, lambda p: p.__setitem__("code", p["code"].replace(
        "def dp_2(lam, a, b, tau):\n", f"def dp_2(lam, a, b, tau):\n    x_ = {pay}\n")))
    capsys.readouterr()
    cf = cached_characteristic(NAME, "k1", lambda: pytest.fail("eager parts are intact"))
    assert capsys.readouterr().err == ""  # nothing of dp_* is looked at yet
    lam, av, bv, tv = _points(50, seed=3)
    got = cf.dparam("tau", lam, a=av, b=bv, tau=tv)
    err = capsys.readouterr().err
    assert not marker.exists()
    assert err.count("\n") == 1 and "re-deriving" in err, err
    np.testing.assert_allclose(got, -lam * bv * np.exp(-lam * tv), rtol=1e-12, atol=1e-12)
    assert np.array_equal(got, _build().dparam("tau", lam, a=av, b=bv, tau=tv))
    assert not path.exists()  # dropped: the next run derives and stores it again
    cached_characteristic(NAME, "k1", _build)
    assert path.exists()
