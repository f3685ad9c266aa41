"""Root location by contour moments against closed forms."""

import numpy as np
import pytest
import sympy as sp
from scipy.special import lambertw

from ddecont.characteristic import CharacteristicFunction, NeutralRoot
from ddecont.roots.contours import Rectangle
from ddecont.roots.locate import RootResult, find_roots, rightmost

SCALAR = CharacteristicFunction.from_string("lam - a - b*exp(-lam*tau)", ["a", "b", "tau"])


def lambert_roots(a, b, tau, kmax=60):
    k = np.arange(-kmax, kmax + 1)
    return a + lambertw(b * tau * np.exp(-a * tau), k) / tau


def _match(found, expected, tol):
    assert len(found) == len(expected)
    for z in expected:
        assert np.min(np.abs(found - z)) < tol * max(1, abs(z))


@pytest.mark.parametrize("a, b, tau", [(0.5, -2.0, 1.0), (-1.0, 0.5, 2.0)])
def test_lambert_w_roots_in_box(a, b, tau):
    box = Rectangle(-3.0, 3.0, -25.0, 25.0)
    res = find_roots(lambda z: SCALAR(z, a=a, b=b, tau=tau),
                     lambda z: SCALAR.dlam(z, a=a, b=b, tau=tau), box)
    lw = lambert_roots(a, b, tau)
    lw = lw[box.contains(lw)]
    assert res.status == "ok"
    _match(res.roots, lw, 1e-12)
    assert np.all(res.multiplicities == 1)
    assert np.all(res.residuals < 1e-10)


def test_polynomial_with_multiple_roots():
    def f(z):
        return (z - 1) ** 3 * (z + 2) * (z - 0.5j) ** 2 * (z - 0.3 - 0.1j)

    def df(z):
        return f(z) * (3 / (z - 1) + 1 / (z + 2) + 2 / (z - 0.5j) + 1 / (z - 0.3 - 0.1j))
    res = find_roots(f, df, Rectangle(-3.0, 3.1, -3.0, 3.2))
    assert res.status == "ok" and res.count == 7
    expected = {1: 3, -2: 1, 0.5j: 2, 0.3 + 0.1j: 1}
    for z, m in expected.items():
        i = np.argmin(np.abs(res.roots - z))
        assert abs(res.roots[i] - z) < 1e-8
        assert res.multiplicities[i] == m


def test_many_roots_need_subdivision():
    roots = np.exp(2j * np.pi * np.arange(12) / 12) * 0.8 + 0.05
    f = lambda z: np.prod(np.asarray(z)[..., None] - roots, axis=-1)  # noqa: E731
    df = lambda z: f(z) * np.sum(1 / (np.asarray(z)[..., None] - roots), axis=-1)  # noqa: E731
    res = find_roots(f, df, Rectangle(-1, 1, -1, 1), max_per_box=3)
    assert res.status == "ok"
    _match(res.roots, roots, 1e-10)


def test_rightmost_matches_lambert_w_order():
    a, b, tau = 0.1, -3.0, 2.5
    res = rightmost(SCALAR, n=6, a=a, b=b, tau=tau)  # three conjugate pairs
    lw = lambert_roots(a, b, tau)
    lw = lw[np.argsort(-lw.real)][:6]
    assert res.status == "ok" and len(res) == 6
    _match(res.roots, lw, 1e-11)
    assert np.all(np.diff(res.roots.real) <= 1e-12)


def test_rightmost_divides_out_neutral_root():
    cf = CharacteristicFunction.from_string("(lam + I*w)*(lam - a - b*exp(-lam*tau))",
                                            ["a", "b", "tau", "w"],
                                            neutral_roots=[NeutralRoot(sp.sympify("-I*w"))])
    res = rightmost(cf, n=3, a=-0.5, b=0.3, tau=1.0, w=0.8)
    lw = lambert_roots(-0.5, 0.3, 1.0)
    lw = lw[np.argsort(-lw.real)][:3]
    _match(res.roots, lw, 1e-10)
    assert np.min(np.abs(res.roots + 0.8j)) > 1e-3


def test_result_json_and_plot():
    import matplotlib
    matplotlib.use("Agg")
    res = rightmost(SCALAR, n=3, a=0.5, b=-2.0, tau=1.0)
    back = RootResult.from_json(res.to_json())
    assert np.array_equal(back.roots, res.roots)
    assert np.array_equal(back.multiplicities, res.multiplicities)
    ax = res.plot()
    off = ax.collections[0].get_offsets()
    assert np.allclose(off[:, 0], res.roots.real) and np.allclose(off[:, 1], res.roots.imag)


def test_bad_input():
    with pytest.raises(ValueError):
        find_roots(np.sin, np.cos, "box")
    with pytest.raises(ValueError):
        rightmost(SCALAR, n=0, a=0.5, b=-2.0, tau=1.0)
