"""``refine_points`` of model files (``ddecont points --model``): precision as claimed.

Independent values, each an mpmath ``findroot`` formulation written here:

* ``x' = -a x(t - t1) - b x(t - t2)`` with ``t1 = 1.1``: the double-Hopf point as the
  self-crossing of the Hopf curve ``(a(w), b(w))``.  The fixed ``t1`` must enter as
  the decimal 1.1: the point computed with the double nearest 1.1 differs by ~1e-15.
* ``x' = mu + 3 tanh x - x - k x(t - tau)`` (equilibrium not in closed form): the
  Bogdanov-Takens point ``F(x) = 0``, ``f(0) = A + k = 0``, ``f'(0) = 1 - k tau = 0``
  with ``A = 1 - 3 sech^2 x``, solved in ``(x, k, tau)``.
"""

import json

import mpmath
import pytest

from ddecont.cli import main
from ddecont.models.file import DDEModel
from ddecont.models.parse import ModelError
from ddecont.models.points import refine_points

from _two_delay_reference import double_hopf_point  # noqa: E402

TWO = """
variables = ["x"]
parameters = { a = -3.0, b = -4.3, t1 = 1.1, t2 = 2.0 }
equations = ["-a*x(t - t1) - b*x(t - t2)"]
"""
BISTABLE = """
variables = ["x"]
parameters = { mu = 0.05, k = 1.2, tau = 2.0 }
equations = ["mu + 3*tanh(x(t)) - x(t) - k*x(t - tau)"]
"""


def _curve(p1, p2, fixed, points, kind="hopf"):
    return type("C", (), {"kind": kind, "p1": p1, "p2": p2, "fixed": fixed,
                          "special_points": points})()


def _two_delay_reference(t1, t2=2):
    """``(omega_low, omega_high, a, b)`` at the current precision."""
    return double_hopf_point(t1, t2, ("2.7", "5.2"))


def _digits(text):
    return len(text.split("e")[0].replace("-", "").replace(".", "").lstrip("0"))


def test_fixed_decimal_parameter_enters_at_full_precision():
    m = DDEModel.from_string(TWO)
    guess = {"type": "double-hopf", "a": -3.04, "b": -4.34, "omegas": [2.74, 5.19],
             "omega1": 2.74, "omega2": 5.19}
    (r,) = refine_points(m, _curve("a", "b", {"t1": 1.1, "t2": 2.0}, [guess]), 30)
    assert r["converged"] and r["digits"] == 30
    assert all(_digits(r[k]) == 30 for k in ("a", "b", "omega1", "omega2"))
    with mpmath.workdps(60):
        w1, w2, a, b = _two_delay_reference(mpmath.mpf("1.1"))
        tol = mpmath.mpf(10) ** -29  # 30 significant digits of numbers of size 1..5
        assert abs(mpmath.mpf(r["a"]) - a) < tol and abs(mpmath.mpf(r["b"]) - b) < tol
        assert abs(mpmath.mpf(r["omega1"]) - w1) < tol and abs(mpmath.mpf(r["omega2"]) - w2) < tol
        # the double-rounded parameter gives another point, beyond 1e-17
        _, _, a_dbl, b_dbl = _two_delay_reference(mpmath.mpf(1.1))
        assert abs(a_dbl - a) > 1e-17 and abs(mpmath.mpf(r["a"]) - a_dbl) > 1e-17


def test_cli_set_value_as_typed_beyond_double_precision(tmp_path, capsys):
    f = tmp_path / "two.toml"
    f.write_text(TWO)
    t1 = "1.1000000000000000000000001"  # float(t1) == 1.1: only the text has the 1e-25
    rc = main(["points", "--model", str(f), "--free", "a", "b", "--range", "a", "-4", "0",
               "--range", "b", "-5", "-4", "--n", "3", "--set", f"t1={t1}", "--json",
               "--quiet", "--digits", "32"])
    assert rc == 0
    (r,) = json.loads(capsys.readouterr().out)["points"]
    assert r["type"] == "double-hopf" and r["converged"]
    with mpmath.workdps(60):
        _, _, a, b = _two_delay_reference(mpmath.mpf(t1))
        _, _, a11, _ = _two_delay_reference(mpmath.mpf("1.1"))
        assert abs(a - a11) > 1e-26  # the 26th digit of t1 moves the point
        assert abs(mpmath.mpf(r["a"]) - a) < mpmath.mpf(10) ** -31
        assert abs(mpmath.mpf(r["b"]) - b) < mpmath.mpf(10) ** -31


def test_bad_exact_value_is_refused():
    m = DDEModel.from_string(TWO)
    with pytest.raises(ModelError, match="t1"):
        refine_points(m, _curve("a", "b", {"t1": 1.1, "t2": 2.0}, []), 30, {"t1": "1.1*2"})


def test_numeric_equilibrium_bogdanov_takens_against_findroot():
    m = DDEModel.from_string(BISTABLE)
    assert m.derive().equilibrium_kind == "numeric"
    guess = {"type": "bogdanov-takens", "k": 1.7465, "tau": 0.5726, "x_eq": -0.2993,
             "omega": 0.0}
    (r,) = refine_points(m, _curve("k", "tau", {"mu": 0.05}, [guess]), 30)
    assert r["converged"] and set(r) >= {"k", "tau", "x_eq"}
    with mpmath.workdps(60):
        mu = mpmath.mpf("0.05")

        def F(x, k, tau):
            A = 1 - 3 / mpmath.cosh(x) ** 2
            return [mu + 3 * mpmath.tanh(x) - x - k * x, A + k, 1 - k * tau]
        x, k, tau = mpmath.findroot(F, (mpmath.mpf("-0.3"), mpmath.mpf("1.75"),
                                        mpmath.mpf("0.57")))
        tol = mpmath.mpf(10) ** -28
        assert abs(mpmath.mpf(r["k"]) - k) < tol and abs(mpmath.mpf(r["tau"]) - tau) < tol
        assert abs(mpmath.mpf(r["x_eq"]) - x) < tol


def test_hayes_model_file_bogdanov_takens_closed_form_at_tau_0_3():
    m = DDEModel.from_toml("examples/models/hayes.toml")
    bt = {"type": "bogdanov-takens", "a": 3.33, "b": -3.34}
    (r,) = refine_points(m, _curve("a", "b", {"tau": 0.3}, [bt]), 30)
    assert r["converged"]
    with mpmath.workdps(50):
        third = 1 / mpmath.mpf("0.3")  # a = 1/tau, b = -1/tau
        assert abs(mpmath.mpf(r["a"]) - third) < mpmath.mpf(10) ** -29
        assert abs(mpmath.mpf(r["b"]) + third) < mpmath.mpf(10) ** -29


def test_oscillator_turning_point_closed_form_with_zeta_0_1():
    """x'' + 2 zeta x' + x + k x(t - tau) = 0: the Hopf curve k = |1 - w^2 + 2 i zeta w|
    turns in k at k* = 2 zeta sqrt(1 - zeta^2), w*^2 = 1 - 2 zeta^2, and
    tau* = arg(w^2 - 1 + 2 i zeta w) / w (the first curve), zeta = 0.1 a decimal."""
    m = DDEModel.from_toml("examples/models/oscillator.toml")
    tp = {"type": "turning-point", "k": 0.199, "tau": 1.7, "omega": 0.99, "parameter": "k"}
    (r,) = refine_points(m, _curve("k", "tau", {"zeta": 0.1}, [tp]), 30)
    assert r["converged"]
    with mpmath.workdps(50):
        z = mpmath.mpf("0.1")
        k = 2 * z * mpmath.sqrt(1 - z ** 2)
        w = mpmath.sqrt(1 - 2 * z ** 2)
        tau = mpmath.atan2(2 * z * w, w ** 2 - 1) % (2 * mpmath.pi) / w  # e^{i w tau} k = w^2 - 1 + 2 i zeta w
        tol = mpmath.mpf(10) ** -29
        assert abs(mpmath.mpf(r["k"]) - k) < tol and abs(mpmath.mpf(r["omega"]) - w) < tol
        assert abs(mpmath.mpf(r["tau"]) - tau) < tol


FOLD_CIRCLE = """
variables = ["x"]
parameters = { p = 0.5, q = 0.5, tau = 0.5 }
equations = ["(p**2 + q**2)*x(t) - x(t - tau) - x(t)**3"]
"""  # f = lam - (p^2 + q^2) + e^{-lam tau} at x = 0: the fold curve p^2 + q^2 = 1


def test_fold_curve_turning_points_closed_form():
    m = DDEModel.from_string(FOLD_CIRCLE)
    tps = [{"type": "turning-point", "p": 0.999, "q": 0.01, "parameter": "p"},
           {"type": "turning-point", "p": -0.02, "q": 1.001, "parameter": "q"}]
    r1, r2 = refine_points(m, _curve("p", "q", {"tau": 0.5}, tps, kind="fold"), 30)
    assert r1["converged"] and r2["converged"] and "omega" not in r1
    tol = mpmath.mpf(10) ** -29
    assert abs(mpmath.mpf(r1["p"]) - 1) < tol and abs(mpmath.mpf(r1["q"])) < tol
    assert abs(mpmath.mpf(r2["p"])) < tol and abs(mpmath.mpf(r2["q"]) - 1) < tol
