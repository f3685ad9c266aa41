"""Generalized-Hopf (Bautin) points of model files refined in mpmath (``points --model``).

Independent values: the closed-form conditions written here and solved by ``mpmath.findroot``.
For ``x' = F(x) - a x(t - tau)`` about an equilibrium ``x*`` (by hand, the formula of
:mod:`ddecont.bifurcation.normal_form`: ``q = 1``, ``p = 1 / Delta'(i w)``,
``B(U, V) = F2 u0 v0``, ``C(U, V, W) = F3 u0 v0 w0``, ``Fk`` the k-th derivative of ``F``
at ``x*``)::

    Delta(lam) = lam - F1 + a exp(-lam tau),   Delta'(lam) = 1 - a tau exp(-lam tau),
    c1 = [F2^2 / (2 Delta(2 i w)) + F2^2 / Delta(0) + F3 / 2] / Delta'(i w),   l1 = Re c1 / w,

and the Bautin point is ``Delta(i w) = 0``, ``Re c1 = 0`` in ``(w, a, c)``.
CLOSED: ``F = c x + b x^2 - g x^3`` about ``x* = 0`` (at ``a tau = pi/2``, ``c = 0`` this
is the known ``g* = b^2 (18 - 2 pi) / (15 a)``, see test_criticality).  NUMERIC:
``F = mu + c x + b x^2 - g sinh x``, whose equilibrium is not in closed form and is
refined with the point (``F(x*) = a x*`` appended).
"""

import json

import mpmath

from ddecont.cli import main
from ddecont.models.file import DDEModel
from ddecont.models.points import refine_points

CLOSED = """
variables = ["x"]
parameters = { a = 1.5, c = 0.0, b = 1.0, g = 0.5, tau = 1.1 }
equations = ["c*x(t) - a*x(t - tau) + b*x(t)**2 - g*x(t)**3"]
equilibrium = { x = 0 }
"""
NUMERIC = """
variables = ["x"]
parameters = { a = 1.5, c = 3.0, b = 1.0, g = 3.0, tau = 1.1, mu = 0.05 }
equations = ["mu + c*x(t) - a*x(t - tau) + b*x(t)**2 - g*sinh(x(t))"]
"""


def _curve(p1, p2, fixed, points):
    return type("C", (), {"kind": "hopf", "p1": p1, "p2": p2, "fixed": fixed,
                          "special_points": points})()


def _conditions(w, a, tau, F1, F2, F3):
    """``[Re Delta(i w), Im Delta(i w), Re c1]`` (module docstring)."""
    def delta(z):
        return z - F1 + a * mpmath.exp(-z * tau)
    lam = mpmath.mpc(0, w)
    c1 = ((F2 ** 2 / (2 * delta(2 * lam)) + F2 ** 2 / delta(0) + F3 / 2)
          / (1 - a * tau * mpmath.exp(-lam * tau)))
    h = delta(lam)
    return [mpmath.re(h), mpmath.im(h), mpmath.re(c1)]


def _reference(tau="1.1"):
    """``(w, a, c)`` of the Bautin point of CLOSED (``b = 1``, ``g = 0.5``)."""
    tau, g = mpmath.mpf(tau), mpmath.mpf("0.5")
    return mpmath.findroot(lambda w, a, c: _conditions(w, a, tau, c, 2, -6 * g),
                           [mpmath.mpf(v) for v in (1.489, 1.4926, -0.1005)])


def _reference_numeric():
    """``(w, a, c, x*)`` of the Bautin point of NUMERIC (``b = 1``, ``g = 3``, ``mu = 0.05``)."""
    tau, mu, g = mpmath.mpf("1.1"), mpmath.mpf("0.05"), mpmath.mpf(3)

    def eqs(w, a, c, x):
        F1 = c + 2 * x - g * mpmath.cosh(x)
        F2, F3 = 2 - g * mpmath.sinh(x), -g * mpmath.cosh(x)
        return (_conditions(w, a, tau, F1, F2, F3)
                + [mu + (c - a) * x + x ** 2 - g * mpmath.sinh(x)])
    return mpmath.findroot(eqs, [mpmath.mpf(v) for v in (1.4157, 1.4158, 2.951, 0.035)])


def _digits(text):
    return len(text.split("e")[0].replace("-", "").replace(".", "").lstrip("0"))


def test_closed_form_bautin_point_to_40_digits():
    m = DDEModel.from_string(CLOSED)
    guess = {"type": "generalized-hopf", "a": 1.4926, "c": -0.1005, "omega": 1.4893}
    (r,) = refine_points(m, _curve("a", "c", {"b": 1.0, "g": 0.5, "tau": 1.1}, [guess]), 40)
    assert r["type"] == "generalized-hopf" and r["converged"] and r["digits"] == 40
    assert all(_digits(r[k]) == 40 for k in ("omega", "a", "c"))
    assert "message" not in r
    with mpmath.workdps(70):
        w, a, c = _reference()
        tol = mpmath.mpf(10) ** -39           # 40 significant digits of numbers of size ~1
        assert abs(mpmath.mpf(r["omega"]) - w) < tol
        assert abs(mpmath.mpf(r["a"]) - a) < tol
        assert abs(mpmath.mpf(r["c"]) - c) < tol / 10   # |c| ~ 0.1
        # tau = 1.1 enters as the decimal: the double nearest 1.1 gives another point
        _, a_dbl, _ = _reference(tau=mpmath.mpf(1.1))
        assert abs(a_dbl - a) > 1e-17 and abs(mpmath.mpf(r["a"]) - a_dbl) > 1e-17


def test_numeric_equilibrium_bautin_point_refines_the_equilibrium_too():
    m = DDEModel.from_string(NUMERIC)
    assert m.derive().equilibrium_kind == "numeric"
    guess = {"type": "generalized-hopf", "a": 1.4158, "c": 2.9511, "omega": 1.4157,
             "x_eq": 0.03496}
    fixed = {"b": 1.0, "g": 3.0, "tau": 1.1, "mu": 0.05}
    (r,) = refine_points(m, _curve("a", "c", fixed, [guess]), 30)
    assert r["converged"] and set(r) >= {"omega", "a", "c", "x_eq"}
    with mpmath.workdps(60):
        w, a, c, x = _reference_numeric()
        tol = mpmath.mpf(10) ** -29
        for key, want in (("omega", w), ("a", a), ("c", c), ("x_eq", x)):
            assert abs(mpmath.mpf(r[key]) - want) < tol * max(abs(want), mpmath.mpf("0.01")), key


def test_cli_points_model_reports_the_bautin_point_refined(tmp_path, capsys):
    f = tmp_path / "bautin.toml"
    f.write_text(CLOSED)
    rc = main(["points", "--model", str(f), "--free", "a", "c", "--range", "a", "0.5", "3",
               "--range", "c", "-2", "1", "--json", "--quiet", "--digits", "32"])
    assert rc == 0
    pts = json.loads(capsys.readouterr().out)["points"]
    (r,) = [p for p in pts if p["type"] == "generalized-hopf"]
    assert r["converged"] and r["digits"] == 32 and _digits(r["a"]) == 32
    with mpmath.workdps(60):
        w, a, c = _reference()
        tol = mpmath.mpf(10) ** -31
        assert abs(mpmath.mpf(r["a"]) - a) < tol and abs(mpmath.mpf(r["omega"]) - w) < tol
        assert abs(mpmath.mpf(r["c"]) - c) < tol


def test_degenerate_l1_is_reported_not_converged():
    """A linear equation has l1 = 0 on the whole Hopf curve: the Bautin system is singular
    (no isolated point) and the record says so instead of claiming digits."""
    m = DDEModel.from_toml("examples/models/hayes.toml")
    guess = {"type": "generalized-hopf", "a": -0.5, "b": -1.2, "omega": 1.2}
    (r,) = refine_points(m, _curve("a", "b", {"tau": 1.0}, [guess]), 30)
    assert r["type"] == "generalized-hopf" and r["converged"] is False
    assert r["message"]


def test_curve_bautin_decimals_use_the_decimal_fixed_parameters():
    """The curve's own Bautin refinement (``curve hopf --model``'s ``decimals``) takes
    ``tau = 1.1`` as the decimal too: right to 28 digits, not only to 16."""
    from ddecont.models.analysis import stability_locus
    m = DDEModel.from_string(CLOSED)
    c = stability_locus(m, "hopf", "a", "c", (0.5, 3.0), (-2.0, 1.0)).to_dict()
    (gh,) = [s for s in c["special_points"] if s["type"] == "generalized-hopf"]
    assert gh["status"] == "refined"
    with mpmath.workdps(60):
        w, a, c_ = _reference()
        tol = mpmath.mpf(10) ** -28
        assert abs(mpmath.mpf(gh["decimals"]["a"]) - a) < tol
        assert abs(mpmath.mpf(gh["decimals"]["omega"]) - w) < tol
        assert abs(mpmath.mpf(gh["decimals"]["c"]) - c_) < tol
