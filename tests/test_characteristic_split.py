"""The one-delay split of a cached characteristic function from its own cache entry
(:mod:`ddecont.characteristic_split`): warm Hopf curves with the delay free need no sympy;
a tampered entry is detected and re-derived.

Independent values: Hutchinson's ``f = lam + r e^{-lam tau}`` at ``x* = K`` (``P = lam``,
``Q = r``, ``sigma = 0``; Hopf points ``tau_k = (pi/2 + 2 pi k)/r`` at ``omega = r``), and
the uncached symbolic split.
"""

import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from ddecont import _cache
from ddecont.models.file import DDEModel
from ddecont.roots import one_delay
from ddecont.roots.one_delay import characteristic_hopf_points, split_one_delay

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _cache_helpers import tamper  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
HUT = ROOT / "examples" / "models" / "hutchinson.toml"
TWO = ROOT / "examples" / "models" / "two_delays.toml"
SPLIT = "model/characteristic|one-delay:"
PAYLOAD = "__import__('os').system('touch {marker}')"
R = 1.3


def _values(model):
    cf = model.derive().cf
    p, q, sigma = split_one_delay(cf, {"r": R, "K": 2.0})
    pm, qm, sm = split_one_delay(cf, {"r": R, "K": 2.0}, dps=40)
    hopf = characteristic_hopf_points(cf, {"r": R, "K": 2.0}, tau_max=12.0)
    return [p, q, sigma, [str(x) for x in pm + qm + [sm]],
            [(h.omega, h.tau) for h in hopf]]


def _entries(cache_dir):
    return [p for p in cache_dir.iterdir() if p.name.startswith(_cache._slug(SPLIT))]


def test_warm_split_equals_cold_and_the_closed_form(cache, monkeypatch):
    cold = _values(DDEModel.from_toml(HUT))
    assert len(_entries(cache)) == 1

    def refuse(*a, **k):
        raise AssertionError("symbolic split on a warm path")

    monkeypatch.setattr(one_delay, "split_symbolic", refuse)
    import sympy

    monkeypatch.setattr(sympy, "lambdify", refuse)
    warm = _values(DDEModel.from_toml(HUT))
    assert warm == cold
    p, q, sigma, _, hopf = warm
    assert p == [1, 0] and q == [R] and sigma == 0
    ref = [(pytest.approx(R, rel=1e-14), pytest.approx((np.pi / 2 + 2 * np.pi * k) / R,
                                                        rel=1e-14)) for k in range(3)]
    assert sorted((abs(w), t) for w, t in hopf) == ref


def test_warm_split_equals_the_uncached_split(cache):
    """The cached code evaluates as the symbolic split's lambdified functions, bit for bit."""
    from ddecont.models.derivation import derive

    warm = (DDEModel.from_toml(HUT).derive(), _values(DDEModel.from_toml(HUT)))[1]
    ref = derive(DDEModel.from_toml(HUT)).cf  # uncached: split_symbolic + lambdify
    assert not hasattr(ref, "one_delay_code")
    p, q, sigma = split_one_delay(ref, {"r": R, "K": 2.0})
    pm, qm, sm = split_one_delay(ref, {"r": R, "K": 2.0}, dps=40)
    assert warm[:4] == [p, q, sigma, [str(x) for x in pm + qm + [sm]]]


def test_a_refusal_is_cached_with_its_message(cache, monkeypatch):
    """Two delays are not of the one-delay form: the same message cold and warm."""
    cf = DDEModel.from_toml(TWO).derive().cf
    with pytest.raises(ValueError) as cold:
        split_one_delay(cf, {})
    assert "2 delays" in str(cold.value)
    monkeypatch.setattr(one_delay, "split_symbolic", lambda *a: pytest.fail("re-derived"))
    with pytest.raises(ValueError) as warm:
        split_one_delay(DDEModel.from_toml(TWO).derive().cf, {})
    assert str(warm.value) == str(cold.value)


def _plant(code, marker):
    return re.sub(r"^(def [^\n]*:\n)", lambda m: m.group(1) + "    x_ = " +
                  PAYLOAD.format(marker=marker) + "\n", code, count=1, flags=re.M)


CASES = {
    "planted __import__": (lambda m: lambda p: p.__setitem__("code", _plant(p["code"], m)), True),
    "attribute": (lambda m: lambda p: p.__setitem__("code", _plant(p["code"], m).replace(
        PAYLOAD.format(marker=m), "().__class__")), True),
    "missing function": (lambda m: lambda p: p.__setitem__("code", re.sub(
        r"^def \w+\(", "def other(", p["code"], count=1, flags=re.M)), True),
    "planted sigma": (lambda m: lambda p: p.__setitem__("sigma", PAYLOAD.format(marker=m)),
                      True),
    "malformed names": (lambda m: lambda p: p.__setitem__("names", ["__import__"]), True),
    "wrong degree": (lambda m: lambda p: p.__setitem__("n_p", 5), True),
    "wrong hash": (lambda m: lambda p: p.__setitem__("code", p["code"] + "\n"), False),
    "truncated": None,
}


@pytest.mark.parametrize("case", list(CASES))
def test_hostile_split_entry_is_detected_and_rederived(cache, tmp_path, capsys, case):
    marker = tmp_path / "MARKER"
    cold = _values(DDEModel.from_toml(HUT))
    (path,) = _entries(cache)
    tamper(path, CASES[case], marker)
    capsys.readouterr()
    again = _values(DDEModel.from_toml(HUT))
    err = capsys.readouterr().err
    assert not marker.exists() and again == cold
    assert err.count("\n") == 1 and "derivation cache" in err and "re-deriving" in err, err
    _values(DDEModel.from_toml(HUT))  # rewritten: the next load is clean and silent
    assert capsys.readouterr().err == ""


def test_warm_hopf_curve_with_the_delay_free_imports_no_sympy(tmp_path):
    """Hutchinson in (tau, r): every point on r tau = pi/2 with omega = r (k = 0; k = 1 is
    outside the box), the same JSON cold and warm, and no sympy in the warm process."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "DDECONT_CACHE_DIR": str(tmp_path / "c")}
    env.pop("DDECONT_NO_CACHE", None)
    argv = ["curve", "hopf", "--model", str(HUT), "--free", "tau", "r", "--range", "tau", "0.5",
            "3", "--range", "r", "0.5", "2", "--json", "--quiet"]
    code = ("import sys, contextlib, io\nfrom ddecont.cli import main\nbuf = io.StringIO()\n"
            "with contextlib.redirect_stdout(buf):\n"
            f"    rc = main({argv!r})\n"
            "print(buf.getvalue())\nprint('sympy' in sys.modules)\n")
    runs = [subprocess.run([sys.executable, "-c", code], env=env, check=True, text=True,
                           capture_output=True).stdout.rsplit("\n", 2)[:2] for _ in range(2)]
    (cold, _), (warm, mods) = runs
    cold, warm = json.loads(cold), json.loads(warm)
    for d in (cold, warm):
        d.pop("timings", None)
    assert mods == "False" and warm == cold
    pts = [p for c in warm["curves"] for p in c["points"]]
    assert len(pts) > 10
    for p in pts:
        assert abs(p["r"] * p["tau"] - np.pi / 2) < 1e-9 and abs(abs(p["omega"]) - p["r"]) < 1e-9
