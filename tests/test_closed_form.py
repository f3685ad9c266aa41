"""Closed-form equilibria by sympy: same answers, nothing left running, stated fallbacks."""

import multiprocessing
import threading

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

from ddecont import _cache
from ddecont.models import closed_form as cfm
from ddecont.models.file import DDEModel

EX = "examples/models/"
a, b, c, K, r, beta, gamma, n = sp.symbols("a b c K r beta gamma n")
# closed forms written by hand from each file's equations at x(t - tau) = x(t)
CLOSED = {
    "hayes": [{"x": 0}],                                   # a x + b x = 0
    "hutchinson": [{"x": 0}, {"x": K}],                    # r x (1 - x/K) = 0
    "logistic_two_delays": [{"x": 0}, {"x": 1 / (a + b)}],  # x (1 - a x - b x) = 0
    "mackey_glass": [{"x": 0}, {"x": ((beta - gamma) / gamma) ** (1 / n)}],
    "oscillator": [{"x": 0, "v": 0}],
    "two_delays": [{"x": 0}, {"x": -sp.sqrt(-(a + b) / c)}, {"x": sp.sqrt(-(a + b) / c)}],
}
NONE = {"hes1": "skipped", "shayer_campbell": "skipped", "two_neuron": "skipped",
        "swarm_meanfield": "none"}


@pytest.fixture(autouse=True)
def cache_dir(tmp_path, monkeypatch):
    monkeypatch.delenv("DDECONT_NO_CACHE", raising=False)
    monkeypatch.setenv("DDECONT_CACHE_DIR", str(tmp_path / "cache"))
    _cache._WARNED.clear()


def _nothing_left(threads_before):
    assert multiprocessing.active_children() == []
    assert set(threading.enumerate()) <= threads_before


def _same(found, expected, params):
    """Same set of solutions: each difference simplifies to 0 and is 0 at the defaults."""
    assert len(found) == len(expected)
    for e in expected:
        assert any(all(sp.simplify(s[v] - sp.sympify(e[v])) == 0 and abs(complex(
            (s[v] - sp.sympify(e[v])).subs(params))) < 1e-14 for v in e) for s in found), e


@pytest.mark.parametrize("name", sorted(CLOSED))
def test_shipped_closed_forms(name):
    before = set(threading.enumerate())
    m = DDEModel.from_toml(EX + name + ".toml")
    cf = m.closed_form()
    assert cf.status == "found" and cf.seconds < cf.timeout
    psub = {sp.Symbol(p): v for p, v in m.defaults.items()}
    _same(cf.solutions, CLOSED[name], psub)
    _nothing_left(before)
    # the right-hand sides vanish there (x(t - tau) = x(t))
    cur, delayed, rhs = m.state_symbols()
    to_cur = {s: x for syms in delayed.values() for s, x in zip(syms, cur)}
    for s in cf.solutions:
        sub = {x: s[v] for x, v in zip(cur, m.variables)}
        pos = {sp.Symbol(p): sp.Symbol(p, positive=True) for p in m.parameters}
        assert all(sp.simplify(sp.powdenest(e.xreplace(to_cur).xreplace(sub).xreplace(pos),
                                            force=True)) == 0 for e in rhs)


@pytest.mark.parametrize("name", sorted(NONE))
def test_shipped_without_closed_form(name):
    before = set(threading.enumerate())
    cf = DDEModel.from_toml(EX + name + ".toml").closed_form()
    assert cf.solutions is None and cf.status == NONE[name] and cf.message
    _nothing_left(before)


def test_transcendental_one_variable_runs_in_a_child_and_leaves_nothing():
    before = set(threading.enumerate())
    m = DDEModel(["x"], ["-x(t) + a*tanh(x(t - tau)) + b"], {"a": 0.5, "b": 0.3, "tau": 1.0},
                 equilibrium_guess={"x": 0.5})
    cf = m.closed_form()
    assert cf.status == "none" and cf.solutions is None and "NotImplementedError" in cf.message
    _nothing_left(before)


def test_timeout_kills_the_child_and_falls_back_to_the_guess(capsys):
    before = set(threading.enumerate())
    m = DDEModel(["x"], ["-x(t) + a*tanh(x(t - tau)) + b*exp(-x(t))"],
                 {"a": 0.5, "b": 0.3, "tau": 1.0}, equilibrium_guess={"x": 0.5})
    cf = m.closed_form(timeout=1e-3)  # far too short for sympy: the child is killed
    assert cf.status == "timeout" and cf.solutions is None and "within 0.001 s" in cf.message
    _nothing_left(before)
    d = m.derive()
    assert d.equilibrium_kind == "numeric" and d.equilibrium_source == "solved"
    assert d.closed_form_status == "timeout" and "equilibrium_guess" in d.equilibrium_message
    assert "within 0.001 s" in capsys.readouterr().err  # not silent
    assert d.to_dict()["closed_form_status"] == "timeout"
    x_ref = brentq(lambda x: -x + 0.5 * np.tanh(x) + 0.3 * np.exp(-x), -5, 5)
    (x_eq,) = d.solve_equilibrium().values()
    assert x_eq == pytest.approx(x_ref, abs=1e-10)
    _nothing_left(before)


def test_closed_form_used_by_the_derivation_is_stated():
    text = open(EX + "hutchinson.toml").read().replace('equilibrium = { x = "K" }',
                                                       "equilibrium_guess = { x = 0.9 }")
    d = DDEModel.from_string(text).derive()
    assert d.equilibrium["x"] == sp.Symbol("K") and d.closed_form_status == "found"
    assert "closed form" in d.equilibrium_message
    assert DDEModel.from_toml(EX + "hayes.toml").derive().closed_form_status == "not-needed"


def test_solved_once_per_model_and_never_warm(monkeypatch):
    from ddecont.models.equilibria import equilibria

    calls = []
    real = cfm.solve_closed_form
    monkeypatch.setattr(cfm, "solve_closed_form", lambda *a, **k: calls.append(1) or real(*a, **k))
    m = DDEModel.from_toml(EX + "two_delays.toml")
    res = equilibria(m, "a", (-2.0, -1.0))
    assert calls == [1] and m.closed_form_equilibria() is m.closed_form_equilibria()
    assert len(res.branches) == 3  # x = 0, +-sqrt(-(a + b)/c) with -(a + b)/c in [0.5, 1.5]
    # a new process (model) on the same file: read from the cache, not solved
    m2 = DDEModel.from_toml(EX + "two_delays.toml")
    sols = m2.closed_form_equilibria()
    assert calls == [1]
    _same(sols, CLOSED["two_delays"], {sp.Symbol(p): v for p, v in m2.defaults.items()})


def test_tampered_entry_is_refused_and_solved_again(capsys):
    m = DDEModel.from_toml(EX + "hutchinson.toml")
    key = m._cache[0]
    bad = {"kind": "model-closed-form", "status": "found", "message": "x", "seconds": 0.1,
           "timeout": 10.0, "solutions": [["__import__('os').system('false')"]]}
    _cache.store(cfm.ENTRY, key, bad)
    cf = m.closed_form()
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "rejected" in err  # one warning line
    assert cf.status == "found"
    _same(cf.solutions, CLOSED["hutchinson"], {sp.Symbol("K"): m.defaults["K"]})
    assert _cache.load(cfm.ENTRY, key)["solutions"] == [["0"], ["K"]]


def test_parse_solutions_refuses_code_and_complex_values():
    rows = [["__import__('os')"], ["1 + I"], ["a.b"], ["sqrt(a)/2"]]
    (s,) = cfm.parse_solutions(rows, ("x",), ("a",))
    assert s["x"] == sp.sqrt(a) / 2
    with pytest.raises(ValueError):
        cfm.parse_solutions([["a", "b"]], ("x",), ("a",))


def test_no_child_possible_is_a_stated_failure(monkeypatch):
    class Ctx:  # as in a daemonic worker process, which may not have children
        def __getattr__(self, name):
            return getattr(multiprocessing.get_context(), name)

        def Process(self, *a, **k):  # noqa: N802
            p = multiprocessing.get_context().Process(*a, **k)
            p.start = lambda: (_ for _ in ()).throw(AssertionError("daemonic"))
            return p

    monkeypatch.setattr(cfm, "_context", Ctx)
    m = DDEModel(["x"], ["-x(t) + a*x(t - tau)"], {"a": 0.5, "tau": 1.0},
                 equilibrium_guess={"x": 0.5})
    cf = m.closed_form()
    assert cf.status == "failed" and "cannot start a solver process" in cf.message
    assert multiprocessing.active_children() == []
