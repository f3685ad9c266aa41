"""Continuation of curves with closed forms: circle, cubic fold, sphere-plane circle."""

import numpy as np
import pytest
from hypothesis import given, settings, strategies as st

from ddecont.continuation import (ContinuationParameters, continue_both_ways, continue_curve,
                                  turning_point_event)


def circle(cx=0.0, cy=0.0, r=1.0):
    F = lambda x: [(x[0] - cx) ** 2 + (x[1] - cy) ** 2 - r ** 2]  # noqa: E731
    J = lambda x: [[2 * (x[0] - cx), 2 * (x[1] - cy)]]  # noqa: E731
    return F, J


@pytest.mark.parametrize("predictor", ["tangent", "secant"])
def test_unit_circle_closed_loop_and_extremes(predictor):
    F, J = circle()
    th0 = 0.3
    b = continue_curve(F, [1.05 * np.cos(th0), 1.05 * np.sin(th0)], jac=J,
                       params=ContinuationParameters(h_max=0.2, predictor=predictor),
                       events=[turning_point_event(0), turning_point_event(1)])
    assert b.status == "closed_loop", b.message
    # points on the circle
    assert np.max(np.abs(np.hypot(b.points[:, 0], b.points[:, 1]) - 1)) < 1e-10
    # the loop closes exactly on the corrected start point
    np.testing.assert_allclose(b.points[-1], b.points[0], atol=1e-14)
    np.testing.assert_allclose(b.points[0], [np.cos(th0), np.sin(th0)], atol=1e-10)
    # covers the whole circle once: polar angle increases monotonically by 2 pi
    ang = np.unwrap(np.arctan2(b.points[:, 1], b.points[:, 0]))
    assert np.all(np.diff(ang) > 0) or np.all(np.diff(ang) < 0)
    assert abs(abs(ang[-1] - ang[0]) - 2 * np.pi) < 1e-10
    # turning points: in x at (+-1, 0), in y at (0, +-1), each once
    tx = sorted(b.special("turning-point", parameter=0), key=lambda e: e.point[0])
    ty = sorted(b.special("turning-point", parameter=1), key=lambda e: e.point[1])
    assert len(tx) == 2 and len(ty) == 2
    np.testing.assert_allclose([e.point for e in tx], [[-1, 0], [1, 0]], atol=1e-8)
    np.testing.assert_allclose([e.point for e in ty], [[0, -1], [0, 1]], atol=1e-8)
    for e in tx + ty:
        np.testing.assert_array_equal(b.points[e.index], e.point)  # inserted in the polyline
        assert e.data["located"]


def test_orientation_and_direction():
    F, J = circle()
    # det([J; t]) > 0 at (1, 0) with J = [2, 0] means t = (0, 1): counter-clockwise
    p3 = ContinuationParameters(max_steps=3)
    b = continue_curve(F, [1, 0], jac=J, params=p3)
    assert b.tangents[0] @ [0, 1] > 0.999 and b.points[-1][1] > 0
    b = continue_curve(F, [1, 0], jac=J, direction=-1, params=p3)
    assert b.tangents[0] @ [0, -1] > 0.999 and b.points[-1][1] < 0
    b = continue_curve(F, [1, 0], jac=J, direction=[0.1, -1], params=p3)
    assert b.tangents[0] @ [0, -1] > 0.999 and b.points[-1][1] < 0
    assert b.status == "max_steps"


def test_cubic_fold_curve_passes_both_turning_points():
    # mu = x^3/3 - x: turning points in mu at x = +-1, mu = -+2/3
    F = lambda z: [z[0] ** 3 / 3 - z[0] - z[1]]  # noqa: E731
    J = lambda z: [[z[0] ** 2 - 1, -1.0]]  # noqa: E731
    b = continue_curve(F, [-2.5, -2.5 ** 3 / 3 + 2.5], jac=J, direction=[1, 0],
                       bounds={0: (-3, 3)}, events=[turning_point_event(1, "mu")])
    assert b.status == "bounds"
    np.testing.assert_allclose(b.points[-1][0], 3, atol=1e-10)  # left the box at x = 3
    x, mu = b.points.T
    assert np.max(np.abs(mu - (x ** 3 / 3 - x))) < 1e-10
    tps = b.special("turning-point", parameter="mu")
    assert len(tps) == 2
    np.testing.assert_allclose(tps[0].point, [-1, 2 / 3], atol=1e-8)
    np.testing.assert_allclose(tps[1].point, [1, -2 / 3], atol=1e-8)
    # x increases monotonically (no backtracking at the folds)
    assert np.all(np.diff(x) > 0)


def test_sphere_plane_circle_in_3d_with_finite_differences():
    # x^2 + y^2 + z^2 = 1, x + y + z = 0: a great circle; max z = sqrt(2/3)
    F = lambda v: [v @ v - 1, v.sum()]  # noqa: E731
    b = continue_curve(F, [0.7, -0.7, 0.05], events=[turning_point_event(2)],
                       params=ContinuationParameters(h_max=0.25))
    assert b.status == "closed_loop"
    assert b.meta["jacobian"] == "finite differences"
    assert np.max(np.abs(np.linalg.norm(b.points, axis=1) - 1)) < 1e-10
    assert np.max(np.abs(b.points.sum(axis=1))) < 1e-10
    z = sorted(e.point[2] for e in b.special("turning-point", parameter=2))
    np.testing.assert_allclose(z, [-np.sqrt(2 / 3), np.sqrt(2 / 3)], atol=1e-8)
    # the extreme point is (-1, -1, 2)/sqrt(6)
    top = max(b.special("turning-point", parameter=2), key=lambda e: e.point[2])
    np.testing.assert_allclose(top.point, np.array([-1, -1, 2]) / np.sqrt(6), atol=1e-8)


def test_both_ways_join_ellipse_arc():
    # ellipse x^2/4 + y^2 = 1, box y in (-0.5, 0.5) around (2, 0): arc between y = -+0.5
    F = lambda v: [v[0] ** 2 / 4 + v[1] ** 2 - 1]  # noqa: E731
    b = continue_both_ways(F, [2.1, 0.0], bounds={1: (-0.5, 0.5)})
    assert b.status == "bounds"
    ends = sorted([b.points[0][1], b.points[-1][1]])
    np.testing.assert_allclose(ends, [-0.5, 0.5], atol=1e-10)
    np.testing.assert_allclose(abs(b.points[0][0]), 2 * np.sqrt(0.75), atol=1e-10)
    assert np.all(np.diff(b.points[:, 1]) > 0) or np.all(np.diff(b.points[:, 1]) < 0)
    k = b.meta["start_index"]
    np.testing.assert_allclose(b.points[k], [2, 0], atol=1e-12)
    # tangents consistently oriented along the joined polyline
    chords = np.diff(b.points, axis=0)
    assert np.all(np.einsum("ij,ij->i", chords, b.tangents[1:]) > 0)
    assert len(b.special("bounds", parameter=1)) == 2


@settings(max_examples=12, deadline=None)
@given(cx=st.floats(-3, 3), cy=st.floats(-3, 3), r=st.floats(0.2, 5))
def test_circles_any_centre_radius_close(cx, cy, r):
    F, J = circle(cx, cy, r)
    b = continue_curve(F, [cx + 1.02 * r, cy + 0.01 * r], jac=J,
                       params=ContinuationParameters(h_max=0.3 * r, h_initial=0.01 * r))
    assert b.status == "closed_loop"
    assert np.max(np.abs(np.hypot(b.points[:, 0] - cx, b.points[:, 1] - cy) - r)) < 1e-9 * max(1, r)
