"""Fold lines and zero-Hopf points, against closed forms.

Hayes equation f = lam - a - b exp(-lam tau): f(0) = -a - b, so the fold line is
a + b = 0; on it f'(0) = 1 + b tau vanishes at b = -1/tau (Bogdanov-Takens).

Zero-Hopf test equation f = (lam - c + a)(lam - a - b exp(-lam)) at c = 0: the
first factor has the real root lam = c - a, crossing 0 at a = c = 0; the Hopf
curve of the second factor (a = w cot w, b = -w / sin w) has a = 0 at w = pi/2,
b = -pi/2.  So a zero-Hopf point sits at (a, b) = (0, -pi/2) with omega = pi/2.
"""

import numpy as np
import pytest

from ddecont.bifurcation import (fold_system, hopf_system, type_change, zero_hopf,
                                 bogdanov_takens)
from ddecont.characteristic import CharacteristicFunction

TAU = 0.8


@pytest.fixture(scope="module")
def hayes():
    return CharacteristicFunction.from_string("lam - a - b*exp(-lam*tau)", ["a", "b", "tau"])


def test_fold_line_and_bt_on_it(hayes):
    system = fold_system(hayes, "a", "b", {"tau": TAU})
    bt = type_change(system, "f_lam(0)=0",
                     lambda v: complex(hayes.dlam(0.0, a=v["a"], b=v["b"], tau=v["tau"])).real)
    br = system.continue_curve([0.3, -0.2], bounds={"a": (-3, 3)}, events=[bt], both_ways=True)
    assert br.status == "bounds"
    a, b = br.points.T
    np.testing.assert_allclose(a + b, 0, atol=1e-12)
    np.testing.assert_allclose(sorted([a[0], a[-1]]), [-3, 3], atol=1e-10)
    hits = br.special("f_lam(0)=0")
    assert len(hits) == 1
    np.testing.assert_allclose(hits[0].point, [1 / TAU, -1 / TAU], atol=1e-9)
    np.testing.assert_allclose(system.jacobian([0.3, -0.3]), system.fd_jacobian([0.3, -0.3]),
                               atol=1e-9)


def test_fold_needs_real_coefficients():
    cf = CharacteristicFunction.from_string("lam - I*a - b*exp(-lam)", ["a", "b"])
    with pytest.raises(ValueError, match="complex coefficients"):
        fold_system(cf, "a", "b")


def test_zero_hopf_located():
    cf = CharacteristicFunction.from_string("(lam - c + a)*(lam - a - b*exp(-lam))",
                                            ["a", "b", "c"])
    system = hopf_system(cf, "a", "b", {"c": 0.0})
    x0 = system.solve({"omega": 1.4, "a": 0.2, "b": -1.4})
    br = system.continue_curve(x0, bounds={"a": (-1.5, 0.9)}, both_ways=True,
                               events=[zero_hopf(system, cf), bogdanov_takens(system)])
    zh = br.special("zero-hopf")
    assert len(zh) == 1
    np.testing.assert_allclose(zh[0].point, [np.pi / 2, 0, -np.pi / 2], atol=1e-9)
    assert abs(zh[0].data["omega"] - np.pi / 2) < 1e-9  # omega != 0: zero-Hopf, not BT
    assert not br.special("bogdanov-takens")  # the box a < 0.9 stops before a -> 1
