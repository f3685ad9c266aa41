"""locate_double_hopf's options (box, same-pair pre-check, point arrays), on the constructed
closed form of test_bifurcation_double_hopf.py: a double-Hopf point at (a, b) = (0, -pi/2)
with omega1 = pi/2, omega2 = pi/3."""

import numpy as np
import pytest

from ddecont.bifurcation import hopf_system, locate_double_hopf
from ddecont.characteristic import CharacteristicFunction

BOX = {"a": (-2.0, 2.0), "b": (-3.0, -0.2)}


@pytest.fixture(scope="module")
def setup():
    cf = CharacteristicFunction.from_string(
        "(lam - a - b*exp(-lam))*(lam - a - pi/(3*sqrt(3)) - (b + pi/2 - 2*pi/(3*sqrt(3)))*exp(-lam))",
        ["a", "b"])
    s = hopf_system(cf, "a", "b")
    b1 = s.continue_curve(s.solve({"omega": 1.5, "a": 0.05, "b": -1.5}), bounds=BOX,
                          both_ways=True)
    b2 = s.continue_curve(s.solve({"omega": 1.0, "a": 0.02, "b": -1.55}), bounds=BOX,
                          both_ways=True)
    return s, b1, b2


def test_point_arrays_box_and_solution_vector(setup):
    s, b1, b2 = setup
    (p,) = locate_double_hopf(s, b1.points, "a", "b", s, b2.points, same_pair_rtol=1e-6)
    np.testing.assert_allclose([p.values["a"], p.values["b"]], [0, -np.pi / 2], atol=1e-10)
    assert p.x is not None and np.allclose(p.x, [p.values[u] for u in ("omega1", "omega2", "a", "b")])
    inside = ((-0.1, 0.1), (-1.6, -1.5))
    outside = ((0.5, 1.0), (-1.6, -1.5))
    assert len(locate_double_hopf(s, b1, "a", "b", s, b2, box=inside)) == 1
    assert locate_double_hopf(s, b1, "a", "b", s, b2, box=outside) == []
