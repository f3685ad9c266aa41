"""Finite-N theory of the rotating state (exact a/(N-1) sum_{j != i} coupling)."""

import numpy as np
import sympy as sp

from ddecont.models.swarm import derivation as d
from ddecont.models.swarm.characteristic import rotating_nonhomogeneous
from ddecont.models.swarm.finite_n import rotating_nonhomogeneous_finite_n
from ddecont.models.swarm.states import rotating_state

ST = rotating_state(a=2.0, tau=2.0, m=1.0, alpha=1.0, beta=1.0)
P = dict(a=2.0, tau=2.0, Omega=ST.Omega)


def _shape_error(N):
    """Deviation of f_N / quartic from a constant (the functions agree up to a lam-free factor)."""
    fN, q = rotating_nonhomogeneous_finite_n(), rotating_nonhomogeneous()
    zs = np.array([0.3 + 0.5j, -0.2 + 1.1j, 0.8 - 0.4j])
    r = fN(zs, N=N, **P) / q(zs, **P)
    return np.max(np.abs(r / r[0] - 1))


def test_tends_to_the_quartic_like_one_over_n():
    e1, e2, e3 = _shape_error(100), _shape_error(1000), _shape_error(10000)
    assert e3 < 1e-3
    assert 8 < e1 / e2 < 12 and 8 < e2 / e3 < 12  # O(1/N)


def test_matches_the_self_term_identity():
    """Independent algebra: exact non-homogeneous = M_nh + (M_nh - M_hom)/(N - 1) in the N >> 1 matrices
    (the homogeneous family adds the whole delayed coupling a*(j-part); the exact one removes 1/(N-1) of it)."""
    Mnh = d.rotating_family_matrix("nonhomogeneous", mean_field=True)
    Mh = d.rotating_family_matrix("homogeneous", mean_field=True)
    N = 37
    M = Mnh + (Mnh - Mh) / (N - 1)
    vals = {d.a: 2.0, d.tau: 2.0, d.m: 1.0, d.alpha: 1.0, d.beta: 1.0, d.Omega: ST.Omega, d.R: ST.R}
    detf = sp.lambdify(d.lam, M.det().subs(vals), "numpy")
    fN = rotating_nonhomogeneous_finite_n()
    zs = [0.3 + 0.5j, -0.2 + 1.1j, 0.8 - 0.4j]
    r = [complex(detf(z)) / complex(fN(z, N=N, **P)) for z in zs]
    assert np.allclose(r, r[0], rtol=1e-9)


def test_roots_converge_to_quartic_roots():
    q = rotating_nonhomogeneous()
    P4 = sp.Poly(d.rotating_quartic(True), d.lam)
    vals = {d.a: 2.0, d.tau: 2.0, d.m: 1.0, d.alpha: 1.0, d.Omega: ST.Omega}
    roots4 = np.roots([complex(c.subs(vals)) for c in P4.all_coeffs()])
    fN = rotating_nonhomogeneous_finite_n()
    for N, tol in ((1000, 5e-2), (100000, 5e-4)):
        for z0 in roots4:
            z = complex(z0)
            for _ in range(50):
                dz = complex(fN(z, N=N, **P)) / complex(fN.dlam(z, N=N, **P))
                z -= dz
                if abs(dz) < 1e-14:
                    break
            assert abs(z - z0) < tol * max(1, abs(z0))
    assert abs(q(roots4[0], **P)) < 1e-8 * abs(q(1.0, **P))


# ------------------------------------------------------------------------------------ ring
def test_ring_state_relations_match_the_hand_derivation():
    from ddecont.models.swarm.finite_n import W, ring_finite_n_relations

    rel = ring_finite_n_relations()
    Nn = d.N
    # by hand: sum_{j != i} e^{i(theta_j - theta_i)} = -1, so the self term is all that is left
    w_eq = d.m * W**2 - d.a * (1 + sp.cos(W * d.tau) / (Nn - 1))
    assert sp.simplify(rel["W_equation"] - w_eq) == 0
    br2 = (d.alpha + d.a * sp.sin(W * d.tau) / ((Nn - 1) * W)) / W**2
    assert sp.simplify(rel["beta_rho2"] - br2) == 0


def test_ring_first_harmonic_tends_to_eq6_and_keeps_the_translation_root():
    from ddecont.models.swarm.characteristic import ring_first_harmonic
    from ddecont.models.swarm.finite_n import ring_first_harmonic_finite_n, ring_state_finite_n

    cf, rf = ring_first_harmonic_finite_n(), ring_first_harmonic()
    zs = np.array([0.3 + 0.5j, -0.2 + 1.1j, 0.8 - 0.4j])
    errs = []
    for N in (100, 1000, 10000):
        s = ring_state_finite_n(a=2.0, tau=1.3, N=N)
        r = cf(zs, a=2.0, tau=1.3, N=N, W=s["W"]) / rf(zs, a=2.0, tau=1.3)
        errs.append(np.max(np.abs(r / r[0] - 1)))
        scale = abs(cf(1.0, a=2.0, tau=1.3, N=N, W=s["W"]))
        assert abs(cf(-1j * s["W"], a=2.0, tau=1.3, N=N, W=s["W"])) < 1e-12 * scale
    assert 8 < errs[0] / errs[1] < 12 and 8 < errs[1] / errs[2] < 12


def test_finite_n_theory_predicts_the_exact_n_simulation():
    """A run of the exact Eq. (1) with N = 20 agents grows at the rate of the finite-N root, not the N >> 1 one."""
    from ddecont.models.swarm.characteristic import ring_first_harmonic
    from ddecont.models.swarm.finite_n import ring_first_harmonic_finite_n, ring_state_finite_n
    from ddecont.simulate import simulate

    a, tau, N = 3.243, 1.65, 20

    def newton(f, df, z):
        for _ in range(100):
            dz = f(z) / df(z)
            z -= dz
            if abs(dz) < 1e-14:
                break
        return z

    rf = ring_first_harmonic()
    z_mf = newton(lambda z: complex(rf(z, a=a, tau=tau)), lambda z: complex(rf.dlam(z, a=a, tau=tau)),
                  0.07 + 0.41j)
    cf = ring_first_harmonic_finite_n()
    s = ring_state_finite_n(a=a, tau=tau, N=N)
    p = dict(a=a, tau=tau, N=N, W=s["W"])
    zN = newton(lambda z: complex(cf(z, **p)), lambda z: complex(cf.dlam(z, **p)), z_mf)
    run = simulate("ring", a=a, tau=tau, N=N, t_end=150, seed=3)
    assert abs(zN.real - z_mf.real) > 0.3 * z_mf.real  # the finite-N effect is large at N = 20 ...
    assert abs(run.growth_rate - zN.real) < 0.01 * zN.real  # ... and the theory captures it
    assert abs(run.peak_frequency - (s["W"] + zN.imag)) < 1e-3


def test_declared_coefficient_symmetry_holds_numerically():
    """The finite-N functions declare real_coefficients (True: rotating, False: ring) without a symbolic check."""
    from ddecont.models.swarm.finite_n import ring_first_harmonic_finite_n, ring_state_finite_n

    z = 0.37 + 0.81j
    g = rotating_nonhomogeneous_finite_n()
    assert g.real_coefficients
    assert np.isclose(g(np.conj(z), N=30, **P), np.conj(g(z, N=30, **P)), rtol=1e-12)
    f = ring_first_harmonic_finite_n()
    s = ring_state_finite_n(a=2.0, tau=1.3, N=30)
    p = dict(a=2.0, tau=1.3, N=30, W=s["W"])
    assert not f.real_coefficients
    assert not np.isclose(f(np.conj(z), **p), np.conj(f(z, **p)), rtol=1e-3)
