"""Defining systems: complex coefficients, extra unknowns, user loci, input checks."""

import numpy as np
import pytest

from ddecont.bifurcation import (DefiningSystem, EquationBlock, hopf_block, hopf_system,
                                 locus_system)
from ddecont.characteristic import CharacteristicFunction


def test_complex_coefficients_distinguish_omega_signs():
    # f = lam - i c - a - b exp(-lam): i(w - c) - a - b e^{-i w} = 0 gives
    #   b = -(w - c)/sin w,  a = (w - c) cot w       (no w -> -w symmetry)
    cf = CharacteristicFunction.from_string("lam - I*c - a - b*exp(-lam)", ["a", "b", "c"])
    assert not cf.real_coefficients
    c = 0.4
    s = hopf_system(cf, "a", "b", {"c": c})
    assert not s.blocks[0].info["regularised"]
    w = 1.2
    x0 = [w, (w - c) / np.tan(w), -(w - c) / np.sin(w)]
    np.testing.assert_allclose(s.residual(x0), 0, atol=1e-14)
    # -w with the same (a, b) is not a solution
    assert np.max(np.abs(s.residual([-w, x0[1], x0[2]]))) > 0.1
    br = s.continue_curve(x0, bounds={"a": (-3, 3), "b": (-3, 3)}, both_ways=True)
    w_, a_, b_ = br.points.T
    np.testing.assert_allclose(a_, (w_ - c) / np.tan(w_), atol=1e-10)
    np.testing.assert_allclose(b_, -(w_ - c) / np.sin(w_), atol=1e-10)
    # through w = c (a = b = 0 there, a regular point of the unregularised system)
    assert w_.min() < c < w_.max()
    x = np.array([0.9, 0.3, -0.5])
    np.testing.assert_allclose(s.jacobian(x), s.fd_jacobian(x), atol=1e-8)


def test_extra_unknown_block():
    # f = lam - Omega - b exp(-lam tau) with Omega fixed by g = Omega^3 + Omega - a = 0:
    # on the Hopf curve Omega = w cot(w tau), b = -w/sin(w tau), a = Omega^3 + Omega
    tau = 1.0
    cf = CharacteristicFunction.from_string("lam - Omega - b*exp(-lam*tau)",
                                            ["Omega", "b", "tau"])
    g = EquationBlock("Omega equation", 1,
                      lambda v: [v["Omega"] ** 3 + v["Omega"] - v["a"]],
                      lambda v: {"Omega": [3 * v["Omega"] ** 2 + 1], "a": [-1.0]},
                      variables=("Omega", "a"))
    s = hopf_system(cf, "Omega", "b", {"tau": tau}).extend(g, unknowns=("a",))
    assert s.unknowns == ("omega", "Omega", "b", "a") and s.n_equations == 3
    w = 1.0
    Om = w / np.tan(w)
    br = s.continue_curve({"omega": w, "Omega": Om, "b": -w / np.sin(w), "a": Om ** 3 + Om},
                          bounds={"a": (-4, 4), "b": (-4, 0)}, both_ways=True)
    w_, Om_, b_, a_ = br.points.T
    ok = np.abs(w_) > 1e-6
    np.testing.assert_allclose(Om_[ok], w_[ok] / np.tan(w_[ok]), atol=1e-10)
    np.testing.assert_allclose(b_[ok], -w_[ok] / np.sin(w_[ok]), atol=1e-10)
    np.testing.assert_allclose(a_, Om_ ** 3 + Om_, atol=1e-10)
    x = np.array([0.7, 0.5, -0.9, 0.6])
    np.testing.assert_allclose(s.jacobian(x), s.fd_jacobian(x), atol=1e-8)


@pytest.mark.parametrize("with_gradient", [True, False])
def test_user_locus(with_gradient):
    # one real equation h(p, q) = q - p^3 + c p = 0 (the cubic fold curve)
    c = 2.0
    h = lambda v: v["q"] - v["p"] ** 3 + v["c"] * v["p"]  # noqa: E731
    gh = (lambda v: {"p": -3 * v["p"] ** 2 + v["c"], "q": 1.0}) if with_gradient else None
    s = locus_system(("p", "q"), [(h, gh)], {"c": c})
    br = s.continue_curve([0.1, 0.0], bounds={"p": (-2, 2)}, both_ways=True)
    p, q = br.points.T
    np.testing.assert_allclose(q, p ** 3 - c * p, atol=1e-10)
    np.testing.assert_allclose(sorted([p[0], p[-1]]), [-2, 2], atol=1e-10)
    np.testing.assert_allclose(s.jacobian([0.5, 0.3]), [[-3 * 0.25 + c, 1.0]], atol=1e-8)


def test_input_checks():
    cf = CharacteristicFunction.from_string("lam - a - b*exp(-lam*tau)", ["a", "b", "tau"])
    with pytest.raises(ValueError, match="not a parameter"):
        hopf_system(cf, "a", "z")
    with pytest.raises(ValueError, match="must differ"):
        hopf_system(cf, "a", "a")
    with pytest.raises(ValueError, match="clashes"):
        hopf_block(cf, omega="tau")
    with pytest.raises(ValueError, match="finite"):
        hopf_system(cf, "a", "b", {"tau": np.nan})
    s = hopf_system(cf, "a", "b", {"tau": 1.0})
    with pytest.raises(ValueError, match="no value for unknown"):
        s.vector({"a": 1.0})
    with pytest.raises(ValueError, match="expected 3 unknowns"):
        s.residual([1.0, 2.0])
    with pytest.raises(ValueError, match="both unknown and fixed"):
        DefiningSystem(("a",), [], {"a": 1.0})
    sq = s.fix(a=0.5)
    with pytest.raises(ValueError, match="one more unknown"):
        sq.continue_curve([1.0, -1.0])
    r = repr(s)
    assert "hopf" in r and "tau=1" in r
