"""Double-Hopf points from crossing Hopf branches, against a constructed closed form.

f = (lam - a - b e^{-lam}) (lam - a - c - (b + d) e^{-lam}) with
c = pi/(3 sqrt 3), d = pi/2 - 2 pi/(3 sqrt 3).  Factor 1 has a Hopf pair at
omega when (a, b) = (w cot w, -w/sin w); at w = pi/2: (0, -pi/2).  Factor 2 is
factor 1 with (a, b) shifted by (c, d); at w = pi/3 its Hopf point is
(a + c, b + d) = ((pi/3) cot(pi/3), -(pi/3)/sin(pi/3)) = (pi/(3 sqrt 3), -2 pi/(3 sqrt 3)),
i.e. again (a, b) = (0, -pi/2).  So (0, -pi/2) is a double-Hopf point with
omega1 = pi/2 and omega2 = pi/3.
"""

import numpy as np
import pytest

from ddecont.bifurcation import (hopf_system, intersect_polylines, locate_double_hopf,
                                 double_hopf_system)
from ddecont.characteristic import CharacteristicFunction

BOX = {"a": (-2.0, 2.0), "b": (-3.0, -0.2)}


@pytest.fixture(scope="module")
def setup():
    cf = CharacteristicFunction.from_string(
        "(lam - a - b*exp(-lam))*(lam - a - pi/(3*sqrt(3)) - (b + pi/2 - 2*pi/(3*sqrt(3)))*exp(-lam))",
        ["a", "b"])
    s = hopf_system(cf, "a", "b")
    x1 = s.solve({"omega": 1.5, "a": 0.05, "b": -1.5})
    x2 = s.solve({"omega": 1.0, "a": 0.02, "b": -1.55})
    b1 = s.continue_curve(x1, bounds=BOX, both_ways=True)
    b2 = s.continue_curve(x2, bounds=BOX, both_ways=True)
    return cf, s, b1, b2


def test_double_hopf_closed_form(setup):
    cf, s, b1, b2 = setup
    pts = locate_double_hopf(s, b1, "a", "b", s, b2)
    assert len(pts) == 1
    p = pts[0]
    np.testing.assert_allclose([p.values["a"], p.values["b"]], [0, -np.pi / 2], atol=1e-10)
    np.testing.assert_allclose(sorted(np.abs(p.omegas)), [np.pi / 3, np.pi / 2], atol=1e-10)
    for w in p.omegas:  # both pairs on the imaginary axis
        assert abs(complex(cf(1j * w, a=p.values["a"], b=p.values["b"]))) < 1e-10
    assert p.residual < 1e-10
    assert "double-hopf" == p.to_dict()["kind"]
    assert type(p).from_json(p.to_json()).to_dict() == p.to_dict()


def test_no_self_crossing_double_hopf(setup):
    # each branch runs through BT into its mirror image: overlap, not a double-Hopf point
    _, s, b1, _ = setup
    assert locate_double_hopf(s, b1, "a", "b") == []


def test_double_hopf_system_is_square_with_analytic_jacobian(setup):
    _, s, _, _ = setup
    d = double_hopf_system(s)
    assert d.unknowns == ("omega1", "omega2", "a", "b") and d.n_equations == 4
    x = np.array([1.4, 1.1, 0.1, -1.4])
    np.testing.assert_allclose(d.jacobian(x), d.fd_jacobian(x), atol=1e-8)


def test_intersect_polylines_known_crossings():
    P = np.array([[0, 0], [2, 2], [4, 0]], dtype=float)
    Q = np.array([[0, 1], [4, 1]], dtype=float)
    hits = intersect_polylines(P, Q)
    np.testing.assert_allclose(sorted(h[4][0] for h in hits), [1, 3])
    np.testing.assert_allclose([h[4][1] for h in hits], [1, 1])
    # a figure-eight-like self crossing
    R = np.array([[0, 0], [2, 2], [2, 0], [0, 2]], dtype=float)
    (hit,) = intersect_polylines(R)
    np.testing.assert_allclose(hit[4], [1, 1])
    assert intersect_polylines(P, P + [0, 5]) == []


# locate_double_hopf's options (box, same-pair pre-check, point arrays, solution vector)
def test_point_arrays_box_and_solution_vector(setup):
    _, s, b1, b2 = setup
    (p,) = locate_double_hopf(s, b1.points, "a", "b", s, b2.points, same_pair_rtol=1e-6)
    np.testing.assert_allclose([p.values["a"], p.values["b"]], [0, -np.pi / 2], atol=1e-10)
    assert p.x is not None and np.allclose(p.x, [p.values[u] for u in ("omega1", "omega2", "a", "b")])
    inside = ((-0.1, 0.1), (-1.6, -1.5))
    outside = ((0.5, 1.0), (-1.6, -1.5))
    assert len(locate_double_hopf(s, b1, "a", "b", s, b2, box=inside)) == 1
    assert locate_double_hopf(s, b1, "a", "b", s, b2, box=outside) == []
