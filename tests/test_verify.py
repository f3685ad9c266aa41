"""mpmath polishing, multiplicity and Newton checks against closed forms."""

import mpmath
import pytest

from ddecont.characteristic import CharacteristicFunction
from ddecont.verify import mp_newton, mp_polish_root, root_multiplicity

SCALAR = CharacteristicFunction.from_string("lam - a - b*exp(-lam*tau)", ["a", "b", "tau"])


def test_polish_lambert_root_to_30_digits():
    # lam = a + W_0(b tau e^{-a tau}) / tau with a = 1/2, b = -2, tau = 1
    r = mp_polish_root(SCALAR, 0.3 + 1.4j, 30, a="0.5", b="-2", tau="1")
    with mpmath.workdps(60):
        exact = mpmath.mpf("0.5") + mpmath.lambertw(-2 * mpmath.exp(mpmath.mpf("-0.5")), 0)
        assert abs(r.root - exact) < mpmath.mpf(10) ** -30
    assert r.converged and r.error_estimate < mpmath.mpf(10) ** -30
    assert r.residual < mpmath.mpf(10) ** -29


def test_polish_at_50_digits_other_branch():
    r = mp_polish_root(SCALAR, -1.4 + 7.6j, 50, a="0.5", b="-2", tau="1")
    with mpmath.workdps(80):
        exact = mpmath.mpf("0.5") + mpmath.lambertw(-2 * mpmath.exp(mpmath.mpf("-0.5")), 1)
        assert abs(r.root - exact) < mpmath.mpf(10) ** -49


def test_multiplicity_of_triple_root():
    cf = CharacteristicFunction.from_string("(lam-1)**3*(lam+2)*exp(lam) + c*0", ["c"])
    r = mp_polish_root(cf, 1.01, 30, multiplicity=3, c=0)
    assert abs(r.root - 1) < mpmath.mpf(10) ** -9
    m = root_multiplicity(cf, r.root, 30, c=0)
    assert m.multiplicity == 3
    # third Taylor coefficient is f'''(1)/3! = 3 e (closed form)
    assert abs(m.coefficients[3] - 3 * mpmath.e) < 1e-8
    assert root_multiplicity(cf, -2, 30, c=0).multiplicity == 1


def test_mp_newton_system_closed_form():
    # x^2 = 2, y = x^3  ->  (sqrt 2, 2 sqrt 2)
    F = lambda x: [x[0] ** 2 - 2, x[1] - x[0] ** 3]  # noqa: E731
    J = lambda x: [[2 * x[0], 0], [-3 * x[0] ** 2, 1]]  # noqa: E731
    res = mp_newton(F, J, [1.5, 2.5], dps=30)
    assert res.converged and res.residual < mpmath.mpf(10) ** -25
    with mpmath.workdps(40):
        assert abs(res.x[0] - mpmath.sqrt(2)) < mpmath.mpf(10) ** -28
        assert abs(res.x[1] - 2 * mpmath.sqrt(2)) < mpmath.mpf(10) ** -28


def test_mp_newton_singular_jacobian_reports_failure():
    F = lambda x: [x[0] ** 2 + 1]  # noqa: E731
    J = lambda x: [[2 * x[0]]]  # noqa: E731
    res = mp_newton(F, J, [0], dps=20)
    assert not res.converged and "singular" in res.message


def test_bad_dps():
    with pytest.raises(ValueError):
        mp_polish_root(SCALAR, 0.3, 5, a=0.5, b=-2, tau=1)
    with pytest.raises(ValueError):
        mp_newton(lambda x: x, lambda x: [[1]], [1], dps=2.5)
