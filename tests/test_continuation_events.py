"""Events located on the curve for test functions with known zeros."""

import numpy as np

from ddecont.continuation import ContinuationParameters, Event, continue_curve

F = lambda x: [x[0] ** 2 + x[1] ** 2 - 1]  # noqa: E731
J = lambda x: [[2 * x[0], 2 * x[1]]]  # noqa: E731


def test_level_crossings_on_circle():
    ev = Event("x=0.5", lambda x: x[0] - 0.5,
               classify=lambda x, t: {"upper": bool(x[1] > 0)})
    b = continue_curve(F, [0.0, 1.0], jac=J, events=[ev],
                       params=ContinuationParameters(h_max=0.3))
    hits = b.special("x=0.5")
    assert len(hits) == 2
    got = sorted((tuple(h.point) for h in hits), key=lambda p: p[1])
    np.testing.assert_allclose(got, [[0.5, -np.sqrt(3) / 2], [0.5, np.sqrt(3) / 2]], atol=1e-10)
    assert sorted(h.data["upper"] for h in hits) == [False, True]
    for h in hits:
        assert abs(h.value) < 1e-10  # test function ~0 at the located point
        assert abs(h.point @ h.point - 1) < 1e-12  # corrected onto the curve


def test_product_test_function_axis_crossings_in_order():
    # g = x y vanishes at the four axis crossings; from angle 0.2 counter-clockwise they
    # come at angles pi/2, pi, 3 pi/2, 2 pi
    ev = Event("axis", lambda x: x[0] * x[1])
    b = continue_curve(F, [np.cos(0.2), np.sin(0.2)], jac=J, events=[ev],
                       params=ContinuationParameters(h_max=0.4))
    assert b.status == "closed_loop"
    ang = [0.2 + np.mod(np.arctan2(e.point[1], e.point[0]) - 0.2, 2 * np.pi)
           for e in b.special("axis")]
    np.testing.assert_allclose(ang, [np.pi / 2, np.pi, 3 * np.pi / 2, 2 * np.pi], atol=1e-9)
    # recorded arclength is increasing and indices point at the inserted points
    s = [e.arclength for e in b.special("axis")]
    assert np.all(np.diff(s) > 0)
    for e in b.events:
        np.testing.assert_array_equal(b.points[e.index], e.point)
