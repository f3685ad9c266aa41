"""The engine's Newton on one complex unknown (ddecont.roots.newton) against closed forms."""

import cmath
import math

import mpmath
import numpy as np
import pytest

from ddecont.roots.newton import STATUSES, NewtonRoot, newton, newton_ratio, newton_real


def test_quadratic_convergence_on_a_cube_root_of_unity():
    # f = z^3 - 1, root r = exp(2 pi i / 3); Newton's error obeys e_{k+1} ~ |f''/(2 f')| e_k^2
    # = e_k^2 / |r| = e_k^2
    r = cmath.exp(2j * math.pi / 3)
    f, df = (lambda z: z ** 3 - 1), (lambda z: 3 * z ** 2)
    z0 = r + 0.05 * (1 + 1j)
    errs = [abs(z0 - r)]
    for k in range(1, 4):
        res = newton(f, df, z0, maxit=k)
        assert res.iterations == k and not res.converged and res.status == "max-iterations"
        errs.append(abs(res.root - r))
    for e0, e1 in zip(errs[:-1], errs[1:]):
        assert 0.5 < e1 / e0 ** 2 < 2.0
    res = newton(f, df, z0)
    assert res.converged and res.status == "converged" and res.iterations <= 7
    assert abs(res.root - r) <= 4e-16


def test_double_root_needs_multiplicity_two():
    # f = (z - r)^2 (z + 3): plain Newton is linear with rate 1/2, the m = 2 step is quadratic
    r = 1 + 2j
    f = lambda z: (z - r) ** 2 * (z + 3)  # noqa: E731
    df = lambda z: 2 * (z - r) * (z + 3) + (z - r) ** 2  # noqa: E731
    z0 = r + 0.3 - 0.2j
    plain = newton(f, df, z0, maxit=8)
    assert not plain.converged
    ratio = abs(plain.root - r) / abs(newton(f, df, z0, maxit=7).root - r)
    assert 0.45 < ratio < 0.6  # linear convergence, rate -> 1/2
    double = newton(f, df, z0, multiplicity=2)
    assert double.converged and double.iterations <= 8
    assert abs(double.root - r) <= 1e-15 * abs(r)


def test_lambert_w_root_against_mpmath():
    # lam = -exp(-lam)  <=>  lam exp(lam) = -1  <=>  lam = W_k(-1)
    f = lambda z: z + cmath.exp(-z)  # noqa: E731
    df = lambda z: 1 - cmath.exp(-z)  # noqa: E731
    for k, z0 in ((0, 1j), (-1, -1j), (1, -2 + 7.5j), (-2, -2 - 7.5j)):
        res = newton(f, df, z0)
        assert res.converged, res.message
        w = complex(mpmath.lambertw(-1, k))
        assert abs(res.root - w) <= 1e-15 * abs(w)


def test_newton_ratio_logarithmic_derivative_form():
    # the same root from g = f'/f: the step is 1 / g
    w = complex(mpmath.lambertw(-1, 0))

    def ratio(z):
        fz = z + cmath.exp(-z)
        return (0.0, 1.0) if fz == 0 else (1.0, (1 - cmath.exp(-z)) / fz)

    res = newton_ratio(ratio, 1j)
    assert res.converged and abs(res.root - w) <= 1e-15 * abs(w)


def test_non_converging_iterations_are_flagged():
    # z^2 + 1 from a real start: real iterates never reach +-i
    res = newton(lambda z: z * z + 1, lambda z: 2 * z, 0.5, maxit=40)
    assert not res.converged and res.status == "max-iterations" and res.iterations == 40
    assert abs(res.root.imag) == 0.0
    # exp has no root: every step is 1
    res = newton(cmath.exp, cmath.exp, 0.0, maxit=10)
    assert res.status == "max-iterations" and res.root == -10 and res.step == 1.0
    # f' = 0 at the start
    res = newton(lambda z: z * z + 1, lambda z: 2 * z, 0.0)
    assert res.status == "zero-derivative" and res.iterations == 0 and res.root == 0
    # f not finite
    res = newton(lambda z: complex(math.inf, 0), lambda z: 1.0, 1.0)
    assert res.status == "not-finite" and not res.converged
    assert all(r.status in STATUSES for r in (res,))


def test_step_limit_and_region():
    f, df = (lambda z: z * z + 1), (lambda z: 2 * z)
    # from 0.01 + 0.01j the first step is about 50 long
    res = newton(f, df, 0.01 + 0.01j, max_step=1.0)
    assert res.status == "step-limit" and res.root == 0.01 + 0.01j and res.iterations == 0
    res = newton(f, df, 0.01 + 0.01j, radius=1.0)
    assert res.status == "left-region" and res.iterations == 1 and abs(res.root) > 1
    # a start near the root stays in a small disc and converges there
    res = newton(f, df, 0.1 + 0.9j, center=1j, radius=0.2)
    assert res.converged and abs(res.root - 1j) < 1e-15


def test_exact_root_and_truth_value():
    res = newton(lambda z: z - 2, lambda z: 1.0, 2.0)
    assert res.converged and res.iterations == 0 and res.step == 0.0
    with pytest.raises(TypeError):
        bool(res)
    assert isinstance(res, NewtonRoot)


def test_bad_parameters():
    f, df = (lambda z: z), (lambda z: 1.0)
    for kw in ({"multiplicity": 0}, {"multiplicity": 1.5}, {"tol": 0.0}, {"tol": math.nan},
               {"maxit": 0}, {"maxit": True}):
        with pytest.raises(ValueError):
            newton(f, df, 1.0, **kw)


def test_newton_real_hopf_point_of_a_scalar_dde():
    # f(lam; tau) = lam + exp(-lam tau): Hopf point lam = i at tau = pi/2
    F = lambda w, t: 1j * w + cmath.exp(-1j * w * t)  # noqa: E731

    def J(w, t):
        e = cmath.exp(-1j * w * t)
        return 1j - 1j * t * e, -1j * w * e

    res = newton_real(F, J, [0.8, 1.2], max_relative_step=(np.inf, 0.5))
    assert res.converged, res.message
    assert abs(res.root[0] - 1.0) < 1e-14 and abs(res.root[1] - math.pi / 2) < 1e-14
    # a far start: tau damped to at most half its value a step, so it stays positive
    taus = [newton_real(F, J, [1.0, 10.0], maxit=k, max_relative_step=(np.inf, 0.5)).root[1]
            for k in range(1, 6)]
    prev = 10.0
    for t in taus:
        assert 0 < t and abs(t - prev) <= 0.5 * prev * (1 + 1e-15)
        prev = t


def test_newton_real_singular_jacobian_flagged():
    res = newton_real(lambda a, b: complex(a + b, a + b), lambda a, b: (1 + 1j, 1 + 1j), [1.0, 2.0])
    assert res.status == "zero-derivative" and not res.converged


def test_polish_zero_reaches_rounding_from_a_solver_tolerance():
    """``polish_zero`` on ``x = cos y, y = sin x`` (the fixed point by mpmath) from a start
    1e-9 off, as scipy's ``root`` leaves it; a singular Jacobian leaves the point as it is."""
    import mpmath

    from ddecont.roots.newton import polish_zero

    mpmath.mp.dps = 30
    ref = mpmath.findroot([lambda x, y: x - mpmath.cos(y), lambda x, y: y - mpmath.sin(x)],
                          (0.8, 0.7))
    ref = np.array([float(ref[0]), float(ref[1])])
    F = lambda v: np.array([v[0] - np.cos(v[1]), v[1] - np.sin(v[0])])  # noqa: E731
    J = lambda v: np.array([[1.0, np.sin(v[1])], [-np.cos(v[0]), 1.0]])  # noqa: E731
    x = polish_zero(F, J, ref + np.array([1e-9, -2e-9]))
    assert np.max(np.abs(x - ref)) < 4e-16
    start = np.array([0.3, 0.2])
    same = polish_zero(lambda v: np.array([v[0] ** 2 + 1.0, 0.0]), lambda v: np.zeros((2, 2)),
                       start)
    assert np.array_equal(same, start)
