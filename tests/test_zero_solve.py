"""The equilibrium solver :func:`ddecont.roots.zero_solve.solve_zero` (certified Newton, else
``hybr``) gives the answers the former ``scipy.optimize.root`` + polish gave, and the root.

Independent values: for every shipped model with a numerically solved equilibrium (Ivlev,
inertial neuron, Hes1, Shayer-Campbell) and Nicholson's blowflies (solved by
``find_equilibria`` in ``model equilibria``), at many parameter points,

* ``scipy.optimize.root(method="hybr")`` + :func:`~ddecont.roots.newton.polish_zero` from the
  same guess on the model's equilibrium block (the former code path, rerun here), and
* ``mpmath.findroot`` at 30 digits on the right-hand sides written out by hand below with
  mpmath functions (not the generated code), from the same guess;

closed forms for the small systems of the fallback and hostile tests (``x^2 = 1``,
``atan x = 0``, ``x^2 = delta``, the inertial neuron's fold ``x = (a + b) tanh x + J``
solved by mpmath); ``sys.modules`` of a fresh interpreter for the import claim.
"""

import os
import subprocess
import sys
from pathlib import Path

import mpmath as mp
import numpy as np
import pytest

from ddecont.bifurcation.equilibria import find_equilibria
from ddecont.models.equilibria import equilibrium_block
from ddecont.models.file import DDEModel
from ddecont.roots.newton import polish_zero
from ddecont.roots.zero_solve import solve_zero

ROOT = Path(__file__).resolve().parents[1]
MODELS = ROOT / "examples" / "models"
REL = 1e-13


def _ivlev(v, p):
    x, y = v
    fx = 1 - mp.exp(-p["g"] * x)
    return [p["r"] * x * (1 - x / p["K"]) - p["a"] * y * fx,
            p["k"] * p["a"] * y * fx - p["d"] * y - p["m"] * y * y]


def _neuron(v, p):
    x, w = v
    return [w, -p["c"] * w - x + (p["a"] + p["b"]) * mp.tanh(x) + p["J"]]


def _hes1(v, p):
    m, q = v
    return [p["alpha"] / (1 + (q / p["p0"]) ** p["n"]) - p["mu"] * m, p["beta"] * m - p["nu"] * q]


def _shayer(v, p):
    u1, u2 = v
    return [-u1 + p["beta"] * mp.tanh(u1) + p["a12"] * mp.tanh(u2) + p["I1"],
            -u2 + p["beta"] * mp.tanh(u2) + p["a21"] * mp.tanh(u1) + p["I2"]]


def _nicholson(v, p):
    (x,) = v
    return [-p["d"] * x + p["p"] * x * mp.exp(-x / p["x0"])]


#: file, hand-written F(x; p) in mpmath, the file's guess (or given starting values)
NUMERIC = {"ivlev_predator_prey.toml": (_ivlev, [1.0, 1.0]),
           "inertial_neuron.toml": (_neuron, [0.1, 0.0]),
           "hes1.toml": (_hes1, [5.0, 150.0]),
           "shayer_campbell.toml": (_shayer, [0.2, -0.05])}


def _points(model, n, seed):
    rng = np.random.default_rng(seed)
    return [{k: v * (1 + 0.3 * rng.uniform(-1, 1)) for k, v in model.defaults.items()}
            for _ in range(n)]


def _FJ(block, names, vals):
    """``F(x)`` and ``dF/dx`` of an equilibrium block at the parameters ``vals``."""
    def F(x):
        return block.residual({**vals, **dict(zip(names, x))})

    def J(x):
        g = block.gradient({**vals, **dict(zip(names, x))})
        return np.column_stack([g[n] for n in names])
    return F, J


def _hybr(F, J, x0):
    """The former path: ``scipy.optimize.root`` (hybr) with the Jacobian, then polish."""
    from scipy.optimize import root

    with np.errstate(all="ignore"):
        x = polish_zero(F, J, root(F, x0, jac=J, method="hybr").x)
        r = np.max(np.abs(F(x))) if np.all(np.isfinite(x)) else np.inf
    return x, bool(r <= 1e-9 * (1 + np.max(np.abs(x))))


def _mp_root(fmp, x0, vals):
    mp.mp.dps = 30
    try:
        p = {k: mp.mpf(v) for k, v in vals.items()}
        r = mp.findroot(lambda *v: fmp(v, p), [mp.mpf(c) for c in x0], tol=mp.mpf(10) ** -25)
        return np.array([float(c) for c in (r if hasattr(r, "rows") else [r])])
    except (ValueError, ZeroDivisionError, OverflowError):
        return None
    finally:
        mp.mp.dps = 15


def _close(a, b, rel=REL):
    return np.max(np.abs(a - b)) <= rel * max(1.0, np.max(np.abs(b)))


@pytest.mark.parametrize("fname", sorted(NUMERIC))
def test_solve_equilibrium_agrees_with_hybr_and_mpmath(fname):
    """``ModelDerivation.solve_equilibrium`` at 30 points (defaults +- 30%) equals the former
    hybr + polish and the 30-digit mpmath root to 1e-13; both fail at the same points."""
    fmp, guess = NUMERIC[fname]
    model = DDEModel.from_toml(MODELS / fname)
    d = model.derive()
    block, names = d.equilibrium_block(), d.equilibrium_names
    methods = []
    for p in [dict(model.defaults)] + _points(model, 29, seed=len(fname)):
        sol = d.equilibrium_solution(p)
        F, J = _FJ(block, names, p)
        ref, ok = _hybr(F, J, np.array(guess))
        assert sol.converged == ok, (p, sol.message)
        if not ok:
            continue
        methods.append(sol.method)
        assert _close(np.array(list(d.solve_equilibrium(p).values())), ref), (p, sol.message)
        exact = _mp_root(fmp, guess, p)
        assert exact is not None and _close(sol.x, exact), (p, sol.x, exact, sol.message)
    assert len(methods) >= 20 and methods[0] == "newton"  # the defaults: Newton certified


@pytest.mark.parametrize("fname", sorted(NUMERIC) + ["nicholson.toml"])
def test_find_equilibria_multistart_agrees_per_guess(fname):
    """``find_equilibria`` from the multistart spread (as ``model equilibria`` uses it):
    each guess gives the root the former hybr (+ polish) gives from it, to 1e-13, and that
    root is mpmath's (30 digits, started at the answer); the deduplicated set is the same."""
    fmp = NUMERIC.get(fname, (_nicholson,))[0]
    model = DDEModel.from_toml(MODELS / fname)
    block = equilibrium_block(model)
    names = model.variables
    spread = (-10.0, -3.0, -1.0, -0.3, 0.0, 0.3, 1.0, 3.0, 10.0)
    n = len(names)
    guesses = [np.array(g) for g in (np.array(np.meshgrid(*[spread] * n)).reshape(n, -1).T)]
    for p in [dict(model.defaults)] + _points(model, 3, seed=7):
        seen = []
        F, J = _FJ(block, names, p)
        found = find_equilibria(block, names, p, guesses,
                                on_solution=lambda g, s: seen.append((g, s)))
        old = []
        for g, s in seen:
            ref, ok = _hybr(F, J, g)
            ok = ok and np.max(np.abs(F(ref))) <= 1e-10 * (1 + np.max(np.abs(ref)))
            assert s.converged == ok, (p, g, s.message)
            if ok:
                assert _close(s.x, ref), (p, g, s.x, ref, s.message)
                exact = _mp_root(fmp, s.x, p)
                assert exact is not None and _close(s.x, exact)
                if not any(_close(ref, y, 1e-6) for y in old):
                    old.append(ref)
        assert len(found) == len(old) and all(_close(x, y) for x, y in zip(found, old))


def test_singular_jacobian_at_the_guess_goes_to_hybr_and_says_so():
    """``x^2 = 1`` from 0 (``J = 0``): Newton cannot start; hybr gives +-1."""
    s = solve_zero(lambda x: x ** 2 - 1, lambda x: np.diag(2 * x), [0.0])
    assert s.method == "hybr" and "singular" in s.newton and "not certified" in s.message
    assert s.converged and abs(abs(s.x[0]) - 1) <= 1e-15


def test_far_guess_goes_to_hybr():
    """``atan x = 0`` from 10: Newton's first step overshoots to -139 (it diverges from
    |x| > 1.39); the contraction test refuses it, hybr reaches 0."""
    s = solve_zero(np.arctan, lambda x: np.diag(1 / (1 + x ** 2)), [10.0])
    assert s.method == "hybr" and "contraction" in s.newton
    assert s.converged and abs(s.x[0]) <= 1e-15


def test_near_a_fold_goes_to_hybr():
    """``x^2 = delta`` (``delta = 1e-10``) from 1e-9, between the two roots +-1e-5 that
    merge at the fold ``delta = 0``: the Jacobian is nearly singular, the first step
    throws the iterate to 0.05, where the Jacobian is 5e7 times larger; refused, hybr
    gives a root.  From 2e-5, above the root, Newton is quadratic and certified."""
    F, J = (lambda x: x ** 2 - 1e-10), (lambda x: np.diag(2 * x))
    s = solve_zero(F, J, [1e-9])
    assert s.method == "hybr" and "the Jacobian changed" in s.newton
    assert s.converged and abs(abs(s.x[0]) - 1e-5) <= 1e-20
    s = solve_zero(F, J, [2e-5])
    assert s.method == "newton" and abs(s.x[0] - 1e-5) <= 1e-14 * 1e-5


def test_model_near_its_fold_goes_to_hybr():
    """The inertial neuron near its fold ``s (a + b) = 1`` (``s = sech^2 x``): with
    ``a = cosh^2 x_f - b`` and ``J = x_f - sinh x_f cosh x_f + dJ`` two equilibria lie at
    about ``x_f +- sqrt(dJ / tanh x_f)``.  At ``x_f = 0.1002``, ``dJ = 1e-6`` they straddle
    the file's guess x = 0.1 (0.0970 and 0.1034), where the Jacobian is nearly singular:
    Newton is refused, hybr gives one of the two mpmath roots.  At ``x_f = 0.1`` the
    Jacobian is singular at the guess to rounding and hybr does not move: a status, and
    ``solve_equilibrium`` a ModelError that says so."""
    from ddecont.models.parse import ModelError

    model = DDEModel.from_toml(MODELS / "inertial_neuron.toml")
    d = model.derive()
    b = model.defaults["b"]

    def at(xf, dJ):
        return {**model.defaults, "a": np.cosh(xf) ** 2 - b,
                "J": xf - np.sinh(xf) * np.cosh(xf) + dJ}
    p = at(0.1002, 1e-6)
    s = d.equilibrium_solution(p)
    assert s.method == "hybr" and "the Jacobian changed" in s.newton
    assert "Newton not certified" in s.message
    mp.mp.dps = 30
    try:
        q = {k: mp.mpf(v) for k, v in p.items()}
        roots = [float(mp.findroot(lambda x: _neuron([x, 0], q)[1], mp.mpf(0.1002) + dx))
                 for dx in (-0.003, 0.003)]
    finally:
        mp.mp.dps = 15
    assert roots[0] < 0.0975 and roots[1] > 0.103
    assert s.converged and min(abs(s.x[0] - r) for r in roots) <= 1e-13 and s.x[1] == 0
    s = d.equilibrium_solution(at(0.1, 1e-6))
    assert s.status == "not-converged" and s.method == "hybr" and s.newton
    with pytest.raises(ModelError, match="hybr did not converge"):
        d.solve_equilibrium(at(0.1, 1e-6))


@pytest.mark.parametrize("F, J, why", [
    (lambda x: np.array([np.nan]), lambda x: np.eye(1), "F at the guess"),
    (lambda x: x - 1, lambda x: np.array([[np.inf]]), "J at the guess"),
    (lambda x: np.array([1 / 0.0 if x[0] == 0 else 1.0]), lambda x: np.eye(1), "ZeroDivision"),
    (lambda x: np.zeros(2), lambda x: np.eye(1), "shape"),
])
def test_not_finite_at_the_guess_is_a_status(F, J, why):
    s = solve_zero(F, J, [0.0])
    assert s.status == "not-finite" and s.method == "none" and why in s.message
    assert not s.converged and s.x.tolist() == [0.0]


def test_hostile_systems_give_a_status_not_an_exception():
    """A Jacobian singular everywhere, ``F`` raising once the iterate leaves its domain,
    ``J`` not finite at a guess where ``F`` is exactly 0 (the guess is the answer, as hybr
    returned it), a guess not finite: each a status and a message."""
    s = solve_zero(lambda x: x ** 2 + 1, lambda x: np.zeros((1, 1)), [0.5])
    assert s.status == "not-converged" and s.method == "hybr" and "singular" in s.newton

    def F(x):
        if abs(x[0]) > 20:
            raise ValueError("outside the domain")
        return np.arctan(x)
    s = solve_zero(F, lambda x: np.diag(1 / (1 + x ** 2)), [10.0])
    assert s.method == "hybr" and s.status in ("failed", "converged")
    assert s.status == "converged" or "outside the domain" in s.message
    assert not s.converged or abs(s.x[0]) <= 1e-15
    s = solve_zero(lambda x: x - 1, lambda x: np.array([[np.nan]]), [1.0])  # F(1) = 0
    assert s.converged and s.method == "guess" and s.x.tolist() == [1.0]
    s = solve_zero(lambda x: x, lambda x: np.eye(1), [np.nan])
    assert s.status == "not-finite" and s.method == "none"
    with pytest.raises(ValueError, match="tol"):
        solve_zero(lambda x: x, lambda x: np.eye(1), [1.0], tol=0.0)


def test_certified_solve_does_not_import_scipy_optimize():
    """A fresh interpreter solving a certified case (the engine on ``x = cos y, y = sin x``,
    and the Ivlev model at its defaults) never imports ``scipy.optimize``; a refused case
    does (so the check sees the import where it happens)."""
    code = """if True:
        import sys, numpy as np
        from ddecont.roots.zero_solve import solve_zero
        from ddecont.models.file import DDEModel
        F = lambda v: np.array([v[0] - np.cos(v[1]), v[1] - np.sin(v[0])])
        J = lambda v: np.array([[1.0, np.sin(v[1])], [-np.cos(v[0]), 1.0]])
        s = solve_zero(F, J, [0.7, 0.6])
        d = DDEModel.from_toml(sys.argv[1]).derive()
        e = d.equilibrium_solution()
        print(s.method, e.method, "scipy.optimize" in sys.modules)
        s = solve_zero(np.arctan, lambda x: np.diag(1 / (1 + x ** 2)), [10.0])
        print(s.method, "scipy.optimize" in sys.modules)
    """
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    out = subprocess.run([sys.executable, "-c", code, str(MODELS / "ivlev_predator_prey.toml")],
                         env=env, capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    assert out.stdout.split("\n")[:2] == ["newton newton False", "hybr True"]


def test_warm_model_equilibria_imports_no_sympy(cache):
    """``model equilibria`` on Mackey-Glass (its file's equilibrium ``(beta/gamma - 1)^(1/n)``
    and sympy's closed forms are the starts), after a ``model stability`` run has cached the
    model's derivation: the first equilibria run derives the starting points, the second
    evaluates them from the cache without importing sympy and prints the same JSON; the
    nonzero branch starts at mpmath's ``(beta/0.5 - 1)^(1/n)``."""
    import json

    code = """if True:
        import contextlib, io, json, runpy, sys
        sys.argv = ["ddecont", "model", "equilibria", sys.argv[1], "--free", "gamma",
                    "--range", "gamma", "0.5", "1.5", "--json", "--quiet"]
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            try:
                runpy.run_module("ddecont", run_name="__main__")
            except SystemExit as exc:
                assert exc.code in (0, None), exc.code
        print(json.dumps({"out": json.loads(out.getvalue()), "sympy": "sympy" in sys.modules}))
    """
    env = dict(os.environ, PYTHONPATH=str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    r = subprocess.run([sys.executable, "-m", "ddecont", "model", "stability",
                        str(MODELS / "mackey_glass.toml"), "--json"], env=env,
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    runs = []
    for _ in range(2):
        r = subprocess.run([sys.executable, "-c", code, str(MODELS / "mackey_glass.toml")],
                           env=env, capture_output=True, text=True, timeout=600)
        assert r.returncode == 0, r.stderr
        runs.append(json.loads(r.stdout.splitlines()[-1]))
    cold, warm = runs
    assert cold["sympy"] and not warm["sympy"]
    assert warm["out"] == cold["out"]
    pts = warm["out"]["points"]
    mp.mp.dps = 30
    want = float(mp.power(mp.mpf(2) / mp.mpf("0.5") - 1, 1 / mp.mpf("9.65")))
    mp.mp.dps = 15
    starts = sorted(p["x"] for p in pts if p["gamma"] == 0.5)
    assert len(starts) == 2 and starts[0] == 0.0 and abs(starts[1] - want) <= 1e-13 * want
