"""Decimal strings and floats as parameter values of the mpmath normal forms.

A string is the decimal it spells (``"0.1"`` is 1/10, made at the working precision), a
float is the double it is (``0.1`` is 0.1000000000000000055...).  Independent values: the
hand-derived conditions below, solved by ``mpmath.findroot`` at more digits.  For
``x' = c x - a x(t - tau) + b x^2 - g x^3`` about ``x* = 0`` (formula of
:mod:`ddecont.bifurcation.normal_form` by hand: ``q = 1``, ``p = 1 / Delta'(i w)``,
``B(U, V) = 2 b u0 v0``, ``C(U, V, W) = -6 g u0 v0 w0``)::

    Delta(lam) = lam - c + a exp(-lam tau),   Delta'(lam) = 1 - a tau exp(-lam tau),
    c1 = [4 b^2 / (2 Delta(2 i w)) + 4 b^2 / Delta(0) - 3 g] / Delta'(i w),  l1 = Re c1 / w,

and the generalized-Hopf (Bautin) point is ``Delta(i w) = 0``, ``Re c1 = 0`` in ``(w, a, c)``.
The Hopf curve is ``a = w / sin(w tau)``, ``c = w cot(w tau)``.
"""

import math

import mpmath
import pytest

from ddecont.models.file import DDEModel
from ddecont.models.normal_form import first_lyapunov, generalized_hopf
from ddecont.models.parse import ModelError

MODEL = """
variables = ["x"]
parameters = { a = 1.5, c = 0.0, b = 1.0, g = 0.5, tau = 1.0 }
equations = ["c*x(t) - a*x(t - tau) + b*x(t)**2 - g*x(t)**3"]
equilibrium = { x = 0 }
"""
STRINGS = {"b": "0.45", "g": "0.1", "tau": "1.1"}
FLOATS = {"b": 0.45, "g": 0.1, "tau": 1.1}


def _c1(w, a, c, tau, b, g):
    """``c1`` and ``Delta(i w)`` by the module docstring's formula."""
    def delta(z):
        return z - c + a * mpmath.exp(-z * tau)
    lam = mpmath.mpc(0, w)
    c1 = ((4 * b ** 2 / (2 * delta(2 * lam)) + 4 * b ** 2 / delta(0) - 3 * g)
          / (1 - a * tau * mpmath.exp(-lam * tau)))
    return c1, delta(lam)


def _bautin_reference(tau, b, g):
    """``(w, a, c)`` of ``Delta(i w) = 0``, ``Re c1 = 0`` by ``findroot``, from a hand guess."""
    def eqs(w, a, c):
        c1, h = _c1(w, a, c, tau, b, g)
        return [mpmath.re(h), mpmath.im(h), mpmath.re(c1)]
    return list(mpmath.findroot(eqs, [mpmath.mpf(v) for v in ("1.49", "1.49", "-0.1")]))


def _hopf_point(w, tau=1.1):
    return {"omega": w, "a": w / math.sin(w * tau), "c": w / math.tan(w * tau)}


def _close(text, want, dps):
    """``text`` (``dps`` significant digits) equals ``want`` to the digits claimed."""
    return abs(mpmath.mpf(text) - want) <= mpmath.mpf(10) ** (1 - dps) * abs(want)


@pytest.mark.parametrize("dps", [30, 45])
def test_generalized_hopf_fixed_as_decimal_strings_and_as_floats(dps):
    m = DDEModel.from_string(MODEL)
    a, b = _hopf_point(1.4), _hopf_point(1.6)          # l1 > 0 at w = 1.4, < 0 at 1.6
    by_text = generalized_hopf(m, "a", "c", a, b, dps=dps, fixed=STRINGS)
    by_float = generalized_hopf(m, "a", "c", a, b, dps=dps, fixed=FLOATS)
    assert by_text.converged and by_float.converged
    with mpmath.workdps(dps + 20):
        decimal = _bautin_reference(*(mpmath.mpf(STRINGS[k]) for k in ("tau", "b", "g")))
        double = _bautin_reference(*(mpmath.mpf(FLOATS[k]) for k in ("tau", "b", "g")))
        for i in range(3):
            assert _close(by_text.mp[i], decimal[i], dps), (i, by_text.mp[i], decimal[i])
            assert _close(by_float.mp[i], double[i], dps), (i, by_float.mp[i], double[i])
            # the two are different points: the test tells a decimal from a double
            assert abs(decimal[i] - double[i]) > 1e-18
            assert abs(mpmath.mpf(by_text.mp[i]) - double[i]) > 1e-18


def test_first_lyapunov_with_digits_takes_decimal_strings_and_floats():
    """``c = 0``, ``tau = 1``: Hopf at ``a = w = pi/2``; ``b``, ``g`` only enter ``l1``."""
    m = DDEModel.from_string(MODEL)
    dps = 40
    with mpmath.workdps(dps + 20):
        half_pi = mpmath.nstr(mpmath.pi / 2, dps + 15)
        want = {}
        for name, vals in (("text", STRINGS), ("float", FLOATS)):
            b, g = mpmath.mpf(vals["b"]), mpmath.mpf(vals["g"])
            c1, h = _c1(mpmath.pi / 2, mpmath.pi / 2, 0, 1, b, g)
            assert abs(h) < mpmath.mpf(10) ** -(dps + 10)
            want[name] = mpmath.re(c1) / (mpmath.pi / 2)
        assert abs(want["text"] - want["float"]) > 1e-17 * abs(want["text"])
    for name, vals in (("text", STRINGS), ("float", FLOATS)):
        params = {"a": half_pi, "c": "0", "tau": 1, "b": vals["b"], "g": vals["g"]}
        nf = first_lyapunov(m, params, half_pi, dps=dps)
        with mpmath.workdps(dps + 20):
            assert abs(nf.mp["l1"] - want[name]) < mpmath.mpf(10) ** (1 - dps) * abs(want[name])
    # a negative frequency string is the conjugate root, at full precision too
    nf = first_lyapunov(m, {**STRINGS, "a": half_pi, "c": 0, "tau": 1},
                        "-" + half_pi, dps=dps)
    with mpmath.workdps(dps + 20):
        assert abs(nf.mp["l1"] - want["text"]) < mpmath.mpf(10) ** (1 - dps) * abs(want["text"])


@pytest.mark.parametrize("fixed, msg", [
    ({"g": "abc"}, "parameter 'g' must be a number"),
    ({"g": "nan"}, "parameter 'g' must be finite"),
    ({"g": "1e400"}, "parameter 'g' must be finite"),
    ({"zz": "0.1"}, "unknown parameter 'zz'"),
    ({"tau": "-0.1"}, "delay tau must be positive"),
])
def test_generalized_hopf_refuses_bad_fixed_values(fixed, msg):
    m = DDEModel.from_string(MODEL)
    with pytest.raises((ModelError, ValueError), match=msg):
        generalized_hopf(m, "a", "c", _hopf_point(1.4), _hopf_point(1.6), fixed=fixed)


def test_hopf_curve_criticality_takes_float_fixed_values_as_the_decimals_typed():
    """A curve's ``fixed`` holds floats (from ``--set``): its Bautin point is that of the
    decimals typed (0.1 is 1/10), as ``curve hopf --model`` reports it, to 30 digits."""
    from ddecont.models.normal_form import decimal_strings, hopf_curve_criticality
    assert decimal_strings({"g": 0.1, "b": "0.45", "n": 3}) == {"g": "0.1", "b": "0.45",
                                                                 "n": "3.0"}
    m = DDEModel.from_string(MODEL)
    curve = type("Curve", (), {"p1": "a", "p2": "c", "fixed": dict(FLOATS),
                               "points": [_hopf_point(w) for w in (1.3, 1.4, 1.6, 1.7)]})()
    out = hopf_curve_criticality(m, curve, dps=30)
    assert [p["criticality"] for p in out["points"]] == ["subcritical"] * 2 + ["supercritical"] * 2
    (gh,) = out["special_points"]
    assert gh["converged"] and gh["between"] == [1, 2]
    with mpmath.workdps(50):
        want = _bautin_reference(*(mpmath.mpf(STRINGS[k]) for k in ("tau", "b", "g")))
        for name, w in zip(("omega", "a", "c"), want):
            assert _close(gh["mp"][name], w, 30), name
