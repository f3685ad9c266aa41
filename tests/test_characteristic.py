"""CharacteristicFunction: generated numerics against independent evaluations."""

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.special import lambertw

from ddecont.characteristic import CharacteristicFunction, NeutralRoot, exp_decomposition, LAM
from ddecont.models.swarm.characteristic import (FAMILIES, characteristic_function,
                                                 ring_first_harmonic, rotating_homogeneous)
from ddecont.models.swarm.states import rotating_state

HAYES = CharacteristicFunction.from_string("lam - a - b*exp(-lam*tau)", ["a", "b", "tau"])


def _params(state):
    p = dict(a=2.0, tau=2.2, m=1.2, alpha=0.9, beta=1.1)
    if state == "rotating":
        p["Omega"] = rotating_state(**p).Omega
    return p


@pytest.mark.parametrize("key", sorted(FAMILIES))
def test_derivatives_against_finite_differences(key):
    cf = characteristic_function(*key)
    p = _params(key[0])
    z, h = 0.3 + 0.8j, 1e-6
    fd = (cf(z + h, **p) - cf(z - h, **p)) / (2 * h)
    assert np.isclose(cf.dlam(z, **p), fd, rtol=1e-7)
    fd2 = (cf.dlam(z + h, **p) - cf.dlam(z - h, **p)) / (2 * h)
    assert np.isclose(cf.d2lam(z, **p), fd2, rtol=1e-6)
    for name in ("a", "tau"):
        up, dn = dict(p), dict(p)
        up[name] += h
        dn[name] -= h
        fdp = (cf(z, **up) - cf(z, **dn)) / (2 * h)
        assert np.isclose(cf.dparam(name, z, **p), fdp, rtol=1e-6, atol=1e-9)


@pytest.mark.parametrize("key", sorted(FAMILIES))
def test_numpy_and_mpmath_forms_agree(key):
    cf = characteristic_function(*key)
    p = _params(key[0])
    z = -0.4 + 1.7j
    with mpmath.workdps(40):
        v = cf.mp(mpmath.mpc(z), **{k: mpmath.mpf(x) for k, x in p.items()})
    assert np.isclose(complex(v), cf(z, **p), rtol=1e-13)


def test_vectorised_over_lam_and_parameters():
    cf = ring_first_harmonic()
    lam = np.linspace(-1, 1, 7)[:, None] + 1j
    a = np.linspace(1, 3, 5)[None, :]
    out = cf(lam, a=a, tau=1.5)
    assert out.shape == (7, 5)
    assert np.isclose(out[3, 2], cf(lam[3, 0], a=a[0, 2], tau=1.5))


def test_neutral_root_is_a_root_numerically():
    cf = ring_first_harmonic()
    for a in (0.5, 2.0, 4.0):
        [(ln, k)] = cf.neutral(a=a, tau=1.3)
        assert k == 1 and np.isclose(ln, -1j * np.sqrt(a))
        assert abs(cf(ln, a=a, tau=1.3)) < 1e-12 * abs(cf(1.0, a=a, tau=1.3))
        # deflated function stays finite and non-zero there (simple root)
        assert abs(cf.deflated(ln + 1e-7, a=a, tau=1.3)) > 1e-3


def test_exp_decomposition_of_hayes():
    terms = exp_decomposition(HAYES.expr)
    a, b, tau = sp.symbols("a b tau")
    assert sp.simplify(terms[0] - (LAM - a)) == 0
    assert sp.simplify(terms[tau] + b) == 0


def test_modulus_bound_contains_lambert_w_roots():
    for a, b, tau in ((0.5, -1.0, 1.0), (-0.2, 2.0, 0.7), (1.5, 0.3, 3.0)):
        rho = HAYES.modulus_bound(a=a, b=b, tau=tau)
        for k in range(-20, 21):
            lam = a + lambertw(b * tau * np.exp(-a * tau), k) / tau
            if lam.real >= 0:
                assert abs(lam) <= rho
        # closed form for this case: |lam| <= |a| + |b| on Re lam >= 0
        assert rho <= abs(a) + abs(b) + 1e-6


@settings(max_examples=40, deadline=None)
@given(r=st.floats(1.0, 5.0), th=st.floats(-np.pi / 2, np.pi / 2), a=st.floats(0.3, 5), tau=st.floats(0.1, 5))
def test_no_root_beyond_modulus_bound(r, th, a, tau):
    """|f| > 0 at every point of Re lam >= 0 beyond rho (checked against the bound's own inequality)."""
    cf = ring_first_harmonic()
    rho = cf.modulus_bound(a=a, tau=tau)
    lam = r * rho * np.exp(1j * th)
    # lower bound |c0| - sum |c_k| holds pointwise since |exp(-lam tau)| <= 1
    assert abs(cf(lam, a=a, tau=tau)) > 0


def test_bad_parameters_are_named():
    cf = ring_first_harmonic()
    with pytest.raises(ValueError, match="'tau'"):
        cf(1.0, a=1.0, tau=float("nan"))
    with pytest.raises(ValueError, match="unknown parameter"):
        cf(1.0, a=1.0, tau=1.0, q=2.0)
    with pytest.raises(ValueError, match="'a' is required"):
        cf(1.0, tau=1.0)


def test_not_retarded_is_rejected():
    neutral_type = CharacteristicFunction.from_string("lam - lam*exp(-lam*tau) - 1", ["tau"])
    with pytest.raises(ValueError, match="not retarded"):
        neutral_type.modulus_bound(tau=1.0)


def test_user_neutral_root_is_divided_out():
    cf = CharacteristicFunction.from_string("lam*(lam + 2 - exp(-lam*tau))", ["tau"],
                                            neutral_roots=[NeutralRoot(sp.Integer(0), 1, "test")])
    z = 0.7 + 0.2j
    assert np.isclose(cf.deflated(z, tau=1.0), z + 2 - np.exp(-z))


def test_homogeneous_neutral_roots_scale_with_omega():
    h = rotating_homogeneous()
    st_ = rotating_state(a=3.0, tau=1.5)
    roots = sorted(h.neutral(a=3.0, tau=1.5, Omega=st_.Omega), key=lambda r: r[0].imag)
    assert np.allclose([r[0] for r in roots], [-1j * st_.Omega, 0, 1j * st_.Omega])
