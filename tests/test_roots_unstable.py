"""Unstable-root counts of retarded characteristic functions against closed forms."""

import numpy as np
import pytest
import sympy as sp
from scipy.special import lambertw

from ddecont.characteristic import CharacteristicFunction, NeutralRoot
from ddecont.roots.contours import RightHalfDisc
from ddecont.roots.unstable import UnstableCount, UnstableGrid, count_unstable, count_unstable_grid

SCALAR = CharacteristicFunction.from_string("lam - a - b*exp(-lam*tau)", ["a", "b", "tau"])


def lambert_roots(a, b, tau, kmax=60):
    """lam_k = a + W_k(b tau exp(-a tau)) / tau (all roots of lam = a + b exp(-lam tau))."""
    k = np.arange(-kmax, kmax + 1)
    return a + lambertw(b * tau * np.exp(-a * tau), k) / tau


def ring_standin():
    s = ("(m*lam**2+2*alpha*lam - a/2*E)*(m*lam**2 - a/2*E) + "
         "(2*w*(m*lam+alpha) - a/(2*I)*E)*(2*m*w*lam - a/(2*I)*E)")
    s = s.replace("E", "exp(-tau*(lam + I*w))").replace("w", "sqrt(a/m)")
    return CharacteristicFunction.from_string(
        s, ["a", "tau", "m", "alpha", "beta"],
        neutral_roots=[NeutralRoot(sp.sympify("-I*sqrt(a/m)"), 1, "translation")])


@pytest.mark.parametrize("a, b, tau", [(0.5, -2.0, 1.0), (-1.0, 0.5, 2.0), (0.1, -3.0, 2.5),
                                       (-0.5, -4.0, 3.0), (0.2, 1.0, 0.7), (-2.0, -1.0, 0.3),
                                       (0.0, -1.0, 1.4), (0.0, -1.0, 1.8), (0.0, -1.0, 8.0)])
def test_scalar_dde_count_matches_lambert_w(a, b, tau):
    expected = int(np.sum(lambert_roots(a, b, tau).real > 0))
    res = count_unstable(SCALAR, a=a, b=b, tau=tau)
    assert res.count == expected
    assert res.on_axis == [] and res.status == "ok"
    # every root with Re >= 0 lies inside the contour radius
    lw = lambert_roots(a, b, tau)
    assert np.all(np.abs(lw[lw.real >= 0]) <= res.rho * (1 + 1e-9))


def test_hopf_point_roots_on_axis_reported_not_counted():
    # lam = -exp(-lam tau): lam = +-i exactly at tau = pi/2
    res = count_unstable(SCALAR, a=0.0, b=-1.0, tau=np.pi / 2)
    assert res.count == 0
    assert res.status == "on-axis"
    got = sorted(res.on_axis, key=lambda zk: zk[0].imag)
    assert len(got) == 2
    assert abs(got[0][0] + 1j) < 1e-10 and abs(got[1][0] - 1j) < 1e-10
    assert [k for _, k in got] == [1, 1]
    # just after the Hopf point both roots are unstable
    assert count_unstable(SCALAR, a=0.0, b=-1.0, tau=np.pi / 2 + 1e-6).count == 2
    assert count_unstable(SCALAR, a=0.0, b=-1.0, tau=np.pi / 2 - 1e-6).count == 0


def test_real_root_at_zero_on_axis():
    # lam = a + b exp(-lam tau) with a = -b has the root 0 (not declared neutral here)
    res = count_unstable(SCALAR, a=2.0, b=-2.0, tau=1.0)
    lw = lambert_roots(2.0, -2.0, 1.0)
    assert res.count == int(np.sum(lw.real > 1e-8))
    assert len(res.on_axis) == 1 and abs(res.on_axis[0][0]) < 1e-10


@pytest.mark.parametrize("b, tau", [(-2.0, 1.0), (1.5, 2.0), (-0.5, 3.0)])
def test_neutral_root_at_zero_divided_out(b, tau):
    cf = CharacteristicFunction.from_string("lam + b - b*exp(-lam*tau)", ["b", "tau"],
                                            neutral_roots=[NeutralRoot(sp.Integer(0))])
    lw = lambert_roots(-b, b, tau)
    lw = lw[np.abs(lw) > 1e-9]  # drop the neutral root
    res = count_unstable(cf, b=b, tau=tau)
    assert res.count == int(np.sum(lw.real > 0))
    assert res.on_axis == []
    assert res.neutral_roots_divided == [(0j, 1)]


@pytest.mark.parametrize("a, b, tau, w", [(0.5, -2.0, 1.0, 0.7), (-1.0, 0.5, 2.0, 1.3),
                                          (0.1, -3.0, 2.5, 0.2)])
def test_complex_neutral_root_on_axis_divided_out(a, b, tau, w):
    cf = CharacteristicFunction.from_string("(lam + I*w)*(lam - a - b*exp(-lam*tau))",
                                            ["a", "b", "tau", "w"],
                                            neutral_roots=[NeutralRoot(sp.sympify("-I*w"))])
    assert not cf.real_coefficients
    res = count_unstable(cf, a=a, b=b, tau=tau, w=w)
    assert res.count == int(np.sum(lambert_roots(a, b, tau).real > 0))
    assert res.on_axis == []


def _dense_count(cf, n=200_000, **p):
    """Independent brute-force winding number of the deflated function (uniform samples)."""
    R = 1.05 * cf.modulus_bound(**p)
    _, z = RightHalfDisc(R).sample(n // 2)
    g = cf.deflated(z, **p)
    d = np.angle(np.roll(g, -1) / g)
    assert np.max(np.abs(d)) < 0.5  # brute force resolved
    return int(np.rint(d.sum() / (2 * np.pi)))


RING = ring_standin()


@pytest.mark.parametrize("a, tau", [(3.243, 1.5), (3.243, 1.6), (1.0, 1.0), (5.0, 4.0),
                                    (0.5, 0.2), (2.0, 3.0), (4.5, 0.9)])
def test_ring_counts_match_brute_force(a, tau):
    p = dict(a=a, tau=tau, m=1.0, alpha=1.0, beta=1.0)
    res = count_unstable(RING, **p)
    assert res.count == _dense_count(RING, **p)
    ln = RING.neutral(**p)[0][0]
    assert abs(ln + 1j * np.sqrt(a)) < 1e-14


def test_ring_hopf_crossing_near_tau_156():
    p = dict(a=3.243, m=1.0, alpha=1.0, beta=1.0)
    assert count_unstable(RING, tau=1.5, **p).count == 0
    assert count_unstable(RING, tau=1.6, **p).count == 1


def test_grid_matches_scalar_counts():
    A, T = np.meshgrid(np.linspace(0.5, 5, 6), np.linspace(0.2, 4, 5))
    g = count_unstable_grid(RING, {"a": A, "tau": T}, m=1.0, alpha=1.0, beta=1.0)
    assert g.count.shape == A.shape and g.n_failed == 0
    for i in range(A.size):
        p = dict(a=A.flat[i], tau=T.flat[i], m=1.0, alpha=1.0, beta=1.0)
        assert g.count.flat[i] == count_unstable(RING, **p).count
    back = UnstableGrid.from_json(g.to_json())
    assert np.array_equal(back.count, g.count)


def test_grid_hands_on_axis_points_to_scalar_path():
    g = count_unstable_grid(SCALAR, {"tau": np.array([1.0, np.pi / 2, 2.0])}, a=0.0, b=-1.0)
    assert g.count.tolist() == [0, 0, 2]
    assert list(g.on_axis) == [1] and len(g.on_axis[1]) == 2
    assert g.status.tolist() == ["ok", "on-axis", "ok"]


def test_bad_input():
    with pytest.raises(ValueError):
        count_unstable(SCALAR, a=np.nan, b=1.0, tau=1.0)
    with pytest.raises(ValueError):
        count_unstable(SCALAR, a=0.0, b=1.0, tau=-1.0)
    with pytest.raises(ValueError):
        count_unstable(SCALAR, a=0.0, b=1.0)
    with pytest.raises(ValueError):
        count_unstable(SCALAR, a=0.0, b=1.0, tau=1.0, safety=0.9)
    with pytest.raises(ValueError):
        count_unstable_grid(SCALAR, {"tau": [1.0, np.inf]}, a=0.0, b=1.0)


def test_json_roundtrip():
    res = count_unstable(SCALAR, a=0.0, b=-1.0, tau=np.pi / 2)
    back = UnstableCount.from_json(res.to_json())
    assert back.count == res.count and back.on_axis == res.on_axis and back.rho == res.rho
