"""Hopf curve of the Hayes equation f = lam - a - b exp(-lam tau) against its closed form.

With lam = i omega: i omega - a - b (cos omega tau - i sin omega tau) = 0, so
    Re: -a - b cos(omega tau) = 0,   Im: omega + b sin(omega tau) = 0,
    b = -omega / sin(omega tau),     a = -b cos(omega tau) = omega cot(omega tau).
As omega -> 0: a -> 1/tau, b -> -1/tau, where the Hopf curve meets the fold line
a + b = 0 (f(0) = -a - b) and f'(0) = 1 + b tau = 0: the Bogdanov-Takens point.
"""

import numpy as np
import pytest
from scipy.optimize import brentq
from scipy.special import lambertw

from ddecont.bifurcation import (bogdanov_takens, find_starts, hopf_system, turning_point,
                                 type_change)
from ddecont.characteristic import CharacteristicFunction
from ddecont.continuation import ContinuationParameters

TAU = 1.3


@pytest.fixture(scope="module")
def cf():
    return CharacteristicFunction.from_string("lam - a - b*exp(-lam*tau)", ["a", "b", "tau"])


@pytest.fixture(scope="module")
def system(cf):
    return hopf_system(cf, "a", "b", {"tau": TAU})


def closed_form(w, tau=TAU):
    return w / np.tan(w * tau), -w / np.sin(w * tau)


@pytest.fixture(scope="module")
def branch(system):
    w = 1.5
    a, b = closed_form(w)
    start = [w + 0.05, a - 0.03, b + 0.02]  # a rough guess; corrected onto the curve
    return system.continue_curve(
        start, direction=[-1, 0, 0], bounds={"a": (-6, 6), "b": (-6, 6)},
        events=[bogdanov_takens(system), turning_point(system, "a"),
                type_change(system, "b=-2", lambda v: v["b"] + 2)],
        params=ContinuationParameters(h_max=0.2))


def test_points_on_closed_form(branch, cf):
    w, a, b = branch.points.T
    ok = np.abs(w) > 1e-6
    a_cf, b_cf = closed_form(w[ok])
    np.testing.assert_allclose(a[ok], a_cf, atol=1e-10, rtol=1e-10)
    np.testing.assert_allclose(b[ok], b_cf, atol=1e-10, rtol=1e-10)
    # the complex equation itself
    f = cf(1j * w, a=a, b=b, tau=TAU)
    assert np.max(np.abs(f)) < 1e-10
    assert branch.status == "bounds"


def test_passes_bt_into_mirror_branch(branch):
    w = branch.column("omega")
    assert w[0] > 0 and w[-1] < 0  # through omega = 0: the mirror image (-omega, a, b)
    a = branch.column("a")
    assert a.max() <= 1 / TAU + 1e-12  # a = omega cot(omega tau) <= 1/tau


def test_bogdanov_takens_located(branch):
    bt = branch.special("bogdanov-takens")
    assert len(bt) == 1
    w, a, b = bt[0].point
    assert abs(w) < 1e-10
    np.testing.assert_allclose([a, b], [1 / TAU, -1 / TAU], atol=1e-8)
    # a = omega cot(omega tau) is even in omega with its maximum 1/tau at omega = 0:
    # the curve turns in a exactly there
    tp = branch.special("turning-point", parameter="a")
    assert len(tp) == 1
    np.testing.assert_allclose(tp[0].point[1:], [1 / TAU, -1 / TAU], atol=1e-8)


def test_user_type_change_located(branch):
    # b = -2 on the curve: omega / sin(omega tau) = 2, solved independently by brentq
    hits = branch.special("b=-2")
    w_pos = brentq(lambda w: w / np.sin(w * TAU) - 2, 0.1, np.pi / TAU - 1e-9)
    # the branch starts at omega = 1.5 (b = -1.62), runs down to BT (b = -1/tau) and out
    # along the mirror image omega < 0 to b = -6: it crosses b = -2 once, at omega < 0
    assert len(hits) == 1 and hits[0].point[0] < 0
    for h in hits:
        np.testing.assert_allclose(abs(h.point[0]), w_pos, atol=1e-9)
        np.testing.assert_allclose(h.point[1:], [w_pos / np.tan(w_pos * TAU), -2], atol=1e-9)


def test_jacobian_matches_finite_differences(system):
    for w in (1.5, 0.3, 1e-4, 1e-9, 0.0, -0.7):
        a, b = (1 / TAU, -1 / TAU) if w == 0 else closed_form(w)
        x = np.array([w, a + 0.1, b - 0.2])
        np.testing.assert_allclose(system.jacobian(x), system.fd_jacobian(x), atol=2e-8)


def rightmost_root(a, b, tau=TAU):
    """lam = a + W_0(b tau exp(-a tau)) / tau: principal Lambert-W branch."""
    return a + complex(lambertw(b * tau * np.exp(-a * tau), 0)) / tau


def test_rightmost_root_formula_is_a_root(cf):
    lam = rightmost_root(0.2, -1.7)
    assert abs(complex(cf(lam, a=0.2, b=-1.7, tau=TAU))) < 1e-12


def test_start_found_by_scanning_rightmost_root(system):
    a0 = 0.2
    starts = find_starts(
        system, "b", (-4.0, -0.5), {"a": a0},
        indicator=lambda v: rightmost_root(v["a"], v["b"], v["tau"]).real,
        guess=lambda v: {"omega": abs(rightmost_root(v["a"], v["b"], v["tau"]).imag)}, n=15)
    assert len(starts) == 1 and starts[0].converged
    w_cf = brentq(lambda w: w / np.tan(w * TAU) - a0, 1e-6, np.pi / TAU - 1e-9)
    v = starts[0].values
    np.testing.assert_allclose([v["omega"], v["a"], v["b"]], [w_cf, a0, -w_cf / np.sin(w_cf * TAU)],
                               atol=1e-10)
    np.testing.assert_allclose(starts[0].crossing, v["b"], atol=1e-9)
