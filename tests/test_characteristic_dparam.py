"""Cold-path economies of the characteristic function (issue 13): the parameter derivatives in
an entry of their own, derived on first use (:mod:`ddecont.characteristic_dparam`), and the
shifted function evaluated from the base function's numerics
(:mod:`ddecont.characteristic_shift`).

Independent values: the closed form ``f = lam + a e^{-lam tau1} + b e^{-lam tau2}`` of
``examples/models/two_delays.toml`` and its derivatives written by hand, the freshly
lambdified (uncached) derivation, and the symbolic shift ``f(mu + x)``.
"""

import re
import sys
from pathlib import Path

import numpy as np
import pytest

from ddecont import _cache
from ddecont.characteristic_derived import shifted_symbolic
from ddecont.models.derivation import derive
from ddecont.models.file import DDEModel

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _cache_helpers import tamper  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
TWO = ROOT / "examples" / "models" / "two_delays.toml"
IVLEV = ROOT / "examples" / "models" / "ivlev_predator_prey.toml"
DPARAM = "model/characteristic|dparam"
PAYLOAD = "__import__('os').system('touch {marker}')"
LAM = np.array([0.3 + 1.1j, -0.2 + 2.5j, 1.0 + 0.0j, -1.5 - 0.7j])
VALS = {"a": 1.25, "b": 0.5, "c": 1.0, "tau1": 1.0, "tau2": 2.0}


def _entries(cache_dir, name):
    return [p for p in cache_dir.iterdir() if p.name.startswith(_cache._slug(name) + "-")] \
        if cache_dir.exists() else []


def _dp_values(model):
    cf = model.derive().cf
    return [*(cf.dparam(q, LAM, VALS) for q in cf.parameters),
            *(cf.dlam_dparam(q, LAM, VALS) for q in cf.parameters)]


def _closed_dp():
    a, b, t1, t2 = VALS["a"], VALS["b"], VALS["tau1"], VALS["tau2"]
    e1, e2 = np.exp(-LAM * t1), np.exp(-LAM * t2)
    z = np.zeros_like(LAM)
    dp = [e1, e2, z, -a * LAM * e1, -b * LAM * e2]
    dlam_dp = [-t1 * e1, -t2 * e2, z, -a * e1 + a * t1 * LAM * e1, -b * e2 + b * t2 * LAM * e2]
    return dp + dlam_dp


def test_parameter_derivatives_wait_for_first_use_and_equal_the_cold_ones(cache):
    """Stability needs no df/dp: no entry is written then; on first use the entry is derived
    from the record's expression, equals the uncached derivation bit for bit and the closed
    form; a warm process reads it back (no sympy derivative)."""
    model = DDEModel.from_toml(TWO)
    cf = model.derive().cf
    assert cf._record["dparam"] == "entry"
    cf(LAM, VALS)
    assert _entries(cache, DPARAM) == []
    warm = _dp_values(DDEModel.from_toml(TWO))  # a new model: from the record, parsed
    assert len(_entries(cache, DPARAM)) == 1
    ref = derive(DDEModel.from_toml(TWO)).cf  # uncached, sympy-lambdified from the derivation
    cold = [*(ref.dparam(q, LAM, VALS) for q in ref.parameters),
            *(ref.dlam_dparam(q, LAM, VALS) for q in ref.parameters)]
    assert all(np.array_equal(u, v) for u, v in zip(warm, cold, strict=True))
    for u, v in zip(warm, _closed_dp(), strict=True):
        np.testing.assert_allclose(u, v, rtol=1e-14, atol=1e-15)
    import sympy

    def refuse(*a, **k):
        raise AssertionError("sympy work on a warm path")

    with pytest.MonkeyPatch.context() as mp:
        for name in ("diff", "lambdify", "simplify"):
            mp.setattr(sympy, name, refuse)
        again = _dp_values(DDEModel.from_toml(TWO))
    assert all(np.array_equal(u, v) for u, v in zip(again, warm, strict=True))


def _plant(code, marker):
    return re.sub(r"^(def [^\n]*:\n)", lambda m: m.group(1) + "    x_ = " +
                  PAYLOAD.format(marker=marker) + "\n", code, count=1, flags=re.M)


CASES = {
    "planted __import__": (lambda m: lambda p: p.__setitem__("code", _plant(p["code"], m)), True),
    "attribute": (lambda m: lambda p: p.__setitem__("code", _plant(p["code"], m).replace(
        PAYLOAD.format(marker=m), "().__class__")), True),
    "missing function": (lambda m: lambda p: p.__setitem__("code", re.sub(
        r"^def \w+\(", "def other(", p["code"], count=1, flags=re.M)), True),
    "malformed meta": (lambda m: lambda p: p.__setitem__("parameters", ["__import__"]), True),
    "wrong hash": (lambda m: lambda p: p.__setitem__("code", p["code"] + "\n"), False),
    "truncated": None,
}


@pytest.mark.parametrize("case", list(CASES))
def test_hostile_dparam_entry_is_detected_and_rederived(cache, tmp_path, capsys, case):
    marker = tmp_path / "MARKER"
    cold = _dp_values(DDEModel.from_toml(TWO))
    (path,) = _entries(cache, DPARAM)
    tamper(path, CASES[case], marker)
    capsys.readouterr()
    again = _dp_values(DDEModel.from_toml(TWO))
    err = capsys.readouterr().err
    assert not marker.exists()
    assert all(np.array_equal(u, v) for u, v in zip(again, cold, strict=True))
    assert err.count("\n") == 1 and "derivation cache" in err and "re-deriving" in err, err
    _dp_values(DDEModel.from_toml(TWO))  # rewritten: the next load is clean and silent
    assert capsys.readouterr().err == ""


# ---------------------------------------------------------------- the numeric shift
@pytest.mark.parametrize("path", [TWO, IVLEV])
def test_numeric_shift_equals_the_symbolic_shift(cache, path):
    """g(mu; p, x) = f(mu + x; p) from f's code agrees with the sympy form f(lam + x), its
    mu- and parameter derivatives, neutral roots and modulus bound, at random points."""
    model = DDEModel.from_toml(path)
    cf = model.derive().cf
    base = dict(zip(cf.parameters, cf.param_values(model.point({}))))
    sh = cf.shifted("_re_shift")
    sy = shifted_symbolic(cf._symbolic, "_re_shift")
    rng = np.random.default_rng(7)
    for x in rng.uniform(-2.0, 1.0, 4):
        p = {**base, "_re_shift": x}
        mu = rng.normal(size=5) + 3j * rng.normal(size=5)
        pairs = [(sh(mu, p), sy(mu, p)), (sh.dlam(mu, p), sy.dlam(mu, p)),
                 (sh.d2lam(mu, p), sy.d2lam(mu, p))]
        pairs += [(sh.dparam(q, mu, p), sy.dparam(q, mu, p)) for q in sh.parameters]
        pairs += [(sh.dlam_dparam(q, mu, p), sy.dlam_dparam(q, mu, p)) for q in sh.parameters]
        for u, v in pairs:
            np.testing.assert_allclose(u, v, rtol=1e-12, atol=1e-12)
        assert sh.modulus_bound(p) == pytest.approx(sy.modulus_bound(p), rel=1e-12)
        assert sh.lam_degree == sy.lam_degree
        for (u, k), (v, m) in zip(sh.neutral(p), sy.neutral(p), strict=True):
            assert k == m and abs(u - v) < 1e-12


def test_numeric_shift_of_two_delays_is_the_closed_form(cache):
    """f = lam + a e^{-lam t1} + b e^{-lam t2}: g(mu) = mu + x + a e^{-x t1} e^{-mu t1} + ...;
    on Re mu >= 0 every root has |mu| <= |x| + a e^{-x t1} + b e^{-x t2} (Cauchy: degree 1)."""
    cf = DDEModel.from_toml(TWO).derive().cf
    sh = cf.shifted("_re_shift")
    a, b, t1, t2 = VALS["a"], VALS["b"], VALS["tau1"], VALS["tau2"]
    for x in (-0.7, 0.0, 0.4):
        p = {**VALS, "_re_shift": x}
        g = LAM + x + a * np.exp(-x * t1) * np.exp(-LAM * t1) + b * np.exp(-x * t2) * np.exp(
            -LAM * t2)
        np.testing.assert_allclose(sh(LAM, p), g, rtol=1e-14)
        np.testing.assert_allclose(sh.dparam("_re_shift", LAM, p), cf.dlam(LAM + x, VALS),
                                   rtol=1e-15)
        rho = abs(x) + a * np.exp(-x * t1) + b * np.exp(-x * t2)
        assert rho <= sh.modulus_bound(p) <= rho * (1 + 1e-6) + 1e-9


# ---------------------------------------------------------------- d^j f/dlam^j in mpmath
MP_DLAM = "model/characteristic|mp-dlam:"


def _mp_dlam_values(model):
    import mpmath

    from ddecont.verify import _mp_derivative

    cf = model.derive().cf
    with mpmath.workdps(40):
        lam = mpmath.mpc("0.3", "1.1")
        vals = [mpmath.mpf(x) for x in ("1.25", "0.5", "1", "1", "2")]
        return [_mp_derivative(cf, j)(lam, *vals) for j in range(4)]


def test_mp_lam_derivatives_warm_equal_cold_and_the_closed_form(cache, monkeypatch):
    """d^j f/dlam^j = [j = 0] lam + [j = 1] + a (-t1)^j e^{-lam t1} + b (-t2)^j e^{-lam t2}."""
    import mpmath
    import sympy

    cold = _mp_dlam_values(DDEModel.from_toml(TWO))
    assert len([p for p in cache.iterdir() if p.name.startswith(_cache._slug(MP_DLAM))]) == 4

    def refuse(*a, **k):
        raise AssertionError("sympy work on a warm path")

    monkeypatch.setattr(sympy, "diff", refuse)
    monkeypatch.setattr(sympy, "lambdify", refuse)
    warm = _mp_dlam_values(DDEModel.from_toml(TWO))
    assert warm == cold
    with mpmath.workdps(40):
        lam, a, b = mpmath.mpc("0.3", "1.1"), mpmath.mpf("1.25"), mpmath.mpf("0.5")
        for j, v in enumerate(warm):
            ref = (lam if j == 0 else 1 if j == 1 else 0) + a * (-1) ** j * mpmath.exp(-lam) \
                + b * (-2) ** j * mpmath.exp(-2 * lam)
            assert abs(v - ref) < mpmath.mpf(10) ** -37


@pytest.mark.parametrize("case", list(CASES))
def test_hostile_mp_dlam_entry_is_detected_and_rederived(cache, tmp_path, capsys, case):
    marker = tmp_path / "MARKER"
    cold = _mp_dlam_values(DDEModel.from_toml(TWO))
    (path,) = [p for p in cache.iterdir() if p.name.startswith(_cache._slug(MP_DLAM + "2"))]
    tamper(path, CASES[case], marker)
    capsys.readouterr()
    again = _mp_dlam_values(DDEModel.from_toml(TWO))
    err = capsys.readouterr().err
    assert not marker.exists() and again == cold
    assert err.count("\n") == 1 and "derivation cache" in err and "re-deriving" in err, err
    _mp_dlam_values(DDEModel.from_toml(TWO))
    assert capsys.readouterr().err == ""
