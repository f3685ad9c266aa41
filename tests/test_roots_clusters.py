"""Close zeros versus multiple zeros in :func:`ddecont.roots.find_roots`, against closed forms.

The moments of a large rectangle see two simple zeros closer than about ``1e-4`` of its
size as one double zero; :mod:`ddecont.roots.clusters` checks every multiplicity above one
in nested small squares.  Closed forms: the exact pair of a product, the Lambert-W roots of
``z + 1 + e^{-z} / 2`` (``z = -1 + W_k(-e/2)``) and of ``lam + a + b e^{-lam tau}``
(``lam = -a + W_k(-b tau e^{a tau}) / tau``, double at the branch point
``b tau e^{a tau} = 1/e``, ``lam = -a - 1/tau``).
"""

import mpmath
import numpy as np
import pytest
from scipy.special import lambertw

from ddecont.roots.contours import Rectangle
from ddecont.roots.locate import find_roots

BOX = Rectangle(-6.0, 6.3, -6.1, 6.2)
G_ROOTS = -1 + lambertw(-np.e / 2, np.arange(-3, 3))  # zeros of g(z) = z + 1 + e^{-z}/2


def g(z):
    return z + 1 + 0.5 * np.exp(-z)


def dg(z):
    return 1 - 0.5 * np.exp(-z)


def _in_box(z):
    return z[BOX.contains(z)]


def _close(found, expected, tol):
    assert len(found) == len(expected)
    for z in expected:
        assert np.min(np.abs(found - z)) < tol * max(1.0, abs(z)), (z, found)


@pytest.mark.parametrize("d", [1e-3, 1e-4, 2.2e-5, 1e-5, 1e-6, 1e-7])
@pytest.mark.parametrize("direction", [1.0, 1j])
def test_close_pair_is_two_simple_zeros(d, direction):
    a, b = -0.5 + direction * d / 2, -0.5 - direction * d / 2
    res = find_roots(lambda z: (z - a) * (z - b) * g(z),
                     lambda z: (2 * z - a - b) * g(z) + (z - a) * (z - b) * dg(z), BOX)
    assert res.status == "ok" and res.count == 4
    assert np.all(res.multiplicities == 1)
    _close(res.roots, np.concatenate([[a, b], _in_box(G_ROOTS)]), 1e-12)


@pytest.mark.parametrize("k", [2, 3])
def test_genuine_multiple_zero(k):
    a = 0.3 + 0.2j

    def f(z):
        return (z - a) ** k * np.exp(z) * (z + 2)
    res = find_roots(f, lambda z: f(z) * (k / (z - a) + 1 + 1 / (z + 2)), BOX)
    assert res.status == "ok" and res.count == k + 1
    i = np.argmin(np.abs(res.roots - a))
    assert abs(res.roots[i] - a) < 1e-10 and res.multiplicities[i] == k
    assert sorted(res.multiplicities.tolist()) == [1, k]


def test_square_of_a_quasi_polynomial_has_double_zeros():
    """``g^2`` (as a swarm's mean-field determinant): every zero double."""
    res = find_roots(lambda z: g(z) ** 2, lambda z: 2 * g(z) * dg(z), BOX)
    assert res.status == "ok"
    assert np.all(res.multiplicities == 2)
    _close(res.roots, _in_box(G_ROOTS), 1e-9)


def _lambert(a, b, tau, ks=range(-4, 4)):
    """Lambert-W roots at 40 digits from the double-precision ``a, b, tau`` the function
    uses (scipy's W loses half the digits next to the branch point)."""
    with mpmath.workdps(40):
        a, b, tau = mpmath.mpf(a), mpmath.mpf(b), mpmath.mpf(tau)
        return np.array([complex(-a + mpmath.lambertw(-b * tau * mpmath.exp(a * tau), k) / tau)
                         for k in ks])


@pytest.mark.parametrize("a, tau", [(0.5, 1.0), (-0.2, 2.0)])
def test_quasi_polynomial_double_zero_at_the_branch_point(a, tau):
    b = np.exp(-a * tau - 1) / tau
    f = lambda z: z + a + b * np.exp(-z * tau)  # noqa: E731
    df = lambda z: 1 - b * tau * np.exp(-z * tau)  # noqa: E731
    res = find_roots(f, df, BOX)
    assert res.status == "ok"
    lam = -a - 1 / tau
    i = np.argmin(np.abs(res.roots - lam))
    assert res.multiplicities[i] == 2 and abs(res.roots[i] - lam) < 1e-7
    others = np.delete(res.roots, i)
    assert np.all(np.delete(res.multiplicities, i) == 1)
    ref = _in_box(_lambert(a, b, tau, [k for k in range(-4, 4) if k not in (0, -1)]))
    _close(others, ref, 1e-11)


@pytest.mark.parametrize("rel", [1e-4, -1e-4, 1e-8, -1e-8, 1e-10, -1e-10, 5e-13, -5e-13])
def test_quasi_polynomial_pair_near_the_branch_point(rel):
    """``b`` moved off the double point: two real zeros (``rel < 0``) or a complex pair
    (``rel > 0``) about ``sqrt(2 |rel|) / tau`` apart; their accuracy is ``eps / |f'|``."""
    a, tau = 0.5, 1.0
    b = np.exp(-a * tau - 1) / tau * (1 + rel)
    f = lambda z: z + a + b * np.exp(-z * tau)  # noqa: E731
    df = lambda z: 1 - b * tau * np.exp(-z * tau)  # noqa: E731
    res = find_roots(f, df, BOX)
    assert res.status == "ok" and np.all(res.multiplicities == 1)
    ref = _in_box(_lambert(a, b, tau))
    assert len(res) == len(ref)
    sep = abs(ref[np.argsort(np.abs(ref + 1.5))[:2]] @ [1, -1])
    _close(res.roots, ref, 1e-12 + 1e-14 / sep)


def test_quasi_polynomial_pair_below_resolution_is_a_problem_not_a_double_zero():
    """``b`` off the double point by ``5e-15`` (relative): two zeros ``1e-7`` apart, at the
    rounding level of ``f``; reported as an unresolved cluster with its radius."""
    a, tau = 0.5, 1.0
    b = np.exp(-a * tau - 1) / tau * (1 - 5e-15)
    res = find_roots(lambda z: z + a + b * np.exp(-z * tau),
                     lambda z: 1 - b * tau * np.exp(-z * tau), BOX)
    assert np.all(res.multiplicities == 1)
    if res.status != "ok":
        assert "2 zeros within" in res.message and "not resolved" in res.message
        ref = _lambert(a, b, tau, [k for k in range(-4, 4) if k not in (0, -1)])
        _close(res.roots, _in_box(ref), 1e-11)


def test_unresolvable_pair_is_not_reported_as_double():
    """Two zeros ``1e-10`` apart: whatever is reported, not one double zero."""
    a, b = -0.5 + 5e-11, -0.5 - 5e-11
    res = find_roots(lambda z: (z - a) * (z - b) * g(z),
                     lambda z: (2 * z - a - b) * g(z) + (z - a) * (z - b) * dg(z), BOX)
    assert res.count == 4 and np.all(res.multiplicities == 1)
    if res.status == "ok":
        _close(res.roots, np.concatenate([[a, b], _in_box(G_ROOTS)]), 1e-12)
    else:
        assert "not resolved" in res.message and len(res) == 2
        _close(res.roots, _in_box(G_ROOTS), 1e-12)


@pytest.mark.parametrize("expanded", [False, True])
@pytest.mark.parametrize("c", [1e-11, -1e-11])
def test_pair_across_the_first_cut(c, expanded):
    """``(lam + a)^2 - c e^{-lam T}`` (two variables, two delays ``T = tau1 + tau2``; the
    strip rectangle of tests/test_spectral_strip.py): the pair ``-a +- sqrt(c)`` (``c < 0``:
    ``+- 3.2e-6 i``, straddling the cut ``Im lam = 0`` of the symmetric rectangle, where
    ``f`` is rounding-limited on the small boxes' sides where it is evaluated expanded,
    ``lam^2 + 2 a lam + a^2 - c e^{-lam T}``, as a determinant is) against Lambert W,
    ``lam = -a + (2/T) W_j(+- (T/2) sqrt(c) e^{a T / 2})`` at 40 digits."""
    a, T = 0.5, 5.0
    box = Rectangle(-6.03685, 14.2425, -20.2794, 20.2794)
    if expanded:
        f = lambda z: z * z + 2 * a * z + a * a - c * np.exp(-z * T)  # noqa: E731
    else:
        f = lambda z: (z + a) ** 2 - c * np.exp(-z * T)  # noqa: E731
    res = find_roots(f, lambda z: 2 * (z + a) + c * T * np.exp(-z * T), box)
    with mpmath.workdps(40):
        q = mpmath.sqrt(mpmath.mpf(c)) * T / 2 * mpmath.exp(mpmath.mpf(a) * T / 2)
        ref = np.array([complex(-a + 2 / T * mpmath.lambertw(sg * q, j))
                        for sg in (1, -1) for j in range(-12, 12)])
    ref = ref[box.contains(ref)]
    assert res.status == "ok" and np.all(res.multiplicities == 1)
    _close(res.roots, ref, 1e-9)
    pair = res.roots[np.abs(res.roots + a) < 1e-3]
    assert len(pair) == 2
    _close(pair, ref[np.abs(ref + a) < 1e-3], 1e-12 + 1e-15 / np.sqrt(abs(c)))


def test_branch_point_double_zero_is_noted_with_its_radius():
    a, tau = 0.5, 1.0
    b = np.exp(-a * tau - 1) / tau
    res = find_roots(lambda z: z + a + b * np.exp(-z * tau),
                     lambda z: 1 - b * tau * np.exp(-z * tau), BOX)
    assert res.status == "ok"
    assert "2 zeros within about" in res.message and "taken as one 2-fold zero" in res.message


def test_swarm_mean_field_double_zeros_at_the_translation_bifurcation():
    """``f = g^2 / m^2``, ``g = m lam^2 - alpha lam + a - a e^{-lam tau}``, with the neutral
    ``lam = 0`` (twice) divided out; at ``a tau = alpha`` ``g'(0) = 0``, so ``lam = 0`` stays
    a double zero of the deflated function.  Every zero double; each checked against
    ``mpmath.findroot`` on ``g`` at 30 digits."""
    from ddecont.models.file import DDEModel
    from ddecont.roots.locate import rightmost

    d = DDEModel.from_toml("examples/models/swarm_meanfield.toml").derive()
    res = rightmost(d.cf, n=6, params=d.point({"tau": 1.0}))
    assert res.status == "ok" and len(res) == 6
    assert np.all(res.multiplicities == 2)
    assert abs(res.roots[0]) < 1e-6
    with mpmath.workdps(30):
        for z in res.roots[1:]:
            w = mpmath.findroot(lambda x: x * x - x + 1 - mpmath.exp(-x), mpmath.mpc(z))
            assert abs(complex(w) - z) < 1e-7 * (1 + abs(z))
